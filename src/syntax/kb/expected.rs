//! pest's failures → diagnostics in an author's words.
//!
//! pest reports the grammar rules it tried at the furthest position it
//! reached. [`describe`] is the one table that maps every rule to what an
//! author would call it; rule names never reach the user.

use super::codes;
use super::parser::Rule;
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use pest::error::{Error, ErrorVariant, InputLocation};

/// What the parser could have accepted, as an author says it. The order of
/// the variants is the order in which they are listed in a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Expected {
    Token(&'static str),
    Condition,
    Term,
    Atom,
    Name,
    Variable,
    Number,
    Str,
    Comparison,
    Operator,
    Item,
    EndOfItem,
    Dot,
}

impl Expected {
    fn words(self) -> String {
        match self {
            Expected::Token("[") => "`[` (a confidence)".into(),
            Expected::Token(t) => format!("`{t}`"),
            Expected::Condition => {
                "a condition (an atom such as `p(X)`, `not p(X)` or a comparison)".into()
            }
            Expected::Term => "a term".into(),
            Expected::Atom => "an atom such as `p(X)`".into(),
            Expected::Name => "a lower-case name".into(),
            Expected::Variable => "a variable".into(),
            Expected::Number => "a number".into(),
            Expected::Str => "a string in double quotes".into(),
            Expected::Comparison => "a comparison (`=`, `!=`, `<`, `<=`, `>`, `>=`)".into(),
            Expected::Operator => "an operator".into(),
            Expected::Item => "a fact, a rule, a declaration, an include or a section".into(),
            Expected::EndOfItem => "nothing more in this item".into(),
            Expected::Dot => "`.`".into(),
        }
    }
}

/// The one table from grammar rules to author-facing words.
fn describe(rule: Rule) -> Option<Expected> {
    use Expected::*;
    Some(match rule {
        Rule::dot => Dot,
        Rule::comma => Token(","),
        Rule::colon => Token(":"),
        Rule::arrow => Token("=>"),
        Rule::assign => Token(":="),
        Rule::lparen => Token("("),
        Rule::rparen => Token(")"),
        Rule::lbrace => Token("{"),
        Rule::rbrace => Token("}"),
        Rule::lbracket => Token("["),
        Rule::rbracket => Token("]"),
        Rule::bar => Token("|"),
        Rule::slash => Token("/"),
        Rule::kw_from => Token("from"),
        Rule::kw_when => Token("when"),
        Rule::kw_not => Atom,
        Rule::kw_include | Rule::kw_external | Rule::kw_section | Rule::kw_retract => Item,
        Rule::expr | Rule::compound | Rule::set | Rule::wildcard | Rule::neg | Rule::effect => Term,
        Rule::numeral | Rule::number => Number,
        Rule::string | Rule::string_body => Str,
        Rule::symbol => Name,
        Rule::pred_name => Atom,
        Rule::variable => Variable,
        Rule::atom | Rule::negative | Rule::heads => Atom,
        Rule::condition => Condition,
        Rule::cmp_op => Comparison,
        Rule::bin_op => Operator,
        Rule::include
        | Rule::declaration
        | Rule::section
        | Rule::fact
        | Rule::belief_rule
        | Rule::pragmatic
        | Rule::rule_label
        | Rule::item_only
        | Rule::rule_only
        | Rule::rules_only
        | Rule::items_only
        | Rule::pragmatic_only => Item,
        Rule::EOI => EndOfItem,
        _ => return None,
    })
}

/// Builds the diagnostic for a pest failure in the item `text[start..end]`.
pub(crate) fn syntax_error(
    error: &Error<Rule>,
    text: &str,
    start: usize,
    end: usize,
    source: SourceId,
) -> Diagnostic {
    let pos = start
        + match error.location {
            InputLocation::Pos(p) => p,
            InputLocation::Span((s, _)) => s,
        };
    let item = &text[start..end];
    let mut expected: Vec<Expected> = match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => {
            positives.iter().filter_map(|r| describe(*r)).collect()
        }
        ErrorVariant::CustomError { .. } => Vec::new(),
    };
    expected.sort();
    expected.dedup();
    simplify(&mut expected);
    let found = found_at(text, pos, end);
    let kind = item_kind(item);
    let list = phrase(&expected, kind);
    let message = if list.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {list}, found {found}")
    };
    let (span, label) = place(text, source, start, pos, &expected);
    let mut d = Diagnostic::error(codes::SYNTAX, message).with_primary(span, label);
    for (close, open) in [(")", '('), ("}", '{'), ("]", '[')] {
        if expected.contains(&Expected::Token(close))
            && let Some(at) = unclosed(text, start, pos, open)
        {
            d = d.with_secondary(
                Span::new(source, at, at + 1),
                format!("this `{open}` is not closed"),
            );
        }
    }
    if let Some(help) = hint(text, start, pos, end, &expected) {
        d = d.with_help(help);
    }
    d
}

/// Drops alternatives that only add noise next to better ones: operators
/// and comparisons can follow almost any term.
fn simplify(expected: &mut Vec<Expected>) {
    let structural = expected
        .iter()
        .any(|e| matches!(e, Expected::Token(_) | Expected::Dot | Expected::EndOfItem));
    if structural {
        expected.retain(|e| !matches!(e, Expected::Operator | Expected::Comparison));
    }
    if expected.contains(&Expected::Token(")")) || expected.contains(&Expected::Token(",")) {
        // `(` only continues a name into a compound term: rarely the point.
        expected.retain(|e| *e != Expected::Token("("));
    }
    if expected.contains(&Expected::Term) && expected.contains(&Expected::Atom) {
        expected.retain(|e| !matches!(e, Expected::Term | Expected::Atom));
        expected.push(Expected::Condition);
        expected.sort();
    }
    if expected.contains(&Expected::Term) || expected.contains(&Expected::Condition) {
        expected.retain(|e| {
            !matches!(
                e,
                Expected::Name
                    | Expected::Variable
                    | Expected::Number
                    | Expected::Str
                    | Expected::Token("(")
                    | Expected::Token("{")
            )
        });
    }
    if expected.contains(&Expected::Item) {
        expected.retain(|e| {
            !matches!(
                e,
                Expected::Atom
                    | Expected::Name
                    | Expected::Term
                    | Expected::Variable
                    | Expected::Token("[")
            )
        });
    }
}

/// "`,` or `.` to end the rule".
fn phrase(expected: &[Expected], kind: &str) -> String {
    let words: Vec<String> = expected
        .iter()
        .map(|e| match e {
            Expected::Dot => format!("`.` to end the {kind}"),
            other => other.words(),
        })
        .collect();
    match words.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// What kind of item the author was writing, guessed from its text.
fn item_kind(item: &str) -> &'static str {
    let first = item
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('%'))
        .unwrap_or("");
    if first.starts_with("include") {
        "include"
    } else if first.starts_with("external") {
        "declaration"
    } else if first.starts_with("section") {
        "section entry"
    } else if item.contains(":=") {
        "pragmatic rule"
    } else if item.contains("=>") {
        "rule"
    } else {
        "fact"
    }
}

/// The token at `pos`, quoted, or "the end of the file".
fn found_at(text: &str, pos: usize, item_end: usize) -> String {
    let rest = &text[pos.min(text.len())..];
    let Some(c) = rest.chars().next() else {
        return "the end of the file".into();
    };
    if pos >= item_end && item_end < text.len() {
        return "the end of the item".into();
    }
    let len = if c.is_ascii_alphanumeric() || c == '_' {
        rest.find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
            .unwrap_or(rest.len())
    } else if [":-", "->", "=>", ":=", "!=", "<=", ">="]
        .iter()
        .any(|t| rest.starts_with(t))
    {
        2
    } else {
        c.len_utf8()
    };
    let token: String = rest[..len].chars().take(40).collect();
    format!("`{}`", token.escape_debug())
}

/// Where to point. When a `.` was expected and the next token is on a later
/// line, the author most likely forgot the `.` at the end of the previous
/// line: point there, like a compiler does.
fn place(
    text: &str,
    source: SourceId,
    item_start: usize,
    pos: usize,
    expected: &[Expected],
) -> (Span, String) {
    let pos = pos.min(text.len());
    if expected.contains(&Expected::Dot) {
        let before = &text[item_start..pos];
        let trimmed = before.trim_end();
        if trimmed.len() < before.len()
            && before[trimmed.len()..].contains('\n')
            && !trimmed.is_empty()
        {
            let end = item_start + trimmed.len();
            let last = trimmed.chars().next_back().map_or(1, char::len_utf8);
            return (
                Span::new(source, end - last, end),
                "expected `.` after this".into(),
            );
        }
    }
    let len = text[pos..].chars().next().map_or(0, char::len_utf8);
    (Span::new(source, pos, pos + len), "unexpected here".into())
}

/// The last bracket `open` in `text[start..pos]` that is still open at
/// `pos` (strings and comments skipped).
fn unclosed(text: &str, start: usize, pos: usize, open: char) -> Option<usize> {
    let close = match open {
        '(' => b')',
        '{' => b'}',
        _ => b']',
    };
    let bytes = &text.as_bytes()[start..pos.min(text.len())];
    let mut stack = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'%' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b if b == open as u8 => stack.push(start + i),
            b if b == close => {
                stack.pop();
            }
            _ => {}
        }
        i += 1;
    }
    stack.pop()
}

/// A hint for the mistakes authors make most. Looks only inside the item
/// (`start..end`), so a file of many broken items costs linear time.
fn hint(text: &str, start: usize, pos: usize, end: usize, expected: &[Expected]) -> Option<String> {
    let pos = pos.min(text.len());
    let rest = &text[pos..];
    if text[..pos].ends_with('-') && rest.starts_with('>') {
        return Some("a belief rule's arrow is `=>`".into());
    }
    let item = &text[start..end.clamp(pos, text.len())];
    let in_pragmatic = item.contains(":=") && !text[start..pos].contains(":=");
    let utterance_too_short =
        in_pragmatic && rest.starts_with(')') && expected.contains(&Expected::Token(","));
    if utterance_too_short || (rest.starts_with(":=") && !expected.contains(&Expected::Token(":=")))
    {
        return Some(
            "a pragmatic rule's utterance has four arguments: `kind(Speaker, Listener, Semantics, {modifiers})`; write `{}` for no modifiers"
                .into(),
        );
    }
    if expected.contains(&Expected::EndOfItem) && text[..pos].ends_with('.') {
        return Some("put a space or a line break after the `.` that ends an item".into());
    }
    let word: String = rest
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    const RESERVED: [&str; 8] = [
        "not", "mod", "include", "external", "from", "section", "when", "retract",
    ];
    if RESERVED.contains(&word.as_str()) {
        return Some(format!("`{word}` is a reserved word; choose another name"));
    }
    if rest.starts_with(":-") {
        return Some("rules are written `body => head.`, not Prolog's `head :- body.`".into());
    }
    if rest.starts_with("->") {
        return Some("a belief rule's arrow is `=>`".into());
    }
    let wants_name = expected
        .iter()
        .any(|e| matches!(e, Expected::Atom | Expected::Item | Expected::Name));
    if wants_name
        && word.starts_with(|c: char| c.is_ascii_uppercase())
        && !expected.contains(&Expected::Term)
    {
        return Some(format!(
            "`{word}` starts with a capital letter, so it is a variable; predicate names start with a lower-case letter"
        ));
    }
    let before = text[..pos.min(text.len())].trim_end();
    let previous: String = before
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    if rest.starts_with('(') && previous == "not" {
        return Some("write `not p(X)`, without parentheses around the atom".into());
    }
    if rest.starts_with(')') && text[..pos].trim_end().ends_with('(') {
        return Some(
            "a predicate with no arguments is written without parentheses: `p`, not `p()`".into(),
        );
    }
    if rest.starts_with(')') && unclosed(text, start, pos, '(').is_none() {
        return Some("this `)` closes no `(`".into());
    }
    if rest.starts_with('(') && previous.starts_with(|c: char| c.is_ascii_uppercase()) {
        return Some(format!(
            "`{previous}` starts with a capital letter, so it is a variable; predicate and function names start with a lower-case letter"
        ));
    }
    if expected.contains(&Expected::Dot) && rest.is_empty() {
        return Some("every fact, rule and declaration ends with `.`".into());
    }
    None
}

//! Tokens (pest) → s-expression tree, with a nesting limit.
//!
//! The tree is built with an explicit stack, so a file of a million `(` gets
//! a diagnostic instead of a stack overflow. Names keep their spelling; the
//! reader decides what they mean.

use super::ParseLimits;
use crate::diag::Diagnostic;
use crate::pddl::codes;
use crate::source::{SourceId, Span};
use pest::Parser;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/pddl.pest"]
struct TokenParser;

/// What kind of atom a token is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum AtomKind {
    /// A plain name: `move`, `at`, `-`, `=`.
    Name,
    /// `?x` (the text keeps the `?`).
    Variable,
    /// `:requirements` (the text keeps the `:`).
    Keyword,
    /// A number literal.
    Number(f64),
}

/// One node of the tree.
#[derive(Clone, Debug)]
pub(crate) struct SExpr {
    pub kind: SKind,
    pub span: Span,
}

/// A list in parentheses, a list in brackets, or an atom.
#[derive(Clone, Debug)]
pub(crate) enum SKind {
    List(Vec<SExpr>),
    Bracket(Vec<SExpr>),
    Atom { text: String, kind: AtomKind },
}

impl SExpr {
    /// The items if this is a parenthesised list.
    pub fn as_list(&self) -> Option<&[SExpr]> {
        match &self.kind {
            SKind::List(items) => Some(items),
            _ => None,
        }
    }

    /// The atom's text and kind.
    pub fn as_atom(&self) -> Option<(&str, &AtomKind)> {
        match &self.kind {
            SKind::Atom { text, kind } => Some((text, kind)),
            _ => None,
        }
    }

    /// A short description for "found …" messages.
    pub fn describe(&self) -> String {
        match &self.kind {
            SKind::List(items) => match items.first().and_then(|i| i.as_atom()) {
                Some((head, _)) => format!("a list starting with `{head}`"),
                None if items.is_empty() => "an empty list `()`".to_string(),
                None => "a list".to_string(),
            },
            SKind::Bracket(_) => "a bracketed annotation `[…]`".to_string(),
            SKind::Atom { text, kind } => match kind {
                AtomKind::Name => format!("the name `{text}`"),
                AtomKind::Variable => format!("the variable `{text}`"),
                AtomKind::Keyword => format!("the keyword `{text}`"),
                AtomKind::Number(_) => format!("the number `{text}`"),
            },
        }
    }
}

/// A word that is a decimal number (`10`, `-3`, `2.5`, `.5`); names such as
/// `10-floor`, `inf` or `1e3x` are not.
fn number(word: &str) -> Option<f64> {
    let digits = word.strip_prefix('-').unwrap_or(word);
    let plain = !digits.is_empty()
        && digits.chars().all(|c| c.is_ascii_digit() || c == '.')
        && digits.chars().filter(|&c| c == '.').count() <= 1
        && digits.chars().any(|c| c.is_ascii_digit());
    if !plain {
        return None;
    }
    word.parse::<f64>().ok().filter(|v| v.is_finite())
}

struct Frame {
    start: usize,
    bracket: bool,
    items: Vec<SExpr>,
}

/// Reads every top-level s-expression of `text`. Returns `None` (with
/// diagnostics) when the brackets do not balance or nest too deeply.
pub(crate) fn read(
    text: &str,
    source: SourceId,
    limits: &ParseLimits,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Vec<SExpr>> {
    let span = |s: usize, e: usize| Span::new(source, s, e);
    let pairs = match TokenParser::parse(Rule::file, text) {
        Ok(mut pairs) => pairs.next()?.into_inner(),
        Err(err) => {
            // The grammar accepts every input; keep a diagnostic anyway
            // rather than trusting that forever.
            let at = match err.location {
                pest::error::InputLocation::Pos(p) => p,
                pest::error::InputLocation::Span((s, _)) => s,
            };
            diagnostics.push(
                Diagnostic::error(codes::E_UNEXPECTED, "this text cannot be read as PDDL")
                    .with_primary(span(at, at), "here"),
            );
            return None;
        }
    };
    let mut stack: Vec<Frame> = vec![Frame {
        start: 0,
        bracket: false,
        items: Vec::new(),
    }];
    let mut ok = true;
    for pair in pairs {
        let (s, e) = (pair.as_span().start(), pair.as_span().end());
        match pair.as_rule() {
            Rule::open | Rule::open_bracket => {
                if stack.len() > limits.max_depth {
                    diagnostics.push(
                        Diagnostic::error(
                            codes::E_TOO_DEEP,
                            format!("expressions nest more than {} levels deep", limits.max_depth),
                        )
                        .with_primary(span(s, e), "this bracket is one level too deep")
                        .with_help("no real domain nests this deeply; check for runaway brackets, or raise the nesting limit"),
                    );
                    return None;
                }
                stack.push(Frame {
                    start: s,
                    bracket: pair.as_rule() == Rule::open_bracket,
                    items: Vec::new(),
                });
            }
            Rule::close | Rule::close_bracket => {
                let bracket = pair.as_rule() == Rule::close_bracket;
                if stack.len() == 1 {
                    let what = if bracket { "]" } else { ")" };
                    diagnostics.push(
                        Diagnostic::error(
                            codes::E_UNBALANCED,
                            format!("this `{what}` closes nothing"),
                        )
                        .with_primary(span(s, e), "no matching opening bracket")
                        .with_help("delete it, or add the missing opening bracket earlier"),
                    );
                    ok = false;
                    continue;
                }
                let Some(frame) = stack.pop() else { break };
                if frame.bracket != bracket {
                    let (opened, closed) = if frame.bracket {
                        ("[", ")")
                    } else {
                        ("(", "]")
                    };
                    diagnostics.push(
                        Diagnostic::error(
                            codes::E_UNBALANCED,
                            format!("`{opened}` is closed by `{closed}`"),
                        )
                        .with_primary(span(s, e), "wrong closing bracket")
                        .with_secondary(span(frame.start, frame.start + 1), "opened here"),
                    );
                    ok = false;
                }
                let node = SExpr {
                    kind: if frame.bracket {
                        SKind::Bracket(frame.items)
                    } else {
                        SKind::List(frame.items)
                    },
                    span: span(frame.start, e),
                };
                if let Some(top) = stack.last_mut() {
                    top.items.push(node);
                }
            }
            Rule::EOI => {}
            rule => {
                let raw = pair.as_str();
                let kind = match rule {
                    Rule::variable => AtomKind::Variable,
                    Rule::keyword => AtomKind::Keyword,
                    _ => match number(raw) {
                        Some(v) => AtomKind::Number(v),
                        None => AtomKind::Name,
                    },
                };
                if let Some(top) = stack.last_mut() {
                    top.items.push(SExpr {
                        kind: SKind::Atom {
                            text: raw.to_string(),
                            kind,
                        },
                        span: span(s, e),
                    });
                }
            }
        }
    }
    // Report the innermost open bracket: the missing `)` belongs to it or to
    // something inside it (the outer ones only look unclosed because of it).
    if stack.len() > 1 {
        let open = stack.len() - 1;
        let frame = &stack[open];
        let what = if frame.bracket { "[" } else { "(" };
        let closer = if frame.bracket { "]" } else { ")" };
        let mut d = Diagnostic::error(
            codes::E_UNBALANCED,
            format!("this `{what}` is never closed"),
        )
        .with_primary(span(frame.start, frame.start + 1), "opened here")
        .with_secondary(span(text.len(), text.len()), "the file ends here")
        .with_help(format!("add `{closer}` where the expression should end"));
        if open > 1 {
            d = d.with_note(format!(
                "{} enclosing bracket(s) are left open as well",
                open - 1
            ));
        }
        diagnostics.push(d);
        return None;
    }
    let top = stack.pop().map(|f| f.items).unwrap_or_default();
    ok.then_some(top)
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_are_plain_decimals() {
        assert_eq!(number("10"), Some(10.0));
        assert_eq!(number("-3"), Some(-3.0));
        assert_eq!(number("2.5"), Some(2.5));
        assert_eq!(number(".5"), Some(0.5));
        for name in ["10-floor", "-", ".", "1e3", "inf", "NaN", "1.2.3", "-x"] {
            assert_eq!(number(name), None, "{name}");
        }
    }
}

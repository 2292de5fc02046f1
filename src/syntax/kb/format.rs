//! The canonical text of a KB: what `cindy fmt` prints and every AST node's
//! `Display`.
//!
//! Parsing the printed text gives back the same tree (spans aside): numbers
//! keep their kind (`1.0` stays a decimal), strings are re-escaped and
//! arithmetic gets exactly the parentheses its shape needs. [`format_file`]
//! also keeps the author's comments and blank lines between items, and the
//! comments inside rules and sections where the author put them: a rule or
//! section with comments inside is printed one part (literal, head, effect,
//! entry) per line, each comment on its own line before the part it
//! preceded, or at the end of the line of the part it followed on the same
//! line. A comment inside a part (between an atom's arguments, say) goes on
//! its own line before that part; one inside a fact, an include or a
//! declaration goes before the item.

use super::ast::*;
use super::scan;
use crate::source::Span;
use std::fmt::{self, Display, Formatter, Write as _};

/// Lines longer than this are broken, one literal per line.
pub const LINE_WIDTH: usize = 100;

/// The canonical text of `file`, which was parsed from `text`, keeping the
/// comments of `text`. Format only files that parsed without errors: items
/// that did not parse are not in the tree.
pub fn format_file(text: &str, file: &KbFile) -> String {
    let comments = scan::comments(text);
    let mut next_comment = 0;
    let mut out = String::new();
    let mut previous_end = 0usize;
    for item in &file.items {
        let span = item_span(item);
        let (start, end) = (span.start as usize, span.end as usize);
        let mut gap_start = previous_end;
        let mut inside = Vec::new();
        while next_comment < comments.len() && comments[next_comment].0 < end {
            let (c_start, c_end) = comments[next_comment];
            if c_start >= start {
                inside.push((c_start, c_end));
                next_comment += 1;
                continue;
            } else if is_trailing(text, previous_end, c_start) && !out.is_empty() {
                trim_newline(&mut out);
                out.push(' ');
                out.push_str(text[c_start..c_end].trim_end());
                out.push('\n');
            } else {
                push_blank_line_if(&mut out, has_blank_line(&text[gap_start..c_start]));
                out.push_str(text[c_start..c_end].trim_end());
                out.push('\n');
            }
            gap_start = c_end;
            next_comment += 1;
        }
        push_blank_line_if(&mut out, has_blank_line(&text[gap_start.min(start)..start]));
        match Layout::of(item).filter(|_| !inside.is_empty()) {
            Some(layout) => layout.write(text, start, &inside, &mut out),
            None => {
                // Nowhere inside to keep them: before the item.
                for &(c_start, c_end) in &inside {
                    out.push_str(text[c_start..c_end].trim_end());
                    out.push('\n');
                }
                let _ = writeln!(out, "{item}");
            }
        }
        previous_end = end;
    }
    for &(c_start, c_end) in &comments[next_comment..] {
        if is_trailing(text, previous_end, c_start) && !out.is_empty() {
            trim_newline(&mut out);
            out.push(' ');
        } else {
            push_blank_line_if(
                &mut out,
                has_blank_line(&text[previous_end.min(c_start)..c_start]),
            );
        }
        out.push_str(text[c_start..c_end].trim_end());
        out.push('\n');
        previous_end = c_end;
    }
    out
}

/// An item printed one part per line, so that comments can stand between
/// the parts.
struct Layout {
    /// The first line (a rule's label, a section's opening), if any.
    header: Option<String>,
    /// Each part: where it is in the source, its indentation and its text
    /// (with the punctuation that follows it).
    parts: Vec<(Span, usize, String)>,
    /// The last line (a section's `}`), if any.
    footer: Option<String>,
}

impl Layout {
    /// The one-part-per-line form of a rule or section; `None` for items
    /// without parts to put comments between.
    fn of(item: &Item) -> Option<Layout> {
        let (header, mut parts, footer) = match item {
            Item::Rule(r) => {
                let body = r.body.iter().map(|l| (literal_span(l), l.to_string()));
                let head = r.head.iter().map(|a| (a.span, a.to_string()));
                let parts = joined(body, "=>", head);
                (label(&r.name, &r.confidence), parts, None)
            }
            Item::Pragmatic(p) => {
                let when = if p.context.is_empty() { "" } else { " when" };
                let utterance = (p.utterance.span, format!("{}{when}", p.utterance));
                let context = p.context.iter().map(|l| (literal_span(l), l.to_string()));
                let effects = p.effects.iter().map(|e| {
                    let (Effect::Assert { term } | Effect::Retract { term }) = e;
                    (term.span, e.to_string())
                });
                let lhs = std::iter::once(utterance).chain(context);
                let mut parts = joined(lhs, ":=", effects);
                if let Some(first) = parts.first_mut().filter(|_| !p.context.is_empty()) {
                    // `utterance when` leads the conditions: no comma.
                    first.2.pop();
                }
                (label(&p.name, &None), parts, None)
            }
            Item::Section(s) => {
                let entries = s.entries.iter().map(|e| (e.span, 4, section_entry(e)));
                let header = format!("section {} {{ ", s.name.name);
                (header, entries.collect(), Some("}".to_string()))
            }
            _ => return None,
        };
        if parts.is_empty() {
            return None;
        }
        parts.sort_by_key(|(span, _, _)| span.start);
        let header = Some(header.trim_end().to_string()).filter(|h| !h.is_empty());
        if let Some(first) = parts.first_mut().filter(|_| header.is_none()) {
            // Without a label the first part starts the item.
            first.1 = 0;
        }
        Some(Layout {
            header,
            parts,
            footer,
        })
    }

    /// Writes the item with `comments` (byte ranges of `text` inside the
    /// item, which starts at `start`) where they stood.
    fn write(&self, text: &str, start: usize, comments: &[(usize, usize)], out: &mut String) {
        // Comments before part k (k = parts.len(): after the last part), and
        // at the end of line k (k = 0 is the header).
        let n = self.parts.len();
        let mut before: Vec<Vec<&str>> = vec![Vec::new(); n + 1];
        let mut after: Vec<Vec<&str>> = vec![Vec::new(); n + 1];
        for &(c_start, c_end) in comments {
            let comment = text[c_start..c_end].trim_end();
            let k = self
                .parts
                .iter()
                .position(|(span, _, _)| span.end as usize > c_start)
                .unwrap_or(n);
            let line_end = if k == 0 {
                self.header.as_ref().map(|_| start)
            } else {
                Some(self.parts[k - 1].0.end as usize)
            };
            match line_end {
                Some(e) if e <= c_start && !text[e..c_start].contains('\n') => {
                    after[k].push(comment)
                }
                _ => before[k].push(comment),
            }
        }
        let line = |out: &mut String, indent: usize, body: &str, trailing: &[&str]| {
            out.push_str(&" ".repeat(indent));
            out.push_str(body);
            for c in trailing {
                out.push(' ');
                out.push_str(c);
            }
            out.push('\n');
        };
        if let Some(header) = &self.header {
            line(out, 0, header, &after[0]);
        }
        for (k, (_, indent, part)) in self.parts.iter().enumerate() {
            for c in &before[k] {
                line(out, *indent, c, &[]);
            }
            line(out, *indent, part, &after[k + 1]);
        }
        // After the last part: still inside a section (before its `}`), but
        // after a rule's final `.`, where the next format finds them too.
        let indent = if self.footer.is_some() { 4 } else { 0 };
        for c in &before[n] {
            line(out, indent, c, &[]);
        }
        if let Some(footer) = &self.footer {
            line(out, 0, footer, &[]);
        }
    }
}

/// The parts of `lhs ARROW rhs.`, one per line: the left ones indented 4
/// and joined by commas, the first right one after the arrow, the others
/// lined up under it, the last ending the item.
fn joined(
    lhs: impl Iterator<Item = (Span, String)>,
    arrow: &str,
    rhs: impl Iterator<Item = (Span, String)>,
) -> Vec<(Span, usize, String)> {
    let lhs: Vec<_> = lhs.collect();
    let rhs: Vec<_> = rhs.collect();
    let mut parts = Vec::new();
    for (i, (span, text)) in lhs.iter().enumerate() {
        let comma = if i + 1 < lhs.len() { "," } else { "" };
        parts.push((*span, 4, format!("{text}{comma}")));
    }
    for (i, (span, text)) in rhs.iter().enumerate() {
        let end = if i + 1 < rhs.len() { "," } else { "." };
        let (indent, text) = if i == 0 {
            (4, format!("{arrow} {text}{end}"))
        } else {
            (4 + arrow.len() + 1, format!("{text}{end}"))
        };
        parts.push((*span, indent, text));
    }
    parts
}

fn literal_span(literal: &Literal) -> Span {
    match literal {
        Literal::Positive(atom) => atom.span,
        Literal::Negative { span, .. } | Literal::Compare { span, .. } => *span,
        Literal::Variable(term) => term.span,
    }
}

fn item_span(item: &Item) -> crate::source::Span {
    match item {
        Item::Include(i) => i.span,
        Item::Fact(f) => f.span,
        Item::Rule(r) => r.span,
        Item::Pragmatic(p) => p.span,
        Item::Declaration(d) => d.span,
        Item::Section(s) => s.span,
    }
}

/// A comment on the same line as the end of the previous item.
fn is_trailing(text: &str, previous_end: usize, comment_start: usize) -> bool {
    previous_end > 0
        && previous_end <= comment_start
        && !text[previous_end..comment_start].contains('\n')
}

fn has_blank_line(gap: &str) -> bool {
    gap.matches('\n').count() >= 2
}

fn push_blank_line_if(out: &mut String, blank: bool) {
    if blank && !out.is_empty() && !out.ends_with("\n\n") {
        out.push('\n');
    }
}

fn trim_newline(out: &mut String) {
    if out.ends_with('\n') {
        out.pop();
    }
}

impl Display for KbFile {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        for item in &self.items {
            writeln!(f, "{item}")?;
        }
        Ok(())
    }
}

impl Display for Item {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Item::Include(i) => write!(f, "include {}.", quoted(&i.path)),
            Item::Fact(fact) => {
                write!(f, "{}", fact.atom)?;
                if let Some(c) = &fact.confidence {
                    write!(f, " {c}")?;
                }
                f.write_str(".")
            }
            Item::Rule(rule) => write!(f, "{rule}"),
            Item::Pragmatic(rule) => write!(f, "{rule}"),
            Item::Declaration(d) => write!(f, "{d}"),
            Item::Section(s) => write!(f, "{s}"),
        }
    }
}

fn label(name: &Option<Ident>, confidence: &Option<Confidence>) -> String {
    match (name, confidence) {
        (Some(n), Some(c)) => format!("{} {c}: ", n.name),
        (Some(n), None) => format!("{}: ", n.name),
        (None, Some(c)) => format!("{c}: "),
        (None, None) => String::new(),
    }
}

/// `label body ARROW heads.` on one line when it fits, else one part per
/// line.
fn write_rule(
    f: &mut Formatter<'_>,
    label: &str,
    body: &[String],
    middle: &str,
    tail: &[String],
) -> fmt::Result {
    let one_line = format!("{label}{} {middle} {}.", body.join(", "), tail.join(", "));
    if one_line.len() <= LINE_WIDTH && !one_line.contains('\n') {
        return f.write_str(&one_line);
    }
    f.write_str(label.trim_end())?;
    for (i, part) in body.iter().enumerate() {
        let comma = if i + 1 < body.len() { "," } else { "" };
        write!(f, "\n    {part}{comma}")?;
    }
    let tail_line = format!("    {middle} {}.", tail.join(", "));
    if tail_line.len() <= LINE_WIDTH {
        return write!(f, "\n{tail_line}");
    }
    let indent = " ".repeat(4 + middle.len() + 1);
    write!(f, "\n    {middle} {}.", tail.join(&format!(",\n{indent}")))
}

impl Display for BeliefRule {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let body: Vec<String> = self.body.iter().map(ToString::to_string).collect();
        let head: Vec<String> = self.head.iter().map(ToString::to_string).collect();
        write_rule(f, &label(&self.name, &self.confidence), &body, "=>", &head)
    }
}

impl Display for PragmaticRule {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let mut lhs = vec![self.utterance.to_string()];
        if !self.context.is_empty() {
            let context: Vec<String> = self.context.iter().map(ToString::to_string).collect();
            lhs[0] = format!("{} when {}", lhs[0], context.join(", "));
        }
        let effects: Vec<String> = self.effects.iter().map(ToString::to_string).collect();
        write_rule(f, &label(&self.name, &None), &lhs, ":=", &effects)
    }
}

impl Display for Declaration {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write!(f, "external {}", self.predicate.name)?;
        match &self.sorts {
            Some(sorts) if !sorts.is_empty() => {
                let names: Vec<&str> = sorts.iter().map(|s| s.name.as_str()).collect();
                write!(f, "({})", names.join(", "))?;
            }
            _ if self.arity > 0 => write!(f, "/{}", self.arity)?,
            _ => {}
        }
        if let Some(origin) = &self.origin {
            write!(f, " from {}", origin.name)?;
        }
        f.write_str(".")
    }
}

/// A section entry with its `.`: on one line when it fits; a longer entry
/// whose last argument is a set (a goal mapping's clauses) puts each member
/// on its own line, indented under the entry.
fn section_entry(entry: &Term) -> String {
    let line = format!("{entry}.");
    if line.len() + 4 <= LINE_WIDTH {
        return line;
    }
    let TermKind::Compound { functor, args } = &entry.kind else {
        return line;
    };
    let Some((last, first)) = args.split_last() else {
        return line;
    };
    let TermKind::Set(members) = &last.kind else {
        return line;
    };
    let mut out = format!("{}(", functor.name);
    for a in first {
        let _ = write!(out, "{a}, ");
    }
    out.push_str("{\n");
    let members: Vec<String> = members.iter().map(|m| format!("        {m}")).collect();
    out.push_str(&members.join(",\n"));
    out.push_str("\n    }).");
    out
}

impl Display for Section {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        writeln!(f, "section {} {{", self.name.name)?;
        for entry in &self.entries {
            writeln!(f, "    {}", section_entry(entry))?;
        }
        f.write_str("}")
    }
}

impl Display for Confidence {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        if self.lo == self.hi {
            write!(f, "[{}]", decimal(self.lo))
        } else {
            write!(f, "[{}, {}]", decimal(self.lo), decimal(self.hi))
        }
    }
}

impl Display for UtterancePattern {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}({}, {}, {}, {})",
            self.kind.name, self.speaker, self.listener, self.semantics, self.modifiers
        )
    }
}

impl Display for ModifierSet {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        if self.open && self.items.is_empty() {
            return f.write_str("_");
        }
        f.write_str("{")?;
        write_list(f, &self.items)?;
        if self.open {
            f.write_str(" | _")?;
        }
        f.write_str("}")
    }
}

impl Display for Effect {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Effect::Assert { term } => write!(f, "{term}"),
            Effect::Retract { term } => write!(f, "retract {term}"),
        }
    }
}

impl Display for Literal {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Literal::Positive(atom) => write!(f, "{atom}"),
            Literal::Negative { atom, .. } => write!(f, "not {atom}"),
            Literal::Compare { op, lhs, rhs, .. } => write!(f, "{lhs} {op} {rhs}"),
            Literal::Variable(term) => write!(f, "{term}"),
        }
    }
}

impl Display for CompareOp {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CompareOp::Eq => "=",
            CompareOp::Ne => "!=",
            CompareOp::Lt => "<",
            CompareOp::Le => "<=",
            CompareOp::Gt => ">",
            CompareOp::Ge => ">=",
        })
    }
}

impl Display for ArithOp {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ArithOp::Add => "+",
            ArithOp::Sub => "-",
            ArithOp::Mul => "*",
            ArithOp::Div => "/",
            ArithOp::Mod => "mod",
        })
    }
}

impl Display for Atom {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(&self.predicate.name)?;
        if !self.args.is_empty() {
            f.write_str("(")?;
            write_list(f, &self.args)?;
            f.write_str(")")?;
        }
        Ok(())
    }
}

fn write_list(f: &mut Formatter<'_>, terms: &[Term]) -> fmt::Result {
    for (i, t) in terms.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        write!(f, "{t}")?;
    }
    Ok(())
}

/// Binding strength: sums 1, products 2, everything else 3.
fn precedence(term: &Term) -> u8 {
    match &term.kind {
        TermKind::Arith {
            op: ArithOp::Add | ArithOp::Sub,
            ..
        } => 1,
        TermKind::Arith { .. } => 2,
        _ => 3,
    }
}

fn write_operand(f: &mut Formatter<'_>, term: &Term, parens: bool) -> fmt::Result {
    if parens {
        write!(f, "({term})")
    } else {
        write!(f, "{term}")
    }
}

impl Display for Term {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            TermKind::Variable(name) | TermKind::Symbol(name) => f.write_str(name),
            TermKind::Wildcard => f.write_str("_"),
            TermKind::Integer(n) => write!(f, "{n}"),
            TermKind::Decimal(x) => f.write_str(&decimal(*x)),
            TermKind::String(s) => f.write_str(&quoted(s)),
            TermKind::Compound { functor, args } => {
                write!(f, "{}(", functor.name)?;
                write_list(f, args)?;
                f.write_str(")")
            }
            TermKind::Set(items) => {
                f.write_str("{")?;
                write_list(f, items)?;
                f.write_str("}")
            }
            TermKind::Arith { op, lhs, rhs } => {
                let own = precedence(self);
                write_operand(f, lhs, precedence(lhs) < own)?;
                write!(f, " {op} ")?;
                write_operand(f, rhs, precedence(rhs) <= own)
            }
            TermKind::Neg(inner) => {
                // `-3` would read back as the literal −3, so a negated
                // literal keeps its parentheses.
                let literal = matches!(inner.kind, TermKind::Integer(_) | TermKind::Decimal(_));
                f.write_str("-")?;
                write_operand(f, inner, precedence(inner) < 3 || literal)
            }
        }
    }
}

/// A decimal that reads back as a decimal (`1.0`, never `1`).
fn decimal(x: f64) -> String {
    let mut s = format!("{x}");
    if !s.contains(['.', 'e', 'E', 'i', 'N']) {
        s.push_str(".0");
    }
    s
}

/// A string literal with the escapes the parser decodes.
pub fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{{{:x}}}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

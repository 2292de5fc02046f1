//! Rendering diagnostics: ariadne for people, JSON for tools.

use super::{Diagnostic, Severity};
use crate::source::Sources;
use ariadne::{Config, IndexType, Label, Report, ReportKind};
use serde::Serialize;

/// Renders every diagnostic for a terminal (or, with `color == false`, for
/// snapshots and pipes).
///
/// The ariadne source cache is built once for the whole batch, and only from
/// the texts the diagnostics point into: a run with thousands of findings
/// must not copy every loaded file once per finding.
pub fn render(diagnostics: &[Diagnostic], sources: &Sources, color: bool) -> String {
    let mut cache = source_cache(diagnostics, sources);
    diagnostics
        .iter()
        .map(|d| render_with(d, sources, color, &mut cache))
        .collect()
}

/// Renders one diagnostic.
pub fn render_one(diagnostic: &Diagnostic, sources: &Sources, color: bool) -> String {
    let mut cache = source_cache(std::slice::from_ref(diagnostic), sources);
    render_with(diagnostic, sources, color, &mut cache)
}

/// An ariadne cache of the texts that `diagnostics` label.
fn source_cache(diagnostics: &[Diagnostic], sources: &Sources) -> impl ariadne::Cache<String> {
    let mut wanted: Vec<_> = diagnostics
        .iter()
        .flat_map(|d| d.labels.iter().map(|l| l.span.source))
        .collect();
    wanted.sort();
    wanted.dedup();
    ariadne::sources(wanted.into_iter().map(|id| {
        let file = sources.get(id);
        (file.name.clone(), file.text.clone())
    }))
}

fn render_with(
    diagnostic: &Diagnostic,
    sources: &Sources,
    color: bool,
    cache: &mut impl ariadne::Cache<String>,
) -> String {
    let Some(primary) = diagnostic.primary_span() else {
        return render_without_span(diagnostic);
    };
    if diagnostic
        .labels
        .iter()
        .any(|l| labelled_line_len(l, sources) > MAX_SNIPPET_LINE)
    {
        return render_located(diagnostic, sources);
    }
    let kind = match diagnostic.severity {
        Severity::Error => ReportKind::Error,
        Severity::Warning => ReportKind::Warning,
        Severity::Note => ReportKind::Advice,
    };
    let name = |id| sources.get(id).name.clone();
    let config = Config::default()
        .with_color(color)
        .with_index_type(IndexType::Byte);
    let primary_range = char_range(
        &sources.get(primary.source).text,
        primary.start as usize,
        primary.end as usize,
    );
    let mut report = Report::build(kind, (name(primary.source), primary_range))
        .with_config(config)
        .with_code(diagnostic.code)
        .with_message(&diagnostic.message);
    for (order, label) in diagnostic.labels.iter().enumerate() {
        let mut l = Label::new((name(label.span.source), clamp(label, sources)))
            .with_order(order as i32)
            .with_priority(if label.primary { 1 } else { 0 });
        if !label.message.is_empty() {
            l = l.with_message(&label.message);
        }
        report = report.with_label(l);
    }
    if let Some(help) = &diagnostic.help {
        report = report.with_help(help);
    }
    for note in &diagnostic.notes {
        report = report.with_note(note);
    }
    let mut out = Vec::new();
    if report.finish().write(cache, &mut out).is_err() {
        return render_without_span(diagnostic);
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Keeps a label's range inside its text (a span may point one past the end
/// for "unexpected end of file") and on character boundaries: a span that
/// starts or ends inside a multi-byte character widens to the whole
/// character, so any span renders.
fn clamp(label: &super::Label, sources: &Sources) -> std::ops::Range<usize> {
    char_range(
        &sources.get(label.span.source).text,
        label.span.start as usize,
        label.span.end as usize,
    )
}

/// `start..end` inside `text`, widened to character boundaries.
fn char_range(text: &str, start: usize, end: usize) -> std::ops::Range<usize> {
    let start = text.floor_char_boundary(start.min(text.len()));
    let end = text.ceil_char_boundary(end.clamp(start, text.len()));
    start..end
}

/// Longest source line (in bytes) shown as a whole snippet. A diagnostic on
/// a 10 MB single-line file must not copy or scan 10 MB: past this, each
/// label shows a window of the line around its span.
const MAX_SNIPPET_LINE: usize = 1000;

/// Bytes of context shown on each side of a span on a long line.
const WINDOW: usize = 40;

/// Longest stretch of a span shown on a long line.
const MAX_SPAN_SHOWN: usize = 80;

/// Length in bytes of the lines a label touches, from the start of its
/// first to the end of its last (binary searches in the line table,
/// independent of the lines' length).
fn labelled_line_len(label: &super::Label, sources: &Sources) -> usize {
    let file = sources.get(label.span.source);
    let range = clamp(label, sources);
    let first = file.line_range(range.start);
    let last = file.line_range(range.end);
    last.end.saturating_sub(first.start)
}

/// The form for labels on very long lines: `file:line:col` and, for each
/// label, a window of its line around the span with a caret under it.
/// Costs the window's length, not the line's.
fn render_located(d: &Diagnostic, sources: &Sources) -> String {
    let kind = match d.severity {
        Severity::Error => "Error",
        Severity::Warning => "Warning",
        Severity::Note => "Advice",
    };
    let mut out = format!("[{}] {kind}: {}\n", d.code, d.message);
    for label in &d.labels {
        let file = sources.get(label.span.source);
        let (line, column) = file.line_col(label.span.start as usize);
        out.push_str(&format!("   --> {}:{line}:{column}\n", file.name));
        out.push_str(&window(label, sources, line));
    }
    if let Some(help) = &d.help {
        out.push_str(&format!("    help: {help}\n"));
    }
    for note in &d.notes {
        out.push_str(&format!("    note: {note}\n"));
    }
    out
}

/// Two lines: up to [`WINDOW`] bytes of the label's line on each side of
/// its span (elided ends marked `…`), then carets under the span and the
/// label's message.
fn window(label: &super::Label, sources: &Sources, line: usize) -> String {
    let file = sources.get(label.span.source);
    let range = clamp(label, sources);
    let start = file.floor_char_boundary(range.start);
    let span = start..range.end.max(start);
    let line_range = file.line_range(span.start);
    let span_end = span
        .end
        .min(line_range.end)
        .min(span.start + MAX_SPAN_SHOWN);
    let span_end = file.floor_char_boundary(span_end).max(span.start);
    let from = file.floor_char_boundary(span.start.saturating_sub(WINDOW).max(line_range.start));
    let to = file.ceil_char_boundary((span_end + WINDOW).min(line_range.end));
    let show = |text: &str| text.replace(['\t', '\r'], " ");
    let before = show(&file.text[from..span.start]);
    let marked = show(&file.text[span.start..span_end]);
    let after = show(&file.text[span_end..to]);
    let open = if from > line_range.start { "…" } else { "" };
    let close = if to < line_range.end { "…" } else { "" };
    let gutter = line.to_string();
    let pad = " ".repeat(gutter.len());
    let indent = " ".repeat(open.chars().count() + before.chars().count());
    let carets = "^".repeat(marked.chars().count().max(1));
    let mut out =
        format!(" {gutter} │ {open}{before}{marked}{after}{close}\n {pad} │ {indent}{carets}");
    if !label.message.is_empty() {
        out.push(' ');
        out.push_str(&label.message);
    }
    out.push('\n');
    out
}

fn render_without_span(d: &Diagnostic) -> String {
    let mut out = format!("[{}] {}: {}\n", d.code, d.severity, d.message);
    if let Some(help) = &d.help {
        out.push_str(&format!("    help: {help}\n"));
    }
    for note in &d.notes {
        out.push_str(&format!("    note: {note}\n"));
    }
    out
}

/// The machine-readable form of one diagnostic: positions as 1-based line and
/// column (in characters) and as byte offsets.
#[derive(Clone, Debug, Serialize)]
pub struct JsonDiagnostic {
    /// `error`, `warning` or `note`.
    pub severity: Severity,
    /// Stable code.
    pub code: &'static str,
    /// The message.
    pub message: String,
    /// Every label, primary first in source order as given.
    pub labels: Vec<JsonLabel>,
    /// Help line, if any.
    pub help: Option<String>,
    /// Notes.
    pub notes: Vec<String>,
}

/// One label of a [`JsonDiagnostic`].
#[derive(Clone, Debug, Serialize)]
pub struct JsonLabel {
    /// The file's display name.
    pub file: String,
    /// 1-based line of the start.
    pub line: usize,
    /// 1-based column (characters) of the start.
    pub column: usize,
    /// 1-based line of the end.
    pub end_line: usize,
    /// 1-based column of the end.
    pub end_column: usize,
    /// Byte offset of the start.
    pub start: u32,
    /// Byte offset one past the end.
    pub end: u32,
    /// The label's message.
    pub message: String,
    /// Whether this label marks the mistake itself.
    pub primary: bool,
}

/// Converts diagnostics to their JSON form.
pub fn to_json(diagnostics: &[Diagnostic], sources: &Sources) -> Vec<JsonDiagnostic> {
    diagnostics
        .iter()
        .map(|d| JsonDiagnostic {
            severity: d.severity,
            code: d.code,
            message: d.message.clone(),
            labels: d
                .labels
                .iter()
                .map(|l| {
                    let file = sources.get(l.span.source);
                    let (line, column) = file.line_col(l.span.start as usize);
                    let (end_line, end_column) = file.line_col(l.span.end as usize);
                    JsonLabel {
                        file: file.name.clone(),
                        line,
                        column,
                        end_line,
                        end_column,
                        start: l.span.start,
                        end: l.span.end,
                        message: l.message.clone(),
                        primary: l.primary,
                    }
                })
                .collect(),
            help: d.help.clone(),
            notes: d.notes.clone(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::Span;

    #[test]
    fn renders_primary_label_without_color() {
        let mut sources = Sources::new();
        let id = sources.add("a.kb", "p(X) => q(Y).\n");
        let d = Diagnostic::error("E0001", "unsafe variable `Y`")
            .with_primary(Span::new(id, 10, 11), "not bound in the body")
            .with_help("bind `Y` in a positive body literal");
        let text = render(&[d], &sources, false);
        assert!(text.contains("E0001"), "{text}");
        assert!(text.contains("a.kb:1:11"), "{text}");
        assert!(text.contains("not bound in the body"), "{text}");
    }

    #[test]
    fn any_span_renders_even_inside_a_multi_byte_character() {
        let mut sources = Sources::new();
        let text = "p(→) é\nq(ü).";
        let id = sources.add("u.kb", text);
        for start in 0..=text.len() + 2 {
            for end in 0..=text.len() + 2 {
                let d = Diagnostic::error("E0001", "bad")
                    .with_primary(Span::new(id, start, end), "here")
                    .with_secondary(Span::new(id, end, start), "there");
                let out = render(std::slice::from_ref(&d), &sources, false);
                assert!(out.contains("u.kb:"), "{start}..{end}: {out}");
                let _ = crate::diag::to_json(&[d], &sources);
            }
        }
    }

    #[test]
    fn a_label_on_a_huge_line_shows_a_window_not_the_line() {
        let mut sources = Sources::new();
        let text = format!("{} oops", "a".repeat(10_000));
        let id = sources.add("big.kb", text);
        let d =
            Diagnostic::error("E0001", "bad").with_primary(Span::new(id, 10_001, 10_005), "here");
        let out = render(&[d], &sources, false);
        assert!(out.len() < 400, "{out}");
        assert!(out.contains("big.kb:1:10002"), "{out}");
        assert!(
            out.contains(" │ …aaaa") && out.contains("aaaa oops"),
            "{out}"
        );
        assert!(out.contains("^^^^ here"), "{out}");
    }

    #[test]
    fn a_window_on_a_long_line_keeps_to_character_boundaries() {
        let mut sources = Sources::new();
        let text = format!("{}→ é{}", "é".repeat(3000), "→".repeat(3000));
        let id = sources.add("big.kb", text.clone());
        let at = text.find("→ é").unwrap();
        for (start, end) in [(at, at + 3), (at + 1, at + 2), (at + 4, at + 5), (0, 1)] {
            let d = Diagnostic::error("E0001", "bad").with_primary(Span::new(id, start, end), "x");
            let out = render(&[d], &sources, false);
            assert!(out.len() < 800, "{out}");
        }
    }

    #[test]
    fn json_has_line_and_column() {
        let mut sources = Sources::new();
        let id = sources.add("a.kb", "x.\np(X) => q(Y).\n");
        let d = Diagnostic::warning("W0001", "m").with_primary(Span::new(id, 13, 14), "");
        let json = to_json(&[d], &sources);
        assert_eq!((json[0].labels[0].line, json[0].labels[0].column), (2, 11));
    }
}

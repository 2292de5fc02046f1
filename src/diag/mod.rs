//! One diagnostic type for every front end (KB, PDDL, maps, scenarios).
//!
//! Errors are data: a stage builds [`Diagnostic`] values carrying spans and
//! plain messages, and only [`render`] (ariadne, for people) and [`to_json`]
//! (serde, for editors and scripts) turn them into text. No other module knows
//! ariadne.

mod cap;
mod render;

pub use cap::{Capper, Caps, cap};
pub use render::{JsonDiagnostic, render, render_one, to_json};

use crate::source::Span;
use serde::Serialize;

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The input is wrong; the command fails.
    Error,
    /// Probably a mistake; fails only under `--deny warnings`.
    Warning,
    /// Information attached to a run, never a failure.
    Note,
}

impl std::fmt::Display for Severity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        })
    }
}

/// A span with a short message pointing at it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What is there (may be empty).
    pub message: String,
    /// Primary labels mark the mistake; secondary ones give context.
    pub primary: bool,
    /// On a primary label: a replacement that fixes the mistake, when the
    /// checker is sure enough to offer one (the predicate a misspelt name is
    /// closest to); editors apply it as a code action, and the help line
    /// says the same in words.
    pub fix: Option<Box<Fix>>,
}

/// One finding about the user's input.
///
/// `code` is stable across releases (`E0101`, `W0203`…): tests, editors and
/// `--deny` lists refer to it. The first primary label's span is "where" the
/// diagnostic is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error, warning or note.
    pub severity: Severity,
    /// Stable code such as `E0101`.
    pub code: &'static str,
    /// One sentence, lower case start, no trailing period.
    pub message: String,
    /// Primary and secondary spans.
    pub labels: Vec<Label>,
    /// What to do about it.
    pub help: Option<String>,
    /// Further facts worth knowing.
    pub notes: Vec<String>,
}

/// Text to put in place of a span.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fix {
    /// What to replace.
    pub span: Span,
    /// The new text.
    pub replacement: String,
}

impl Diagnostic {
    /// A new error with code and message and no labels yet.
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Error, code, message)
    }

    /// A new warning with code and message and no labels yet.
    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Warning, code, message)
    }

    /// A new diagnostic of any severity.
    pub fn new(severity: Severity, code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity,
            code,
            message: message.into(),
            labels: Vec::new(),
            help: None,
            notes: Vec::new(),
        }
    }

    /// Adds the primary label.
    pub fn with_primary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
            primary: true,
            fix: None,
        });
        self
    }

    /// Adds a secondary (context) label.
    pub fn with_secondary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
            primary: false,
            fix: None,
        });
        self
    }

    /// Sets the help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Offers `replacement` for the text at `span` as the fix (kept on the
    /// primary label, which must come first).
    pub fn with_fix(mut self, span: Span, replacement: impl Into<String>) -> Diagnostic {
        if let Some(label) = self.labels.iter_mut().find(|l| l.primary) {
            label.fix = Some(Box::new(Fix {
                span,
                replacement: replacement.into(),
            }));
        }
        self
    }

    /// The fix offered, if any.
    pub fn fix(&self) -> Option<&Fix> {
        self.labels.iter().find_map(|l| l.fix.as_deref())
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// The span of the first primary label, if any.
    pub fn primary_span(&self) -> Option<Span> {
        self.labels.iter().find(|l| l.primary).map(|l| l.span)
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Sorts diagnostics by where they point (source, offset), then code, so that
/// output never depends on the order checks happened to run in.
pub fn sort(diagnostics: &mut [Diagnostic]) {
    diagnostics.sort_by(order);
}

/// The order of [`sort`].
pub fn order(a: &Diagnostic, b: &Diagnostic) -> std::cmp::Ordering {
    let key = |d: &Diagnostic| d.primary_span().map(|s| (s.source, s.start, s.end));
    key(a)
        .cmp(&key(b))
        .then_with(|| a.code.cmp(b.code))
        .then_with(|| a.message.cmp(&b.message))
}

/// Counts of errors and warnings, for the summary line and exit status.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Tally {
    /// Number of errors.
    pub errors: usize,
    /// Number of warnings.
    pub warnings: usize,
}

impl Tally {
    /// Counts `diagnostics`.
    pub fn of(diagnostics: &[Diagnostic]) -> Tally {
        let mut tally = Tally::default();
        for d in diagnostics {
            match d.severity {
                Severity::Error => tally.errors += 1,
                Severity::Warning => tally.warnings += 1,
                Severity::Note => {}
            }
        }
        tally
    }
}

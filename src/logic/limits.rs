//! Limits on evaluation, and the error reported when one is hit.
//!
//! Forward chaining over compound terms need not terminate:
//! `grow: p(X) => p(f(X)).` derives ever deeper terms. The engine checks
//! term depth and size when it builds a head, the number of facts when it
//! stores one, and the number of semi-naive rounds per stratum; the error
//! names the rule responsible (the one that built the term, or the one that
//! derived most in the last round) and the update is rolled back.

use crate::diag::Diagnostic;
use crate::source::Span;
use std::fmt;

/// Configurable bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Most facts stored at once.
    pub max_facts: usize,
    /// Deepest term a rule may build (a constant has depth 1).
    pub max_depth: u32,
    /// Largest term (in nodes) a rule may build.
    pub max_size: u32,
    /// Most semi-naive rounds in one stratum during one update.
    pub max_iterations: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_facts: 10_000_000,
            max_depth: 64,
            max_size: 4096,
            max_iterations: 100_000,
        }
    }
}

/// Which limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// [`Limits::max_facts`].
    Facts,
    /// [`Limits::max_depth`].
    TermDepth,
    /// [`Limits::max_size`].
    TermSize,
    /// [`Limits::max_iterations`].
    Iterations,
}

impl LimitKind {
    fn what(self) -> &'static str {
        match self {
            LimitKind::Facts => "facts",
            LimitKind::TermDepth => "term depth",
            LimitKind::TermSize => "term size",
            LimitKind::Iterations => "rounds",
        }
    }
}

/// A limit was hit; the update that hit it was rolled back.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LimitError {
    /// Which limit.
    pub kind: LimitKind,
    /// Its configured value.
    pub limit: usize,
    /// The value that exceeded it.
    pub value: usize,
    /// The rule that grew without bound, as text.
    pub rule: Option<String>,
    /// Where that rule is written.
    pub span: Option<Span>,
    /// A term it built, when the limit is about terms.
    pub example: Option<String>,
}

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} limit of {} exceeded ({})",
            self.kind.what(),
            self.limit,
            self.value
        )?;
        if let Some(rule) = &self.rule {
            write!(f, " by rule `{rule}`")?;
        }
        Ok(())
    }
}

impl LimitError {
    /// The error as a diagnostic (code `E0410`), pointing at the rule.
    pub fn to_diagnostic(&self) -> Diagnostic {
        let mut d = Diagnostic::error(
            super::codes::LIMIT,
            match &self.rule {
                Some(rule) => format!(
                    "rule `{rule}` grew without bound: {} limit of {} exceeded",
                    self.kind.what(),
                    self.limit
                ),
                None => self.to_string(),
            },
        );
        if let Some(span) = self.span {
            d = d.with_primary(span, "this rule keeps deriving new facts");
        }
        if let Some(example) = &self.example {
            d = d.with_note(format!("it built `{example}`"));
        }
        d.with_help(match self.kind {
            LimitKind::TermDepth | LimitKind::TermSize => {
                "a rule whose head nests a body variable inside a new term (`p(X) => p(f(X))`) derives terms without end; bound it with a condition, or raise the limit"
            }
            _ => "check for rules that derive new constants or numbers in a cycle (`n(X), Y = X + 1 => n(Y)`), or raise the limit",
        })
    }
}

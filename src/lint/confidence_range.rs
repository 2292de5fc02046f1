//! Confidences out of range (`E0209`).
//!
//! **What it finds.** A confidence `[c]` with `c` outside `[0, 1]`, or a
//! Dempster–Shafer interval `[lo, hi]` with a bound outside `[0, 1]` or
//! `lo > hi`.
//!
//! **Why it matters.** Confidences are degrees of belief: `[1.2]` or
//! `[0.9, 0.6]` has no meaning, and the engine would propagate nonsense.

use super::program::Program;
use crate::diag::Diagnostic;
use crate::syntax::kb::ast::{Confidence, Item};

/// The code.
pub const CODE: &str = "E0209";

/// Runs the lint over facts and rules.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    program
        .kb
        .items()
        .filter_map(|item| match item {
            Item::Fact(f) => f.confidence.as_ref(),
            Item::Rule(r) => r.confidence.as_ref(),
            _ => None,
        })
        .filter_map(check_one)
        .collect()
}

fn check_one(c: &Confidence) -> Option<Diagnostic> {
    let in_range = |x: f64| (0.0..=1.0).contains(&x);
    let problem = if !in_range(c.lo) || !in_range(c.hi) {
        "confidences lie between 0 and 1"
    } else if c.lo > c.hi {
        "an interval's lower bound (belief) cannot exceed its upper bound (plausibility)"
    } else {
        return None;
    };
    Some(
        Diagnostic::error(CODE, format!("confidence {c} is out of range"))
            .with_primary(c.span, problem)
            .with_help(
                "write `[c]` with 0 ≤ c ≤ 1, or an interval `[lo, hi]` with 0 ≤ lo ≤ hi ≤ 1",
            ),
    )
}

//! Confidences out of range (`E0209`).
//!
//! **What it finds.** A confidence `[c]` with `c` outside `[0, 1]`, or a
//! Dempster–Shafer interval `[lo, hi]` with a bound outside `[0, 1]` or
//! `lo > hi`.
//!
//! **Why it matters.** Confidences are degrees of belief: `[1.2]` or
//! `[0.9, 0.6]` has no meaning, and the engine would propagate nonsense.

//!
//! The engine reports the same fault under the same code and words when
//! it lowers a KB that was not checked: both go through
//! [`crate::logic::conf::Conf::written`].

use super::program::Program;
use crate::diag::Diagnostic;
use crate::logic::conf::{self, Conf};
use crate::syntax::kb::ast::Item;

/// The code.
pub const CODE: &str = conf::OUT_OF_RANGE;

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
        .filter_map(|c| Conf::written(c).err())
        .collect()
}

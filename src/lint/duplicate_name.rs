//! Duplicate rule names (`E0207`).
//!
//! **What it finds.** Two rules (belief or pragmatic, in any file of the KB)
//! with the same name.
//!
//! **Why it matters.** Names identify rules in explanations ("believed
//! because of `helping`") and in diagnostics; two rules with one name make
//! both ambiguous.

use super::program::Program;
use crate::diag::Diagnostic;
use crate::source::Span;
use std::collections::BTreeMap;

/// The code.
pub const CODE: &str = "E0207";

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let names = program
        .rules()
        .filter_map(|r| r.name.as_ref())
        .chain(program.pragmatics().filter_map(|p| p.name.as_ref()));
    let mut first: BTreeMap<&str, Span> = BTreeMap::new();
    let mut out = Vec::new();
    for name in names {
        match first.get(name.name.as_str()) {
            None => {
                first.insert(&name.name, name.span);
            }
            Some(earlier) => out.push(
                Diagnostic::error(CODE, format!("two rules are named `{}`", name.name))
                    .with_primary(name.span, "this name")
                    .with_secondary(*earlier, "is already used here")
                    .with_help("give each rule its own name"),
            ),
        }
    }
    out
}

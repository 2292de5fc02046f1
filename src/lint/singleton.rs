//! Singleton variables (`W0203`).
//!
//! **What it finds.** A variable that occurs exactly once in its rule.
//!
//! **Why it matters.** A variable that appears once constrains nothing; it
//! is usually a typo for another variable (`goal(R, have(H, X), U),
//! robot(Rr)`). If "anything" is really meant, write `_`, or start the name
//! with `_` (`_Speaker`) to keep it readable.
//!
//! **Example.** `adopt: want(A, bel(self, X)) => bel(self, Y).` — `X` and `Y`
//! are singletons (and `Y` is also unsafe).

use super::program::Program;
use crate::diag::Diagnostic;
use crate::source::Span;

/// The code.
pub const CODE: &str = "W0203";

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut names = Vec::new();
    for vars in &program.rule_vars {
        report(
            &vars.positive,
            vars.other_conditions.iter().chain(&vars.conclusions),
            &mut names,
            &mut out,
        );
    }
    out
}

/// Reports variables of `conditions` that occur once in both lists together.
/// Variables only in `conclusions` (heads, `not`, comparisons) are left to
/// the unsafe-variable lint, which says more. `names` is a buffer reused
/// across rules: every occurrence's name, sorted, so that counting one is
/// two binary searches and no rule allocates.
fn report<'a>(
    conditions: &'a [(&'a str, Span)],
    conclusions: impl Iterator<Item = &'a (&'a str, Span)>,
    names: &mut Vec<&'a str>,
    out: &mut Vec<Diagnostic>,
) {
    names.clear();
    names.extend(conditions.iter().chain(conclusions).map(|(name, _)| *name));
    names.sort_unstable();
    let count =
        |name: &str| names.partition_point(|n| *n <= name) - names.partition_point(|n| *n < name);
    for (name, span) in conditions {
        if name.starts_with('_') || count(name) != 1 {
            continue;
        }
        out.push(
            Diagnostic::warning(CODE, format!("variable `{name}` occurs only once"))
                .with_primary(*span, "not used anywhere else in this rule")
                .with_help(format!(
                    "if any value will do, write `_` or `_{name}`; otherwise check for a misspelt variable"
                )),
        );
    }
}

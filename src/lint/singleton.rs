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

use super::program::{Program, atom_vars, literal_vars, term_vars, utterance_vars};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::{Effect, Literal};
use std::collections::BTreeMap;

/// The code.
pub const CODE: &str = "W0203";

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for rule in program.rules() {
        let (positive, mut others) = split(&rule.body);
        rule.head.iter().for_each(|a| atom_vars(a, &mut others));
        report(&positive, &others, &mut out);
    }
    for rule in program.pragmatics() {
        let mut positive = Vec::new();
        utterance_vars(&rule.utterance, &mut positive);
        let (context, mut others) = split(&rule.context);
        positive.extend(context);
        for e in &rule.effects {
            let (Effect::Assert { term } | Effect::Retract { term }) = e;
            term_vars(term, &mut others);
        }
        report(&positive, &others, &mut out);
    }
    out
}

/// Variable names with where they occur.
type Occurrences<'a> = Vec<(&'a str, Span)>;

/// Variable occurrences in positive atoms, and in every other literal.
fn split(literals: &[Literal]) -> (Occurrences<'_>, Occurrences<'_>) {
    let (mut positive, mut others) = (Vec::new(), Vec::new());
    for l in literals {
        match l {
            Literal::Positive(a) => atom_vars(a, &mut positive),
            other => literal_vars(other, &mut others),
        }
    }
    (positive, others)
}

/// Reports variables of `conditions` that occur once in both lists together.
/// Variables only in `conclusions` (heads, `not`, comparisons) are left to
/// the unsafe-variable lint, which says more.
fn report(conditions: &[(&str, Span)], conclusions: &[(&str, Span)], out: &mut Vec<Diagnostic>) {
    let mut counts: BTreeMap<&str, (usize, Span)> = BTreeMap::new();
    for (name, span) in conditions.iter().chain(conclusions) {
        counts.entry(name).or_insert((0, *span)).0 += 1;
    }
    for (name, span) in conditions {
        if name.starts_with('_') || counts[name].0 != 1 {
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

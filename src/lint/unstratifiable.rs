//! Negation through recursion (`E0206`) in the KB's text; the fault, its
//! code and words are [`crate::logic::safety`]'s, which the rule compiler
//! reports too.
//!
//! **What it finds.** A predicate that depends, through a chain of belief
//! rules, on the negation of itself — for instance `p(X), not q(X) => r(X).`
//! together with `r(X) => q(X).`: `q` depends on `r`, which depends on
//! `not q`. The check builds the predicate dependency graph (an edge from
//! each body predicate to each head predicate, marked when the body literal
//! is negated) and looks for a strongly connected component that contains
//! a marked edge; the diagnostic shows the whole cycle.
//!
//! **Why it matters.** Negation as failure is evaluated stratum by stratum:
//! everything `not q` looks at must be complete before it is asked. A cycle
//! through `not` has no such order, so the program has no single meaning.
//! Break the cycle, e.g. with a separate predicate for the negated
//! condition. (Pragmatic rules run once per utterance, outside the fixpoint,
//! and are not part of the graph.)

use super::program::{PredicateKey, Program, literal_atom};
use crate::diag::Diagnostic;
use crate::logic::safety;
use crate::logic::strata::{Dependencies, NegativeCycle};
use crate::source::Span;

/// The code.
pub const CODE: &str = safety::NEGATION_CYCLE;

/// What a dependency edge shows: the body literal's atom and the head atom
/// of the first rule that made it.
#[derive(Clone, Copy, Debug)]
struct Place {
    /// The body literal's atom.
    literal: Span,
    /// The head atom.
    head: Span,
}

/// Runs the lint: one error per strongly connected component with a
/// negative edge (the first in text order), through
/// [`crate::logic::strata`], the analysis the rule compiler uses too.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let mut graph: Dependencies<PredicateKey, Place> = Dependencies::new();
    for rule in program.rules() {
        for literal in &rule.body {
            let Some((atom, negative)) = literal_atom(literal) else {
                continue;
            };
            for head in &rule.head {
                let place = Place {
                    literal: atom.span,
                    head: head.span,
                };
                graph.depend(
                    PredicateKey::of(atom),
                    PredicateKey::of(head),
                    negative,
                    place,
                );
            }
        }
    }
    graph
        .negative_cycles(|place| place.literal)
        .iter()
        .map(report)
        .collect()
}

/// The diagnostic for a cycle: `head` depends on `not body`, and `body` on
/// `head` along the path.
fn report(cycle: &NegativeCycle<PredicateKey, Place>) -> Diagnostic {
    let (u, v) = (cycle.body, cycle.head);
    let chain: Vec<String> = cycle
        .path
        .iter()
        .map(|(from, to, _)| format!("{to} depends on {from}"))
        .collect();
    let mut d = safety::negation_cycle(&u, &v, &chain)
        .with_primary(cycle.negated.literal, format!("`not {}` here", u.name))
        .with_secondary(cycle.negated.head, format!("concludes `{}`", v.name));
    for (from, to, place) in &cycle.path {
        d = d.with_secondary(
            place.head,
            format!("`{}` depends on `{}` here", to.name, from.name),
        );
    }
    d
}

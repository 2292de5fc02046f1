//! Conditions that nothing produces (`W0205`).
//!
//! **What it finds.** A predicate used as a condition (in a rule body or a
//! pragmatic context) that no fact asserts, no rule concludes, no pragmatic
//! rule asserts and no `external` declaration announces.
//!
//! **Why it matters.** Such a condition can never hold, so its rule never
//! fires (or, under `not`, always holds) — usually a misspelt name. The
//! warning suggests the closest known predicate. If the facts come from
//! outside the KB (dialogue, perception), declare them:
//! `external room(place) from perception.`

use super::edit_distance;
use super::program::{PredicateKey, Program, Role};
use crate::diag::Diagnostic;
use crate::source::Span;
use rustc_hash::FxHashSet;
use std::collections::BTreeSet;

/// The code.
pub const CODE: &str = "W0205";

/// Runs the lint, once per predicate (at its first unproduced use).
pub fn check(program: &Program) -> Vec<Diagnostic> {
    // Hash sets for the lookups (one per use); the ordered set stays for
    // the suggestions, whose choice must not depend on hashing.
    let produced: FxHashSet<&PredicateKey> = program.produced.iter().collect();
    let produced_names: FxHashSet<&str> = program.produced.iter().map(|k| k.name).collect();
    let mut reported = FxHashSet::default();
    let mut out = Vec::new();
    for u in &program.uses {
        if u.role.produces()
            || produced.contains(&u.key)
            || crate::logic::builtins::reserved(u.key.name, u.key.arity).is_some()
            || !reported.insert(&u.key)
        {
            continue;
        }
        if produced_names.contains(u.key.name) {
            // Produced with another arity: the arity lint says that better.
            continue;
        }
        let mut d = Diagnostic::warning(CODE, format!("nothing produces `{}`", u.key))
            .with_primary(
                u.span,
                match u.role {
                    Role::Negated => "so `not` here always holds",
                    _ => "so this condition never holds",
                },
            );
        d = match suggestion(&u.key, &program.produced) {
            Some(s) => {
                // An atom starts with its predicate's name.
                let name = Span::new(
                    u.span.source,
                    u.span.start as usize,
                    u.span.start as usize + u.key.name.len(),
                );
                d.with_help(format!("did you mean `{}`?", s.name))
                    .with_fix(name, s.name)
            }
            None => d.with_help(format!(
                "add facts or rules for `{}`, or declare it: `external {}/{}.`",
                u.key, u.key.name, u.key.arity
            )),
        };
        out.push(d);
    }
    out
}

/// The produced predicate closest in spelling, preferring the same arity.
fn suggestion<'p, 'a>(
    key: &PredicateKey,
    produced: &'p BTreeSet<PredicateKey<'a>>,
) -> Option<&'p PredicateKey<'a>> {
    let limit = (key.name.chars().count() / 3).max(1);
    produced
        .iter()
        .map(|p| {
            (
                edit_distance(key.name, p.name),
                usize::from(p.arity != key.arity),
                p,
            )
        })
        .filter(|(d, _, _)| *d <= limit)
        .min_by(|a, b| (a.0, a.1, a.2).cmp(&(b.0, b.1, b.2)))
        .map(|(_, _, p)| p)
}

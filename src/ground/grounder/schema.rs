//! What an action schema's text says, independent of any binding: its
//! conditions and effects, the atoms its bindings are joined on, and the
//! shape facts the fixpoint relies on.

use crate::pddl::{self, Action, ActionBody, Atom, EffectKind, Term};

pub(super) fn effects_of(a: &Action) -> Vec<&pddl::Effect> {
    match &a.body {
        ActionBody::Instant { effects, .. } => effects.iter().collect(),
        ActionBody::Durative(d) => d.start_effects.iter().chain(&d.end_effects).collect(),
    }
}

/// Positive atoms in the top-level conjunction of `c`.
pub(super) fn conjunct_atoms<'c>(c: &'c pddl::Condition, out: &mut Vec<&'c Atom>) {
    match c {
        pddl::Condition::Atom(a) => out.push(a),
        pddl::Condition::And(parts) => parts.iter().for_each(|p| conjunct_atoms(p, out)),
        pddl::Condition::Timed(_, inner) => conjunct_atoms(inner, out),
        _ => {}
    }
}

/// Whether some parameter of `a` occurs in none of its join atoms.
pub(super) fn has_free_parameter(a: &Action) -> bool {
    let atoms = join_atoms(a);
    a.params.iter().any(|p| {
        !atoms
            .iter()
            .any(|at| at.args.iter().any(|t| matches!(t, Term::Var(v) if v == p)))
    })
}

/// The positive atoms a schema's bindings are joined on: the top-level
/// conjunction of its precondition (durative: at start, then over all and
/// at end without the atoms its own start adds).
pub(super) fn join_atoms(a: &Action) -> Vec<&Atom> {
    let mut atoms = Vec::new();
    match &a.body {
        ActionBody::Instant { precondition, .. } => conjunct_atoms(precondition, &mut atoms),
        ActionBody::Durative(d) => {
            conjunct_atoms(&d.at_start, &mut atoms);
            let own: Vec<&Atom> = d
                .start_effects
                .iter()
                .filter_map(|e| match &e.kind {
                    EffectKind::Add(at) if e.forall.is_empty() => Some(at),
                    _ => None,
                })
                .collect();
            let mut later = Vec::new();
            conjunct_atoms(&d.over_all, &mut later);
            conjunct_atoms(&d.at_end, &mut later);
            atoms.extend(later.into_iter().filter(|at| !own.contains(at)));
        }
    }
    atoms
}

/// The conditions of a schema (precondition, or at start, over all, at end).
pub(super) fn schema_conditions(a: &Action) -> Vec<&pddl::Condition> {
    match &a.body {
        ActionBody::Instant { precondition, .. } => vec![precondition],
        ActionBody::Durative(d) => vec![&d.at_start, &d.over_all, &d.at_end],
    }
}

/// Whether a schema's conditions are conjunctions of literals, equalities
/// and comparisons: then whether a binding passes the relaxed check
/// depends only on its join atoms and static parts, so a later join need
/// only look at new tuples (semi-naive evaluation).
pub(super) fn conjunctive_schema(a: &Action) -> bool {
    pub(super) fn literal(c: &pddl::Condition) -> bool {
        use pddl::Condition as C;
        match c {
            C::True | C::Atom(_) | C::Equal(..) | C::Compare(..) | C::Preference(..) => true,
            C::Not(inner) => matches!(**inner, C::Atom(_) | C::Equal(..)),
            C::And(parts) => parts.iter().all(literal),
            C::Timed(_, inner) => literal(inner),
            C::Or(_) | C::Imply(..) | C::Forall(..) | C::Exists(..) => false,
        }
    }
    schema_conditions(a).into_iter().all(literal)
}

pub(super) fn predicates_in(c: &pddl::Condition, out: &mut Vec<usize>) {
    use pddl::Condition as C;
    match c {
        C::Atom(a) => out.push(a.predicate.index()),
        C::Not(x) | C::Forall(_, x) | C::Exists(_, x) | C::Preference(_, x) | C::Timed(_, x) => {
            predicates_in(x, out)
        }
        C::And(xs) | C::Or(xs) => xs.iter().for_each(|x| predicates_in(x, out)),
        C::Imply(x, y) => {
            predicates_in(x, out);
            predicates_in(y, out);
        }
        C::True | C::Equal(..) | C::Compare(..) => {}
    }
}

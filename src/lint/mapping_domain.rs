//! Goal mappings that name what the domain lacks (`E0212`).
//!
//! **What it finds.** An entry of `section goals` that names a predicate
//! (with its arity), a type or an action that the planning domain does not
//! declare. Checked when a domain is known: `cindy check KB --domain FILE`,
//! and every `cindy run` against the scenario's `domain`.
//!
//! **Why it matters.** The goal manager hands the mapping's atoms to the
//! planner as they are: a goal on a predicate no action achieves is never
//! planned for, a closure no sensing action makes true never closes, a
//! report on an action that never runs is never said.
//!
//! **How to fix it.** Use the domain's names (the hint names the closest),
//! or add the predicate, type or action to the domain.

use super::edit_distance;
use super::program::Program;
use crate::diag::Diagnostic;
use crate::goals::GoalMappings;
use std::collections::{BTreeMap, BTreeSet};

/// The code.
pub const CODE: &str = "E0212";

/// What a planning domain declares, as the mapping lint needs it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DomainVocabulary {
    /// Predicates and their arities.
    pub predicates: BTreeMap<String, usize>,
    /// Type names (`object` included).
    pub types: BTreeSet<String>,
    /// Actions and their arities.
    pub actions: BTreeMap<String, usize>,
}

impl DomainVocabulary {
    /// The vocabulary of a typed task.
    pub fn of_task(task: &crate::pddl::Task) -> DomainVocabulary {
        DomainVocabulary {
            predicates: task
                .predicates
                .iter()
                .map(|p| (p.name.clone(), p.params.len()))
                .collect(),
            types: task.types.iter().map(|t| t.name.clone()).collect(),
            actions: task
                .actions
                .iter()
                .map(|a| (a.name.clone(), a.params.len()))
                .collect(),
        }
    }
}

/// Runs the lint (nothing without a domain).
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let Some(domain) = program.domain else {
        return Vec::new();
    };
    check_mappings(&program.goal_mappings(), domain)
}

/// The findings for loaded mappings against a domain.
pub fn check_mappings(mappings: &GoalMappings, domain: &DomainVocabulary) -> Vec<Diagnostic> {
    let v = mappings.vocabulary();
    let mut out = Vec::new();
    let closest = |name: &str, names: &mut dyn Iterator<Item = &String>| {
        names
            .min_by_key(|k| edit_distance(k, name))
            .filter(|k| edit_distance(k, name) <= 3)
            .map(|k| format!("did you mean `{k}`?"))
    };
    for (name, arity, span) in &v.predicates {
        match domain.predicates.get(name) {
            Some(a) if a == arity => {}
            found => {
                let message = match found {
                    Some(a) => format!(
                        "the domain's predicate `{name}` takes {a} argument(s), the mapping gives {arity}"
                    ),
                    None => format!("the domain has no predicate `{name}`"),
                };
                let help = closest(name, &mut domain.predicates.keys())
                    .unwrap_or_else(|| "use one of the domain's `:predicates`".into());
                out.push(
                    Diagnostic::error(CODE, message)
                        .with_primary(*span, "named by a goal mapping")
                        .with_help(help),
                );
            }
        }
    }
    for (name, span) in &v.types {
        if !domain.types.contains(name) {
            let help = closest(name, &mut domain.types.iter())
                .unwrap_or_else(|| "use one of the domain's `:types`".into());
            out.push(
                Diagnostic::error(CODE, format!("the domain has no type `{name}`"))
                    .with_primary(*span, "named by a goal mapping")
                    .with_help(help),
            );
        }
    }
    for (name, arity, span) in &v.actions {
        if domain.actions.get(name) != Some(arity) {
            let help = closest(name, &mut domain.actions.keys())
                .unwrap_or_else(|| "use one of the domain's actions".into());
            out.push(
                Diagnostic::error(
                    CODE,
                    format!("the domain has no action `{name}` with {arity} parameter(s)"),
                )
                .with_primary(*span, "named by a goal mapping")
                .with_help(help),
            );
        }
    }
    out
}

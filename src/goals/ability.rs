//! What the robot's actions can do to an object of a type: whether some
//! action of the domain can sense it (make a mapping's closure true of it)
//! or carry it (make the mapping's goal true of it). A goal over a type no
//! action accepts is refused in words ("I do not know how to look for a
//! survivor.") instead of being planned for and silently never reached.
//!
//! Decided from the domain's action schemas only: the types each action
//! accepts at the argument positions of the atoms it adds
//! ([`crate::owq::Domain::added_argument_types`]), with the type hierarchy
//! of the problem; never from the names of types or actions.

use super::mapping::{Mapping, parts, var_name};
use crate::nl::sem::Sem;
use crate::owq::{Domain, OpenProblem};
use crate::syntax::kb::ast::Term;
use std::collections::{BTreeMap, BTreeSet};

/// Per predicate some action adds, the types each argument accepts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Abilities {
    added: BTreeMap<String, Vec<BTreeSet<String>>>,
}

impl Abilities {
    /// The abilities of `domain`'s actions.
    pub fn of(domain: &Domain) -> Abilities {
        Abilities {
            added: domain.added_argument_types(),
        }
    }

    /// Whether some action makes `atom` true with an object of type `kind`
    /// where `atom` has the variable `var`; true when `atom` does not
    /// mention `var` (nothing to check).
    fn accepts(&self, atom: &Term, var: &str, kind: &str, problem: &OpenProblem) -> bool {
        let Some((predicate, args)) = parts(atom) else {
            return true;
        };
        let Some(k) = args.iter().position(|a| var_name(a) == Some(var)) else {
            return true;
        };
        self.added
            .get(predicate)
            .and_then(|slots| slots.get(k))
            .is_some_and(|types| types.iter().any(|t| problem.is_subtype(kind, t)))
    }

    /// Why the robot cannot pursue an open-world mapping for objects of
    /// type `kind` (`sensed` as said): no action senses it
    /// (`cannot_sense(X)`), or none carries it to the goal
    /// (`cannot_carry(X)`); `None` when it can.
    pub(super) fn refusal(
        &self,
        m: &Mapping,
        var: &str,
        kind: &str,
        sensed: &Sem,
        problem: &OpenProblem,
    ) -> Option<Sem> {
        let senses = m
            .search
            .as_ref()
            .is_none_or(|s| self.accepts(&s.closure, var, kind, problem));
        if !senses {
            return Some(Sem::app("cannot_sense", vec![sensed.clone()]));
        }
        let carries = [&m.achieve, &m.meanwhile]
            .into_iter()
            .flatten()
            .all(|a| self.accepts(a, var, kind, problem));
        (!carries).then(|| Sem::app("cannot_carry", vec![sensed.clone()]))
    }
}

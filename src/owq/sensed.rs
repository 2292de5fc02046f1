//! Where the robot has already sensed: an OWQG instance whose closure the
//! robot made true once, for any OWQG, is not sensed again.
//!
//! A sensing action perceives every object it could be looking for at its
//! place (the world reports them all, whatever was sought), so once
//! `(lookedfor medkit!1 room2)` held, what room2 holds of that kind is
//! known. A later OWQG instance with the same closure at the same place
//! (`(lookedfor medkit!3 room2)`, for "Find all medical kits") is closed at
//! once from what the robot already knows: the known objects that match it
//! and that a known fact puts at the place. This is the robot's own
//! knowledge, never the world's hidden truth.

use super::problem::{InstanceId, OpenProblem, Origin};
use super::sense::{SenseReport, close_with};
use crate::world::Atom;

/// One sensing that happened: the closure's predicate and arguments, with
/// the position of the object sensed for left open.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Sensed {
    /// The closure's predicate (`lookedfor`).
    pub predicate: String,
    /// Its arguments; `None` where the runtime object stood.
    pub args: Vec<Option<String>>,
}

impl Sensed {
    /// The sensing `closure` records, `runtime` being the object sensed for.
    pub fn of(closure: &Atom, runtime: &str) -> Sensed {
        Sensed {
            predicate: closure.predicate.clone(),
            args: closure
                .args
                .iter()
                .map(|a| (a != runtime).then(|| a.clone()))
                .collect(),
        }
    }
}

/// Closes every open instance whose closure the robot has sensed before,
/// with the known objects that match it at the sensed place.
pub fn close_sensed(problem: &mut OpenProblem, report: &mut SenseReport) {
    let due: Vec<(Atom, InstanceId)> = problem
        .open_closures()
        .into_iter()
        .filter(|(closure, id)| {
            problem
                .instances
                .get(id)
                .is_some_and(|i| problem.sensed.contains(&Sensed::of(closure, &i.runtime)))
        })
        .collect();
    if due.is_empty() {
        return;
    }
    let known: Vec<Atom> = problem.facts.iter().cloned().collect();
    let objects: Vec<String> = problem
        .objects
        .iter()
        .filter(|(_, o)| !matches!(o.origin, Origin::Runtime { .. }))
        .map(|(n, _)| n.clone())
        .collect();
    for (closure, id) in due {
        close_with(problem, &closure, id, &objects, &known, report);
    }
}

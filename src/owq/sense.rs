//! Applying what the world reported: new objects, facts observed true or
//! false, and the OWQG closure conditions they make true (paper §5.2.2).
//!
//! When an open instance's ground closure condition holds after an update,
//! its runtime object, the facts and the goals on it leave the problem; the
//! real objects sensed in the same update that match the OWQG (type under
//! the sensed type, every descriptor fact observed, seen together with the
//! closure's other objects, e.g. `(at mk1 room1)`) enter with goals
//! instantiated from the OWQG's templates. An existential OWQG that finds
//! its object drops its other open instances.

use super::problem::{
    Binding, GoalId, Instance, InstanceId, InstanceState, OpenProblem, Origin, Owqg, Quantifier,
};
use super::sensed::{Sensed, close_sensed};
use crate::world::{Atom, Observation};
use std::collections::BTreeSet;
use std::fmt;

/// What one update changed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SenseReport {
    /// Objects that entered the problem.
    pub new_objects: Vec<String>,
    /// Known objects whose type sensing narrowed, with the new type.
    pub refined: Vec<(String, String)>,
    /// Believed facts the world said are false.
    pub contradicted: Vec<Atom>,
    /// Facts observed true that were not believed.
    pub learned: Vec<Atom>,
    /// Instances closed, with the real objects found for them.
    pub closed: Vec<(InstanceId, String, Vec<String>)>,
    /// Instances dropped because an existential OWQG was satisfied.
    pub dropped: Vec<(InstanceId, String)>,
    /// Goals instantiated on real objects.
    pub new_goals: Vec<GoalId>,
}

impl SenseReport {
    /// Whether the update holds information the current plan did not
    /// assume (any change at all beyond expected effects).
    pub fn is_news(&self) -> bool {
        !(self.new_objects.is_empty()
            && self.refined.is_empty()
            && self.contradicted.is_empty()
            && self.learned.is_empty()
            && self.closed.is_empty()
            && self.dropped.is_empty()
            && self.new_goals.is_empty())
    }
}

impl fmt::Display for SenseReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for o in &self.new_objects {
            writeln!(f, "new object {o}")?;
        }
        for (o, t) in &self.refined {
            writeln!(f, "refined {o} - {t}")?;
        }
        for a in &self.contradicted {
            writeln!(f, "contradicted {a}")?;
        }
        for a in &self.learned {
            writeln!(f, "learned {a}")?;
        }
        for (_, runtime, found) in &self.closed {
            if found.is_empty() {
                writeln!(f, "closed {runtime}: nothing found")?;
            } else {
                writeln!(f, "closed {runtime}: found {}", found.join(" "))?;
            }
        }
        for (_, runtime) in &self.dropped {
            writeln!(f, "dropped {runtime}")?;
        }
        Ok(())
    }
}

/// Applies `observations` to `problem` and resolves the closures they make
/// true.
pub fn apply_observations(problem: &mut OpenProblem, observations: &[Observation]) -> SenseReport {
    let mut report = SenseReport::default();
    let mut seen: Vec<Atom> = Vec::new();
    let mut batch: BTreeSet<String> = BTreeSet::new();
    for o in observations {
        match o {
            Observation::NewObject { name, type_name } => {
                if !problem.objects.contains_key(name) {
                    if !problem.types.contains_key(type_name) {
                        // A type the domain lacks is a sibling of the type
                        // being sensed for (an extinguisher seen while
                        // looking for a medkit is an item too).
                        let parent = problem
                            .owqgs
                            .iter()
                            .rev()
                            .find_map(|o| problem.types.get(&o.sense.1))
                            .cloned()
                            .unwrap_or_else(|| "object".to_string());
                        problem.add_type(type_name, &parent);
                    }
                    problem.add_object(name, type_name, Origin::Sensed);
                    report.new_objects.push(name.clone());
                } else {
                    // A known object seen to be of a narrower type.
                    let before = problem.objects.get(name).map(|o| o.type_name.clone());
                    problem.refine_type(name, type_name);
                    if before.as_ref() != problem.objects.get(name).map(|o| &o.type_name) {
                        report.refined.push((name.clone(), type_name.clone()));
                    }
                }
                batch.insert(name.clone());
            }
            Observation::Holds { atom } => {
                if problem.facts.insert(atom.clone()) {
                    report.learned.push(atom.clone());
                }
                batch.extend(atom.args.iter().cloned());
                seen.push(atom.clone());
            }
            Observation::NotHolds { atom } => {
                if problem.facts.remove(atom) {
                    report.contradicted.push(atom.clone());
                }
            }
        }
    }
    if !report.learned.is_empty() {
        problem.instantiate_within(&report.learned);
    }
    close_instances(problem, &seen, &batch, &mut report);
    report
}

/// Closes every open instance whose closure condition now holds.
pub fn close_instances(
    problem: &mut OpenProblem,
    seen: &[Atom],
    batch: &BTreeSet<String>,
    report: &mut SenseReport,
) {
    let batch: Vec<String> = batch.iter().cloned().collect();
    for (closure, id) in problem.open_closures() {
        if problem.facts.contains(&closure) {
            close_with(problem, &closure, id, &batch, seen, report);
        }
    }
    close_sensed(problem, report);
}

/// Closes instance `id`, whose `closure` the robot made true, with those of
/// `candidates` that match its OWQG by what was `seen`, and records the
/// sensing so that a later instance with the same closure closes at once.
pub(super) fn close_with(
    problem: &mut OpenProblem,
    closure: &Atom,
    id: InstanceId,
    candidates: &[String],
    seen: &[Atom],
    report: &mut SenseReport,
) {
    let Some(instance) = problem.instances.get(&id).cloned() else {
        return;
    };
    let owqg = problem.owqgs[instance.owqg.0].clone();
    let places: Vec<String> = closure
        .args
        .iter()
        .filter(|a| **a != instance.runtime)
        .cloned()
        .collect();
    let found: Vec<String> = candidates
        .iter()
        .filter(|c| matches_owqg(problem, &owqg, &instance.binding, c, &places, seen))
        .cloned()
        .collect();
    problem
        .sensed
        .insert(Sensed::of(closure, &instance.runtime));
    settle(problem, id, &instance, &owqg, found, report);
}

/// Closes instance `id` with the real objects `found` for it: its runtime
/// object retires, each found object gets the OWQG's goals, and an
/// existential OWQG that found one drops its other open instances.
pub(super) fn settle(
    problem: &mut OpenProblem,
    id: InstanceId,
    instance: &Instance,
    owqg: &Owqg,
    found: Vec<String>,
    report: &mut SenseReport,
) {
    problem.retire_runtime(id);
    for real in &found {
        let mut b = instance.binding.clone();
        b.insert(owqg.sense.0.clone(), real.clone());
        let before: BTreeSet<GoalId> = problem.goals.keys().copied().collect();
        problem.add_template_goals(owqg, &b, id);
        report.new_goals.extend(
            problem
                .goals
                .keys()
                .filter(|g| !before.contains(g))
                .copied(),
        );
    }
    if let Some(i) = problem.instances.get_mut(&id) {
        i.state = InstanceState::Closed {
            found: found.clone(),
        };
    }
    report
        .closed
        .push((id, instance.runtime.clone(), found.clone()));
    if owqg.quantifier == Quantifier::Exists && !found.is_empty() {
        let others: Vec<(InstanceId, String)> = problem
            .instances
            .iter()
            .filter(|(j, i)| **j != id && i.owqg == instance.owqg && i.state == InstanceState::Open)
            .map(|(j, i)| (*j, i.runtime.clone()))
            .collect();
        let reason = format!("{} was found for {}", found.join(" "), instance.runtime);
        for (j, runtime) in others {
            problem.drop_instance(j, &reason);
            report.dropped.push((j, runtime));
        }
    }
}

/// Whether `candidate` is a real object that the OWQG instance sought: of
/// the sensed type, every descriptor fact true of it, and seen together
/// with each of the closure's other objects.
pub(super) fn matches_owqg(
    problem: &OpenProblem,
    owqg: &Owqg,
    binding: &Binding,
    candidate: &str,
    places: &[String],
    seen: &[Atom],
) -> bool {
    let Some(object) = problem.objects.get(candidate) else {
        return false;
    };
    if matches!(object.origin, Origin::Runtime { .. })
        || !problem.is_subtype(&object.type_name, &owqg.sense.1)
    {
        return false;
    }
    let mut b = binding.clone();
    b.insert(owqg.sense.0.clone(), candidate.to_string());
    let described = owqg.facts.iter().all(|t| {
        t.instantiate(&b)
            .is_some_and(|a| problem.facts.contains(&a))
    });
    let placed = places.iter().all(|p| {
        seen.iter()
            .any(|a| a.args.iter().any(|x| x == candidate) && a.args.iter().any(|x| x == p))
    });
    described && placed
}

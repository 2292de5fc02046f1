//! Plan post-processing: greedy action elimination.
//!
//! The search's plans often carry steps nothing needs: a crate lifted and
//! dropped back in a loop on a plateau, a truck driven somewhere and never
//! used, a lift boarded twice. Each such step costs time when it lies on the
//! critical path (and cost under a cost metric), and rescheduling cannot
//! remove it: it keeps every step and only moves them.
//!
//! [`eliminate`] removes them by greedy justification (Fink and Yang's
//! "greedily justified" plans; Nakhost and Müller's action elimination):
//! for each step in plan order, drop it, then drop every later step the
//! validator reports as failing (its condition now fails because the
//! dropped step produced what it needed), until the rest validates; keep
//! the removal when the whole remaining plan is valid and not worse than
//! before by [`super::better`] (so a step that reached a soft goal stays).
//! The validator is the only judge, so every result is valid by
//! construction, including over-all conditions, numeric effects and timed
//! literals; a removal that breaks a goal is rejected.

use super::plan::{Plan, PlanStep};
use super::validate::{Valuation, validate};
use crate::ground::GroundTask;

/// At most this many steps are validated in all while eliminating from one
/// plan (each try validates the whole remaining plan). A work budget, not
/// a clock, so that the same plan always gives the same result however
/// busy the machine is.
const MAX_VALIDATED_STEPS: usize = 3_000_000;

/// Above this many steps, elimination is skipped (its work is quadratic in
/// the plan length).
const MAX_STEPS: usize = 1_000;

/// What elimination did.
#[derive(Clone, Debug, PartialEq)]
pub struct Elimination {
    /// The plan without the steps it did not need.
    pub plan: Plan,
    /// Its value (from the validator).
    pub value: Valuation,
    /// Steps removed, by name, in the order they were removed.
    pub removed: Vec<String>,
}

/// Removes every step (and the later steps that only it justified) whose
/// removal keeps `plan` valid and not worse (see the module docs); passes
/// repeat until one removes nothing or the work budget is spent. `None`
/// when nothing could be removed or `plan` is invalid or too long.
pub fn eliminate(task: &GroundTask, plan: &Plan) -> Option<Elimination> {
    if plan.steps.len() > MAX_STEPS {
        return None;
    }
    let mut value = validate(task, &plan.steps).ok()?;
    let mut steps = plan.steps.clone();
    let mut removed = Vec::new();
    let mut budget = MAX_VALIDATED_STEPS;
    loop {
        let before = removed.len();
        let mut k = 0;
        while k < steps.len() && budget > 0 {
            match without(task, &steps, k, &mut budget) {
                Some((rest, gone, v)) if !super::better(task, &value, &v) => {
                    steps = rest;
                    value = v;
                    removed.extend(gone);
                }
                _ => k += 1,
            }
        }
        if removed.len() == before || budget == 0 {
            break;
        }
    }
    (!removed.is_empty()).then_some(Elimination {
        plan: Plan { steps },
        value,
        removed,
    })
}

/// `steps` without step `k` and the later steps that fail once it is gone:
/// the remaining steps, the names removed and the value, or `None` when
/// what is left does not reach the goals (or violates something that is not
/// a later step's condition).
fn without(
    task: &GroundTask,
    steps: &[PlanStep],
    k: usize,
    budget: &mut usize,
) -> Option<(Vec<PlanStep>, Vec<String>, Valuation)> {
    let mut rest = steps.to_vec();
    let mut gone = vec![rest.remove(k).name];
    loop {
        if rest.is_empty() || *budget < rest.len() {
            return None;
        }
        *budget -= rest.len();
        match validate(task, &rest) {
            Ok(v) => return Some((rest, gone, v)),
            // Only steps after the dropped one can have depended on it; a
            // failure before it (cannot happen in a valid plan's prefix)
            // or of the goals ends the attempt.
            Err(invalid) => match invalid.step {
                Some(j) if j >= k && j < rest.len() => gone.push(rest.remove(j).name),
                _ => return None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::{GroundOptions, ground};
    use crate::source::SourceId;

    const DOMAIN: &str = "(define (domain hoist)
      (:requirements :typing :durative-actions)
      (:types crate place)
      (:predicates (at ?c - crate ?p - place) (held ?c - crate) (free))
      (:durative-action lift
        :parameters (?c - crate ?p - place)
        :duration (= ?duration 1)
        :condition (and (at start (at ?c ?p)) (at start (free)))
        :effect (and (at start (not (at ?c ?p))) (at start (not (free)))
                     (at end (held ?c))))
      (:durative-action drop
        :parameters (?c - crate ?p - place)
        :duration (= ?duration 1)
        :condition (at start (held ?c))
        :effect (and (at start (not (held ?c))) (at end (at ?c ?p)) (at end (free)))))";

    const PROBLEM: &str = "(define (problem p) (:domain hoist)
      (:objects c1 c2 - crate a b - place)
      (:init (at c1 a) (at c2 a) (free))
      (:goal (at c2 b)))";

    fn task() -> GroundTask {
        let (typed, diagnostics) = crate::pddl::load(DOMAIN, SourceId(0), PROBLEM, SourceId(1));
        let typed = typed.unwrap_or_else(|| panic!("the task loads: {diagnostics:?}"));
        ground(&typed, &GroundOptions::default())
            .expect("the task grounds")
            .0
    }

    fn plan_of(task: &GroundTask, text: &[(f64, &str)]) -> Plan {
        let index = task.action_index();
        let steps = text
            .iter()
            .map(|&(time, name)| PlanStep {
                time,
                name: name.to_string(),
                duration: Some(1.0),
                action: index.get(name).and_then(|ids| ids.first().copied()),
            })
            .collect();
        Plan { steps }
    }

    #[test]
    fn a_lift_and_drop_loop_goes_and_the_needed_steps_stay() {
        let task = task();
        // c1 is lifted and dropped back where it was: the drop needs the
        // lift, so removing the lift removes the drop with it.
        let plan = plan_of(
            &task,
            &[
                (0.0, "lift c1 a"),
                (1.001, "drop c1 a"),
                (2.002, "lift c2 a"),
                (3.003, "drop c2 b"),
            ],
        );
        let e = eliminate(&task, &plan).expect("the loop is removable");
        assert_eq!(e.removed, vec!["lift c1 a", "drop c1 a"]);
        let names: Vec<_> = e.plan.steps.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, vec!["lift c2 a", "drop c2 b"]);
        assert!(validate(&task, &e.plan.steps).is_ok());
    }

    #[test]
    fn a_plan_without_spare_steps_is_left_alone() {
        let task = task();
        let plan = plan_of(&task, &[(0.0, "lift c2 a"), (1.001, "drop c2 b")]);
        assert_eq!(eliminate(&task, &plan), None);
    }
}

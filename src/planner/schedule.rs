//! Plan compression: move each action of a valid plan to the earliest start
//! that keeps the whole plan valid.
//!
//! Actions are taken in plan order; for each, the candidate start times are
//! 0 and ε after every start and end of the actions before it, tried from
//! the earliest. A candidate is accepted when the validator accepts the
//! whole plan with the action moved there (the actions not yet moved keep
//! their later times), so the result is valid by construction. This turns
//! the sequential plans of the fallback search into concurrent ones and
//! tightens the ε-steps of the concurrent search.

use super::plan::{Plan, PlanStep};
use super::state::EPSILON;
use super::validate::{Valuation, validate};
use crate::ground::GroundTask;
use std::time::Instant;

/// Above this many steps, compression is skipped (it validates the plan
/// once per candidate time).
const MAX_STEPS: usize = 400;

/// The compressed plan and its value, or `None` when the input is invalid
/// or too long. Stops moving actions at `deadline` (the plan stays valid).
pub fn compress(
    task: &GroundTask,
    plan: &Plan,
    deadline: Option<Instant>,
) -> Option<(Plan, Valuation)> {
    if plan.steps.len() > MAX_STEPS || !task.is_temporal() {
        return None;
    }
    let mut steps: Vec<PlanStep> = plan.steps.clone();
    validate(task, &steps).ok()?;
    for i in 0..steps.len() {
        let mut candidates: Vec<f64> = vec![0.0];
        for s in &steps[..i] {
            candidates.push(s.time + EPSILON);
            if let Some(d) = s.duration {
                candidates.push(s.time + d + EPSILON);
            }
        }
        candidates.retain(|t| *t < steps[i].time - 1e-9);
        candidates.sort_by(f64::total_cmp);
        candidates.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let original = steps[i].time;
        if deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        for t in candidates {
            steps[i].time = t;
            if validate(task, &sorted(&steps)).is_ok() {
                break;
            }
            steps[i].time = original;
        }
    }
    let steps = sorted(&steps);
    let value = validate(task, &steps).ok()?;
    Some((Plan { steps }, value))
}

fn sorted(steps: &[PlanStep]) -> Vec<PlanStep> {
    let mut v = steps.to_vec();
    v.sort_by(|a, b| a.time.total_cmp(&b.time));
    v
}

//! Cutting a plan after the sensing action that makes a closure condition
//! true: the plan beyond it rests on an optimistic guess the world is about
//! to confirm or refute (paper §5.2.2).

use super::ground::Grounded;
use crate::planner::{Plan, PlanStep};

/// Where a plan was cut.
#[derive(Clone, Debug, PartialEq)]
pub struct Cut {
    /// The steps to execute: everything that starts no later than the
    /// first closing sensing action, that action included.
    pub prefix: Plan,
    /// The sensing step the cut ends with, if any.
    pub sensing: Option<PlanStep>,
    /// How many steps were cut away.
    pub dropped: usize,
}

/// Cuts `plan` after its first step whose effects make an open closure
/// condition of `grounded` true. A plan without one is kept whole.
pub fn cut_after_sensing(grounded: &Grounded, plan: &Plan) -> Cut {
    let mut steps = plan.steps.clone();
    steps.sort_by(|a, b| a.time.total_cmp(&b.time));
    let closes = |s: &PlanStep| {
        s.action
            .and_then(|id| grounded.actions.get(id))
            .is_some_and(|a| {
                a.start
                    .add
                    .iter()
                    .chain(&a.end.add)
                    .any(|f| grounded.closures.contains_key(f))
            })
    };
    let Some(k) = steps.iter().position(closes) else {
        return Cut {
            prefix: Plan { steps },
            sensing: None,
            dropped: 0,
        };
    };
    let limit = steps[k].time;
    let sensing = steps[k].clone();
    let total = steps.len();
    steps.retain(|s| s.time <= limit + 1e-9);
    Cut {
        dropped: total - steps.len(),
        prefix: Plan { steps },
        sensing: Some(sensing),
    }
}

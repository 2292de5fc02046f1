//! The polish: a short, bounded anytime improvement after the first plan
//! (`cindy plan` without `--anytime`), whose budget is a share of what
//! the first plan cost to find.

use super::{Driver, FoundPlan, improve};
use crate::ground::Condition;
use std::time::{Duration, Instant};

/// What the polish may spend after the first plan ([`polish_budget`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PolishBudget {
    /// Expansions beyond the first search's.
    pub nodes: u64,
    /// Time beyond what the first plan took.
    pub time: Duration,
}

/// The polish's budget after a first plan that took `expanded` expansions
/// and `took` of the planner's time: [`POLISH_NODE_FACTOR`] times the
/// expansions plus [`POLISH_NODE_BASE`] (at most [`POLISH_NODE_MAX`]), and
/// [`POLISH_TIME_FACTOR`] times the time plus [`POLISH_TIME_BASE`]. Both
/// grow with the first search, so the polish costs a fixed share of what
/// the plan cost to find on tasks of every size: a task solved in a few
/// dozen expansions pays a few milliseconds, a large one is not polished
/// for much longer than it was searched. A bounded search's expansion
/// costs more than a first search's (it also runs the makespan estimate
/// in every state), so on most tasks the time ends the polish; where the
/// node budget does, the plan does not depend on the machine's load.
pub fn polish_budget(expanded: u64, took: Duration) -> PolishBudget {
    PolishBudget {
        nodes: expanded
            .saturating_mul(POLISH_NODE_FACTOR)
            .saturating_add(POLISH_NODE_BASE)
            .min(POLISH_NODE_MAX),
        time: took.mul_f64(POLISH_TIME_FACTOR) + POLISH_TIME_BASE,
    }
}

/// See [`polish_budget`].
pub const POLISH_NODE_FACTOR: u64 = 4;
/// See [`polish_budget`].
pub const POLISH_NODE_BASE: u64 = 150;
/// See [`polish_budget`].
pub const POLISH_NODE_MAX: u64 = 3_000;
/// See [`polish_budget`].
pub const POLISH_TIME_FACTOR: f64 = 1.0;
/// See [`polish_budget`].
pub const POLISH_TIME_BASE: Duration = Duration::from_millis(30);

/// The polish is skipped when the first plan is within this fraction of
/// the temporal relaxed lower bound on the makespan: too little to gain
/// for the search.
const POLISH_MIN_GAIN: f64 = 0.02;

/// A short anytime improvement after the first plan, bounded by
/// [`polish_budget`]: the bounded searches of [`super::improve_makespan`] aim a
/// quarter below the incumbent and prune by the makespan estimate, so they
/// find much shorter plans in few expansions when there are any. It stops
/// at the first bounded search that expands states and finds nothing
/// (each later one aims lower or searches differently, and rarely finds
/// what the first did not), and is skipped when the
/// first plan is already close to the lower bound ([`POLISH_MIN_GAIN`]).
pub(super) fn polish(
    driver: &mut Driver<'_>,
    goal: &Condition,
    on_improve: &mut dyn FnMut(&FoundPlan),
) {
    if !driver.dynamics.task.is_temporal() || little_to_gain(driver, goal) {
        return;
    }
    let saved = driver.limits.nodes;
    let spent = driver.stats.expanded;
    let budget = polish_budget(spent, driver.started.elapsed());
    let cap = spent.saturating_add(budget.nodes);
    driver.limits.nodes = Some(saved.map_or(cap, |n| n.min(cap)));
    driver.stop_searches_at = Some(Instant::now() + budget.time);
    improve(driver, goal, true, on_improve);
    driver.limits.nodes = saved;
    driver.stop_searches_at = None;
}

/// Whether the best plan's makespan is within [`POLISH_MIN_GAIN`] of the
/// temporal relaxed lower bound from the initial state (when durations
/// are fixed, so that it is one: [`Relaxed::makespan_lower_bound`]).
fn little_to_gain(driver: &Driver<'_>, goal: &Condition) -> bool {
    let task = driver.dynamics.task;
    let Some(best) = driver.best.as_ref().map(|b| b.value.makespan) else {
        return true;
    };
    let mut facts = goal.pos.clone();
    facts.extend(task.goal_deadlines.iter().map(|d| d.fact));
    facts.sort();
    facts.dedup();
    driver
        .relaxed
        .makespan_lower_bound(task, &driver.dynamics.initial(), &facts)
        .is_some_and(|lb| best <= lb * (1.0 + POLISH_MIN_GAIN) + 1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_is_a_share_of_the_first_search() {
        let small = polish_budget(40, Duration::from_millis(2));
        assert_eq!(small.nodes, 4 * 40 + 150);
        assert_eq!(small.time, Duration::from_millis(32));
        let large = polish_budget(20_000, Duration::from_secs(2));
        assert_eq!(large.nodes, POLISH_NODE_MAX);
        assert_eq!(large.time, Duration::from_millis(2_030));
        assert!(polish_budget(0, Duration::ZERO).time < Duration::from_millis(50));
    }
}

//! Partial satisfaction planning: which soft goals to pursue.
//!
//! Following SapaPS (Benton, Do, Kambhampati) and the paper's §5.1, goals
//! are chosen before search: a soft goal that is unreachable even in the
//! delete relaxation is skipped; the others are added greedily while the
//! reward of the next one exceeds the growth of the relaxed plan's action
//! cost it causes. The chosen goals are treated as hard by the search; if
//! that search fails, the planner falls back to the hard goals alone, and
//! anytime mode then tries each skipped goal in turn (richest first),
//! keeping a plan only when its net benefit, computed by the validator on
//! the real plan, is higher.

use super::heuristic::{CostModel, Relaxed};
use super::state::{SAME_TIME, State};
use super::{Driver, FoundPlan, StopReason, improve_makespan};
use crate::ground::{Condition, FactId, GroundTask};

/// Why a soft goal is not reached by the returned plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SkipReason {
    /// Unreachable even ignoring deletes.
    Unreachable,
    /// Its reward does not pay for the estimated cost of reaching it, or a
    /// plan reached it only through steps that cost more than its reward
    /// (plan post-processing dropped them).
    Unprofitable,
    /// Its deadline cannot be met: even ignoring deletes, the actions that
    /// reach it take longer than the deadline allows, or the plan found
    /// reaches it only after its deadline.
    Deadline,
    /// Pursued, but no plan reaching it (with the others) was found within
    /// the limits, or reaching it lowered the net benefit.
    NotFound,
}

impl std::fmt::Display for SkipReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SkipReason::Unreachable => "unreachable",
            SkipReason::Unprofitable => "unprofitable",
            SkipReason::Deadline => "its deadline cannot be met",
            SkipReason::NotFound => "not reached within the limits",
        })
    }
}

/// A soft goal the plan does not reach.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SkippedGoal {
    /// The goal's name.
    pub name: String,
    /// Its reward.
    pub reward: f64,
    /// Why.
    pub reason: SkipReason,
}

/// The result of goal selection.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// Soft goals to pursue, in the order they were chosen.
    pub chosen: Vec<usize>,
    /// Soft goals ruled out, with the reason.
    pub ruled_out: Vec<(usize, SkipReason)>,
}

/// Expansions the first search for the chosen soft goals gets before the
/// planner falls back to the hard goals alone.
const CHOSEN_GOAL_NODES: u64 = 5_000;

/// Above this many soft goals, the greedy selection estimates each goal
/// alone instead of re-evaluating the growing set (quadratic).
const GREEDY_LIMIT: usize = 40;

fn goal_facts(task: &GroundTask, soft: &[usize]) -> Vec<FactId> {
    let mut g = task.goal.pos.clone();
    for &i in soft {
        g.extend(&task.soft_goals[i].condition.pos);
    }
    g.sort();
    g.dedup();
    g
}

fn relaxed_cost(task: &GroundTask, relaxed: &Relaxed, init: &State, soft: &[usize]) -> Option<f64> {
    relaxed
        .evaluate(task, init, &goal_facts(task, soft), CostModel::Metric)
        .map(|e| e.value)
}

/// Chooses the soft goals to pursue from the initial state.
pub fn select(task: &GroundTask, relaxed: &Relaxed, init: &State) -> Selection {
    let mut sel = Selection::default();
    let reachable = relaxed.reachable(init);
    let mut candidates = Vec::new();
    let earliest = task
        .soft_goals
        .iter()
        .any(|g| g.deadline.is_some())
        .then(|| crate::ground::earliest_times(task));
    for (i, g) in task.soft_goals.iter().enumerate() {
        let reached_by = |times: &Vec<f64>| {
            g.condition
                .pos
                .iter()
                .map(|f| times[f.0 as usize])
                .fold(0.0, f64::max)
        };
        if !g.condition.pos.iter().all(|f| reachable[f.0 as usize]) {
            sel.ruled_out.push((i, SkipReason::Unreachable));
        } else if let (Some(dl), Some(times)) = (g.deadline, &earliest)
            && reached_by(times) > dl + SAME_TIME
        {
            sel.ruled_out.push((i, SkipReason::Deadline));
        } else {
            candidates.push(i);
        }
    }
    let Some(mut base) = relaxed_cost(task, relaxed, init, &[]) else {
        return sel;
    };
    if candidates.len() > GREEDY_LIMIT {
        for i in candidates {
            let c = relaxed_cost(task, relaxed, init, &[i]).unwrap_or(f64::INFINITY);
            if task.soft_goals[i].reward > c - base {
                sel.chosen.push(i);
            } else {
                sel.ruled_out.push((i, SkipReason::Unprofitable));
            }
        }
        return sel;
    }
    while !candidates.is_empty() {
        let mut best: Option<(usize, f64, f64)> = None;
        for (k, &i) in candidates.iter().enumerate() {
            let mut set = sel.chosen.clone();
            set.push(i);
            let Some(c) = relaxed_cost(task, relaxed, init, &set) else {
                continue;
            };
            let net = task.soft_goals[i].reward - (c - base);
            if best.is_none_or(|(_, n, _)| net > n) {
                best = Some((k, net, c));
            }
        }
        match best {
            Some((k, net, c)) if net > 0.0 => {
                sel.chosen.push(candidates.remove(k));
                base = c;
            }
            _ => break,
        }
    }
    sel.ruled_out.extend(
        candidates
            .into_iter()
            .map(|i| (i, SkipReason::Unprofitable)),
    );
    sel.ruled_out.sort_by_key(|(i, _)| *i);
    sel
}

/// The hard goal plus the soft goals `soft`, as one condition.
fn goal_with(task: &GroundTask, soft: &[usize]) -> Condition {
    let mut c = task.goal.clone();
    for &i in soft {
        let g = &task.soft_goals[i].condition;
        c.pos.extend(&g.pos);
        c.neg.extend(&g.neg);
        c.num.extend(g.num.iter().cloned());
    }
    c.normalize();
    c
}

fn reached(task: &GroundTask, best: Option<&FoundPlan>) -> Vec<usize> {
    let Some(b) = best else { return Vec::new() };
    (0..task.soft_goals.len())
        .filter(|&i| !b.value.violated.contains(&task.soft_goals[i].name))
        .collect()
}

/// Plans with soft goals (see the module docs).
pub(super) fn plan_soft(
    driver: &mut Driver<'_>,
    selection: &Selection,
    anytime: bool,
    on_improve: &mut dyn FnMut(&FoundPlan),
) -> StopReason {
    let task = driver.dynamics.task;
    if !selection.chosen.is_empty() {
        // A bounded try (a fifth of the time and a few thousand
        // expansions: when the relaxed estimate was right, the plan comes
        // quickly): a plan for the hard goals alone is the fallback, and
        // anytime mode adds goals back afterwards.
        let goal = goal_with(task, &selection.chosen);
        let deadline = driver
            .remaining()
            .map(|r| std::time::Instant::now() + r.mul_f64(0.2));
        let (stop, _) = driver.run_one_capped(
            &goal,
            deadline,
            CHOSEN_GOAL_NODES,
            super::Space::Concurrent,
            on_improve,
        );
        if stop.is_limit() && driver.remaining().is_some_and(|r| r.is_zero()) {
            return stop;
        }
    }
    if driver.best.is_none() {
        let stop = driver.run(&task.goal, None, 0.5, on_improve);
        if driver.best.is_none() {
            return stop;
        }
    }
    if !anytime {
        return StopReason::Solved;
    }
    if !selection.chosen.is_empty() {
        // The chosen goals were estimated profitable; check against the
        // plan for the hard goals alone, by the real metric.
        let stop = driver.run(&task.goal, None, 0.2, on_improve);
        if stop.is_limit() && driver.remaining().is_some_and(|r| r.is_zero()) {
            return stop;
        }
    }
    let unreachable: Vec<usize> = selection
        .ruled_out
        .iter()
        .filter(|(_, r)| *r == SkipReason::Unreachable)
        .map(|(i, _)| *i)
        .collect();
    let mut tried = Vec::new();
    loop {
        let have = reached(task, driver.best.as_ref());
        let mut todo: Vec<usize> = (0..task.soft_goals.len())
            .filter(|i| !have.contains(i) && !unreachable.contains(i) && !tried.contains(i))
            .collect();
        todo.sort_by(|a, b| {
            task.soft_goals[*b]
                .reward
                .total_cmp(&task.soft_goals[*a].reward)
        });
        let Some(&next) = todo.first() else { break };
        tried.push(next);
        let mut set = have.clone();
        set.push(next);
        let share = 1.0 / (todo.len() as f64 + 1.0);
        let stop = driver.run(&goal_with(task, &set), None, share, on_improve);
        if stop.is_limit() && driver.remaining().is_some_and(|r| r.is_zero()) {
            return stop;
        }
    }
    let have = reached(task, driver.best.as_ref());
    improve_makespan(driver, &goal_with(task, &have), on_improve)
}

/// The soft goals the best plan misses, with the reason (`unprofitable`:
/// the goals post-processing dropped because they did not pay).
pub fn skipped_in(
    task: &GroundTask,
    selection: &Selection,
    best: Option<&FoundPlan>,
    unprofitable: &[String],
) -> Vec<SkippedGoal> {
    let have = reached(task, best);
    (0..task.soft_goals.len())
        .filter(|i| !have.contains(i))
        .map(|i| {
            let reason = selection
                .ruled_out
                .iter()
                .find(|(j, _)| *j == i)
                .map_or(SkipReason::NotFound, |(_, r)| *r);
            let name = &task.soft_goals[i].name;
            let reason = match (reason, best) {
                (SkipReason::NotFound, Some(b)) if late(task, i, b) => SkipReason::Deadline,
                (SkipReason::NotFound, _) if unprofitable.contains(name) => {
                    SkipReason::Unprofitable
                }
                (r, _) => r,
            };
            SkippedGoal {
                name: task.soft_goals[i].name.clone(),
                reward: task.soft_goals[i].reward,
                reason,
            }
        })
        .collect()
}

/// Whether soft goal `i` holds at the end of the plan but its deadline
/// passed first (it was reached, only too late).
fn late(task: &GroundTask, i: usize, best: &FoundPlan) -> bool {
    let g = &task.soft_goals[i];
    let Some(deadline) = g.deadline else {
        return false;
    };
    if best.value.makespan <= deadline + SAME_TIME {
        return false;
    }
    // Replay without the deadline: if the goal then holds, the deadline
    // was what it missed.
    let mut relaxed_task = task.clone();
    relaxed_task.soft_goals[i].deadline = None;
    super::validate(&relaxed_task, &best.plan.steps).is_ok_and(|v| !v.violated.contains(&g.name))
}

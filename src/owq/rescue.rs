//! A second search for goals the planner pursued but did not reach within
//! its bounded tries.
//!
//! The planner gives the soft goals it chose a bounded search and, when
//! that finds nothing, plans for the hard goals alone; a warm start's
//! search is smaller still. In the open world every OWQG goal is soft, so
//! a goal whose plan needs more expansions than those tries allow would be
//! skipped "not reached within the limits" although it is reachable, and
//! the robot would stop with the goal unpursued. When the round's plan is
//! empty (the robot would stop here), [`rescue`] plans again with those
//! goals hard: the planner's unbounded search for hard goals, under the
//! configuration's own limits (time, memory, nodes). Its plan, valued on
//! the original task, replaces the empty one only when its net benefit is
//! higher. A round the configuration's limits stopped, or one with an
//! expansion budget of its own, is not searched again. A round whose plan does something keeps it: the skipped goals
//! are planned for again once it is done, from a state nearer to them.

use crate::ground::GroundTask;
use crate::planner::{self, FoundPlan, PlanConfig, PlanOutcome, SkipReason};

/// `outcome`, or, when its plan is empty, a better one from a search with
/// the goals it skipped as not found made hard (see the module docs).
pub(super) fn rescue(task: &GroundTask, config: &PlanConfig, outcome: PlanOutcome) -> PlanOutcome {
    let missed: Vec<usize> = task
        .soft_goals
        .iter()
        .enumerate()
        .filter(|(_, g)| {
            outcome
                .skipped
                .iter()
                .any(|s| s.name == g.name && s.reason == SkipReason::NotFound)
        })
        .map(|(i, _)| i)
        .collect();
    let idle = outcome
        .best
        .as_ref()
        .is_none_or(|b| b.plan.steps.is_empty());
    // A limit of the configuration that stopped the round stops it, and an
    // expansion budget is the round's: a second search would exceed it.
    if missed.is_empty() || !idle || outcome.stop.is_limit() || config.limits.nodes.is_some() {
        return outcome;
    }
    let mut hard = task.clone();
    for &i in &missed {
        let c = &task.soft_goals[i].condition;
        hard.goal.pos.extend(&c.pos);
        hard.goal.neg.extend(&c.neg);
        hard.goal.num.extend(c.num.iter().cloned());
    }
    hard.goal.pos.sort();
    hard.goal.pos.dedup();
    hard.goal.neg.sort();
    hard.goal.neg.dedup();
    let mut second = planner::plan(&hard, config);
    let Some(found) = second.best.take() else {
        return with_stats(outcome, &second);
    };
    // The plan reaches the promoted goals on `hard`; its value is the
    // original task's (a plan of `hard` is a plan of `task`).
    let Ok(value) = planner::validate(task, &found.plan.steps) else {
        return with_stats(outcome, &second);
    };
    let before = outcome
        .best
        .as_ref()
        .map_or(f64::NEG_INFINITY, |b| b.value.net_benefit);
    if value.net_benefit <= before + 1e-9 {
        return with_stats(outcome, &second);
    }
    let found = FoundPlan { value, ..found };
    let mut out = with_stats(outcome, &second);
    out.skipped
        .retain(|s| found.value.violated.contains(&s.name));
    out.improvements.push(found.clone());
    out.best = Some(found);
    out.stop = planner::StopReason::Solved;
    out.unsolvable_reasons.clear();
    out
}

/// `outcome` with the second search's counters and time added.
fn with_stats(mut outcome: PlanOutcome, second: &PlanOutcome) -> PlanOutcome {
    outcome.stats.absorb(&second.stats);
    outcome.seconds += second.seconds;
    outcome
}

//! Warm start for replanning: the previous round's plan, repaired for the
//! new ground task, as an incumbent.
//!
//! A replan after an observation usually wants much of what the previous
//! plan still had to do (its uncommitted suffix). [`plan_warm`] maps that
//! suffix by action name into the new task, drops steps the task no longer
//! has, re-times the rest from "now" (0), keeps the longest prefix that
//! validates, drops steps the plan does not need
//! ([`super::postprocess::eliminate`]: a step whose removal leaves a valid
//! plan that is not worse, e.g. one that served a goal that left; all of
//! them when no goal is left), and reschedules it. When the repaired plan reaches every goal of
//! the task (no soft goal violated), it is returned without a search: a
//! search could only find a shorter schedule for the same goals, and the
//! repaired plan has just been rescheduled, so what a replan after an
//! observation that changed nothing the plan relies on costs is the
//! grounding plus the repair (a few validations), not the heuristic's
//! set-up, a search and plan compression. Otherwise the search runs with
//! a small node budget ([`WARM_SEARCH_NODES`]): its plan wins when better
//! by the metric, else the repaired plan is returned. Every plan returned
//! is validated against the task (the repaired plan by
//! [`super::validate`] as the last step of the repair).
//!
//! What is sound to keep and what is not: the suffix is only a candidate —
//! its steps are re-resolved by name and the whole plan is validated, so a
//! step whose action vanished or whose conditions no longer hold is never
//! returned. Heuristic tables are not kept: they are computed from the new
//! task's initial state, which changed with the observation.

use super::{FoundPlan, Plan, PlanConfig, PlanOutcome, PlanStep, Valuation, plan_with, validate};
use crate::ground::GroundTask;
use std::time::Instant;

/// Node budget of the search when a repaired plan is at hand.
pub const WARM_SEARCH_NODES: u64 = 400;

/// What a warm start begins from.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WarmStart {
    /// The previous plan's steps not yet committed, with their times in
    /// the previous round's clock (re-timed from the first).
    pub steps: Vec<PlanStep>,
}

/// What the warm start did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct WarmReport {
    /// Steps of the suffix found in the new task.
    pub mapped: usize,
    /// Steps dropped by the repair (missing, invalid or not needed), by
    /// name.
    pub dropped: Vec<String>,
    /// The repaired plan's value, when one validated.
    pub repaired: Option<Valuation>,
    /// Whether the repaired plan was returned (it reached every goal, or
    /// the search found nothing better within its budget).
    pub used: bool,
    /// Whether a search ran (not when the repaired plan reached every
    /// goal).
    pub searched: bool,
}

/// Plans for `task` starting from `warm` (see the module docs).
pub fn plan_warm(
    task: &GroundTask,
    config: &PlanConfig,
    warm: &WarmStart,
    on_improve: &mut dyn FnMut(&FoundPlan),
) -> (PlanOutcome, WarmReport) {
    let started = Instant::now();
    let mut report = WarmReport::default();
    let Some((plan, value)) = repair(task, warm, &mut report) else {
        return (plan_with(task, config, on_improve), report);
    };
    report.repaired = Some(value.clone());
    if value.violated.is_empty() && !config.anytime {
        let found = FoundPlan {
            plan,
            value,
            seconds: started.elapsed().as_secs_f64(),
        };
        on_improve(&found);
        report.used = true;
        let outcome = PlanOutcome {
            best: Some(found.clone()),
            improvements: vec![found],
            stop: super::StopReason::Solved,
            unsolvable_reasons: Vec::new(),
            skipped: Vec::new(),
            stats: super::SearchStats::default(),
            landmarks: None,
            seconds: started.elapsed().as_secs_f64(),
        };
        return (outcome, report);
    }
    report.searched = true;
    let mut small = config.clone();
    small.limits.nodes = Some(
        config
            .limits
            .nodes
            .map_or(WARM_SEARCH_NODES, |n| n.min(WARM_SEARCH_NODES)),
    );
    small.anytime = false;
    let mut outcome = plan_with(task, &small, on_improve);
    let search_better = outcome
        .best
        .as_ref()
        .is_some_and(|b| super::better(task, &b.value, &value));
    if !search_better {
        let found = FoundPlan {
            plan,
            value,
            seconds: started.elapsed().as_secs_f64(),
        };
        on_improve(&found);
        outcome.improvements.push(found.clone());
        // Goals the repaired plan reaches are not skipped.
        let violated = &found.value.violated;
        outcome.skipped.retain(|s| violated.contains(&s.name));
        outcome.best = Some(found);
        outcome.unsolvable_reasons.clear();
        report.used = true;
    }
    outcome.seconds = started.elapsed().as_secs_f64();
    (outcome, report)
}

/// The suffix mapped into `task`, re-timed, cut to its longest valid
/// prefix, stripped of unneeded steps and rescheduled; `None` when no
/// non-empty prefix validates.
fn repair(
    task: &GroundTask,
    warm: &WarmStart,
    report: &mut WarmReport,
) -> Option<(Plan, Valuation)> {
    let index = task.action_index();
    let origin = warm
        .steps
        .iter()
        .map(|s| s.time)
        .fold(f64::INFINITY, f64::min);
    let mut steps = Vec::new();
    for s in &warm.steps {
        match index.get(&s.name).and_then(|ids| ids.first()) {
            Some(&id) => steps.push(PlanStep {
                time: (s.time - origin).max(0.0),
                name: s.name.clone(),
                duration: task
                    .action(id)
                    .duration
                    .as_ref()
                    .map(|_| s.duration.unwrap_or(0.0)),
                action: Some(id),
            }),
            None => report.dropped.push(s.name.clone()),
        }
    }
    report.mapped = steps.len();
    // The longest valid prefix.
    let mut value = None;
    while !steps.is_empty() {
        if let Ok(v) = validate(task, &steps) {
            value = Some(v);
            break;
        }
        if let Some(s) = steps.pop() {
            report.dropped.push(s.name);
        }
    }
    let mut value = value?;
    // Steps the plan does not need (those that served goals that left),
    // as the planner drops them from its own plans.
    if let Some(e) = super::postprocess::eliminate(
        task,
        &Plan {
            steps: steps.clone(),
        },
    ) {
        steps = e.plan.steps;
        value = e.value;
        report.dropped.extend(e.removed);
    }
    // When every goal the suffix served has left, no step is needed at all
    // (elimination never empties a plan).
    if let Ok(v) = validate(task, &[])
        && !super::better(task, &value, &v)
    {
        report.dropped.extend(steps.drain(..).map(|s| s.name));
        value = v;
    }
    let plan = Plan { steps };
    match super::schedule::reschedule(task, &plan) {
        // `reschedule` returns its plan already validated, with its value.
        Some((p, v)) if !super::better(task, &value, &v) => Some((p, v)),
        _ => Some((plan, value)),
    }
}

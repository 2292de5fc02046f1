//! Open-world planning: OWQGs, runtime objects, closure conditions, problem
//! updates and replanning (paper §5.2.2).
//!
//! Pipeline, in the order the executive uses it:
//! 1. [`OpenProblem`] holds the problem as it stands; [`OpenProblem::add_owqg`]
//!    compiles an OWQG into instances, each with a system-generated runtime
//!    object (`medkit!1`), its sense facts and its goals.
//! 2. [`Grounder::ground`] lowers the problem to a typed task and grounds
//!    it with [`crate::ground::ground`] (the one grounder), or reuses the
//!    previous round's ground actions where they are still valid; goals
//!    whose deadline cannot be met ([`crate::ground::earliest`]) are left out.
//! 3. [`replan`] plans with [`crate::planner::plan`] and [`cut_after_sensing`]
//!    keeps the plan only up to the first closing sensing action.
//! 4. [`apply_observations`] applies the world's answer: closed instances
//!    leave, sensed objects enter with goals from the OWQG templates, and an
//!    existential OWQG drops its other instances once it found its object.
//!
//! Public API: [`OpenProblem`] (update methods `add_object`, `remove_object`,
//! `add_fact`, `remove_fact`, `set_value`, `add_goal`, `remove_goal`,
//! `set_reward`, `set_deadline`, `advance_to`, `add_owqg`), [`Grounder`],
//! [`replan`], [`replan_warm`], [`apply_observations`], [`Domain`] (from a
//! domain file's typed task, [`from_task`]).

pub mod cut;
pub mod domain;
pub mod edit;
pub mod formula;
pub mod from_map;
pub mod ground;
pub mod lower;
pub mod problem;
mod rescue;
pub mod sense;
pub mod sensed;

pub use cut::{Cut, cut_after_sensing};
pub use domain::Domain;
pub use edit::{OwqgId, OwqgProgress};
pub use formula::{GoalExpr, GoalFormula, GroundGoal};
pub use from_map::problem_from_map;
pub use ground::{
    AtomAction, AtomActions, AtomPart, Excluded, GroundStats, Grounded, Grounder, Unsupported,
    WhenEffect,
};
pub use lower::from_task;
pub use problem::{
    Binding, Goal, GoalId, GoalSource, GoalTemplate, Instance, InstanceId, InstanceState, Object,
    OpenProblem, Origin, Owqg, Quantifier, Template, Term, TimedFact,
};
pub use sense::{SenseReport, apply_observations};

use crate::planner::{self, PlanConfig, PlanOutcome, WarmStart};

/// One planning round on the problem as it stands.
#[derive(Clone, Debug)]
pub struct Replan {
    /// The grounded problem the plan was made for.
    pub grounded: Grounded,
    /// What the planner returned.
    pub outcome: PlanOutcome,
    /// The best plan cut after its first closing sensing action (empty when
    /// the planner found none).
    pub cut: Cut,
}

/// Grounds `problem`, plans, and cuts the plan after sensing.
///
/// Existential OWQGs are valued once: an existential OWQG with several open
/// instances stands for one object, so its goals are kept on one instance
/// at a time, each candidate is planned, and the best net benefit wins (one
/// OWQG after the other, each choice fixed before the next). Without this,
/// the planner would count the reward of "the one medkit" once per room.
pub fn replan(grounder: &mut Grounder, problem: &OpenProblem, config: &PlanConfig) -> Replan {
    replan_from(grounder, problem, config, None)
}

/// [`replan`], warm-started from the previous round's uncommitted plan
/// suffix ([`planner::plan_warm`]: mapped into the new ground task by
/// action name, repaired, validated, and kept unless a short search finds
/// a better plan). For an existential OWQG the previous round's choice is
/// carried over: the candidate whose runtime object the suffix's actions
/// (`previous`, the round's ground actions its steps' ids index) take as
/// an argument is planned warm, the others cold.
pub fn replan_warm(
    grounder: &mut Grounder,
    problem: &OpenProblem,
    config: &PlanConfig,
    warm: &WarmStart,
    previous: &AtomActions,
) -> Replan {
    replan_from(grounder, problem, config, Some((warm, previous)))
}

fn replan_from(
    grounder: &mut Grounder,
    problem: &OpenProblem,
    config: &PlanConfig,
    warm_from: Option<(&WarmStart, &AtomActions)>,
) -> Replan {
    let warm = warm_from.map(|(w, _)| w);
    let groups = existential_groups(problem);
    if groups.is_empty() {
        return plan_once(grounder, problem, config, warm);
    }
    let mut fixed = problem.clone();
    let mut chosen = None;
    for group in groups {
        let mut best: Option<(f64, OpenProblem, Replan)> = None;
        let chosen_before =
            warm_from.and_then(|(w, actions)| previous_choice(problem, &group, w, actions));
        for &keep in &group {
            let mut candidate = fixed.clone();
            suppress_goals(&mut candidate, &group, keep);
            // The previous round's choice keeps its plan as the warm start;
            // the other candidates, whose goals that plan did not pursue,
            // are planned cold.
            let start = warm.filter(|_| chosen_before.is_none_or(|c| c == keep));
            let round = plan_once(grounder, &candidate, config, start);
            let value = round
                .outcome
                .best
                .as_ref()
                .map_or(f64::NEG_INFINITY, |b| b.value.net_benefit);
            if best.as_ref().is_none_or(|(v, _, _)| value > *v + 1e-9) {
                best = Some((value, candidate, round));
            }
        }
        if let Some((_, candidate, round)) = best {
            fixed = candidate;
            chosen = Some(round);
        }
    }
    chosen.unwrap_or_else(|| plan_once(grounder, problem, config, warm))
}

/// The instance of `group` the previous plan pursued: the one whose
/// runtime object is an argument of its remaining steps' actions, found by
/// their ids in the previous round's `actions` (none, or several: unknown).
fn previous_choice(
    problem: &OpenProblem,
    group: &[InstanceId],
    warm: &WarmStart,
    actions: &AtomActions,
) -> Option<InstanceId> {
    let args: Vec<Vec<String>> = warm
        .steps
        .iter()
        .filter_map(|s| actions.get(s.action?))
        .map(|a| a.command.args)
        .collect();
    let named: Vec<InstanceId> = group
        .iter()
        .copied()
        .filter(|id| {
            problem
                .instances
                .get(id)
                .is_some_and(|i| args.iter().any(|a| a.contains(&i.runtime)))
        })
        .collect();
    match named.as_slice() {
        [one] => Some(*one),
        _ => None,
    }
}

/// Open instances of each existential OWQG that has more than one.
fn existential_groups(problem: &OpenProblem) -> Vec<Vec<InstanceId>> {
    (0..problem.owqgs.len())
        .filter(|k| problem.owqgs[*k].quantifier == Quantifier::Exists)
        .map(|k| {
            problem
                .instances
                .iter()
                .filter(|(_, i)| i.owqg == OwqgId(k) && i.state == InstanceState::Open)
                .map(|(id, _)| *id)
                .collect::<Vec<_>>()
        })
        .filter(|g| g.len() > 1)
        .collect()
}

/// Removes the goals of every instance of `group` but `keep`.
fn suppress_goals(problem: &mut OpenProblem, group: &[InstanceId], keep: InstanceId) {
    problem.goals.retain(|_, g| match g.source {
        GoalSource::Owqg { instance } => instance == keep || !group.contains(&instance),
        GoalSource::Given => true,
    });
}

fn plan_once(
    grounder: &mut Grounder,
    problem: &OpenProblem,
    config: &PlanConfig,
    warm: Option<&WarmStart>,
) -> Replan {
    let (grounded, outcome) = match grounder.try_ground(problem) {
        Ok(grounded) => {
            let outcome = match warm {
                Some(w) => planner::plan_warm(&grounded.task, config, w, &mut |_| {}).0,
                None => planner::plan(&grounded.task, config),
            };
            let outcome = rescue::rescue(&grounded.task, config, outcome);
            (grounded, outcome)
        }
        Err(refused) => (grounder.ground_failed(problem), refused_outcome(&refused)),
    };
    let plan = outcome
        .best
        .as_ref()
        .map(|b| b.plan.clone())
        .unwrap_or_default();
    let cut = cut_after_sensing(&grounded, &plan);
    Replan {
        grounded,
        outcome,
        cut,
    }
}

/// The outcome of a round whose grounding was refused (too large).
fn refused_outcome(refused: &crate::diag::Diagnostic) -> PlanOutcome {
    PlanOutcome {
        best: None,
        improvements: Vec::new(),
        stop: planner::StopReason::Unsolvable,
        unsolvable_reasons: vec![refused.message.clone()],
        skipped: Vec::new(),
        stats: Default::default(),
        landmarks: None,
        seconds: 0.0,
    }
}

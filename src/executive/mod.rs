//! The executive: dispatches plan actions at their times through a
//! [`World`], compares what it expected with what it observed, updates the
//! open-world problem, and replans on any deviation or new information.
//!
//! One round: ground and plan the problem as it stands
//! ([`crate::owq::replan`]), keep the plan up to the first closing sensing
//! action, validate that prefix against the task it was made for, then run
//! it step by step. After each step the expected effects are applied (for
//! a sensing action only its closure condition: what it finds is the
//! world's to say), then the observations ([`crate::owq::apply_observations`]).
//! A failed action, a contradicted belief, a new object, a closed OWQG
//! instance or any fact learned beyond the expected effects ends the round
//! and triggers a replan; so does reaching the end of the prefix. The run
//! ends when the planner has nothing left to do, the world rejects a
//! command, or the round limit is hit; [`Execution`] says which.

pub mod observed;
mod status;
mod timeline;

pub use status::{GoalRecord, GoalStatus, SkipCause};
pub use timeline::{Event, ReplanReason, StopCause};

use crate::owq::{GoalId, Grounder, OpenProblem, Replan, apply_observations, replan};
use crate::planner::{self, Plan, PlanConfig};
use crate::world::{Command, Observation, Outcome, Time, World};
use status::Statuses;
use std::collections::BTreeMap;

/// How the executive runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecConfig {
    /// Planner configuration for every round.
    pub plan: PlanConfig,
    /// At most this many planning rounds (a guard against oscillation).
    pub max_rounds: usize,
}

impl Default for ExecConfig {
    fn default() -> ExecConfig {
        ExecConfig {
            plan: PlanConfig::default(),
            max_rounds: 50,
        }
    }
}

/// A planning round as it was made: the task (the problem as it stood,
/// times relative to `start`) and the prefix that was executed.
#[derive(Clone, Debug)]
pub struct Round {
    /// World time when the round planned.
    pub start: Time,
    /// What triggered it.
    pub reason: ReplanReason,
    /// The grounded problem and the planner's answer.
    pub replan: Replan,
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct Execution {
    /// Everything that happened, in order.
    pub events: Vec<Event>,
    /// Every planning round.
    pub rounds: Vec<Round>,
    /// Each goal's final status.
    pub goals: BTreeMap<GoalId, GoalRecord>,
    /// Why the run ended.
    pub stop: StopCause,
}

/// Runs the executive on `problem` in `world` until it stops.
pub fn execute(
    world: &mut dyn World,
    grounder: &mut Grounder,
    problem: &mut OpenProblem,
    config: &ExecConfig,
) -> Execution {
    let mut run = Run {
        last_closed: Vec::new(),
        events: Vec::new(),
        rounds: Vec::new(),
        statuses: Statuses::default(),
    };
    let mut reason = ReplanReason::Start;
    let stop = loop {
        if run.rounds.len() >= config.max_rounds {
            break StopCause::RoundLimit(config.max_rounds);
        }
        problem.advance_to(world.now().seconds());
        run.statuses.observe_problem(problem, world.now());
        let round = replan(grounder, problem, &config.plan);
        run.statuses.observe_round(problem, &round);
        run.events.push(timeline::plan_event(
            world.now(),
            run.rounds.len() + 1,
            &reason,
            &round,
        ));
        let prefix = round.cut.prefix.clone();
        let no_plan = round.outcome.best.is_none();
        run.rounds.push(Round {
            start: world.now(),
            reason: reason.clone(),
            replan: round,
        });
        if prefix.steps.is_empty() {
            break if no_plan {
                StopCause::NoPlan
            } else {
                StopCause::NothingToDo
            };
        }
        match run.execute_prefix(world, problem, &prefix) {
            Ok(next) => reason = next,
            Err(stop) => break stop,
        }
    };
    run.statuses.observe_problem(problem, world.now());
    run.events.push(Event::Stop {
        at: world.now(),
        cause: stop.clone(),
    });
    Execution {
        events: run.events,
        rounds: run.rounds,
        goals: run.statuses.finish(problem),
        stop,
    }
}

struct Run {
    /// Instances closed by the last update, with what was found.
    last_closed: Vec<(crate::owq::InstanceId, String, Vec<String>)>,
    events: Vec<Event>,
    rounds: Vec<Round>,
    statuses: Statuses,
}

impl Run {
    /// Runs the steps of one prefix; returns why to replan, or why to stop.
    fn execute_prefix(
        &mut self,
        world: &mut dyn World,
        problem: &mut OpenProblem,
        prefix: &Plan,
    ) -> Result<ReplanReason, StopCause> {
        let offset = world.now();
        let Some(round) = self.rounds.last() else {
            return Err(StopCause::NoPlan);
        };
        let actions = round.replan.grounded.actions.clone();
        for step in &prefix.steps {
            let due = offset.after(Time::from_seconds(step.time));
            if world.now() < due {
                let seen = world.wait_until(due);
                if let Some(reason) = self.absorb(problem, world.now(), &seen) {
                    return Ok(reason);
                }
            }
            let Some(action) = actions.get(&step.name) else {
                return Err(StopCause::UnknownAction(step.name.clone()));
            };
            let command: Command = action.command.clone();
            self.events.push(Event::Dispatch {
                at: world.now(),
                command: command.to_string(),
            });
            let result = world.execute(&command);
            self.events.push(Event::Result {
                at: result.end,
                command: command.to_string(),
                outcome: result.outcome.to_string(),
                observations: result.observations.iter().map(|o| o.to_string()).collect(),
            });
            problem.advance_to(result.end.seconds());
            match &result.outcome {
                Outcome::Rejected { reason } => {
                    return Err(StopCause::Rejected {
                        command: command.to_string(),
                        reason: reason.clone(),
                    });
                }
                Outcome::Failed { failure } => {
                    self.absorb(problem, result.end, &result.observations);
                    return Ok(ReplanReason::ActionFailed {
                        command: command.to_string(),
                        reason: failure.to_string(),
                    });
                }
                Outcome::Succeeded => {
                    apply_expected(problem, action);
                    let reason = self.absorb(problem, result.end, &result.observations);
                    if action.sensing {
                        credit_finds(problem, action, &self.last_closed);
                        self.statuses.observe_problem(problem, result.end);
                    }
                    if let Some(reason) = reason {
                        return Ok(reason);
                    }
                }
            }
        }
        Ok(ReplanReason::PlanDone)
    }

    /// Applies observations; returns a replan reason when they hold news.
    fn absorb(
        &mut self,
        problem: &mut OpenProblem,
        at: Time,
        observations: &[Observation],
    ) -> Option<ReplanReason> {
        let report = apply_observations(problem, observations);
        self.last_closed = report.closed.clone();
        self.statuses.observe_report(problem, &report);
        self.statuses.observe_problem(problem, at);
        if !report.is_news() {
            return None;
        }
        self.events.push(Event::Update {
            at,
            changes: report.to_string().lines().map(str::to_string).collect(),
        });
        Some(ReplanReason::from_report(&report))
    }
}

/// Applies the effects the plan expects of a successful action. A sensing
/// action only closes: what it finds comes from the observations.
fn apply_expected(problem: &mut OpenProblem, action: &crate::owq::AtomAction) {
    let closures = problem.open_closures();
    for part in [&action.start, &action.end] {
        if action.sensing {
            for a in part.add.iter().filter(|a| closures.contains_key(*a)) {
                problem.add_fact(a.clone());
            }
            continue;
        }
        for a in &part.del {
            problem.remove_fact(a);
        }
        for a in &part.add {
            problem.add_fact(a.clone());
        }
    }
}

/// A sensing action that found a real object for a runtime one did, for
/// that object, what it optimistically promised for the runtime object
/// (`(found medkit!1 r1)` becomes `(found mk1 r1)`); the closure itself
/// stays with the runtime object.
fn credit_finds(
    problem: &mut OpenProblem,
    action: &crate::owq::AtomAction,
    closed: &[(crate::owq::InstanceId, String, Vec<String>)],
) {
    let closure_predicates: Vec<&str> = problem
        .owqgs
        .iter()
        .map(|o| o.closure.predicate.as_str())
        .collect();
    let mut credited = Vec::new();
    for (_, runtime, found) in closed {
        for atom in action.start.add.iter().chain(&action.end.add) {
            if !atom.args.contains(runtime) || closure_predicates.contains(&atom.predicate.as_str())
            {
                continue;
            }
            for real in found {
                let mut a = atom.clone();
                for x in &mut a.args {
                    if x == runtime {
                        *x = real.clone();
                    }
                }
                credited.push(a);
            }
        }
    }
    for a in credited {
        problem.add_fact(a);
    }
}

/// Validates a round's executed prefix against the task it was made for.
/// A prefix need not reach the hard goals (the rest of the plan was cut
/// away), so those are checked only for an uncut plan.
pub fn validate_round(round: &Round) -> Result<(), String> {
    let mut task = round.replan.grounded.task.clone();
    if round.replan.cut.dropped > 0 || round.replan.cut.sensing.is_some() {
        task.goal = Default::default();
        task.goal_deadlines.clear();
    }
    planner::validate(&task, &round.replan.cut.prefix.steps)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

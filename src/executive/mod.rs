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
//! ends when the planner has nothing left to do (and no update is
//! pending), the world rejects a command, or the round limit is hit;
//! [`Execution`] says which.
//!
//! New goals and instructions arrive through an [`Updates`] queue
//! ([`execute_with`]), polled at each decision point: an update due before
//! the next step interrupts the wait and replans at its time; one that
//! arrives while an action runs replans at its time on the problem with
//! that action committed (its effects at its planned end, where the new
//! plan starts), and that plan runs once the action ends as expected.

pub mod observed;
mod status;
mod timeline;
pub mod updates;

pub use status::{GoalRecord, GoalStatus, SkipCause};
pub use timeline::{Event, ReplanReason, StopCause};
pub use updates::{ProblemUpdate, TimedUpdate, Updates};

use crate::owq::{
    AtomActions, GoalId, Grounder, OpenProblem, Replan, apply_observations, replan, replan_warm,
};
use crate::planner::{self, Plan, PlanConfig, WarmStart};
use crate::world::{Command, Observation, Outcome, Time, World};
use status::Statuses;
use std::collections::BTreeMap;

/// The goal form of a pause, `goal(self, paused(self), _)`: the KB's
/// rules believe it for "Wait." and take it back for "Continue."; while it
/// is believed the agent does not enter the executive (the action under
/// way has ended, no new step starts), and when it goes the remaining
/// goals are planned afresh. No goal mapping is needed for it.
pub const PAUSE_FORM: &str = "paused";

/// Whether a goal of this functor and arity is the executive's pause.
pub fn is_pause_form(functor: &str, arity: usize) -> bool {
    functor == PAUSE_FORM && arity == 1
}

/// How the executive runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecConfig {
    /// Planner configuration for every round.
    pub plan: PlanConfig,
    /// At most this many planning rounds (a guard against oscillation).
    pub max_rounds: usize,
    /// Replan warm: hand the planner the previous round's uncommitted plan
    /// suffix ([`crate::owq::replan_warm`]), repaired for the new task and
    /// kept unless a short search finds better. Every plan is validated
    /// either way.
    pub warm_start: bool,
}

impl Default for ExecConfig {
    fn default() -> ExecConfig {
        ExecConfig {
            plan: PlanConfig::default(),
            max_rounds: 50,
            warm_start: true,
        }
    }
}

/// A planning round as it was made: the task (the problem as it stood,
/// times relative to `start`) and the prefix that was executed.
#[derive(Clone, Debug)]
pub struct Round {
    /// World time the plan's step times are relative to: when it was made,
    /// or, when it was made while an action ran, that action's end.
    pub start: Time,
    /// World time when the round planned.
    pub decided: Time,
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
    execute_with(world, grounder, problem, config, &mut Updates::default())
}

/// What to do after a prefix.
enum Next {
    /// Plan again, for this reason.
    Replan(ReplanReason),
    /// Run the last round's prefix (planned while an action ran).
    Continue,
}

/// [`execute`] with an input queue of problem updates, polled at every
/// decision point (see [`updates`]); the run waits for pending updates
/// before it ends.
pub fn execute_with(
    world: &mut dyn World,
    grounder: &mut Grounder,
    problem: &mut OpenProblem,
    config: &ExecConfig,
    updates: &mut Updates,
) -> Execution {
    let mut run = Run {
        last_closed: Vec::new(),
        events: Vec::new(),
        rounds: Vec::new(),
        statuses: Statuses::default(),
        dispatched: 0,
    };
    let mut next = Next::Replan(ReplanReason::Start);
    let stop = loop {
        if let Next::Replan(reason) = next {
            if run.rounds.len() >= config.max_rounds {
                break StopCause::RoundLimit(config.max_rounds);
            }
            problem.advance_to(world.now().seconds());
            run.take_updates(problem, updates, world.now(), None);
            run.plan(grounder, problem, config, world.now(), None, reason);
        }
        let Some(round) = run.rounds.last() else {
            break StopCause::NoPlan;
        };
        let prefix = round.replan.cut.prefix.clone();
        if prefix.steps.is_empty() {
            let no_plan = round.replan.outcome.best.is_none();
            // Nothing to do now; an instruction still to come is awaited.
            if let Some(t) = updates.next_at() {
                let seen = world.wait_until(t.max(world.now()));
                run.absorb(problem, world.now(), &seen);
                let changes = run.take_updates(problem, updates, world.now(), None);
                next = Next::Replan(ReplanReason::Instruction {
                    changes,
                    during: None,
                });
                continue;
            }
            break if no_plan {
                StopCause::NoPlan
            } else {
                StopCause::NothingToDo
            };
        }
        match run.execute_prefix(world, grounder, problem, config, updates, &prefix) {
            Ok(n) => next = n,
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
    /// Steps of the last round's plan dispatched so far (its prefix runs
    /// in time order, so these are its first steps).
    dispatched: usize,
}

impl Run {
    /// One planning round on `problem`, decided at `at`; `from` is when its
    /// steps start if later (a running action's end).
    fn plan(
        &mut self,
        grounder: &mut Grounder,
        problem: &OpenProblem,
        config: &ExecConfig,
        at: Time,
        from: Option<Time>,
        reason: ReplanReason,
    ) {
        self.statuses.observe_problem(problem, at);
        let round = match self.warm_start(config) {
            Some((warm, previous)) => {
                replan_warm(grounder, problem, &config.plan, &warm, &previous)
            }
            None => replan(grounder, problem, &config.plan),
        };
        self.dispatched = 0;
        self.statuses.observe_round(problem, &round);
        self.events.push(timeline::plan_event(
            at,
            from,
            self.rounds.len() + 1,
            &reason,
            &round,
        ));
        self.rounds.push(Round {
            start: from.unwrap_or(at),
            decided: at,
            reason,
            replan: round,
        });
    }

    /// The last round's plan steps not dispatched yet, when warm starts
    /// are on and there are any: what the previous plan still meant to do.
    /// With the ground actions of that round, which the steps' ids index.
    fn warm_start(&self, config: &ExecConfig) -> Option<(WarmStart, AtomActions)> {
        if !config.warm_start {
            return None;
        }
        let round = &self.rounds.last()?.replan;
        let best = round.outcome.best.as_ref()?;
        let mut steps = best.plan.steps.clone();
        steps.sort_by(|a, b| a.time.total_cmp(&b.time));
        let steps: Vec<_> = steps.into_iter().skip(self.dispatched).collect();
        (!steps.is_empty()).then(|| (WarmStart { steps }, round.grounded.actions.clone()))
    }

    /// Applies the updates that arrived up to `at` (all of them at their
    /// own times), records them, and returns what they changed.
    fn take_updates(
        &mut self,
        problem: &mut OpenProblem,
        updates: &mut Updates,
        at: Time,
        during: Option<&str>,
    ) -> Vec<String> {
        let mut all = Vec::new();
        for u in updates.take_until(at, false) {
            let dropped = u.update.goals_dropped(problem);
            let mut changes = u.update.apply(problem);
            self.statuses.observe_dropped(&dropped, u.at);
            all.extend(changes.iter().cloned());
            if let Some(c) = during {
                changes.push(format!("(arrived during {c}, which runs on)"));
            }
            self.events.push(Event::Update { at: u.at, changes });
        }
        self.statuses.observe_problem(problem, at);
        all
    }

    /// Runs the steps of one prefix; returns what to do next, or why to
    /// stop.
    fn execute_prefix(
        &mut self,
        world: &mut dyn World,
        grounder: &mut Grounder,
        problem: &mut OpenProblem,
        config: &ExecConfig,
        updates: &mut Updates,
        prefix: &Plan,
    ) -> Result<Next, StopCause> {
        let Some(round) = self.rounds.last() else {
            return Err(StopCause::NoPlan);
        };
        let offset = round.start;
        let actions = round.replan.grounded.actions.clone();
        for step in &prefix.steps {
            let due = offset.after(Time::from_seconds(step.time));
            // An instruction due before the next step is taken at its time.
            if let Some(t) = updates.next_at().filter(|t| *t <= due.max(world.now())) {
                if world.now() < t {
                    let seen = world.wait_until(t);
                    self.absorb(problem, world.now(), &seen);
                }
                problem.advance_to(world.now().seconds());
                let changes = self.take_updates(problem, updates, world.now(), None);
                return Ok(Next::Replan(ReplanReason::Instruction {
                    changes,
                    during: None,
                }));
            }
            if world.now() < due {
                let seen = world.wait_until(due);
                if let Some(reason) = self.absorb(problem, world.now(), &seen) {
                    return Ok(Next::Replan(reason));
                }
            }
            let Some(action) = step.action.and_then(|id| actions.get(id)) else {
                return Err(StopCause::UnknownAction(step.name.clone()));
            };
            let command: Command = action.command.clone();
            let started = world.now();
            self.dispatched += 1;
            self.events.push(Event::Dispatch {
                at: started,
                command: command.clone(),
            });
            let result = world.execute(&command);
            // Instructions that arrived while it ran: each replans at its
            // time, with the running action committed to its planned end.
            let mut planned_meanwhile = false;
            while let Some(t) = updates.next_at().filter(|t| *t < result.end) {
                let expected_end = started.after(Time::from_seconds(action.duration));
                let mut changes = Vec::new();
                for u in updates.take_until(t, false) {
                    let dropped = u.update.goals_dropped(problem);
                    let mut c = u.update.apply(problem);
                    self.statuses.observe_dropped(&dropped, u.at);
                    changes.extend(c.iter().cloned());
                    c.push(format!("(arrived during {command}, which runs on)"));
                    self.events.push(Event::Update {
                        at: u.at,
                        changes: c,
                    });
                }
                if self.rounds.len() >= config.max_rounds {
                    continue;
                }
                let mut committed = problem.clone();
                apply_expected(&mut committed, &action);
                committed.advance_to(expected_end.seconds().max(t.seconds()));
                let from = expected_end.max(t);
                self.plan(
                    grounder,
                    &committed,
                    config,
                    t,
                    Some(from),
                    ReplanReason::Instruction {
                        changes,
                        during: Some(command.to_string()),
                    },
                );
                planned_meanwhile = true;
            }
            self.events.push(Event::Result {
                at: result.end,
                command: command.clone(),
                outcome: result.outcome.clone(),
                observations: result.observations.clone(),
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
                    return Ok(Next::Replan(ReplanReason::ActionFailed {
                        command: command.to_string(),
                        reason: failure.to_string(),
                    }));
                }
                Outcome::Succeeded => {
                    apply_expected(problem, &action);
                    let reason = self.absorb(problem, result.end, &result.observations);
                    if action.sensing {
                        credit_finds(problem, &action, &self.last_closed);
                        self.statuses.observe_problem(problem, result.end);
                    }
                    if let Some(reason) = reason {
                        return Ok(Next::Replan(reason));
                    }
                    if planned_meanwhile {
                        return Ok(Next::Continue);
                    }
                }
            }
        }
        Ok(Next::Replan(ReplanReason::PlanDone))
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

/// Applies the effects the plan expects of a successful action, each
/// instant's conditional effects by the state just before that instant. A
/// sensing action only closes: what it finds comes from the observations.
fn apply_expected(problem: &mut OpenProblem, action: &crate::owq::AtomAction) {
    let closures = problem.open_closures();
    for part in [&action.start, &action.end] {
        if action.sensing {
            for a in part.all_adds().filter(|a| closures.contains_key(*a)) {
                problem.add_fact(a.clone());
            }
            continue;
        }
        let fires: Vec<&crate::owq::WhenEffect> = part
            .when
            .iter()
            .filter(|w| {
                w.pos.iter().all(|a| problem.facts.contains(a))
                    && !w.neg.iter().any(|a| problem.facts.contains(a))
            })
            .collect();
        for a in part.del.iter().chain(fires.iter().flat_map(|w| &w.del)) {
            problem.remove_fact(a);
        }
        for a in part.add.iter().chain(fires.iter().flat_map(|w| &w.add)) {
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
        for atom in action.start.all_adds().chain(action.end.all_adds()) {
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
pub fn validate_round(round: &Round) -> Result<(), planner::Invalid> {
    let mut task = round.replan.grounded.task.clone();
    if round.replan.cut.dropped > 0 || round.replan.cut.sensing.is_some() {
        task.goal = Default::default();
        task.goal_deadlines.clear();
        task.goal_disjunctions.clear();
    }
    planner::validate(&task, &round.replan.cut.prefix.steps).map(|_| ())
}

//! Driving the executive: it plans and acts through an [`Interrupting`]
//! world until it is done or a human turn is due; its events become
//! transcript entries and the steps' reports the robot's words.

use super::Session;
use super::transcript::EntryKind;
use super::turns::contains;
use crate::executive::{Event, StopCause, execute};
use crate::goals::{GoalManager, GoalMappings};
use crate::nl::sem::Sem;
use crate::world::{Command, Failure, Observation, Outcome as StepOutcome, Step, Time, World};
use std::collections::BTreeMap;
use std::time::Instant;

/// A world that refuses the next command once a human turn is due, so the
/// executive stops between two actions and the agent can listen.
struct Interrupting<'w, W: World> {
    world: &'w mut W,
    until: Option<Time>,
    /// Robot lines that would wake a waiting `after` turn stop the run too.
    wake_on: Vec<String>,
    /// Puts a report term in words (the KB's `say` templates).
    phrase: &'w dyn Fn(&Sem) -> String,
    /// Which steps report what.
    mappings: &'w GoalMappings,
    /// The types of the objects the robot knows, and of those it senses.
    types: BTreeMap<String, String>,
    /// Set when a command was refused.
    interrupted: bool,
    /// Progress reports produced by the steps, with their times.
    reports: Vec<(f64, String)>,
    /// The last way the world made a command fail.
    failure: Option<Failure>,
}

impl<W: World> World for Interrupting<'_, W> {
    fn now(&self) -> Time {
        self.world.now()
    }

    fn execute(&mut self, command: &Command) -> Step {
        let due = self.until.is_some_and(|t| self.world.now() >= t);
        let woken = self
            .reports
            .iter()
            .any(|(_, r)| self.wake_on.iter().any(|w| contains(r, w)));
        if due || woken {
            self.interrupted = true;
            let now = self.world.now();
            return Step {
                command: command.clone(),
                start: now,
                end: now,
                outcome: StepOutcome::Rejected {
                    reason: "interrupted: a human turn is due".into(),
                },
                observations: Vec::new(),
            };
        }
        let step = self.world.execute(command);
        if let StepOutcome::Failed { failure } = &step.outcome {
            self.failure = Some(failure.clone());
        }
        for o in &step.observations {
            if let Observation::NewObject { name, type_name } = o {
                self.types.insert(name.clone(), type_name.clone());
            }
        }
        let types = &self.types;
        // A runtime object made during this run (a search hinted at a
        // place found on the way) is named after its type.
        let type_of = |name: &str| {
            types
                .get(name)
                .cloned()
                .or_else(|| crate::owq::problem::runtime_type(name).map(str::to_string))
        };
        for report in crate::goals::reports(self.mappings, &step, &type_of) {
            self.reports
                .push((step.end.seconds(), (self.phrase)(&report)));
        }
        step
    }

    fn wait_until(&mut self, time: Time) -> Vec<Observation> {
        self.world.wait_until(time)
    }
}

impl<W: World> Session<'_, W> {
    /// Runs the executive until it is done or a human turn is due.
    pub(super) fn act(&mut self) {
        let until = match (self.turns.next_time(), self.progress.horizon) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        self.progress.dirty_again = false;
        let started = Instant::now();
        let dialogue = &self.dialogue;
        let phrase = |term: &Sem| {
            dialogue
                .phrase(term)
                .or_else(|| crate::goals::without_count(term).and_then(|t| dialogue.phrase(&t)))
                .unwrap_or_else(|| format!("({term})"))
        };
        let mut world = Interrupting {
            world: &mut self.world,
            until,
            wake_on: self.turns.wake_words(),
            phrase: &phrase,
            mappings: self.goals.mappings(),
            types: self
                .problem
                .objects
                .iter()
                .map(|(n, o)| (n.clone(), o.type_name.clone()))
                .collect(),
            interrupted: false,
            reports: Vec::new(),
            failure: None,
        };
        let execution = execute(
            &mut world,
            &mut self.grounder,
            &mut self.problem,
            &self.config.exec,
        );
        let interrupted = world.interrupted;
        if let Some(f) = world.failure.take() {
            self.ledger.last_failure = Some(f);
        }
        let mut reports = std::mem::take(&mut world.reports);
        self.times.executive += started.elapsed();
        self.times.rounds += execution.rounds.len();
        // The command refused for a human turn ends the execution: it is
        // the last result, and not something the robot did.
        let refused = if interrupted {
            execution
                .events
                .iter()
                .rposition(|e| matches!(e, Event::Result { .. }))
        } else {
            None
        };
        for (k, event) in execution.events.iter().enumerate() {
            if Some(k) != refused {
                self.record(event, &mut reports);
            }
        }
        for (time, text) in reports {
            self.say_at(time, text);
        }
        for (id, r) in execution.goals {
            self.ledger.records.insert(id, r);
        }
        let mut spoken = Vec::new();
        self.report_reached(&mut spoken);
        self.report_setbacks(&mut spoken);
        let decisions = self.consult(GoalManager::after_execution);
        for d in decisions {
            self.apply(d, &mut spoken);
        }
        if !spoken.is_empty() {
            self.say(spoken.join(" "));
        }
        if !interrupted && !self.progress.dirty_again {
            self.progress.dirty = false;
            self.progress.stop = execution.stop.to_string();
            if let StopCause::Rejected { reason, .. } = &execution.stop {
                self.trace("executive", reason.clone());
            }
        }
    }

    /// Adds an executive event to the transcript, and the reports due
    /// before it.
    fn record(&mut self, event: &Event, reports: &mut Vec<(f64, String)>) {
        let (time, kind) = match event {
            Event::Plan {
                at,
                reason,
                steps,
                skipped,
                from,
                ..
            } => (
                at.seconds(),
                EntryKind::Plan {
                    reason: reason.to_string(),
                    steps: steps.clone(),
                    skipped: skipped.clone(),
                    from: from.map(Time::seconds),
                },
            ),
            Event::Result {
                at,
                command,
                outcome,
                observations,
            } => (
                at.seconds(),
                EntryKind::Action {
                    command: command.to_string(),
                    outcome: outcome.to_string(),
                    observations: observations.iter().map(ToString::to_string).collect(),
                },
            ),
            Event::Update { at, changes } => {
                if !self.config.trace {
                    return;
                }
                (
                    at.seconds(),
                    EntryKind::Trace {
                        stage: "update".into(),
                        text: changes.join("; "),
                    },
                )
            }
            Event::Dispatch { .. } | Event::Stop { .. } => return,
        };
        while reports.first().is_some_and(|(t, _)| *t <= time + 1e-9) {
            let (t, text) = reports.remove(0);
            self.say_at(t, text);
        }
        self.transcript.push(time, kind);
    }
}

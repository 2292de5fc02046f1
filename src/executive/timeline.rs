//! The executive's timeline: plans, dispatched actions, their results,
//! problem updates and replans, with a stable text form.

use crate::owq::{Replan, SenseReport};
use crate::planner::plan::fmt_time;
use crate::world::{Command, Observation, Outcome, Time};
use std::fmt;

/// Why the executive planned.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "reason", content = "detail")]
pub enum ReplanReason {
    /// The first plan.
    Start,
    /// The previous prefix ran to its end.
    PlanDone,
    /// An action failed.
    ActionFailed {
        /// The command.
        command: String,
        /// The world's reason.
        reason: String,
    },
    /// Sensing closed OWQG instances.
    Sensed(Vec<String>),
    /// Observations contradicted or extended what the plan assumed.
    NewInformation(Vec<String>),
    /// Problem updates arrived (new, dropped or changed goals).
    Instruction {
        /// What changed.
        changes: Vec<String>,
        /// The action that was running when they arrived (it runs on).
        during: Option<String>,
    },
}

impl ReplanReason {
    /// The reason an update gives.
    pub fn from_report(report: &SenseReport) -> ReplanReason {
        if !report.closed.is_empty() {
            ReplanReason::Sensed(report.closed.iter().map(|c| c.1.clone()).collect())
        } else {
            let mut what: Vec<String> = report
                .contradicted
                .iter()
                .map(|a| format!("(not {a})"))
                .collect();
            what.extend(report.new_objects.iter().map(|o| format!("new {o}")));
            what.extend(report.learned.iter().map(|a| a.to_string()));
            ReplanReason::NewInformation(what)
        }
    }
}

impl fmt::Display for ReplanReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReplanReason::Start => f.write_str("start"),
            ReplanReason::PlanDone => f.write_str("plan done"),
            ReplanReason::ActionFailed { command, reason } => {
                write!(f, "{command} failed: {reason}")
            }
            ReplanReason::Sensed(r) => write!(f, "sensed {}", r.join(" ")),
            ReplanReason::NewInformation(w) => write!(f, "new information: {}", w.join(" ")),
            ReplanReason::Instruction { changes, during } => {
                write!(f, "instruction: {}", changes.join("; "))?;
                match during {
                    Some(c) => write!(f, ", during {c}"),
                    None => Ok(()),
                }
            }
        }
    }
}

/// Why the run ended.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "cause", content = "detail")]
pub enum StopCause {
    /// The planner returned an empty plan: every goal is achieved, skipped
    /// or failed.
    NothingToDo,
    /// The planner found no plan (hard goals unreachable or limits).
    NoPlan,
    /// The world rejected a command.
    Rejected {
        /// The command.
        command: String,
        /// The world's reason.
        reason: String,
    },
    /// A plan named an action the grounder does not know.
    UnknownAction(String),
    /// The round limit was hit.
    RoundLimit(usize),
}

impl fmt::Display for StopCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StopCause::NothingToDo => f.write_str("nothing left to do"),
            StopCause::NoPlan => f.write_str("no plan"),
            StopCause::Rejected { command, reason } => {
                write!(f, "the world rejected {command}: {reason}")
            }
            StopCause::UnknownAction(a) => write!(f, "unknown action ({a})"),
            StopCause::RoundLimit(n) => write!(f, "round limit ({n}) reached"),
        }
    }
}

/// One event of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "event")]
pub enum Event {
    /// A planning round.
    Plan {
        /// World time.
        at: Time,
        /// Round number, from 1.
        round: usize,
        /// Why.
        reason: ReplanReason,
        /// The steps to execute (IPC lines, times relative to `at`).
        steps: Vec<String>,
        /// Steps of the planner's plan cut away after the sensing action.
        cut: usize,
        /// The sensing action the prefix ends with.
        sensing: Option<String>,
        /// Net benefit of the planner's whole plan.
        net_benefit: Option<f64>,
        /// Soft goals the plan skips, with the planner's reason.
        skipped: Vec<String>,
        /// When the steps' times start, if later than `at`: a running
        /// action is committed and the plan starts at its end.
        from: Option<Time>,
    },
    /// A command sent to the world.
    Dispatch {
        /// World time.
        at: Time,
        /// The command.
        #[serde(serialize_with = "as_text")]
        command: Command,
    },
    /// A command's result.
    Result {
        /// World time at its end.
        at: Time,
        /// The command.
        #[serde(serialize_with = "as_text")]
        command: Command,
        /// How it ended.
        #[serde(serialize_with = "as_text")]
        outcome: Outcome,
        /// What was perceived.
        #[serde(serialize_with = "all_as_text")]
        observations: Vec<Observation>,
    },
    /// The problem changed beyond the plan's expectations.
    Update {
        /// World time.
        at: Time,
        /// The changes.
        changes: Vec<String>,
    },
    /// The run ended.
    Stop {
        /// World time.
        at: Time,
        /// Why.
        cause: StopCause,
    },
}

/// The plan event of a round.
pub(super) fn plan_event(
    at: Time,
    from: Option<Time>,
    round: usize,
    reason: &ReplanReason,
    r: &Replan,
) -> Event {
    let goal_name = |name: &str| {
        let id = name.trim_start_matches('g');
        r.grounded
            .task
            .soft_goals
            .iter()
            .position(|g| g.name == name)
            .and_then(|k| r.grounded.task.soft_goals[k].condition.pos.first())
            .map(|f| format!("g{id} {}", r.grounded.task.fact_name(*f)))
            .unwrap_or_else(|| name.to_string())
    };
    Event::Plan {
        at,
        round,
        reason: reason.clone(),
        steps: r.cut.prefix.steps.iter().map(|s| s.to_string()).collect(),
        cut: r.cut.dropped,
        sensing: r.cut.sensing.as_ref().map(|s| format!("({})", s.name)),
        net_benefit: r.outcome.best.as_ref().map(|b| b.value.net_benefit),
        skipped: r
            .outcome
            .skipped
            .iter()
            .map(|s| format!("{} ({})", goal_name(&s.name), s.reason))
            .collect(),
        from,
    }
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Event::Plan {
                at,
                round,
                reason,
                steps,
                cut,
                sensing,
                net_benefit,
                skipped,
                from,
            } => {
                write!(f, "[{at}] plan {round} ({reason})")?;
                if let Some(from) = from {
                    write!(f, ", from {from}")?;
                }
                if let Some(nb) = net_benefit {
                    write!(
                        f,
                        ", net benefit {}",
                        fmt_time(if nb.abs() < 5e-4 { 0.0 } else { *nb })
                    )?;
                }
                if let Some(s) = sensing {
                    write!(f, ", cut after {s} ({cut} steps dropped)")?;
                }
                writeln!(f)?;
                for s in steps {
                    writeln!(f, "    {s}")?;
                }
                for s in skipped {
                    writeln!(f, "    skips {s}")?;
                }
                Ok(())
            }
            Event::Dispatch { at, command } => writeln!(f, "[{at}] dispatch {command}"),
            Event::Result {
                at,
                command,
                outcome,
                observations,
            } => {
                writeln!(f, "[{at}] {command} {outcome}")?;
                for o in observations {
                    writeln!(f, "    observed {o}")?;
                }
                Ok(())
            }
            Event::Update { at, changes } => {
                writeln!(f, "[{at}] update")?;
                for c in changes {
                    writeln!(f, "    {c}")?;
                }
                Ok(())
            }
            Event::Stop { at, cause } => writeln!(f, "[{at}] stop: {cause}"),
        }
    }
}

/// A value in the timeline's JSON as its text form (`(move cindy r1 h1)`,
/// `failed: …`), as the text timeline writes it.
fn as_text<T: fmt::Display, S: serde::Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(value)
}

/// A list of values in the timeline's JSON, each as its text form.
fn all_as_text<T: fmt::Display, S: serde::Serializer>(
    values: &[T],
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_seq(values.iter().map(ToString::to_string))
}

impl fmt::Display for super::Execution {
    /// The timeline, then each goal's final status.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for e in &self.events {
            write!(f, "{e}")?;
        }
        writeln!(f, "goals:")?;
        for (id, g) in &self.goals {
            writeln!(f, "  g{} {g}", id.0)?;
        }
        Ok(())
    }
}

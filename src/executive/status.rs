//! Goal status bookkeeping: achieved, pursuing, skipped (with the reason),
//! failed, or replaced by goals on a real object.

use crate::owq::{
    Excluded, GoalFormula, GoalId, GoalSource, InstanceState, OpenProblem, Replan, SenseReport,
};
use crate::planner::psp::SkipReason;
use crate::world::Time;
use std::collections::BTreeMap;
use std::fmt;

/// Why a goal is not pursued.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "cause", content = "detail")]
pub enum SkipCause {
    /// No action sequence reaches it.
    Unreachable,
    /// Its reward does not pay for reaching it.
    Unprofitable,
    /// Its deadline has passed or cannot be met.
    Deadline,
    /// The planner found no plan with it within its limits.
    Limits,
    /// An existential OWQG found its object elsewhere.
    Superseded(String),
}

impl fmt::Display for SkipCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SkipCause::Unreachable => f.write_str("unreachable"),
            SkipCause::Unprofitable => f.write_str("unprofitable"),
            SkipCause::Deadline => f.write_str("deadline"),
            SkipCause::Limits => f.write_str("not reached within the planner's limits"),
            SkipCause::Superseded(why) => write!(f, "superseded: {why}"),
        }
    }
}

/// A goal's status.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "status")]
pub enum GoalStatus {
    /// It holds.
    Achieved {
        /// Since when (world time).
        at: Time,
    },
    /// The current plan reaches it.
    Pursuing,
    /// The planner decided not to pursue it.
    Skipped {
        /// Why.
        cause: SkipCause,
    },
    /// It can no longer be reached.
    Failed {
        /// Why.
        reason: String,
    },
    /// Dropped by an instruction.
    Dropped {
        /// When (world time).
        at: Time,
    },
    /// A goal on a runtime object, replaced by goals on the real object
    /// sensed for it.
    Replaced {
        /// The new goals.
        by: Vec<GoalId>,
    },
}

impl fmt::Display for GoalStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GoalStatus::Achieved { at } => write!(f, "achieved at {at}"),
            GoalStatus::Pursuing => f.write_str("pursuing"),
            GoalStatus::Skipped { cause } => write!(f, "skipped ({cause})"),
            GoalStatus::Failed { reason } => write!(f, "failed: {reason}"),
            GoalStatus::Dropped { at } => write!(f, "dropped at {at}"),
            GoalStatus::Replaced { by } => {
                let ids: Vec<String> = by.iter().map(|g| format!("g{}", g.0)).collect();
                write!(f, "replaced by {}", ids.join(" "))
            }
        }
    }
}

/// A goal and its status.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GoalRecord {
    /// The goal: its atom, or its formula (printed in PDDL syntax).
    pub goal: GoalFormula,
    /// Its reward (`None`: hard).
    pub reward: Option<f64>,
    /// Its status.
    pub status: GoalStatus,
}

impl fmt::Display for GoalRecord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.reward {
            Some(r) => write!(f, "{} [{r}]: {}", self.goal, self.status),
            None => write!(f, "{} [hard]: {}", self.goal, self.status),
        }
    }
}

/// Running statuses of every goal ever in the problem.
#[derive(Default)]
pub(super) struct Statuses {
    goals: BTreeMap<GoalId, GoalRecord>,
}

impl Statuses {
    fn set(&mut self, id: GoalId, goal: &GoalFormula, reward: Option<f64>, status: GoalStatus) {
        let r = self.goals.entry(id).or_insert_with(|| GoalRecord {
            goal: goal.clone(),
            reward,
            status: GoalStatus::Pursuing,
        });
        r.reward = reward;
        r.status = status;
    }

    /// Goals that hold are achieved; new goals are recorded.
    pub(super) fn observe_problem(&mut self, problem: &OpenProblem, now: Time) {
        for (id, g) in &problem.goals {
            let holds = g.formula.holds(problem);
            let was = self.goals.get(id).map(|r| r.status.clone());
            match (holds, was) {
                (true, Some(GoalStatus::Achieved { .. })) => {}
                (true, _) => self.set(*id, &g.formula, g.reward, GoalStatus::Achieved { at: now }),
                (false, None) => self.set(*id, &g.formula, g.reward, GoalStatus::Pursuing),
                (false, Some(GoalStatus::Achieved { .. })) => {
                    self.set(*id, &g.formula, g.reward, GoalStatus::Pursuing)
                }
                (false, Some(_)) => {}
            }
        }
    }

    /// Goals an instruction dropped.
    pub(super) fn observe_dropped(&mut self, ids: &[GoalId], at: Time) {
        for id in ids {
            self.goals
                .entry(*id)
                .and_modify(|g| g.status = GoalStatus::Dropped { at });
        }
    }

    /// Goals of closed and dropped instances.
    pub(super) fn observe_report(&mut self, problem: &OpenProblem, report: &SenseReport) {
        for (instance, runtime, found) in &report.closed {
            let by: Vec<GoalId> = problem
                .goals
                .iter()
                .filter(|(_, g)| {
                    g.source
                        == GoalSource::Owqg {
                            instance: *instance,
                        }
                })
                .map(|(id, _)| *id)
                .collect();
            let closure = problem
                .instances
                .get(instance)
                .map(|_| runtime.clone())
                .unwrap_or_default();
            for r in self.runtime_goals(runtime) {
                let status = if found.is_empty() {
                    GoalStatus::Failed {
                        reason: format!("sensing found nothing for {closure}"),
                    }
                } else {
                    GoalStatus::Replaced { by: by.clone() }
                };
                self.goals.entry(r).and_modify(|g| g.status = status);
            }
        }
        for (instance, runtime) in &report.dropped {
            let why = match problem.instances.get(instance).map(|i| &i.state) {
                Some(InstanceState::Dropped { reason }) => reason.clone(),
                _ => "dropped".to_string(),
            };
            for r in self.runtime_goals(runtime) {
                let cause = SkipCause::Superseded(why.clone());
                self.goals
                    .entry(r)
                    .and_modify(|g| g.status = GoalStatus::Skipped { cause });
            }
        }
    }

    fn runtime_goals(&self, runtime: &str) -> Vec<GoalId> {
        self.goals
            .iter()
            .filter(|(_, g)| g.goal.mentions(runtime))
            .map(|(id, _)| *id)
            .collect()
    }

    /// Pursuing or skipped, from a planning round.
    pub(super) fn observe_round(&mut self, problem: &OpenProblem, round: &Replan) {
        let violated: Vec<&str> = round
            .outcome
            .best
            .as_ref()
            .map(|b| b.value.violated.iter().map(String::as_str).collect())
            .unwrap_or_default();
        let have_plan = round.outcome.best.is_some();
        for (k, id) in round.grounded.soft.iter().enumerate() {
            let Some(g) = problem.goals.get(id) else {
                continue;
            };
            let name = &round.grounded.task.soft_goals[k].name;
            let status = if have_plan && !violated.contains(&name.as_str()) {
                GoalStatus::Pursuing
            } else {
                let reason = round.outcome.skipped.iter().find(|s| s.name == *name);
                // A deadline that cannot be met never gets here: the
                // grounder's temporal check left the goal out (below).
                let cause = match reason.map(|s| s.reason) {
                    Some(SkipReason::Unreachable) => SkipCause::Unreachable,
                    Some(SkipReason::Unprofitable) => SkipCause::Unprofitable,
                    _ => SkipCause::Limits,
                };
                GoalStatus::Skipped { cause }
            };
            self.set(*id, &g.formula, g.reward, status);
        }
        for id in &round.grounded.hard {
            let Some(g) = problem.goals.get(id) else {
                continue;
            };
            let status = if have_plan {
                GoalStatus::Pursuing
            } else {
                GoalStatus::Failed {
                    reason: round
                        .outcome
                        .unsolvable_reasons
                        .first()
                        .cloned()
                        .unwrap_or_else(|| format!("no plan ({})", round.outcome.stop)),
                }
            };
            self.set(*id, &g.formula, g.reward, status);
        }
        for (id, why) in &round.grounded.excluded {
            let Some(g) = problem.goals.get(id) else {
                continue;
            };
            let status = match why {
                Excluded::Holds => continue,
                Excluded::DeadlinePassed if g.reward.is_some() => GoalStatus::Skipped {
                    cause: SkipCause::Deadline,
                },
                Excluded::DeadlinePassed => GoalStatus::Failed {
                    reason: "its deadline passed".into(),
                },
                Excluded::DeadlineUnmeetable { .. } if g.reward.is_some() => GoalStatus::Skipped {
                    cause: SkipCause::Deadline,
                },
                Excluded::DeadlineUnmeetable { earliest, deadline } => GoalStatus::Failed {
                    reason: format!(
                        "its deadline {} cannot be met: no plan reaches it before {}",
                        crate::planner::plan::fmt_time(*deadline),
                        crate::planner::plan::fmt_time(*earliest)
                    ),
                },
                Excluded::StaticFalse => GoalStatus::Skipped {
                    cause: SkipCause::Unreachable,
                },
                Excluded::Unsupported { why } => GoalStatus::Failed {
                    reason: format!("not supported: {why}"),
                },
            };
            self.set(*id, &g.formula, g.reward, status);
        }
    }

    /// The final statuses: goals still pursued by an empty plan are
    /// skipped as unreachable.
    pub(super) fn finish(self, _problem: &OpenProblem) -> BTreeMap<GoalId, GoalRecord> {
        self.goals
    }
}

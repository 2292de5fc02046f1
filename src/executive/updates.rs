//! Problem updates that arrive while the robot runs: new goals, dropped
//! goals, changed deadlines and rewards, new OWQGs (a human's instructions,
//! already understood), each stamped with the world time it arrives.
//!
//! The executive polls an [`Updates`] queue at every decision point: before
//! each dispatch (an update due before the next step's time interrupts the
//! wait), and when an action returns (an update that arrived while it ran is
//! taken at its own time, with the running action committed). Each update
//! triggers a replan at its time.

use crate::owq::{Goal, GoalFormula, GoalId, GoalSource, OpenProblem, Owqg};
use crate::world::{Atom, Time};
use std::collections::VecDeque;
use std::fmt;

/// One change to the problem.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemUpdate {
    /// A new goal.
    AddGoal {
        /// What must hold.
        atom: Atom,
        /// Reward of a soft goal (`None`: hard).
        reward: Option<f64>,
        /// Absolute deadline in seconds.
        deadline: Option<f64>,
    },
    /// Every goal on this atom is dropped.
    DropGoal(Atom),
    /// Every goal on this atom gets this deadline (`None`: no deadline).
    SetDeadline(Atom, Option<f64>),
    /// Every goal on this atom gets this reward (`None`: hard).
    SetReward(Atom, Option<f64>),
    /// A new open-world quantified goal.
    AddOwqg(Owqg),
}

impl fmt::Display for ProblemUpdate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let num = crate::ground::expr::fmt_num;
        match self {
            ProblemUpdate::AddGoal {
                atom,
                reward,
                deadline,
            } => {
                write!(f, "new goal {atom}")?;
                match reward {
                    Some(r) => write!(f, " [{}]", num(*r))?,
                    None => write!(f, " [hard]")?,
                }
                if let Some(d) = deadline {
                    write!(f, " by {}", num(*d))?;
                }
                Ok(())
            }
            ProblemUpdate::DropGoal(a) => write!(f, "drop goal {a}"),
            ProblemUpdate::SetDeadline(a, Some(d)) => write!(f, "deadline of {a} now {}", num(*d)),
            ProblemUpdate::SetDeadline(a, None) => write!(f, "deadline of {a} lifted"),
            ProblemUpdate::SetReward(a, Some(r)) => write!(f, "reward of {a} now {}", num(*r)),
            ProblemUpdate::SetReward(a, None) => write!(f, "{a} is now a hard goal"),
            ProblemUpdate::AddOwqg(o) => write!(f, "new open-world goal over {}", o.closure),
        }
    }
}

impl ProblemUpdate {
    /// The goals this update would drop from `problem`.
    pub fn goals_dropped(&self, problem: &OpenProblem) -> Vec<GoalId> {
        match self {
            ProblemUpdate::DropGoal(atom) => problem
                .goals
                .iter()
                .filter(|(_, g)| g.formula.as_atom().as_ref() == Some(atom))
                .map(|(id, _)| *id)
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Applies the update; returns what it changed (empty: nothing, e.g. a
    /// dropped goal that was not there).
    pub fn apply(&self, problem: &mut OpenProblem) -> Vec<String> {
        let on = |problem: &OpenProblem, atom: &Atom| -> Vec<GoalId> {
            problem
                .goals
                .iter()
                .filter(|(_, g)| g.formula.as_atom().as_ref() == Some(atom))
                .map(|(id, _)| *id)
                .collect()
        };
        let changed = match self {
            ProblemUpdate::AddGoal {
                atom,
                reward,
                deadline,
            } => {
                let id = problem.add_goal(Goal {
                    formula: GoalFormula::atom(atom),
                    reward: *reward,
                    deadline: *deadline,
                    source: GoalSource::Given,
                });
                return vec![format!("{self} (g{})", id.0)];
            }
            ProblemUpdate::DropGoal(atom) => on(problem, atom)
                .into_iter()
                .filter(|id| problem.remove_goal(*id).is_some())
                .count(),
            ProblemUpdate::SetDeadline(atom, d) => on(problem, atom)
                .into_iter()
                .filter(|id| problem.set_deadline(*id, *d))
                .count(),
            ProblemUpdate::SetReward(atom, r) => on(problem, atom)
                .into_iter()
                .filter(|id| problem.set_reward(*id, *r))
                .count(),
            ProblemUpdate::AddOwqg(o) => {
                let made = problem.add_owqg(o.clone());
                return vec![format!("{self} ({} instance(s))", made.len())];
            }
        };
        if changed == 0 {
            vec![format!("{self}: no such goal")]
        } else {
            vec![self.to_string()]
        }
    }
}

/// An update and the world time it arrives.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedUpdate {
    /// When it arrives.
    pub at: Time,
    /// What changes.
    pub update: ProblemUpdate,
}

/// The executive's input queue, in arrival order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Updates {
    queue: VecDeque<TimedUpdate>,
}

impl Updates {
    /// A queue of `updates` (sorted by time, ties kept in order).
    pub fn new(mut updates: Vec<TimedUpdate>) -> Updates {
        updates.sort_by_key(|u| u.at);
        Updates {
            queue: updates.into(),
        }
    }

    /// Adds an update (kept in time order).
    pub fn push(&mut self, update: TimedUpdate) {
        let k = self.queue.partition_point(|u| u.at <= update.at);
        self.queue.insert(k, update);
    }

    /// When the next update arrives.
    pub fn next_at(&self) -> Option<Time> {
        self.queue.front().map(|u| u.at)
    }

    /// Whether no update is pending.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }

    /// Takes the updates that arrive before `limit` (`strict`) or up to and
    /// including it.
    pub(super) fn take_until(&mut self, limit: Time, strict: bool) -> Vec<TimedUpdate> {
        let mut out = Vec::new();
        while let Some(u) = self.queue.front() {
            let due = if strict { u.at < limit } else { u.at <= limit };
            if !due {
                break;
            }
            out.extend(self.queue.pop_front());
        }
        out
    }
}

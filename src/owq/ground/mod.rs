//! Grounding the open-world problem through the one grounder,
//! [`crate::ground`].
//!
//! The problem as it stands is lowered to a typed task ([`crate::pddl::Task`]:
//! the domain's part plus the current objects, facts, values and goals,
//! times relative to the problem's `now`) and grounded by relaxed
//! reachability. Two open-world rules shape the lowered task:
//! - a sensing action (one that adds a closure predicate) is gated by a
//!   static predicate `open!P` holding exactly the open closures: `medkit!1`
//!   stands for "a medkit in room1", so looking for it elsewhere would let
//!   optimism conjure it anywhere. The gate is a precondition when the
//!   closure atom is over the action's parameters, else a condition of the
//!   closing effect; the grounder compiles it away;
//! - the metric is net benefit with time as cost: minimise
//!   `(total-time) + Σ reward·(is-violated goal)`.
//!
//! Goals whose deadline the temporal relaxation proves unmeetable
//! ([`crate::ground::earliest`]) are left out and reported.
//!
//! Replanning grounds incrementally through [`crate::ground::extend`]:
//! when the update since the last grounding only removed objects or
//! closed OWQG instances (their `open!P` facts went), changed facts to
//! ones the previous ground task has, or dropped goals, the previous
//! ground task is kept minus the actions of the retired objects and
//! closures, and only init and goals are rebuilt; when it added objects
//! and facts the previous fixpoint is continued; otherwise the problem is
//! grounded from scratch, and the grounder says why
//! ([`crate::ground::GroundStats`]).
//!
//! What the wrapper adds to [`crate::ground`] is kept small so that an
//! incremental grounding stays cheaper than a cold one: the ground task is
//! shared with the translation into atoms, ground actions are translated
//! only when asked for by id ([`AtomActions`]: the executive and the plan
//! cut ask for a plan's few dozen steps), and the temporal relaxation runs
//! only when a goal has a deadline.

mod atoms;
mod goals;
mod task;

pub use atoms::{AtomAction, AtomActions, AtomPart, WhenEffect};
use atoms::{FactIds, Names};

use super::domain::Domain;
use super::problem::{GoalId, InstanceId, OpenProblem};
use crate::diag::Diagnostic;
use crate::ground::{self, GroundOptions, GroundTask};
use crate::ground::{Nnf, Resolved};
use crate::pddl::Task;
use crate::world::Atom;
use goals::{Candidate, set_goals};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use task::{gate, lower_problem};

/// Counters of grounding work, for reports and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct GroundStats {
    /// Whether the ground actions were grounded again (else the previous
    /// round's ground task was kept, [`crate::ground::GroundStats::kept`]).
    pub regrounded: bool,
    /// Whether that grounding continued the previous one's relaxed
    /// fixpoint ([`crate::ground::extend`]: new objects and facts only
    /// ground the bindings they make reachable).
    pub incremental: bool,
    /// Ground actions kept from the previous round.
    pub actions_reused: u32,
    /// Ground actions of the previous round dropped with retired objects
    /// and closures.
    pub actions_retired: u32,
    /// Ground actions in the task.
    pub actions: u32,
    /// Facts in the task.
    pub facts: u32,
}

/// Why a goal is not in the ground task.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Excluded {
    /// It already holds.
    Holds,
    /// Its deadline has passed.
    DeadlinePassed,
    /// The temporal relaxation proves it cannot be reached by its deadline:
    /// no plan reaches it before `earliest` (absolute seconds).
    DeadlineUnmeetable {
        /// The earliest time any plan could reach it (absolute seconds;
        /// infinite when unreachable).
        earliest: f64,
        /// Its deadline (absolute seconds).
        deadline: f64,
    },
    /// Nothing can make it true: a false static fact, or over a predicate
    /// or object the domain does not have (for a compound goal: every
    /// alternative needs such a fact, or is contradictory).
    StaticFalse,
    /// The goal is beyond what the ground task can express.
    Unsupported {
        /// What, precisely.
        why: Unsupported,
    },
}

/// What about a goal the ground task cannot express.
#[derive(Clone, Debug, PartialEq)]
pub enum Unsupported {
    /// Its disjunctive normal form has more than `limit` alternatives.
    TooManyAlternatives {
        /// The configured limit.
        limit: usize,
    },
    /// A deadline on a hard goal that needs a fact false: deadlines are
    /// checked on facts reached.
    DeadlineOnNegation,
    /// A deadline on a hard goal with alternatives: deadlines are checked
    /// on facts, not on a choice of them.
    DeadlineOnAlternatives,
}

/// Said in machine-readable output as its sentence, as people read it.
impl serde::Serialize for Unsupported {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl std::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unsupported::TooManyAlternatives { limit } => write!(
                f,
                "the goal has more than {limit} alternatives in disjunctive normal form"
            ),
            Unsupported::DeadlineOnNegation => f.write_str(
                "a deadline on a hard goal that needs a fact false (deadlines are checked on facts reached)",
            ),
            Unsupported::DeadlineOnAlternatives => f.write_str(
                "a deadline on a hard goal with alternatives (deadlines are checked on facts, not on a choice of them)",
            ),
        }
    }
}

/// A grounded problem: the task and the maps back to the problem.
#[derive(Clone, Debug)]
pub struct Grounded {
    /// The task the planner searches (times relative to the problem's
    /// `now`).
    pub task: GroundTask,
    /// Ground actions by plan name, in atoms.
    pub actions: AtomActions,
    /// Soft goal index in the task → goal.
    pub soft: Vec<GoalId>,
    /// Hard goals in the task.
    pub hard: Vec<GoalId>,
    /// Goals left out, and why.
    pub excluded: BTreeMap<GoalId, Excluded>,
    /// Open closure conditions → the runtime object.
    pub closures: BTreeMap<Atom, String>,
    /// Work done.
    pub stats: GroundStats,
}

impl Grounded {
    /// A grounding that failed: no actions, no goals.
    fn empty(problem: &OpenProblem) -> Grounded {
        Grounded {
            task: GroundTask {
                problem: problem.name.clone(),
                ..GroundTask::default()
            },
            actions: AtomActions::default(),
            soft: Vec::new(),
            hard: Vec::new(),
            excluded: BTreeMap::new(),
            closures: BTreeMap::new(),
            stats: GroundStats::default(),
        }
    }
}

/// The domain with its sensing actions gated by `open!P` predicates.
#[derive(Clone, Debug)]
struct Gated {
    closure_predicates: BTreeSet<String>,
    task: Task,
}

/// The open-world grounder: lowering, and [`crate::ground`] continuing
/// the previous grounding (see the module docs).
#[derive(Clone, Debug)]
pub struct Grounder {
    domain: Domain,
    statics: BTreeSet<String>,
    options: GroundOptions,
    gated: Option<Gated>,
    /// The last grounding's state, for [`crate::ground::extend`].
    reusable: Option<ground::Reusable>,
    /// [`crate::ground`]'s counters and phase times of the last full
    /// grounding (for benchmarks and reports).
    last_stats: Option<ground::GroundStats>,
}

/// A ground task with its actions in atoms and its fact ids by atom.
type Ground = (GroundTask, AtomActions, FactIds);

impl Grounder {
    /// A grounder for `domain`.
    pub fn new(domain: Domain) -> Grounder {
        let statics = domain.static_predicates();
        Grounder {
            domain,
            statics,
            options: GroundOptions::default(),
            gated: None,
            reusable: None,
            last_stats: None,
        }
    }

    /// [`crate::ground`]'s statistics (counts, phase times, whether it
    /// kept the previous task or continued the previous fixpoint, and why
    /// not) of the last grounding; `None` before the first.
    pub fn last_ground_stats(&self) -> Option<&ground::GroundStats> {
        self.last_stats.as_ref()
    }

    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// Sets the grounder's limits (e.g. the action limit).
    pub fn set_options(&mut self, options: GroundOptions) {
        self.options = options;
        self.reusable = None;
    }

    /// Forgets the previous grounding, so the next one starts cold.
    pub fn clear_cache(&mut self) {
        self.reusable = None;
    }

    /// Grounds `problem` as it stands; a grounding the grounder refuses
    /// (too large) gives an empty task ([`Grounder::try_ground`] says why).
    pub fn ground(&mut self, problem: &OpenProblem) -> Grounded {
        self.try_ground(problem)
            .unwrap_or_else(|_| Grounded::empty(problem))
    }

    /// The empty grounding of a refused `problem`.
    pub fn ground_failed(&self, problem: &OpenProblem) -> Grounded {
        Grounded::empty(problem)
    }

    /// [`Grounder::ground`], with the grounder's refusal as an error.
    pub fn try_ground(&mut self, problem: &OpenProblem) -> Result<Grounded, Diagnostic> {
        let closure_predicates: BTreeSet<String> = problem
            .owqgs
            .iter()
            .map(|o| o.closure.predicate.clone())
            .collect();
        let open = problem.open_closures();
        let closures: BTreeMap<Atom, String> = open
            .iter()
            .filter_map(|(a, id)| Some((a.clone(), problem.instances.get(id)?.runtime.clone())))
            .collect();
        let (goals, mut excluded) = self.candidate_goals(problem);
        let ((mut task, actions, facts), ground_stats) =
            self.ground_lowered(problem, &closure_predicates, &open, &goals)?;
        let stats = GroundStats {
            regrounded: !ground_stats.kept,
            incremental: ground_stats.incremental && !ground_stats.kept,
            actions_reused: if ground_stats.kept {
                task.actions.len() as u32
            } else {
                0
            },
            actions_retired: ground_stats.actions_retired as u32,
            ..GroundStats::default()
        };
        self.last_stats = Some(ground_stats);
        task.problem = problem.name.clone();
        let (soft, hard) = set_goals(
            &mut task,
            &facts,
            problem,
            &goals,
            &self.options,
            &mut excluded,
        );
        let stats = GroundStats {
            actions: task.actions.len() as u32,
            facts: task.facts.len() as u32,
            ..stats
        };
        Ok(Grounded {
            task,
            actions,
            soft,
            hard,
            excluded,
            closures,
            stats,
        })
    }

    /// Goals that may be planned for, each expanded over the problem's
    /// objects with its static literals decided, and those that cannot.
    fn candidate_goals(
        &self,
        problem: &OpenProblem,
    ) -> (Vec<Candidate>, BTreeMap<GoalId, Excluded>) {
        let task = self.domain.task();
        let mut excluded = BTreeMap::new();
        let mut goals = Vec::new();
        for (id, g) in &problem.goals {
            // A literal nothing can change is decided by the facts now: a
            // static predicate, one the domain does not have, or an atom
            // over an object the problem does not have.
            let decided = |a: &Atom| {
                (self.statics.contains(&a.predicate)
                    && !problem
                        .timed
                        .iter()
                        .any(|t| t.atom.predicate == a.predicate))
                    || task.predicate_id(&a.predicate).is_none()
                    || !a.args.iter().all(|x| problem.objects.contains_key(x))
            };
            let ground = g.formula.expand(problem);
            let reduced = ground
                .map(&mut |(a, positive)| {
                    if decided(a) {
                        Resolved::Const(problem.facts.contains(a) == *positive)
                    } else {
                        Resolved::Lit((a.clone(), *positive))
                    }
                })
                .simplified();
            if ground.eval(&|(a, positive)| problem.facts.contains(a) == *positive) {
                excluded.insert(*id, Excluded::Holds);
            } else if g.deadline.is_some_and(|d| d <= problem.now) {
                excluded.insert(*id, Excluded::DeadlinePassed);
            } else if reduced == Nnf::False {
                excluded.insert(*id, Excluded::StaticFalse);
            } else {
                goals.push(Candidate {
                    id: *id,
                    goal: g.clone(),
                    ground: reduced,
                });
            }
        }
        (goals, excluded)
    }

    /// Lowers `problem` and grounds it with [`crate::ground`],
    /// continuing the previous grounding ([`crate::ground::extend`]) when
    /// there is one; with the grounder's statistics.
    fn ground_lowered(
        &mut self,
        problem: &OpenProblem,
        closure_predicates: &BTreeSet<String>,
        open: &BTreeMap<Atom, InstanceId>,
        goals: &[Candidate],
    ) -> Result<(Ground, ground::GroundStats), Diagnostic> {
        if self
            .gated
            .as_ref()
            .is_none_or(|g| g.closure_predicates != *closure_predicates)
        {
            self.gated = Some(Gated {
                closure_predicates: closure_predicates.clone(),
                task: gate(self.domain.task(), closure_predicates),
            });
        }
        let Some(gated) = &self.gated else {
            return Err(Diagnostic::error(
                super::lower::E_UNSUPPORTED,
                "internal: no gated domain",
            ));
        };
        let lowered = lower_problem(&gated.task, problem, open, goals);
        let names = Arc::new(Names::of(&lowered));
        let (task, ground_stats, _, reusable) = match self.reusable.take() {
            Some(previous) => ground::extend(previous, &lowered, &self.options)?,
            None => ground::ground_keeping(&lowered, &self.options)?,
        };
        self.reusable = Some(reusable);
        let facts = FactIds::of(&task, Arc::clone(&names));
        let task = Arc::new(task);
        let actions = AtomActions::new(Arc::clone(&task), names, closure_predicates);
        let task = Arc::try_unwrap(task).unwrap_or_else(|shared| (*shared).clone());
        Ok(((task, actions, facts), ground_stats))
    }
}

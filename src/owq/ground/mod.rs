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
//! Replanning reuses grounding ([`Grounder::ground`]): when the update since
//! the last grounding only removed objects or closed OWQG instances, changed
//! facts to ones the previous grounding already reached, or dropped goals,
//! the previous ground actions stay valid (relaxed reachability from the
//! new state can only reach less), so they are kept, minus those of the
//! retired objects and closures, and only init and goals are rebuilt.
//!
//! What the wrapper adds to [`crate::ground`] is kept small so that an
//! incremental grounding stays cheaper than a cold one: the ground task is
//! shared with the cache (one copy for the planner), ground actions are
//! translated into atoms only when asked for by name ([`AtomActions`]: the
//! executive and the plan cut ask for a plan's few dozen steps), retiring
//! works on fact ids, and the temporal relaxation runs only when a goal has
//! a deadline.

mod atoms;
mod goals;
mod task;

use atoms::Names;
pub use atoms::{AtomAction, AtomActions, AtomPart, WhenEffect};

use super::domain::Domain;
use super::problem::{GoalId, InstanceId, OpenProblem};
use crate::diag::Diagnostic;
use crate::ground::{self, FactId, GroundOptions, GroundTask};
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
    /// Whether [`crate::ground`] ran (else the previous round's ground
    /// actions were reused).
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
        why: String,
    },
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
    /// Open closure conditions (fact names) → the runtime object.
    pub closures: BTreeMap<String, String>,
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

/// What the last full grounding was made from, to decide whether its
/// ground actions are still valid.
#[derive(Clone, Debug)]
struct Cache {
    closure_predicates: BTreeSet<String>,
    objects: BTreeMap<String, String>,
    static_facts: BTreeSet<Atom>,
    values: BTreeMap<Atom, f64>,
    closures: BTreeSet<String>,
    /// Goal literals the grounding was made for (relevance kept what
    /// reaches them).
    goals: BTreeSet<(Atom, bool)>,
    task: Arc<GroundTask>,
    facts: Arc<BTreeMap<String, FactId>>,
    actions: AtomActions,
}

/// The open-world grounder: lowering, [`crate::ground`], and reuse of the
/// previous grounding (see the module docs).
#[derive(Clone, Debug)]
pub struct Grounder {
    domain: Domain,
    statics: BTreeSet<String>,
    options: GroundOptions,
    gated: Option<Gated>,
    cache: Option<Cache>,
    /// The last full grounding's state, for [`crate::ground::extend`].
    reusable: Option<ground::Reusable>,
    /// [`crate::ground`]'s counters and phase times of the last full
    /// grounding (for benchmarks and reports).
    last_stats: Option<ground::GroundStats>,
}

/// A ground task with its actions in atoms and its fact ids by name (the
/// maps shared with the cache).
type Ground = (GroundTask, AtomActions, Arc<BTreeMap<String, FactId>>);

impl Grounder {
    /// A grounder for `domain`.
    pub fn new(domain: Domain) -> Grounder {
        let statics = domain.static_predicates();
        Grounder {
            domain,
            statics,
            options: GroundOptions::default(),
            gated: None,
            cache: None,
            reusable: None,
            last_stats: None,
        }
    }

    /// [`crate::ground`]'s statistics (counts, phase times, whether it
    /// continued the previous fixpoint and why not) of the last grounding
    /// that ran it; `None` before the first.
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
        self.cache = None;
        self.reusable = None;
    }

    /// Forgets the previous grounding, so the next one starts cold.
    pub fn clear_cache(&mut self) {
        self.cache = None;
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
        let closures: BTreeMap<String, String> = open
            .iter()
            .filter_map(|(a, id)| Some((a.to_string(), problem.instances.get(id)?.runtime.clone())))
            .collect();
        let (goals, mut excluded) = self.candidate_goals(problem);
        let mut stats = GroundStats::default();
        let reused = self.reuse(problem, &closure_predicates, &closures, &goals);
        let (mut task, actions, facts) = match reused {
            Some(((task, actions, facts), retired)) => {
                stats.actions_reused = task.actions.len() as u32;
                stats.actions_retired = retired;
                (task, actions, facts)
            }
            None => {
                stats.regrounded = true;
                let (ground, incremental) =
                    self.ground_cold(problem, &closure_predicates, &open, &closures, &goals)?;
                stats.incremental = incremental;
                ground
            }
        };
        task.problem = problem.name.clone();
        let (soft, hard) = set_goals(
            &mut task,
            &facts,
            problem,
            &goals,
            &self.options,
            &mut excluded,
        );
        stats.actions = task.actions.len() as u32;
        stats.facts = task.facts.len() as u32;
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

    /// The previous grounding's task and actions, if still valid for
    /// `problem` (see the module docs), with the count of actions retired.
    fn reuse(
        &self,
        problem: &OpenProblem,
        closure_predicates: &BTreeSet<String>,
        closures: &BTreeMap<String, String>,
        goals: &[Candidate],
    ) -> Option<(Ground, u32)> {
        let cache = self.cache.as_ref()?;
        // Timed facts are relative to `now`, which moved: ground again.
        if !problem.timed.is_empty() {
            return None;
        }
        if cache.closure_predicates != *closure_predicates
            || !closures.keys().all(|c| cache.closures.contains(c))
            || !goals
                .iter()
                .flat_map(Candidate::literals)
                .all(|l| cache.goals.contains(&l))
        {
            return None;
        }
        let objects = object_types(problem);
        if !objects
            .iter()
            .all(|(n, t)| cache.objects.get(n).is_some_and(|c| c == t))
        {
            return None;
        }
        let removed: BTreeSet<&str> = cache
            .objects
            .keys()
            .filter(|n| !objects.contains_key(*n))
            .map(String::as_str)
            .collect();
        let survives = |a: &Atom| a.args.iter().all(|x| !removed.contains(x.as_str()));
        let statics = self.static_facts(problem);
        let expected: BTreeSet<&Atom> = cache.static_facts.iter().filter(|a| survives(a)).collect();
        if statics.iter().collect::<BTreeSet<_>>() != expected {
            return None;
        }
        let values: BTreeMap<&Atom, f64> = cache
            .values
            .iter()
            .filter(|(a, _)| survives(a))
            .map(|(a, v)| (a, *v))
            .collect();
        if problem.values.len() != values.len()
            || !problem
                .values
                .iter()
                .all(|(a, v)| values.get(a).is_some_and(|c| c.to_bits() == v.to_bits()))
        {
            return None;
        }
        let mut init = Vec::new();
        for a in problem.facts.iter().filter(|a| !statics.contains(*a)) {
            if self.domain.task().predicate_id(&a.predicate).is_none() {
                continue;
            }
            init.push(*cache.facts.get(&a.to_string())?);
        }
        init.sort();
        // Closure conditions no longer open: an action adding one senses
        // for a runtime object that left.
        let names = cache.actions.names();
        let is_closure = names.predicate_mask(closure_predicates);
        let closed: Vec<bool> = (0..cache.task.facts.len())
            .map(|i| {
                let f = FactId(i as u32);
                cache
                    .task
                    .atom(f)
                    .is_some_and(|a| is_closure[a.predicate.index()])
                    && !closures.contains_key(cache.task.fact_name(f))
            })
            .collect();
        let removed_ids = names.object_ids(&removed);
        let closes = |snap: &ground::Snap| {
            snap.eff
                .add
                .iter()
                .chain(snap.cond_eff.iter().flat_map(|c| &c.effect.add))
                .any(|f| closed[f.0 as usize])
        };
        let retired: Vec<u32> = cache
            .task
            .actions
            .iter()
            .enumerate()
            .filter(|(_, a)| {
                !a.artificial
                    && (a
                        .call
                        .as_ref()
                        .is_some_and(|c| c.args.iter().any(|o| removed_ids.contains(o)))
                        || closes(&a.start)
                        || closes(&a.end))
            })
            .map(|(i, _)| i as u32)
            .collect();
        let mut task = (*cache.task).clone();
        let mut id = 0;
        task.actions.retain(|_| {
            id += 1;
            retired.binary_search(&(id - 1)).is_err()
        });
        task.init = init;
        let gone = retired.len() as u32;
        let actions = cache.actions.without(&retired);
        Some(((task, actions, Arc::clone(&cache.facts)), gone))
    }

    /// Facts of `problem` over static predicates.
    fn static_facts(&self, problem: &OpenProblem) -> BTreeSet<Atom> {
        problem
            .facts
            .iter()
            .filter(|a| self.statics.contains(&a.predicate))
            .cloned()
            .collect()
    }

    /// Lowers and grounds `problem` with [`crate::ground`] — continuing
    /// the previous grounding ([`crate::ground::extend`]) when there is
    /// one, which grounds from scratch itself when the new task is not an
    /// extension — and remembers what the grounding was made from. Also
    /// says whether the grounding was incremental.
    fn ground_cold(
        &mut self,
        problem: &OpenProblem,
        closure_predicates: &BTreeSet<String>,
        open: &BTreeMap<Atom, InstanceId>,
        closures: &BTreeMap<String, String>,
        goals: &[Candidate],
    ) -> Result<(Ground, bool), Diagnostic> {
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
        let incremental = ground_stats.incremental;
        self.last_stats = Some(ground_stats);
        let facts: Arc<BTreeMap<String, FactId>> = Arc::new(
            task.facts
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), FactId(i as u32)))
                .collect(),
        );
        let task = Arc::new(task);
        let actions = AtomActions::new(Arc::clone(&task), names, closure_predicates);
        self.cache = Some(Cache {
            closure_predicates: closure_predicates.clone(),
            objects: object_types(problem),
            static_facts: self.static_facts(problem),
            values: problem.values.clone(),
            closures: closures.keys().cloned().collect(),
            goals: goals.iter().flat_map(Candidate::literals).collect(),
            task: Arc::clone(&task),
            facts: Arc::clone(&facts),
            actions: actions.clone(),
        });
        let task = (*task).clone();
        Ok(((task, actions, facts), incremental))
    }
}

fn object_types(problem: &OpenProblem) -> BTreeMap<String, String> {
    problem
        .objects
        .iter()
        .map(|(n, o)| (n.clone(), o.type_name.clone()))
        .collect()
}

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

use super::domain::Domain;
use super::problem::{Goal, GoalId, InstanceId, OpenProblem, Origin};
use crate::diag::Diagnostic;
use crate::ground::earliest_times;
use crate::ground::{
    self, Condition, FactId, GoalDeadline, GroundOptions, GroundTask, Metric, MetricExpr, SoftGoal,
};
use crate::ground::{GroundLit, Nnf, Resolved};
use crate::pddl::{self as m, Task, TypeId};
use crate::world::{Atom, Command};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

/// One conditional effect of a ground action, in atoms.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WhenEffect {
    /// Facts that must hold for the effect to fire.
    pub pos: Vec<Atom>,
    /// Facts that must not hold.
    pub neg: Vec<Atom>,
    /// Made true when it fires.
    pub add: Vec<Atom>,
    /// Made false when it fires.
    pub del: Vec<Atom>,
}

/// One instant of a ground action, in atoms.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AtomPart {
    /// Facts that must hold.
    pub pos: Vec<Atom>,
    /// Facts that must not hold.
    pub neg: Vec<Atom>,
    /// Made true.
    pub add: Vec<Atom>,
    /// Made false.
    pub del: Vec<Atom>,
    /// Conditional effects.
    pub when: Vec<WhenEffect>,
}

impl AtomPart {
    /// Every atom this instant may make true (unconditional and
    /// conditional adds).
    pub fn all_adds(&self) -> impl Iterator<Item = &Atom> {
        self.add.iter().chain(self.when.iter().flat_map(|w| &w.add))
    }
}

/// A ground action in atoms, kept so the executive can apply an executed
/// action's expected effects to the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct AtomAction {
    /// The command (`(move cindy r1 h1)`).
    pub command: Command,
    /// Duration in seconds.
    pub duration: f64,
    /// At start.
    pub start: AtomPart,
    /// Over all (only `pos` and `neg` are used).
    pub over_all: AtomPart,
    /// At end.
    pub end: AtomPart,
    /// Whether it adds a closure condition (a sensing action).
    pub sensing: bool,
}

impl AtomAction {
    /// The plan name, `move cindy r1 h1`.
    pub fn plan_name(&self) -> String {
        let mut s = self.command.name.clone();
        for a in &self.command.args {
            s.push(' ');
            s.push_str(a);
        }
        s
    }
}

/// The ground actions of a grounding in atoms, built on demand by plan
/// name ([`AtomActions::get`]): a plan uses a few dozen of the task's
/// actions, and translating every action into atoms each round cost more
/// than grounding them. Cloning is cheap (the task is shared with the
/// grounder's cache).
#[derive(Clone, Debug, Default)]
pub struct AtomActions {
    /// The ground task the actions come from (before goals were set).
    task: Arc<GroundTask>,
    /// (hash of the name, action id) of every non-artificial action,
    /// sorted: the variants a disjunctive precondition split an action
    /// into share a name, and the first in the task is the one used.
    index: Arc<Vec<(u64, u32)>>,
    /// Ids of actions this round dropped (of retired objects and
    /// closures), sorted.
    retired: Arc<Vec<u32>>,
    /// Predicates of closure conditions: an action adding one senses.
    closure_predicates: Arc<BTreeSet<String>>,
}

impl AtomActions {
    fn new(task: Arc<GroundTask>, closure_predicates: &BTreeSet<String>) -> AtomActions {
        let mut index: Vec<(u64, u32)> = task
            .actions
            .iter()
            .enumerate()
            .filter(|(_, a)| !a.artificial)
            .map(|(i, a)| (name_hash(&a.name), i as u32))
            .collect();
        index.sort_unstable();
        AtomActions {
            task,
            index: Arc::new(index),
            retired: Arc::default(),
            closure_predicates: Arc::new(closure_predicates.clone()),
        }
    }

    /// The same actions without those `retired` (sorted ids).
    fn without(&self, retired: Vec<u32>) -> AtomActions {
        AtomActions {
            retired: Arc::new(retired),
            ..self.clone()
        }
    }

    /// The ground action named `name` (`move cindy r1 h1`) in atoms.
    pub fn get(&self, name: &str) -> Option<AtomAction> {
        let hash = name_hash(name);
        let from = self.index.partition_point(|&(h, _)| h < hash);
        let id = self.index[from..]
            .iter()
            .take_while(|&&(h, _)| h == hash)
            .map(|&(_, id)| id)
            .find(|&id| self.task.actions[id as usize].name == name)?;
        if self.retired.binary_search(&id).is_ok() {
            return None;
        }
        Some(atom_action(
            &self.task,
            &self.task.actions[id as usize],
            &self.closure_predicates,
        ))
    }
}

fn name_hash(name: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = rustc_hash::FxHasher::default();
    name.hash(&mut h);
    h.finish()
}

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

/// Prefix of the gate predicate of closure predicate `P`.
const GATE: &str = "open!";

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
        let closed: Vec<bool> = cache
            .task
            .facts
            .iter()
            .map(|n| {
                let predicate = n.trim_start_matches('(').split([' ', ')']).next();
                predicate.is_some_and(|p| closure_predicates.contains(p))
                    && !closures.contains_key(n)
            })
            .collect();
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
                        .name
                        .split_whitespace()
                        .skip(1)
                        .any(|x| removed.contains(x))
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
        let actions = cache.actions.without(retired);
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
        let actions = AtomActions::new(Arc::clone(&task), closure_predicates);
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

/// The domain task with each closing effect gated by `open!P`.
fn gate(domain: &Task, closure_predicates: &BTreeSet<String>) -> Task {
    let mut t = domain.clone();
    let mut gates: BTreeMap<m::PredicateId, m::PredicateId> = BTreeMap::new();
    for p in closure_predicates {
        let Some(id) = t.predicate_id(p) else {
            continue;
        };
        let mut gate = t.predicate(id).clone();
        gate.name = format!("{GATE}{}", gate.name);
        gate.derived = false;
        if let Ok(g) = t.add_predicate(gate) {
            gates.insert(id, g);
        }
    }
    for a in &mut t.actions {
        let params = a.params.clone();
        let mut pre = Vec::new();
        let mut gate_effect = |e: &mut m::Effect| {
            let m::EffectKind::Add(atom) = &e.kind else {
                return;
            };
            let Some(&g) = gates.get(&atom.predicate) else {
                return;
            };
            let guard = m::Condition::Atom(m::Atom {
                predicate: g,
                args: atom.args.clone(),
            });
            let over_params = atom.args.iter().all(|t| match t {
                m::Term::Object(_) => true,
                m::Term::Var(v) => params.contains(v),
            });
            if over_params && e.forall.is_empty() {
                pre.push(guard);
            } else {
                let old = std::mem::replace(&mut e.condition, m::Condition::True);
                e.condition = m::Condition::And(vec![old, guard]);
            }
        };
        match &mut a.body {
            m::ActionBody::Instant {
                precondition,
                effects,
            } => {
                effects.iter_mut().for_each(&mut gate_effect);
                if !pre.is_empty() {
                    pre.insert(0, std::mem::replace(precondition, m::Condition::True));
                    *precondition = m::Condition::And(pre);
                }
            }
            m::ActionBody::Durative(body) => {
                body.start_effects.iter_mut().for_each(&mut gate_effect);
                body.end_effects.iter_mut().for_each(&mut gate_effect);
                if !pre.is_empty() {
                    pre.insert(0, std::mem::replace(&mut body.at_start, m::Condition::True));
                    body.at_start = m::Condition::And(pre);
                }
            }
        }
    }
    t
}

/// The typed task of `problem` over the gated domain `domain`: objects,
/// facts, values, the open closures' gate facts, goals (deadlines relative
/// to `now`) and the net-benefit metric.
fn lower_problem(
    domain: &Task,
    problem: &OpenProblem,
    open: &BTreeMap<Atom, InstanceId>,
    goals: &[Candidate],
) -> Task {
    let mut t = domain.clone();
    t.problem_name = problem.name.clone();
    // Problem types, parents first.
    let mut pending: Vec<(&String, &String)> = problem
        .types
        .iter()
        .filter(|(n, _)| t.type_id(n).is_none())
        .collect();
    while !pending.is_empty() {
        let before = pending.len();
        pending.retain(|(n, parent)| match t.type_id(parent) {
            Some(p) => {
                let _ = t.add_type(n, p, m::Origin::Problem);
                false
            }
            None => true,
        });
        if pending.len() == before {
            for (n, _) in pending.drain(..) {
                let _ = t.add_type(n, TypeId(0), m::Origin::Problem);
            }
        }
    }
    for (name, o) in &problem.objects {
        if t.object_id(name).is_some() {
            continue;
        }
        let ty = t.type_id(&o.type_name).unwrap_or(TypeId(0));
        let origin = match o.origin {
            Origin::Runtime { .. } => m::Origin::Runtime,
            _ => m::Origin::Problem,
        };
        let _ = t.add_object(name, ty, origin);
    }
    let atom = |t: &Task, predicate: &str, args: &[String]| -> Option<m::GroundAtom> {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        t.ground_atom(predicate, &args).ok()
    };
    let mut init = BTreeSet::new();
    for a in &problem.facts {
        if let Some(g) = atom(&t, &a.predicate, &a.args) {
            init.insert(g);
        }
    }
    for c in open.keys() {
        if let Some(g) = atom(&t, &format!("{GATE}{}", c.predicate), &c.args) {
            init.insert(g);
        }
    }
    t.init.facts = init;
    for f in problem.timed.iter().filter(|f| f.at > problem.now) {
        if let Some(g) = atom(&t, &f.atom.predicate, &f.atom.args) {
            t.init.timed.push(m::TimedLiteral {
                time: f.at - problem.now,
                event: if f.value {
                    m::TimedEvent::Add(g)
                } else {
                    m::TimedEvent::Delete(g)
                },
                loc: m::Loc::default(),
            });
        }
    }
    for (a, v) in &problem.values {
        let Some(function) = t.function_id(&a.predicate) else {
            continue;
        };
        let Some(args) = a
            .args
            .iter()
            .map(|x| t.object_id(x))
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        t.init.values.insert(m::GroundFluent { function, args }, *v);
    }
    // One goal item per literal: the grounder makes a fact of each (an
    // unreachable one is reported by name) and relevance keeps what can
    // reach or delete it; the real goals are set on the ground task by
    // [`set_goals`].
    for (a, positive) in goals.iter().flat_map(Candidate::literals) {
        let Some(ga) = atom(&t, &a.predicate, &a.args) else {
            continue;
        };
        let lit = m::Condition::Atom(m::Atom {
            predicate: ga.predicate,
            args: ga.args.iter().map(|o| m::Term::Object(*o)).collect(),
        });
        t.goals.items.push(m::GoalItem {
            condition: if positive {
                lit
            } else {
                m::Condition::Not(Box::new(lit))
            },
            reward: None,
            deadline: None,
            loc: m::Loc::default(),
        });
    }
    let metric = m::Expr::TotalTime;
    t.metric = Some(m::Metric {
        maximize: false,
        expr: metric,
    });
    t
}

/// Sets hard goals, deadlines, soft goals and the metric of `task` from
/// `goals`, leaving out (into `excluded`) those whose deadline the temporal
/// relaxation proves unmeetable. Returns the soft and hard goal ids in task
/// order.
///
/// Each goal's ground formula becomes its disjunctive normal form over the
/// task's facts: one alternative is a plain condition (merged into the
/// hard goal, or a soft goal's condition); several are reached through an
/// artificial fact `(gN-reached)` that one artificial action per
/// alternative adds, as the grounder does for disjunctive PDDL goals
/// (`goal_disjunctions` keeps the exact goal for the validator).
fn set_goals(
    task: &mut GroundTask,
    facts: &BTreeMap<String, FactId>,
    problem: &OpenProblem,
    goals: &[Candidate],
    limits: &GroundOptions,
    excluded: &mut BTreeMap<GoalId, Excluded>,
) -> (Vec<GoalId>, Vec<GoalId>) {
    task.goal = Condition::default();
    task.goal_deadlines.clear();
    task.goal_disjunctions.clear();
    task.soft_goals.clear();
    // The temporal relaxation only decides deadlines: skipped when no goal
    // has one.
    let earliest = if goals.iter().any(|c| c.goal.deadline.is_some()) {
        earliest_times(task)
    } else {
        Vec::new()
    };
    let (mut soft, mut hard) = (Vec::new(), Vec::new());
    let mut metric = MetricExpr::TotalTime;
    for c in goals {
        let (id, g) = (c.id, &c.goal);
        let alternatives = match c.alternatives(facts, problem, limits.max_alternatives) {
            Ok(alts) if alts.is_empty() => {
                excluded.insert(id, Excluded::StaticFalse);
                continue;
            }
            Ok(alts) => alts,
            Err(why) => {
                excluded.insert(id, Excluded::Unsupported { why });
                continue;
            }
        };
        let reached = alternatives
            .iter()
            .map(|alt| {
                alt.pos
                    .iter()
                    .map(|f| earliest.get(f.0 as usize).copied().unwrap_or(f64::INFINITY))
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        // An unreachable goal is the planner's to report (unreachable);
        // a reachable one that cannot be reached in time is a deadline's.
        if let Some(d) = g.deadline
            && reached.is_finite()
            && reached > d - problem.now + 1e-9
        {
            excluded.insert(
                id,
                Excluded::DeadlineUnmeetable {
                    earliest: reached + problem.now,
                    deadline: d,
                },
            );
            continue;
        }
        let relative = g.deadline.map(|d| d - problem.now);
        match g.reward {
            Some(reward) => {
                metric = MetricExpr::Add(
                    Box::new(metric),
                    Box::new(MetricExpr::Mul(
                        Box::new(MetricExpr::Const(reward)),
                        Box::new(MetricExpr::Violated(soft.len())),
                    )),
                );
                let name = format!("g{}", id.0);
                let (condition, alternatives) = match <[Condition; 1]>::try_from(alternatives) {
                    Ok([one]) => (one, Vec::new()),
                    Err(alts) => (reach_any(task, &name, &alts), alts),
                };
                task.soft_goals.push(SoftGoal {
                    name,
                    condition,
                    alternatives,
                    reward,
                    deadline: relative,
                });
                soft.push(id);
            }
            None => {
                match <[Condition; 1]>::try_from(alternatives) {
                    Ok([one]) => {
                        if let Some(deadline) = relative {
                            if !one.neg.is_empty() {
                                excluded.insert(id, Excluded::Unsupported {
                                    why: "a deadline on a hard goal that needs a fact false (deadlines are checked on facts reached)".into(),
                                });
                                continue;
                            }
                            task.goal_deadlines.extend(
                                one.pos.iter().map(|&fact| GoalDeadline { fact, deadline }),
                            );
                        }
                        task.goal.pos.extend(&one.pos);
                        task.goal.neg.extend(&one.neg);
                    }
                    Err(alts) => {
                        if relative.is_some() {
                            excluded.insert(id, Excluded::Unsupported {
                                why: "a deadline on a hard goal with alternatives (deadlines are checked on facts, not on a choice of them)".into(),
                            });
                            continue;
                        }
                        let reached = reach_any(task, &format!("g{}", id.0), &alts);
                        task.goal.pos.extend(&reached.pos);
                        task.goal_disjunctions.push(alts);
                    }
                }
                hard.push(id);
            }
        }
    }
    task.goal.normalize();
    task.metric = Some(Metric {
        minimize: true,
        expr: metric,
    });
    (soft, hard)
}

/// An artificial fact `(NAME-reached)` with one artificial action per
/// alternative that adds it: the condition the search pursues for a goal
/// with several alternatives.
fn reach_any(task: &mut GroundTask, name: &str, alternatives: &[Condition]) -> Condition {
    let fact = FactId(task.facts.len() as u32);
    task.facts.push(format!("({name}-reached)"));
    task.artificial_facts.push(fact);
    task.actions
        .extend(ground::GroundAction::reaching(name, fact, alternatives));
    Condition {
        pos: vec![fact],
        ..Condition::default()
    }
}

/// A goal that may be planned for, expanded over the problem's objects
/// (quantifiers instantiated, static literals decided).
#[derive(Clone, Debug)]
struct Candidate {
    id: GoalId,
    goal: Goal,
    ground: Nnf<(Atom, bool)>,
}

impl Candidate {
    /// The goal's literals.
    fn literals(&self) -> Vec<(Atom, bool)> {
        self.ground.literals().into_iter().cloned().collect()
    }

    /// The goal's alternatives over the task's facts: a literal without a
    /// fact is decided by the facts now (nothing in the task changes it).
    /// Contradictory alternatives are dropped; an error when there are too
    /// many.
    fn alternatives(
        &self,
        facts: &BTreeMap<String, FactId>,
        problem: &OpenProblem,
        limit: usize,
    ) -> Result<Vec<Condition>, String> {
        let resolved = self
            .ground
            .map(&mut |(a, positive)| match facts.get(&a.to_string()) {
                Some(&f) => Resolved::Lit(GroundLit::Fact(f, *positive)),
                None => Resolved::Const(problem.facts.contains(a) == *positive),
            })
            .simplified();
        let alts = resolved.conditions(limit).ok_or_else(|| {
            format!("the goal has more than {limit} alternatives in disjunctive normal form")
        })?;
        let mut out: Vec<Condition> = Vec::with_capacity(alts.len());
        for c in alts {
            if !out.contains(&c) {
                out.push(c);
            }
        }
        Ok(out)
    }
}

/// `(at cindy r1)` → the atom.
fn atom_of(name: &str) -> Atom {
    let inner = name.trim_start_matches('(').trim_end_matches(')');
    let mut words = inner.split_whitespace();
    Atom {
        predicate: words.next().unwrap_or_default().to_string(),
        args: words.map(str::to_string).collect(),
    }
}

/// Ground action `a` of `task` in atoms.
fn atom_action(
    task: &GroundTask,
    a: &ground::GroundAction,
    closure_predicates: &BTreeSet<String>,
) -> AtomAction {
    let atoms = |ids: &[FactId]| -> Vec<Atom> {
        ids.iter()
            .filter_map(|f| task.facts.get(f.0 as usize).map(|n| atom_of(n)))
            .collect()
    };
    let part = |s: &ground::Snap| AtomPart {
        pos: atoms(&s.pre.pos),
        neg: atoms(&s.pre.neg),
        add: atoms(&s.eff.add),
        del: atoms(&s.eff.del),
        when: s
            .cond_eff
            .iter()
            .map(|c| WhenEffect {
                pos: atoms(&c.when.pos),
                neg: atoms(&c.when.neg),
                add: atoms(&c.effect.add),
                del: atoms(&c.effect.del),
            })
            .collect(),
    };
    let mut words = a.name.split_whitespace();
    let command = Command {
        name: words.next().unwrap_or_default().to_string(),
        args: words.map(str::to_string).collect(),
    };
    let duration = a
        .duration
        .as_ref()
        .and_then(|d| d.choose(&task.init_values))
        .unwrap_or(0.0);
    let start = part(&a.start);
    let end = part(&a.end);
    let sensing = start
        .all_adds()
        .chain(end.all_adds())
        .any(|f| closure_predicates.contains(&f.predicate));
    AtomAction {
        command,
        duration,
        start,
        over_all: AtomPart {
            pos: atoms(&a.over_all.pos),
            neg: atoms(&a.over_all.neg),
            ..AtomPart::default()
        },
        end,
        sensing,
    }
}

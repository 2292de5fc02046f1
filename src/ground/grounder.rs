//! The grounder: typed task → [`GroundTask`] by relaxed reachability.
//!
//! Phases (each timed in [`GroundStats`]):
//! 1. *Static analysis*: predicates and functions no effect (and no timed
//!    literal) changes are static; their values come from `:init` and are
//!    compiled away.
//! 2. *Reachability*: a fixpoint over the delete relaxation. Each schema's
//!    bindings are enumerated by joining its positive conjunctive
//!    preconditions against the atoms reached so far (most-bound atom
//!    first), then its full precondition is checked relaxed (fluent atoms
//!    true iff reached, negated fluent atoms always possible, static atoms
//!    and numbers exact). A schema is re-run only when a predicate it joins
//!    on gained atoms. Only the bindings reached this way become actions.
//! 3. *Instantiation*: conditions are simplified (static parts folded) and
//!    split into disjunctive normal form, effects are instantiated over
//!    their `forall` variables, durations and costs folded to numbers where
//!    static.
//! 4. *Goals and metric*: hard goals, deadlines, reward goals, PDDL3
//!    preferences (one soft goal per `forall` binding) and the metric.
//! 5. *Relevance*: no-op effects, effect-free actions and actions no goal
//!    needs are dropped ([`super::relevance`]).
//! 6. *Mutexes*: h² reachability on the ground task finds fact pairs that
//!    never hold together; actions needing one are dropped
//!    ([`super::mutex`]), then relevance runs again.

use super::constraints::{Formula, GroundConstraint};
use super::expr::{Cmp, NumCond, NumEffect, NumExpr, UpdateOp};
use super::nnf::{GroundLit, Nnf};
use super::task::{
    Condition, ConditionalEffect, DurationBounds, Effect, FactId, FluentId, GoalDeadline,
    GroundAction, GroundTask, Metric, MetricExpr, Snap, SoftGoal, TimedLiteral,
};
use crate::diag::Diagnostic;
use crate::pddl::{
    self, Action, ActionBody, AssignOp, Atom, BinOp, CompareOp, EffectKind, Expr, GroundAtom,
    GroundFluent, ObjectId, Task, Term, TimedEvent,
};
use rustc_hash::{FxHashMap, FxHashSet};
use std::time::Instant;

/// Diagnostic codes of the grounder (range E0900–E0919, W0900–W0919).
pub mod codes {
    /// The task uses a feature the grounder does not support.
    pub const E_UNSUPPORTED: &str = "E0900";
    /// Grounding would exceed the action limit.
    pub const E_TOO_LARGE: &str = "E0901";
    /// A part of the task was ignored (warning).
    pub const W_IGNORED: &str = "W0900";
}

/// Limits of the grounder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GroundOptions {
    /// Stop with an error beyond this many ground actions.
    pub max_actions: usize,
    /// Stop with an error when a condition's DNF has more alternatives.
    pub max_alternatives: usize,
    /// Skip mutex pruning (h² reachability, a `facts²` bit table) on tasks
    /// with more facts than this; 0 turns it off.
    pub mutex_max_facts: usize,
    /// Keep every reachable ground action: no relevance or mutex pruning.
    /// A validator needs this task (a plan may use an action no goal
    /// needs); a planner wants the pruned one.
    pub keep_all_actions: bool,
}

impl Default for GroundOptions {
    fn default() -> GroundOptions {
        GroundOptions {
            max_actions: 2_000_000,
            max_alternatives: 256,
            mutex_max_facts: 20_000,
            keep_all_actions: false,
        }
    }
}

/// Counts and phase times of one grounding.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct GroundStats {
    /// Action schemas in the domain.
    pub schemas: usize,
    /// Ground actions instantiated from reachable bindings.
    pub instantiated: usize,
    /// Ground actions kept (after removing no-ops and actions irrelevant
    /// to every goal).
    pub actions: usize,
    /// Ground facts (changing atoms, plus artificial ones).
    pub facts: usize,
    /// Changing numeric fluents.
    pub fluents: usize,
    /// Atoms reached by the relaxed fixpoint (static atoms excluded).
    pub reachable_atoms: usize,
    /// Predicates compiled away as static.
    pub static_predicates: Vec<String>,
    /// Functions compiled away as static.
    pub static_functions: Vec<String>,
    /// Fixpoint rounds.
    pub rounds: usize,
    /// Ground actions removed because their precondition needs a mutex
    /// pair or an unreachable fact (h² reachability).
    pub mutex_pruned: usize,
    /// Pairs of reachable facts found mutex.
    pub mutex_pairs: usize,
    /// Facts found unreachable by the mutex analysis.
    pub unreachable_facts: usize,
    /// Whether the mutex analysis was skipped (task beyond
    /// [`GroundOptions::mutex_max_facts`]).
    pub mutex_skipped: bool,
    /// Phase name and seconds, in order.
    pub phases: Vec<(String, f64)>,
    /// Whether this grounding continued a previous one
    /// ([`super::extend`]).
    pub incremental: bool,
    /// Why [`super::extend`] grounded from scratch instead.
    pub fallback: Option<String>,
    /// Reached bindings carried over from the previous grounding.
    pub bindings_reused: usize,
    /// Carried-over bindings instantiated again (something their
    /// instantiation looked up changed).
    pub reinstantiated: usize,
    /// Whether the reached set may over-approximate what the new initial
    /// state reaches (objects left, or facts of the previous initial state
    /// no longer hold); the mutex analysis then prunes from the real one.
    pub over_approximate: bool,
}

/// A simplified ground condition (negation normal form).
type Gf = Nnf<GroundLit>;

/// How fluent atoms are read while grounding a formula.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Reachability: a fluent atom holds iff reached; its negation may hold.
    Relaxed,
    /// Instantiation: fluent atoms become facts (unreached ones are false).
    Exact,
    /// Goals: every fluent atom becomes a fact, reached or not, so an
    /// unreachable goal is reported by name.
    Goal,
}

pub(super) struct Grounder<'t> {
    pub(super) task: &'t Task,
    pub(super) options: GroundOptions,
    pub(super) static_pred: Vec<bool>,
    pub(super) static_func: Vec<bool>,
    pub(super) static_atoms: FxHashSet<GroundAtom>,
    pub(super) reached: FxHashSet<GroundAtom>,
    pub(super) by_pred: Vec<Vec<Vec<ObjectId>>>,
    pub(super) facts: FxHashMap<GroundAtom, FactId>,
    pub(super) fact_names: Vec<String>,
    pub(super) fluents: FxHashMap<GroundFluent, FluentId>,
    pub(super) fluent_keys: Vec<GroundFluent>,
    pub(super) static_values: FxHashMap<GroundFluent, f64>,
    pub(super) out: GroundTask,
    pub(super) warnings: Vec<Diagnostic>,
    /// Bindings the fixpoint reached, in the order it reached them.
    pub(super) order: Vec<(usize, Vec<ObjectId>)>,
    pub(super) seen: FxHashSet<(usize, Vec<ObjectId>)>,
    /// Per schema: the length of each join atom's tuple list when the
    /// schema was last joined (`None`: never joined). A later join of a
    /// conjunctive schema only enumerates bindings using a newer tuple.
    pub(super) joined: Vec<Option<Vec<usize>>>,
    /// Objects added since the previous grounding (by id; empty when
    /// grounding cold): a conjunctive schema's first join after an
    /// extension also tries them in parameters no join atom binds.
    pub(super) new_objects: Vec<bool>,
    /// Per schema: whether that object pass is still due.
    pub(super) object_pass: Vec<bool>,
    /// The instantiated bindings, in `order`'s order.
    pub(super) instances: Vec<Instance>,
    /// Facts in `fact_names` over objects that left (extensions only).
    pub(super) stale_facts: usize,
    /// Argument index over `by_pred`, synced before each join.
    pub(super) index: super::tuples::ArgIndex,
    /// Per schema and variable: whether each object has its type.
    members: Vec<Vec<Vec<bool>>>,
    recording: bool,
    misses: Vec<Miss>,
}

/// Something instantiation looked up and did not find: an atom that was
/// neither reached nor statically true, or a missing static value. An
/// instantiation stays valid while all of its misses stay missing.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) enum Miss {
    Atom(GroundAtom),
    Value(GroundFluent),
}

/// One reached binding with its ground actions (before relevance).
#[derive(Clone, Debug)]
pub(super) struct Instance {
    pub(super) schema: usize,
    pub(super) args: Vec<ObjectId>,
    pub(super) actions: Vec<GroundAction>,
    pub(super) misses: Vec<Miss>,
}

/// Grounds `task`. Returns the ground task, its statistics and warnings,
/// or an error diagnostic when the task uses something the grounder does
/// not support or is too large.
pub fn ground(
    task: &Task,
    options: &GroundOptions,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>), Diagnostic> {
    let (out, stats, warnings, _) = ground_keeping(task, options)?;
    Ok((out, stats, warnings))
}

/// [`ground`], also returning the grounder's state after instantiation
/// ([`super::Reusable`]), from which [`super::extend`] continues.
pub fn ground_keeping(
    task: &Task,
    options: &GroundOptions,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>, super::Reusable), Diagnostic> {
    check_supported(task)?;
    let g = Grounder::new(task, *options);
    run(g, GroundStats::default(), |g, stats| {
        g.instantiate(0, stats)
    })
}

pub(super) fn check_supported(task: &Task) -> Result<(), Diagnostic> {
    if let Some(axiom) = task.axioms.first() {
        let d = Diagnostic::error(
            codes::E_UNSUPPORTED,
            "derived predicates (`:derived`) are not supported by the grounder",
        )
        .with_help("compile the axioms into actions or preconditions");
        return Err(axiom.loc.point(d, "a derived predicate"));
    }
    Ok(())
}

/// The phases after the grounder `g` is set up: reachability (continued
/// from whatever `g` already reached), instantiation by `instantiate`,
/// goals, metric, relevance and mutexes.
pub(super) fn run(
    mut g: Grounder<'_>,
    mut stats: GroundStats,
    instantiate: impl FnOnce(&mut Grounder<'_>, &mut GroundStats) -> Result<(), Diagnostic>,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>, super::Reusable), Diagnostic> {
    let started = Instant::now();
    let task = g.task;
    stats.schemas = task.actions.len();
    stats.static_predicates = (0..task.predicates.len())
        .filter(|&p| g.static_pred[p])
        .map(|p| task.predicates[p].name.clone())
        .collect();
    stats.static_functions = (0..task.functions.len())
        .filter(|&f| g.static_func[f])
        .map(|f| task.functions[f].name.clone())
        .collect();
    let mut phase = Instant::now();
    let mut lap = |name: &str, stats: &mut GroundStats| {
        stats
            .phases
            .push((name.to_string(), phase.elapsed().as_secs_f64()));
        phase = Instant::now();
    };
    lap("static analysis", &mut stats);
    g.reach(&mut stats)?;
    stats.reachable_atoms = g.reached.len();
    lap("reachability", &mut stats);
    instantiate(&mut g, &mut stats)?;
    g.assemble()?;
    let kept_facts = g.fact_names.len();
    let kept_fluents = g.fluent_keys.len();
    let kept_warnings = g.warnings.len();
    lap("instantiation", &mut stats);
    g.init_and_goals();
    g.constraints()?;
    g.metric();
    g.set_costs();
    lap("goals and metric", &mut stats);

    let mut out = std::mem::take(&mut g.out);
    out.facts = g.fact_names.clone();
    out.fluents = g.fluent_keys.iter().map(|k| show_fluent(task, k)).collect();
    let warnings = g.warnings.clone();
    stats.instantiated = out.actions.len();
    let keep_all = g.options.keep_all_actions;
    if !keep_all {
        super::relevance::simplify(&mut out);
    }
    lap("relevance", &mut stats);
    let mutex_max_facts = if keep_all {
        0
    } else {
        g.options.mutex_max_facts
    };
    let mutex = super::mutex::prune(&mut out, mutex_max_facts);
    stats.mutex_pruned = mutex.pruned_actions;
    stats.mutex_pairs = mutex.mutex_pairs;
    stats.unreachable_facts = mutex.unreachable_facts;
    stats.mutex_skipped = mutex.skipped;
    if mutex.pruned_actions > 0 {
        // Actions that only served the pruned ones are irrelevant now.
        super::relevance::simplify(&mut out);
    }
    lap("mutexes", &mut stats);
    stats.actions = out.actions.len();
    stats.facts = out.facts.len();
    stats.fluents = out.fluents.len();
    stats
        .phases
        .push(("total".into(), started.elapsed().as_secs_f64()));
    // What goals, constraints and the metric added is theirs alone: the
    // state kept for an extension is the one right after instantiation.
    g.fact_names.truncate(kept_facts);
    g.facts.retain(|_, id| (id.0 as usize) < kept_facts);
    g.fluent_keys.truncate(kept_fluents);
    g.fluents.retain(|_, id| (id.0 as usize) < kept_fluents);
    g.warnings.truncate(kept_warnings);
    let reusable = super::extend::Reusable::keep(g);
    Ok((out, stats, warnings, reusable))
}

fn show_atom(task: &Task, a: &GroundAtom) -> String {
    let mut s = format!("({}", task.predicate(a.predicate).name);
    for o in &a.args {
        s.push(' ');
        s.push_str(&task.object(*o).name);
    }
    s.push(')');
    s
}

fn show_fluent(task: &Task, f: &GroundFluent) -> String {
    let mut s = format!("({}", task.function(f.function).name);
    for o in &f.args {
        s.push(' ');
        s.push_str(&task.object(*o).name);
    }
    s.push(')');
    s
}

fn effects_of(a: &Action) -> Vec<&pddl::Effect> {
    match &a.body {
        ActionBody::Instant { effects, .. } => effects.iter().collect(),
        ActionBody::Durative(d) => d.start_effects.iter().chain(&d.end_effects).collect(),
    }
}

/// Positive atoms in the top-level conjunction of `c`.
fn conjunct_atoms<'c>(c: &'c pddl::Condition, out: &mut Vec<&'c Atom>) {
    match c {
        pddl::Condition::Atom(a) => out.push(a),
        pddl::Condition::And(parts) => parts.iter().for_each(|p| conjunct_atoms(p, out)),
        pddl::Condition::Timed(_, inner) => conjunct_atoms(inner, out),
        _ => {}
    }
}

type Binding = Vec<Option<ObjectId>>;

/// One join: schema `ai`'s join atoms, atom `i` against the tuples in
/// `ranges[i]`; with `new_object`, only bindings with a new object in a
/// parameter no atom binds.
struct JoinQuery<'q> {
    ai: usize,
    atoms: &'q [&'q Atom],
    ranges: &'q [(usize, usize)],
    new_object: bool,
}

/// Whether some parameter of `a` occurs in none of its join atoms.
fn has_free_parameter(a: &Action) -> bool {
    let atoms = Grounder::join_atoms(a);
    a.params.iter().any(|p| {
        !atoms
            .iter()
            .any(|at| at.args.iter().any(|t| matches!(t, Term::Var(v) if v == p)))
    })
}

impl<'t> Grounder<'t> {
    pub(super) fn new(task: &'t Task, options: GroundOptions) -> Grounder<'t> {
        let mut static_pred = vec![true; task.predicates.len()];
        let mut static_func = vec![true; task.functions.len()];
        for a in &task.actions {
            for e in effects_of(a) {
                match &e.kind {
                    EffectKind::Add(at) | EffectKind::Delete(at) => {
                        static_pred[at.predicate.index()] = false
                    }
                    EffectKind::Numeric { fluent, .. } => {
                        static_func[fluent.function.index()] = false
                    }
                }
            }
        }
        for t in &task.init.timed {
            match &t.event {
                TimedEvent::Add(a) | TimedEvent::Delete(a) => {
                    static_pred[a.predicate.index()] = false
                }
                TimedEvent::Assign(f, _) => static_func[f.function.index()] = false,
            }
        }
        let mut static_atoms = FxHashSet::default();
        let mut reached = FxHashSet::default();
        let mut by_pred = vec![Vec::new(); task.predicates.len()];
        for f in &task.init.facts {
            if static_pred[f.predicate.index()] {
                static_atoms.insert(f.clone());
            } else if reached.insert(f.clone()) {
                by_pred[f.predicate.index()].push(f.args.clone());
            }
        }
        // Static atoms join like reached ones.
        for f in &task.init.facts {
            if static_pred[f.predicate.index()] {
                by_pred[f.predicate.index()].push(f.args.clone());
            }
        }
        for t in &task.init.timed {
            if let TimedEvent::Add(a) = &t.event
                && reached.insert(a.clone())
            {
                by_pred[a.predicate.index()].push(a.args.clone());
            }
        }
        let static_values = task
            .init
            .values
            .iter()
            .filter(|(k, _)| static_func[k.function.index()])
            .map(|(k, v)| (k.clone(), *v))
            .collect();
        Grounder {
            task,
            options,
            static_pred,
            static_func,
            static_atoms,
            reached,
            by_pred,
            facts: FxHashMap::default(),
            fact_names: Vec::new(),
            fluents: FxHashMap::default(),
            fluent_keys: Vec::new(),
            static_values,
            out: GroundTask {
                domain: task.domain_name.clone(),
                problem: task.problem_name.clone(),
                ..GroundTask::default()
            },
            warnings: Vec::new(),
            order: Vec::new(),
            seen: FxHashSet::default(),
            joined: vec![None; task.actions.len()],
            new_objects: Vec::new(),
            object_pass: vec![false; task.actions.len()],
            instances: Vec::new(),
            stale_facts: 0,
            index: super::tuples::ArgIndex::default(),
            members: super::tuples::type_members(task),
            recording: false,
            misses: Vec::new(),
        }
    }

    pub(super) fn fact(&mut self, a: GroundAtom) -> FactId {
        if let Some(&id) = self.facts.get(&a) {
            return id;
        }
        let id = FactId(self.fact_names.len() as u32);
        self.fact_names.push(show_atom(self.task, &a));
        self.facts.insert(a, id);
        id
    }

    fn artificial_fact(&mut self, name: String) -> FactId {
        let id = FactId(self.fact_names.len() as u32);
        self.fact_names.push(name);
        self.out.artificial_facts.push(id);
        id
    }

    fn fluent(&mut self, f: GroundFluent) -> FluentId {
        if let Some(&id) = self.fluents.get(&f) {
            return id;
        }
        let id = FluentId(self.fluent_keys.len() as u32);
        self.fluent_keys.push(f.clone());
        self.fluents.insert(f, id);
        id
    }

    fn resolve(t: &Term, b: &Binding) -> Option<ObjectId> {
        match t {
            Term::Object(o) => Some(*o),
            Term::Var(v) => b.get(v.index()).copied().flatten(),
        }
    }

    fn ground_atom(a: &Atom, b: &Binding) -> Option<GroundAtom> {
        let args = a
            .args
            .iter()
            .map(|t| Self::resolve(t, b))
            .collect::<Option<Vec<_>>>()?;
        Some(GroundAtom {
            predicate: a.predicate,
            args,
        })
    }

    // ----- formulas -------------------------------------------------------

    fn cond(
        &mut self,
        c: &pddl::Condition,
        vars: &[pddl::Variable],
        b: &mut Binding,
        mode: Mode,
        positive: bool,
    ) -> Gf {
        use pddl::Condition as C;
        match c {
            C::True => {
                if positive {
                    Gf::True
                } else {
                    Gf::False
                }
            }
            C::Atom(a) => {
                let Some(g) = Self::ground_atom(a, b) else {
                    return Gf::False;
                };
                if self.static_pred[a.predicate.index()] {
                    let holds = self.static_atoms.contains(&g);
                    if self.recording && !holds {
                        self.misses.push(Miss::Atom(g.clone()));
                    }
                    if mode == Mode::Goal && positive && !holds {
                        let f = self.fact(g);
                        return Gf::Lit(GroundLit::Fact(f, positive));
                    }
                    return if holds == positive {
                        Gf::True
                    } else {
                        Gf::False
                    };
                }
                let reached = self.reached.contains(&g);
                match mode {
                    Mode::Relaxed => {
                        if !positive || reached {
                            Gf::True
                        } else {
                            Gf::False
                        }
                    }
                    Mode::Exact if !reached => {
                        if self.recording {
                            self.misses.push(Miss::Atom(g));
                        }
                        if positive { Gf::False } else { Gf::True }
                    }
                    _ => Gf::Lit(GroundLit::Fact(self.fact(g), positive)),
                }
            }
            C::Equal(x, y) => {
                let eq = Self::resolve(x, b) == Self::resolve(y, b);
                if eq == positive { Gf::True } else { Gf::False }
            }
            C::Not(inner) => self.cond(inner, vars, b, mode, !positive),
            C::And(parts) | C::Or(parts) => {
                let is_and = matches!(c, C::And(_)) == positive;
                let g: Vec<Gf> = parts
                    .iter()
                    .map(|p| self.cond(p, vars, b, mode, positive))
                    .collect();
                if is_and { Gf::and(g) } else { Gf::or(g) }
            }
            C::Imply(x, y) => {
                // x → y  ≡  ¬x ∨ y
                let nx = self.cond(x, vars, b, mode, !positive);
                let py = self.cond(y, vars, b, mode, positive);
                if positive {
                    Gf::or(vec![nx, py])
                } else {
                    Gf::and(vec![nx, py])
                }
            }
            C::Forall(qs, inner) | C::Exists(qs, inner) => {
                let is_and = matches!(c, C::Forall(..)) == positive;
                let mut parts = Vec::new();
                self.for_each_binding(qs, vars, b, &mut |g, b| {
                    parts.push(g.cond(inner, vars, b, mode, positive));
                });
                if is_and {
                    Gf::and(parts)
                } else {
                    Gf::or(parts)
                }
            }
            C::Compare(op, x, y) => {
                let (x, y) = (self.expr(x, b), self.expr(y, b));
                let cmp = compare(*op);
                let cond = NumCond {
                    cmp,
                    lhs: x,
                    rhs: y,
                };
                let result = match (cond.lhs.as_const(), cond.rhs.as_const()) {
                    (Some(l), Some(r)) => {
                        if cmp.test(l, r) == positive {
                            Gf::True
                        } else {
                            Gf::False
                        }
                    }
                    _ if positive => num_lit(cond),
                    _ => negate_num(cond),
                };
                if mode == Mode::Relaxed && matches!(result, Gf::Lit(GroundLit::Num(_)) | Gf::Or(_))
                {
                    Gf::True
                } else {
                    result
                }
            }
            C::Preference(_, _) => Gf::True,
            C::Timed(_, inner) => self.cond(inner, vars, b, mode, positive),
        }
    }

    fn for_each_binding(
        &mut self,
        qs: &[pddl::VarId],
        vars: &[pddl::Variable],
        b: &mut Binding,
        f: &mut dyn FnMut(&mut Self, &mut Binding),
    ) {
        let Some((first, rest)) = qs.split_first() else {
            f(self, b);
            return;
        };
        let types = vars
            .get(first.index())
            .map(|v| v.types.clone())
            .unwrap_or_default();
        for o in self.task.objects_of(&types) {
            if b.len() <= first.index() {
                b.resize(first.index() + 1, None);
            }
            let old = b[first.index()];
            b[first.index()] = Some(o);
            self.for_each_binding(rest, vars, b, f);
            b[first.index()] = old;
        }
    }

    fn expr(&mut self, e: &Expr, b: &Binding) -> NumExpr {
        let bin = |g: &mut Self, op: BinOp, x: &Expr, y: &Expr| {
            let (x, y) = (Box::new(g.expr(x, b)), Box::new(g.expr(y, b)));
            match op {
                BinOp::Add => NumExpr::Add(x, y),
                BinOp::Sub => NumExpr::Sub(x, y),
                BinOp::Mul => NumExpr::Mul(x, y),
                BinOp::Div => NumExpr::Div(x, y),
            }
        };
        let e = match e {
            Expr::Number(n) => NumExpr::Const(*n),
            Expr::Fluent(r) => {
                let Some(args) = r
                    .args
                    .iter()
                    .map(|t| Self::resolve(t, b))
                    .collect::<Option<Vec<_>>>()
                else {
                    return NumExpr::Const(f64::NAN);
                };
                let key = GroundFluent {
                    function: r.function,
                    args,
                };
                if self.static_func[r.function.index()] {
                    let value = self.static_values.get(&key).copied();
                    if value.is_none() && self.recording {
                        self.misses.push(Miss::Value(key));
                    }
                    NumExpr::Const(value.unwrap_or(f64::NAN))
                } else {
                    NumExpr::Fluent(self.fluent(key))
                }
            }
            Expr::Duration => NumExpr::Duration,
            Expr::TotalTime | Expr::IsViolated(_) => NumExpr::Const(f64::NAN),
            Expr::Neg(x) => NumExpr::Neg(Box::new(self.expr(x, b))),
            Expr::Op(op, x, y) => bin(self, *op, x, y),
        };
        e.simplify()
    }

    /// The condition's alternatives (see [`Nnf::conditions`]).
    fn dnf(&self, g: Gf) -> Result<Vec<Condition>, Diagnostic> {
        g.conditions(self.options.max_alternatives)
            .ok_or_else(|| self.too_many_alternatives())
    }

    fn too_many_alternatives(&self) -> Diagnostic {
        Diagnostic::error(
            codes::E_TOO_LARGE,
            format!(
                "a condition has more than {} alternatives in disjunctive normal form",
                self.options.max_alternatives
            ),
        )
        .with_help("simplify the disjunctions or existential quantifiers of the condition")
    }

    // ----- reachability ---------------------------------------------------

    pub(super) fn join_atoms(a: &Action) -> Vec<&Atom> {
        let mut atoms = Vec::new();
        match &a.body {
            ActionBody::Instant { precondition, .. } => conjunct_atoms(precondition, &mut atoms),
            ActionBody::Durative(d) => {
                conjunct_atoms(&d.at_start, &mut atoms);
                let own: Vec<&Atom> = d
                    .start_effects
                    .iter()
                    .filter_map(|e| match &e.kind {
                        EffectKind::Add(at) if e.forall.is_empty() => Some(at),
                        _ => None,
                    })
                    .collect();
                let mut later = Vec::new();
                conjunct_atoms(&d.over_all, &mut later);
                conjunct_atoms(&d.at_end, &mut later);
                atoms.extend(later.into_iter().filter(|at| !own.contains(at)));
            }
        }
        atoms
    }

    fn relaxed_applicable(&mut self, a: &Action, b: &mut Binding) -> bool {
        let conds: Vec<&pddl::Condition> = match &a.body {
            ActionBody::Instant { precondition, .. } => vec![precondition],
            ActionBody::Durative(d) => vec![&d.at_start, &d.over_all, &d.at_end],
        };
        // Over-all and at-end atoms the action's own start adds hold.
        let mut extra = Vec::new();
        if let ActionBody::Durative(d) = &a.body {
            for e in &d.start_effects {
                if let (EffectKind::Add(at), true) = (&e.kind, e.forall.is_empty())
                    && let Some(g) = Self::ground_atom(at, b)
                    && self.reached.insert(g.clone())
                {
                    extra.push(g);
                }
            }
        }
        let ok = conds
            .iter()
            .all(|c| self.cond(c, &a.vars, b, Mode::Relaxed, true) != Gf::False);
        for g in extra {
            self.reached.remove(&g);
        }
        ok
    }

    fn add_reached(&mut self, g: GroundAtom, changed: &mut [bool]) {
        if !self.static_pred[g.predicate.index()] && self.reached.insert(g.clone()) {
            changed[g.predicate.index()] = true;
            self.by_pred[g.predicate.index()].push(g.args);
        }
    }

    fn reach(&mut self, stats: &mut GroundStats) -> Result<(), Diagnostic> {
        let task = self.task;
        let mut dirty = vec![true; task.actions.len()];
        let join_preds: Vec<Vec<usize>> = task
            .actions
            .iter()
            .map(|a| {
                Self::join_atoms(a)
                    .iter()
                    .map(|at| at.predicate.index())
                    .collect()
            })
            .collect();
        let conjunctive: Vec<bool> = task.actions.iter().map(conjunctive_schema).collect();
        // Schemas with a parameter no join atom binds: only they can gain
        // bindings over old tuples from a new object alone.
        let free: Vec<bool> = task.actions.iter().map(has_free_parameter).collect();
        // Schemas whose conditions mention no predicate at all are only
        // dirty once; others when a predicate they read changes.
        let reads: Vec<Vec<usize>> = task
            .actions
            .iter()
            .map(|a| {
                let mut p = Vec::new();
                for c in schema_conditions(a) {
                    predicates_in(c, &mut p);
                }
                p
            })
            .collect();
        loop {
            stats.rounds += 1;
            let mut changed = vec![false; task.predicates.len()];
            let mut any = false;
            for (ai, a) in task.actions.iter().enumerate() {
                if !dirty[ai] {
                    continue;
                }
                dirty[ai] = false;
                let atoms = Self::join_atoms(a);
                let lengths: Vec<usize> = atoms
                    .iter()
                    .map(|at| self.by_pred[at.predicate.index()].len())
                    .collect();
                self.index.sync(&self.by_pred);
                let found = match (&self.joined[ai], conjunctive[ai]) {
                    (Some(before), true) => {
                        let pass = std::mem::take(&mut self.object_pass[ai]) && free[ai];
                        self.join_delta(ai, &atoms, before, &lengths, pass)
                    }
                    _ => {
                        let ranges: Vec<(usize, usize)> = lengths.iter().map(|&n| (0, n)).collect();
                        let mut found = Vec::new();
                        let mut b: Binding = vec![None; a.vars.len()];
                        let mut used = vec![false; atoms.len()];
                        let q = JoinQuery {
                            ai,
                            atoms: &atoms,
                            ranges: &ranges,
                            new_object: false,
                        };
                        self.join(&q, &mut used, &mut b, &mut found);
                        self.object_pass[ai] = false;
                        found
                    }
                };
                self.joined[ai] = Some(lengths);
                for args in found {
                    if self.seen.contains(&(ai, args.clone())) {
                        continue;
                    }
                    let mut b: Binding = vec![None; a.vars.len()];
                    for (k, p) in a.params.iter().enumerate() {
                        b[p.index()] = Some(args[k]);
                    }
                    if !self.relaxed_applicable(a, &mut b) {
                        continue;
                    }
                    self.seen.insert((ai, args.clone()));
                    self.order.push((ai, args));
                    if self.order.len() > self.options.max_actions {
                        return Err(Diagnostic::error(
                            codes::E_TOO_LARGE,
                            format!("grounding exceeds {} actions", self.options.max_actions),
                        )
                        .with_help("the problem is too large for this machine's grounder limit"));
                    }
                    any = true;
                    for e in effects_of(a) {
                        if let EffectKind::Add(at) = &e.kind {
                            let mut eb = b.clone();
                            let forall = e.forall.clone();
                            let vars = &a.vars;
                            let mut adds = Vec::new();
                            self.for_each_binding(&forall, vars, &mut eb, &mut |_, eb| {
                                if let Some(g) = Self::ground_atom(at, eb) {
                                    adds.push(g);
                                }
                            });
                            for g in adds {
                                self.add_reached(g, &mut changed);
                            }
                        }
                    }
                }
            }
            for (ai, preds) in reads.iter().enumerate() {
                if preds.iter().chain(&join_preds[ai]).any(|p| changed[*p]) {
                    dirty[ai] = true;
                }
            }
            if !any || !dirty.iter().any(|d| *d) {
                break;
            }
        }
        Ok(())
    }

    /// The bindings of a conjunctive schema that use at least one join
    /// tuple newer than `before` (semi-naive evaluation: for each atom k,
    /// atom k takes only new tuples, atoms before it only old ones), and,
    /// when `object_pass`, those over old tuples only that put a new object
    /// in a parameter no join atom binds.
    fn join_delta(
        &self,
        ai: usize,
        atoms: &[&Atom],
        before: &[usize],
        now: &[usize],
        object_pass: bool,
    ) -> Vec<Vec<ObjectId>> {
        let a = &self.task.actions[ai];
        let mut found = Vec::new();
        let mut b: Binding = vec![None; a.vars.len()];
        let mut used = vec![false; atoms.len()];
        for k in 0..atoms.len() {
            if before[k] >= now[k] {
                continue;
            }
            let ranges: Vec<(usize, usize)> = (0..atoms.len())
                .map(|j| match j.cmp(&k) {
                    std::cmp::Ordering::Less => (0, before[j]),
                    std::cmp::Ordering::Equal => (before[j], now[j]),
                    std::cmp::Ordering::Greater => (0, now[j]),
                })
                .collect();
            let q = JoinQuery {
                ai,
                atoms,
                ranges: &ranges,
                new_object: false,
            };
            self.join(&q, &mut used, &mut b, &mut found);
        }
        if object_pass && self.new_objects.iter().any(|n| *n) {
            let ranges: Vec<(usize, usize)> = before.iter().map(|&n| (0, n)).collect();
            let q = JoinQuery {
                ai,
                atoms,
                ranges: &ranges,
                new_object: true,
            };
            self.join(&q, &mut used, &mut b, &mut found);
        }
        found
    }

    /// Enumerates parameter bindings that satisfy the join atoms against
    /// reached (and static) atoms — atom `i` against the tuples in
    /// `ranges[i]` — then fills unbound parameters by type (when
    /// `new_object`, keeping only bindings with a new object). A join atom
    /// with a bound argument visits only the tuples the argument index
    /// lists for it, in tuple order, so the bindings come in the order a
    /// full scan would find them.
    fn join(
        &self,
        q: &JoinQuery<'_>,
        used: &mut [bool],
        b: &mut Binding,
        out: &mut Vec<Vec<ObjectId>>,
    ) {
        // Pick the unused atom with the most bound arguments, then the
        // smallest extension.
        let mut best: Option<(usize, usize, usize)> = None;
        for (i, at) in q.atoms.iter().enumerate() {
            if used[i] {
                continue;
            }
            let bound = at
                .args
                .iter()
                .filter(|t| Self::resolve(t, b).is_some())
                .count();
            let size = q.ranges[i].1 - q.ranges[i].0;
            let better = match best {
                None => true,
                Some((_, bb, bs)) => bound > bb || (bound == bb && size < bs),
            };
            if better {
                best = Some((i, bound, size));
            }
        }
        let Some((i, _, _)) = best else {
            let mut params = Vec::new();
            self.fill_params(q.ai, 0, b, &mut params);
            if q.new_object {
                params.retain(|args| {
                    args.iter()
                        .any(|o| self.new_objects.get(o.index()).copied().unwrap_or(false))
                });
            }
            out.extend(params);
            return;
        };
        used[i] = true;
        let at = q.atoms[i];
        let p = at.predicate.index();
        let (lo, hi) = q.ranges[i];
        let tuples = &self.by_pred[p];
        // The bound argument with the fewest matching tuples, if any.
        let mut narrowest: Option<&[u32]> = None;
        for (pos, t) in at.args.iter().enumerate() {
            if let Some(o) = Self::resolve(t, b) {
                let m = self.index.matching(p, pos, o, lo, hi);
                if narrowest.is_none_or(|n| m.len() < n.len()) {
                    narrowest = Some(m);
                }
            }
        }
        let mut visit = |tuple: &Vec<ObjectId>, b: &mut Binding, used: &mut [bool]| {
            let mut newly = Vec::new();
            let mut ok = true;
            for (t, &o) in at.args.iter().zip(tuple) {
                match t {
                    Term::Object(x) => {
                        if *x != o {
                            ok = false;
                            break;
                        }
                    }
                    Term::Var(v) => match b[v.index()] {
                        Some(x) if x != o => {
                            ok = false;
                            break;
                        }
                        Some(_) => {}
                        None => {
                            if !self.members[q.ai][v.index()][o.index()] {
                                ok = false;
                                break;
                            }
                            b[v.index()] = Some(o);
                            newly.push(v.index());
                        }
                    },
                }
            }
            if ok {
                self.join(q, used, b, out);
            }
            for v in newly {
                b[v] = None;
            }
        };
        match narrowest {
            Some(positions) => {
                for &k in positions {
                    visit(&tuples[k as usize], b, used);
                }
            }
            None => {
                for tuple in &tuples[lo..hi] {
                    visit(tuple, b, used);
                }
            }
        }
        used[i] = false;
    }

    fn fill_params(&self, ai: usize, k: usize, b: &mut Binding, out: &mut Vec<Vec<ObjectId>>) {
        let a = &self.task.actions[ai];
        if k == a.params.len() {
            out.push(a.params.iter().filter_map(|p| b[p.index()]).collect());
            return;
        }
        let p = a.params[k].index();
        if b[p].is_some() {
            self.fill_params(ai, k + 1, b, out);
            return;
        }
        for (o, member) in self.members[ai][p].iter().enumerate() {
            if *member {
                b[p] = Some(ObjectId(o as u32));
                self.fill_params(ai, k + 1, b, out);
            }
        }
        b[p] = None;
    }

    // ----- instantiation --------------------------------------------------

    /// Instantiates the reached bindings from `order[from..]`.
    pub(super) fn instantiate(
        &mut self,
        from: usize,
        _stats: &mut GroundStats,
    ) -> Result<(), Diagnostic> {
        for k in from..self.order.len() {
            let (ai, args) = self.order[k].clone();
            let instance = self.instantiate_one(ai, args)?;
            self.instances.push(instance);
        }
        Ok(())
    }

    /// The ground actions of schema `ai` under `args`, with what their
    /// instantiation looked up and did not find.
    pub(super) fn instantiate_one(
        &mut self,
        ai: usize,
        args: Vec<ObjectId>,
    ) -> Result<Instance, Diagnostic> {
        self.recording = true;
        self.misses.clear();
        let actions = self.ground_binding(ai, &args);
        self.recording = false;
        let mut misses = std::mem::take(&mut self.misses);
        misses.sort_by_key(|m| format!("{m:?}"));
        misses.dedup();
        Ok(Instance {
            schema: ai,
            args,
            actions: actions?,
            misses,
        })
    }

    /// Puts the instances' actions into the output task, in order.
    pub(super) fn assemble(&mut self) -> Result<(), Diagnostic> {
        let total: usize = self.instances.iter().map(|i| i.actions.len()).sum();
        if total > self.options.max_actions {
            return Err(Diagnostic::error(
                codes::E_TOO_LARGE,
                format!("grounding exceeds {} actions", self.options.max_actions),
            ));
        }
        self.out.actions = self
            .instances
            .iter()
            .flat_map(|i| i.actions.iter().cloned())
            .collect();
        Ok(())
    }

    fn ground_binding(
        &mut self,
        ai: usize,
        args: &[ObjectId],
    ) -> Result<Vec<GroundAction>, Diagnostic> {
        let task = self.task;
        let mut actions = Vec::new();
        {
            let a = &task.actions[ai];
            let mut b: Binding = vec![None; a.vars.len()];
            for (k, p) in a.params.iter().enumerate() {
                b[p.index()] = Some(args[k]);
            }
            let mut name = a.name.clone();
            for o in args {
                name.push(' ');
                name.push_str(&task.object(*o).name);
            }
            match &a.body {
                ActionBody::Instant {
                    precondition,
                    effects,
                } => {
                    let g = self.cond(precondition, &a.vars, &mut b, Mode::Exact, true);
                    let pres = self.dnf(g)?;
                    if pres.is_empty() {
                        return Ok(actions);
                    }
                    let (eff, cond_eff) = self.effects(effects, a, &mut b)?;
                    for pre in pres {
                        actions.push(GroundAction {
                            name: name.clone(),
                            duration: None,
                            start: Snap {
                                pre,
                                eff: eff.clone(),
                                cond_eff: cond_eff.clone(),
                            },
                            over_all: Condition::default(),
                            end: Snap::default(),
                            cost: 0.0,
                            artificial: false,
                        });
                    }
                }
                ActionBody::Durative(d) => {
                    let gs = self.cond(&d.at_start, &a.vars, &mut b, Mode::Exact, true);
                    let go = self.cond(&d.over_all, &a.vars, &mut b, Mode::Exact, true);
                    let ge = self.cond(&d.at_end, &a.vars, &mut b, Mode::Exact, true);
                    let (s, o, e) = (self.dnf(gs)?, self.dnf(go)?, self.dnf(ge)?);
                    if s.is_empty() || o.is_empty() || e.is_empty() {
                        return Ok(actions);
                    }
                    let duration = self.duration(&d.duration, &b);
                    let (start_eff, start_cond) = self.effects(&d.start_effects, a, &mut b)?;
                    let (end_eff, end_cond) = self.effects(&d.end_effects, a, &mut b)?;
                    for sp in &s {
                        for op in &o {
                            for ep in &e {
                                actions.push(GroundAction {
                                    name: name.clone(),
                                    duration: Some(duration.clone()),
                                    start: Snap {
                                        pre: sp.clone(),
                                        eff: start_eff.clone(),
                                        cond_eff: start_cond.clone(),
                                    },
                                    over_all: op.clone(),
                                    end: Snap {
                                        pre: ep.clone(),
                                        eff: end_eff.clone(),
                                        cond_eff: end_cond.clone(),
                                    },
                                    cost: 0.0,
                                    artificial: false,
                                });
                            }
                        }
                    }
                }
            }
        }
        Ok(actions)
    }

    fn duration(
        &mut self,
        constraints: &[pddl::DurationConstraint],
        b: &Binding,
    ) -> DurationBounds {
        let mut bounds = DurationBounds {
            min: None,
            max: None,
        };
        for c in constraints {
            let v = self.expr(&c.value, b);
            match c.op {
                CompareOp::Eq => {
                    bounds.min = Some(v.clone());
                    bounds.max = Some(v);
                }
                CompareOp::Ge | CompareOp::Gt => bounds.min = Some(v),
                CompareOp::Le | CompareOp::Lt => bounds.max = Some(v),
            }
        }
        bounds
    }

    fn effects(
        &mut self,
        effects: &[pddl::Effect],
        a: &Action,
        b: &mut Binding,
    ) -> Result<(Effect, Vec<ConditionalEffect>), Diagnostic> {
        let mut eff = Effect::default();
        let mut conditional: Vec<ConditionalEffect> = Vec::new();
        for e in effects {
            let forall = e.forall.clone();
            let mut instances: Vec<(Gf, Effect)> = Vec::new();
            self.for_each_binding(&forall, &a.vars, b, &mut |g, b| {
                let when = g.cond(&e.condition, &a.vars, b, Mode::Exact, true);
                if when == Gf::False {
                    return;
                }
                let mut one = Effect::default();
                match &e.kind {
                    EffectKind::Add(at) => {
                        if let Some(ga) = Self::ground_atom(at, b) {
                            one.add.push(g.fact(ga));
                        }
                    }
                    EffectKind::Delete(at) => {
                        if let Some(ga) = Self::ground_atom(at, b) {
                            if g.reached.contains(&ga) {
                                one.del.push(g.fact(ga));
                            } else if g.recording {
                                g.misses.push(Miss::Atom(ga));
                            }
                        }
                    }
                    EffectKind::Numeric { op, fluent, value } => {
                        let Some(args) = fluent
                            .args
                            .iter()
                            .map(|t| Self::resolve(t, b))
                            .collect::<Option<Vec<_>>>()
                        else {
                            return;
                        };
                        let id = g.fluent(GroundFluent {
                            function: fluent.function,
                            args,
                        });
                        let expr = g.expr(value, b);
                        one.num.push(NumEffect {
                            fluent: id,
                            op: update(*op),
                            expr,
                        });
                    }
                }
                if !one.is_empty() {
                    instances.push((when, one));
                }
            });
            for (when, one) in instances {
                if when == Gf::True {
                    eff.add.extend(one.add);
                    eff.del.extend(one.del);
                    eff.num.extend(one.num);
                    continue;
                }
                let alts = self.dnf(when)?;
                let numeric = !one.num.is_empty();
                for (k, w) in alts.into_iter().enumerate() {
                    if numeric && k > 0 {
                        // Two alternatives holding at once would apply a
                        // numeric update twice: keep the first only.
                        self.warn_once(
                            "a numeric conditional effect with a disjunctive condition uses only \
                             its first alternative",
                        );
                        break;
                    }
                    conditional.push(ConditionalEffect {
                        when: w,
                        effect: one.clone(),
                    });
                }
            }
        }
        eff.normalize();
        Ok((eff, conditional))
    }

    fn warn_once(&mut self, message: &str) {
        if !self.warnings.iter().any(|w| w.message == message) {
            self.warnings
                .push(Diagnostic::warning(codes::W_IGNORED, message.to_string()));
        }
    }

    // ----- init, goals, metric --------------------------------------------

    fn init_and_goals(&mut self) {
        let task = self.task;
        let mut init = Vec::new();
        for f in &task.init.facts {
            if !self.static_pred[f.predicate.index()] {
                init.push(self.fact(f.clone()));
            }
        }
        init.sort();
        self.out.init = init;
        for t in &task.init.timed {
            match &t.event {
                TimedEvent::Add(a) => {
                    let fact = self.fact(a.clone());
                    self.out.timed_literals.push(TimedLiteral {
                        time: t.time,
                        fact,
                        value: true,
                    });
                }
                TimedEvent::Delete(a) => {
                    let fact = self.fact(a.clone());
                    self.out.timed_literals.push(TimedLiteral {
                        time: t.time,
                        fact,
                        value: false,
                    });
                }
                TimedEvent::Assign(..) => self
                    .warn_once("numeric timed initial literals are not supported and were ignored"),
            }
        }
        self.out
            .timed_literals
            .sort_by(|a, b| a.time.total_cmp(&b.time));
        let vars = task.goals.vars.clone();
        let mut goal = Condition::default();
        for (k, item) in task.goals.items.iter().enumerate() {
            let mut b: Binding = vec![None; vars.len()];
            let g = self.cond(&item.condition, &vars, &mut b, Mode::Goal, true);
            let alts = self.dnf(g).unwrap_or_default();
            match item.reward {
                None => {
                    if alts.len() == 1 {
                        if let Some(d) = item.deadline {
                            for f in &alts[0].pos {
                                self.out.goal_deadlines.push(GoalDeadline {
                                    fact: *f,
                                    deadline: d,
                                });
                            }
                        }
                        merge(&mut goal, &alts[0]);
                    } else {
                        let fact = self.disjunction(&format!("goal-{k}"), &alts);
                        goal.pos.push(fact);
                        self.out.goal_disjunctions.push(alts);
                    }
                }
                Some(reward) => {
                    let name = format!("goal-{k}");
                    self.soft(name, alts, reward, item.deadline);
                }
            }
        }
        for p in &task.goals.preferences {
            let reward = task.preference_costs.get(&p.name).copied().unwrap_or(0.0);
            let forall = p.forall.clone();
            let mut b: Binding = vec![None; vars.len()];
            let mut instances = Vec::new();
            self.for_each_binding(&forall, &vars, &mut b, &mut |g, b| {
                instances.push(g.cond(&p.condition, &vars, b, Mode::Goal, true));
            });
            for gf in instances {
                let alts = self.dnf(gf).unwrap_or_default();
                self.soft(p.name.clone(), alts, reward, None);
            }
        }
        goal.normalize();
        self.out.goal = goal;
        self.out.init_values = self
            .fluent_keys
            .iter()
            .map(|k| task.init.values.get(k).copied().unwrap_or(f64::NAN))
            .collect();
    }

    /// Grounds the trajectory constraints: `forall` expanded, conjunctions
    /// split, conditions in DNF (every atom a fact, as in goals).
    fn constraints(&mut self) -> Result<(), Diagnostic> {
        let vars = self.task.constraints.vars.clone();
        for c in &self.task.constraints.items {
            let mut b: Binding = vec![None; vars.len()];
            let mut out = Vec::new();
            self.ground_constraint(c, &vars, &mut b, None, &mut out)?;
            self.out.constraints.extend(out);
        }
        Ok(())
    }

    fn ground_constraint(
        &mut self,
        c: &pddl::Constraint,
        vars: &[pddl::Variable],
        b: &mut Binding,
        preference: Option<&str>,
        out: &mut Vec<GroundConstraint>,
    ) -> Result<(), Diagnostic> {
        use pddl::Constraint as K;
        match c {
            K::And(parts) => {
                if let Some(name) = preference {
                    // One preference over all the parts together.
                    let mut inner = Vec::new();
                    for p in parts {
                        self.ground_constraint(p, vars, b, Some(name), &mut inner)?;
                    }
                    out.push(GroundConstraint {
                        preference: Some(name.to_string()),
                        parts: inner.into_iter().flat_map(|g| g.parts).collect(),
                    });
                    return Ok(());
                }
                for p in parts {
                    self.ground_constraint(p, vars, b, None, out)?;
                }
            }
            K::Forall(qs, body) => {
                let mut bindings = Vec::new();
                self.for_each_binding(qs, vars, b, &mut |_, b| bindings.push(b.clone()));
                let mut inner = Vec::new();
                for mut nb in bindings {
                    self.ground_constraint(body, vars, &mut nb, preference, &mut inner)?;
                }
                match preference {
                    // A preference over a `forall` is one preference.
                    Some(name) => out.push(GroundConstraint {
                        preference: Some(name.to_string()),
                        parts: inner.into_iter().flat_map(|g| g.parts).collect(),
                    }),
                    None => out.extend(inner),
                }
            }
            K::Preference(name, body) => {
                self.ground_constraint(body, vars, b, Some(name), out)?;
            }
            K::Modal(m) => {
                let mut formulas = Vec::new();
                for cond in m.conditions() {
                    let g = self.cond(cond, vars, b, Mode::Goal, true);
                    formulas.push(Formula {
                        alternatives: self.dnf(g)?,
                    });
                }
                let mut it = formulas.into_iter();
                if let Some(modal) = m.map(|_| it.next()) {
                    out.push(GroundConstraint {
                        preference: preference.map(str::to_string),
                        parts: vec![modal],
                    });
                }
            }
        }
        Ok(())
    }

    /// An artificial fact made true by one artificial action per
    /// alternative (how the search reaches a disjunctive goal).
    fn disjunction(&mut self, name: &str, alts: &[Condition]) -> FactId {
        let fact = self.artificial_fact(format!("({name}-reached)"));
        self.out
            .actions
            .extend(GroundAction::reaching(name, fact, alts));
        fact
    }

    fn soft(&mut self, name: String, alts: Vec<Condition>, reward: f64, deadline: Option<f64>) {
        let index = self.out.soft_goals.len();
        let (condition, alternatives) = match alts.len() {
            1 => (alts.into_iter().next().unwrap_or_default(), Vec::new()),
            0 => {
                let never = self.artificial_fact(format!("({name}-{index}-impossible)"));
                (
                    Condition {
                        pos: vec![never],
                        ..Condition::default()
                    },
                    Vec::new(),
                )
            }
            _ => {
                let fact = self.disjunction(&format!("{name}-{index}"), &alts);
                (
                    Condition {
                        pos: vec![fact],
                        ..Condition::default()
                    },
                    alts,
                )
            }
        };
        self.out.soft_goals.push(SoftGoal {
            name,
            condition,
            alternatives,
            reward,
            deadline,
        });
    }

    fn metric(&mut self) {
        let Some(m) = &self.task.metric else { return };
        let expr = self.metric_expr(&m.expr);
        self.out.metric = Some(Metric {
            minimize: !m.maximize,
            expr,
        });
    }

    fn metric_expr(&mut self, e: &Expr) -> MetricExpr {
        let bx = Box::new;
        match e {
            Expr::Number(n) => MetricExpr::Const(*n),
            Expr::TotalTime => MetricExpr::TotalTime,
            Expr::Duration => MetricExpr::Const(0.0),
            Expr::IsViolated(name) => {
                let ids: Vec<usize> = (0..self.out.soft_goals.len())
                    .filter(|&i| self.out.soft_goals[i].name.eq_ignore_ascii_case(name))
                    .collect();
                balanced_sum(ids.into_iter().map(MetricExpr::Violated).collect())
            }
            Expr::Fluent(_) => match self.expr(e, &Vec::new()) {
                NumExpr::Fluent(f) => MetricExpr::Fluent(f),
                NumExpr::Const(c) => MetricExpr::Const(if c.is_nan() { 0.0 } else { c }),
                _ => MetricExpr::Const(0.0),
            },
            Expr::Neg(x) => MetricExpr::Sub(bx(MetricExpr::Const(0.0)), bx(self.metric_expr(x))),
            Expr::Op(op, x, y) => {
                let (x, y) = (bx(self.metric_expr(x)), bx(self.metric_expr(y)));
                match op {
                    BinOp::Add => MetricExpr::Add(x, y),
                    BinOp::Sub => MetricExpr::Sub(x, y),
                    BinOp::Mul => MetricExpr::Mul(x, y),
                    BinOp::Div => MetricExpr::Div(x, y),
                }
            }
        }
    }

    /// Sets each action's cost: how much its constant fluent updates raise
    /// the metric (made "lower is better"), by the metric's linear
    /// coefficients.
    fn set_costs(&mut self) {
        let Some(m) = &self.out.metric else { return };
        let sign = if m.minimize { 1.0 } else { -1.0 };
        let coeffs: Vec<f64> = (0..self.fluent_keys.len())
            .map(|f| sign * linear_coefficient(&m.expr, FluentId(f as u32)))
            .collect();
        // A metric charging time charges each action its duration (an
        // overestimate for actions that run in parallel).
        let per_second = sign * time_coefficient(&m.expr);
        for a in &mut self.out.actions {
            let mut cost = match a
                .duration
                .as_ref()
                .and_then(|d| d.min.as_ref())
                .and_then(NumExpr::as_const)
            {
                Some(d) if per_second > 0.0 => per_second * d,
                _ => 0.0,
            };
            for e in a.start.eff.num.iter().chain(&a.end.eff.num) {
                let c = coeffs.get(e.fluent.0 as usize).copied().unwrap_or(0.0);
                if let Some(k) = e.expr.as_const() {
                    match e.op {
                        UpdateOp::Increase => cost += c * k,
                        UpdateOp::Decrease => cost -= c * k,
                        _ => {}
                    }
                }
            }
            a.cost = cost;
        }
    }
}

/// The sum of `terms` as a balanced tree: a preference under `forall` has
/// one soft goal per binding (thousands of them), and a chain that
/// long would overflow the stack of every recursive walk of the metric.
fn balanced_sum(mut terms: Vec<MetricExpr>) -> MetricExpr {
    match terms.len() {
        0 => MetricExpr::Const(0.0),
        1 => terms.pop().unwrap_or(MetricExpr::Const(0.0)),
        n => {
            let right = terms.split_off(n / 2);
            MetricExpr::Add(Box::new(balanced_sum(terms)), Box::new(balanced_sum(right)))
        }
    }
}

/// The conditions of a schema (precondition, or at start, over all, at end).
pub(super) fn schema_conditions(a: &Action) -> Vec<&pddl::Condition> {
    match &a.body {
        ActionBody::Instant { precondition, .. } => vec![precondition],
        ActionBody::Durative(d) => vec![&d.at_start, &d.over_all, &d.at_end],
    }
}

/// Whether a schema's conditions are conjunctions of literals, equalities
/// and comparisons: then whether a binding passes the relaxed check
/// depends only on its join atoms and static parts, so a later join need
/// only look at new tuples (semi-naive evaluation).
fn conjunctive_schema(a: &Action) -> bool {
    fn literal(c: &pddl::Condition) -> bool {
        use pddl::Condition as C;
        match c {
            C::True | C::Atom(_) | C::Equal(..) | C::Compare(..) | C::Preference(..) => true,
            C::Not(inner) => matches!(**inner, C::Atom(_) | C::Equal(..)),
            C::And(parts) => parts.iter().all(literal),
            C::Timed(_, inner) => literal(inner),
            C::Or(_) | C::Imply(..) | C::Forall(..) | C::Exists(..) => false,
        }
    }
    schema_conditions(a).into_iter().all(literal)
}

fn merge(into: &mut Condition, c: &Condition) {
    into.pos.extend(&c.pos);
    into.neg.extend(&c.neg);
    into.num.extend(c.num.iter().cloned());
}

fn predicates_in(c: &pddl::Condition, out: &mut Vec<usize>) {
    use pddl::Condition as C;
    match c {
        C::Atom(a) => out.push(a.predicate.index()),
        C::Not(x) | C::Forall(_, x) | C::Exists(_, x) | C::Preference(_, x) | C::Timed(_, x) => {
            predicates_in(x, out)
        }
        C::And(xs) | C::Or(xs) => xs.iter().for_each(|x| predicates_in(x, out)),
        C::Imply(x, y) => {
            predicates_in(x, out);
            predicates_in(y, out);
        }
        C::True | C::Equal(..) | C::Compare(..) => {}
    }
}

fn linear_coefficient(e: &MetricExpr, f: FluentId) -> f64 {
    match e {
        MetricExpr::Fluent(g) if *g == f => 1.0,
        MetricExpr::Add(a, b) => linear_coefficient(a, f) + linear_coefficient(b, f),
        MetricExpr::Sub(a, b) => linear_coefficient(a, f) - linear_coefficient(b, f),
        MetricExpr::Mul(a, b) => match (a.as_ref(), b.as_ref()) {
            (MetricExpr::Const(c), x) | (x, MetricExpr::Const(c)) => c * linear_coefficient(x, f),
            _ => 0.0,
        },
        MetricExpr::Div(a, b) => match b.as_ref() {
            MetricExpr::Const(c) if *c != 0.0 => linear_coefficient(a, f) / c,
            _ => 0.0,
        },
        _ => 0.0,
    }
}

fn time_coefficient(e: &MetricExpr) -> f64 {
    match e {
        MetricExpr::TotalTime => 1.0,
        MetricExpr::Add(a, b) => time_coefficient(a) + time_coefficient(b),
        MetricExpr::Sub(a, b) => time_coefficient(a) - time_coefficient(b),
        MetricExpr::Mul(a, b) => match (a.as_ref(), b.as_ref()) {
            (MetricExpr::Const(c), x) | (x, MetricExpr::Const(c)) => c * time_coefficient(x),
            _ => 0.0,
        },
        MetricExpr::Div(a, b) => match b.as_ref() {
            MetricExpr::Const(c) if *c != 0.0 => time_coefficient(a) / c,
            _ => 0.0,
        },
        _ => 0.0,
    }
}

fn compare(op: CompareOp) -> Cmp {
    match op {
        CompareOp::Eq => Cmp::Eq,
        CompareOp::Lt => Cmp::Lt,
        CompareOp::Le => Cmp::Le,
        CompareOp::Gt => Cmp::Gt,
        CompareOp::Ge => Cmp::Ge,
    }
}

/// The comparison as a literal.
fn num_lit(c: NumCond) -> Gf {
    Gf::Lit(GroundLit::Num(c))
}

fn negate_num(c: NumCond) -> Gf {
    let flip = |cmp| NumCond {
        cmp,
        lhs: c.lhs.clone(),
        rhs: c.rhs.clone(),
    };
    match c.cmp {
        Cmp::Lt => num_lit(flip(Cmp::Ge)),
        Cmp::Le => num_lit(flip(Cmp::Gt)),
        Cmp::Gt => num_lit(flip(Cmp::Le)),
        Cmp::Ge => num_lit(flip(Cmp::Lt)),
        Cmp::Eq => Gf::or(vec![num_lit(flip(Cmp::Lt)), num_lit(flip(Cmp::Gt))]),
    }
}

fn update(op: AssignOp) -> UpdateOp {
    match op {
        AssignOp::Assign => UpdateOp::Assign,
        AssignOp::Increase => UpdateOp::Increase,
        AssignOp::Decrease => UpdateOp::Decrease,
        AssignOp::ScaleUp => UpdateOp::ScaleUp,
        AssignOp::ScaleDown => UpdateOp::ScaleDown,
    }
}

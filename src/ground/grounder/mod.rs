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

mod extend;
mod formula;
mod goals;
mod instantiate;
mod keep;
mod reach;
mod schema;

pub use extend::{Fallback, Reusable, extend};
pub use keep::NotKept;

use super::nnf::{GroundLit, Nnf};
use super::task::{FactId, FluentId, GroundAction, GroundFact, GroundTask};
use crate::diag::Diagnostic;
use crate::pddl::{Atom, EffectKind, GroundAtom, GroundFluent, ObjectId, Task, Term, TimedEvent};
use rustc_hash::{FxHashMap, FxHashSet};
use schema::effects_of;
use std::sync::Arc;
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
    /// ([`extend`]).
    pub incremental: bool,
    /// Why [`extend`] grounded from scratch instead.
    pub fallback: Option<Fallback>,
    /// Whether [`extend`] kept the previous ground task (minus retired
    /// actions, with a new initial state and goals).
    pub kept: bool,
    /// Why [`extend`] could not keep the previous ground task.
    pub not_kept: Option<NotKept>,
    /// Actions of the previous ground task dropped when it was kept (over
    /// removed objects, or needing a removed static fact).
    pub actions_retired: usize,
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

/// What a task's static parts say: predicates and functions no effect
/// (and no timed literal) changes, and their values from `:init`, which
/// the grounder compiles away.
#[derive(Clone, Debug)]
struct Statics {
    /// Per predicate: whether it is static.
    pred: Vec<bool>,
    /// Per function: whether it is static.
    func: Vec<bool>,
    /// The static atoms that hold.
    atoms: FxHashSet<GroundAtom>,
    /// The static functions' values.
    values: FxHashMap<GroundFluent, f64>,
}

impl Statics {
    fn of(task: &Task) -> Statics {
        let mut pred = vec![true; task.predicates.len()];
        let mut func = vec![true; task.functions.len()];
        for a in &task.actions {
            for e in effects_of(a) {
                match &e.kind {
                    EffectKind::Add(at) | EffectKind::Delete(at) => {
                        pred[at.predicate.index()] = false
                    }
                    EffectKind::Numeric { fluent, .. } => func[fluent.function.index()] = false,
                }
            }
        }
        for t in &task.init.timed {
            match &t.event {
                TimedEvent::Add(a) | TimedEvent::Delete(a) => pred[a.predicate.index()] = false,
                TimedEvent::Assign(f, _) => func[f.function.index()] = false,
            }
        }
        let atoms = task
            .init
            .facts
            .iter()
            .filter(|f| pred[f.predicate.index()])
            .cloned()
            .collect();
        let values = task
            .init
            .values
            .iter()
            .filter(|(k, _)| func[k.function.index()])
            .map(|(k, v)| (k.clone(), *v))
            .collect();
        Statics {
            pred,
            func,
            atoms,
            values,
        }
    }
}

/// What the relaxed fixpoint and instantiation have built, owned: the
/// state [`Reusable`] keeps and [`extend`] continues from.
#[derive(Clone, Debug, Default)]
struct Fixpoint {
    /// Changing atoms reached (static atoms excluded).
    reached: FxHashSet<GroundAtom>,
    /// Per predicate: the argument tuples of its reached (or static)
    /// atoms, in the order they were reached.
    by_pred: Vec<Vec<Vec<ObjectId>>>,
    /// Fact ids of the atoms that became facts.
    facts: FxHashMap<GroundAtom, FactId>,
    /// The facts by id (artificial facts included; an atom is `None` for
    /// those and for facts over an object that left).
    fact_table: Vec<GroundFact>,
    /// Fluent ids of the changing fluents.
    fluents: FxHashMap<GroundFluent, FluentId>,
    /// Changing fluents by id.
    fluent_keys: Vec<GroundFluent>,
    /// Warnings of the grounding so far.
    warnings: Vec<Diagnostic>,
    /// Bindings the fixpoint reached, in the order it reached them.
    order: Vec<(usize, Vec<ObjectId>)>,
    /// The same bindings, for membership.
    seen: FxHashSet<(usize, Vec<ObjectId>)>,
    /// Per schema: the length of each join atom's tuple list when the
    /// schema was last joined (`None`: never joined). A later join of a
    /// conjunctive schema only enumerates bindings using a newer tuple.
    joined: Vec<Option<Vec<usize>>>,
    /// The instantiated bindings, in `order`'s order.
    instances: Vec<Instance>,
    /// Facts in `fact_table` over objects that left (extensions only).
    stale_facts: usize,
}

impl Fixpoint {
    /// The starting point for `task`: its initial atoms reached (timed
    /// additions too), static atoms joinable like reached ones.
    fn initial(task: &Task, statics: &Statics) -> Fixpoint {
        let mut reached = FxHashSet::default();
        let mut by_pred = vec![Vec::new(); task.predicates.len()];
        for f in &task.init.facts {
            if !statics.pred[f.predicate.index()] && reached.insert(f.clone()) {
                by_pred[f.predicate.index()].push(f.args.clone());
            }
        }
        for f in &task.init.facts {
            if statics.pred[f.predicate.index()] {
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
        Fixpoint {
            reached,
            by_pred,
            joined: vec![None; task.actions.len()],
            ..Fixpoint::default()
        }
    }
}

/// The grounder at work on one task: its static parts, the fixpoint so
/// far, the output being assembled and the scratch state of joins and
/// instantiation.
struct Grounder<'t> {
    task: &'t Task,
    options: GroundOptions,
    statics: Statics,
    fix: Fixpoint,
    out: GroundTask,
    /// Objects added since the previous grounding (by id; empty when
    /// grounding cold): a conjunctive schema's first join after an
    /// extension also tries them in parameters no join atom binds.
    new_objects: Vec<bool>,
    /// Per schema: whether that object pass is still due.
    object_pass: Vec<bool>,
    /// Argument index over `fix.by_pred`, synced before each join.
    index: super::tuples::ArgIndex,
    /// Per schema and variable: whether each object has its type.
    members: Vec<Vec<Vec<bool>>>,
    /// Whether instantiation records its misses.
    recording: bool,
    misses: Vec<Miss>,
}

/// Something instantiation looked up and did not find: an atom that was
/// neither reached nor statically true, or a missing static value. An
/// instantiation stays valid while all of its misses stay missing.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Miss {
    Atom(GroundAtom),
    Value(GroundFluent),
}

/// One reached binding with its ground actions (before relevance).
#[derive(Clone, Debug)]
struct Instance {
    schema: usize,
    args: Vec<ObjectId>,
    actions: Vec<GroundAction>,
    misses: Vec<Miss>,
}

/// Grounds `task`. Returns the ground task, its statistics and warnings,
/// or an error diagnostic when the task uses something the grounder does
/// not support or is too large.
pub fn ground(
    task: &Task,
    options: &GroundOptions,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>), Diagnostic> {
    check_supported(task)?;
    let g = Grounder::new(task, *options);
    let (out, stats, warnings, _) = run(g, GroundStats::default(), |g, stats| {
        g.instantiate(0, stats)
    })?;
    Ok((out, stats, warnings))
}

/// [`ground`], also returning the grounder's state after instantiation
/// ([`Reusable`]), from which [`extend`] continues.
pub fn ground_keeping(
    task: &Task,
    options: &GroundOptions,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>, Reusable), Diagnostic> {
    check_supported(task)?;
    let g = Grounder::new(task, *options);
    run(g, GroundStats::default(), |g, stats| {
        g.instantiate(0, stats)
    })
    .map(with_output)
}

/// A grounding's result with its ground task also kept in its state, for
/// [`extend`] to keep ([`keep`]).
fn with_output(grounded: Grounded) -> Grounded {
    let (out, stats, warnings, reusable) = grounded;
    let out = Arc::new(out);
    let reusable = reusable.with_output(Arc::clone(&out));
    ((*out).clone(), stats, warnings, reusable)
}

/// What a grounding that keeps its state returns.
type Grounded = (GroundTask, GroundStats, Vec<Diagnostic>, Reusable);

fn check_supported(task: &Task) -> Result<(), Diagnostic> {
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
fn run(
    mut g: Grounder<'_>,
    mut stats: GroundStats,
    instantiate: impl FnOnce(&mut Grounder<'_>, &mut GroundStats) -> Result<(), Diagnostic>,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>, Reusable), Diagnostic> {
    let started = Instant::now();
    let task = g.task;
    stats.schemas = task.actions.len();
    stats.static_predicates = (0..task.predicates.len())
        .filter(|&p| g.statics.pred[p])
        .map(|p| task.predicates[p].name.clone())
        .collect();
    stats.static_functions = (0..task.functions.len())
        .filter(|&f| g.statics.func[f])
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
    stats.reachable_atoms = g.fix.reached.len();
    lap("reachability", &mut stats);
    instantiate(&mut g, &mut stats)?;
    g.assemble()?;
    let kept_facts = g.fix.fact_table.len();
    let kept_fluents = g.fix.fluent_keys.len();
    let kept_warnings = g.fix.warnings.len();
    lap("instantiation", &mut stats);
    g.init_and_goals()?;
    g.constraints()?;
    g.metric();
    g.set_costs();
    lap("goals and metric", &mut stats);

    let mut out = std::mem::take(&mut g.out);
    out.facts = g.fix.fact_table.clone();
    out.fluents = g
        .fix
        .fluent_keys
        .iter()
        .map(|k| show_fluent(task, k))
        .collect();
    let warnings = g.fix.warnings.clone();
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
    g.fix.fact_table.truncate(kept_facts);
    g.fix.facts.retain(|_, id| (id.0 as usize) < kept_facts);
    g.fix.fluent_keys.truncate(kept_fluents);
    g.fix.fluents.retain(|_, id| (id.0 as usize) < kept_fluents);
    g.fix.warnings.truncate(kept_warnings);
    let reusable = Reusable::keep(g);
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

/// A binding of a schema's variables (parameters and quantified ones).
type Binding = Vec<Option<ObjectId>>;

impl<'t> Grounder<'t> {
    fn new(task: &'t Task, options: GroundOptions) -> Grounder<'t> {
        let statics = Statics::of(task);
        let fix = Fixpoint::initial(task, &statics);
        Grounder {
            task,
            options,
            statics,
            fix,
            out: GroundTask {
                domain: task.domain_name.clone(),
                problem: task.problem_name.clone(),
                ..GroundTask::default()
            },
            new_objects: Vec::new(),
            object_pass: vec![false; task.actions.len()],
            index: super::tuples::ArgIndex::default(),
            members: super::tuples::type_members(task),
            recording: false,
            misses: Vec::new(),
        }
    }

    fn fact(&mut self, a: GroundAtom) -> FactId {
        if let Some(&id) = self.fix.facts.get(&a) {
            return id;
        }
        let id = FactId(self.fix.fact_table.len() as u32);
        self.fix.fact_table.push(GroundFact {
            name: show_atom(self.task, &a),
            atom: Some(a.clone()),
        });
        self.fix.facts.insert(a, id);
        id
    }

    fn artificial_fact(&mut self, name: String) -> FactId {
        let id = FactId(self.fix.fact_table.len() as u32);
        self.fix.fact_table.push(GroundFact::named(name));
        self.out.artificial_facts.push(id);
        id
    }

    fn fluent(&mut self, f: GroundFluent) -> FluentId {
        if let Some(&id) = self.fix.fluents.get(&f) {
            return id;
        }
        let id = FluentId(self.fix.fluent_keys.len() as u32);
        self.fix.fluent_keys.push(f.clone());
        self.fix.fluents.insert(f, id);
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
}

#[cfg(test)]
mod keep_tests;
#[cfg(test)]
mod tests;

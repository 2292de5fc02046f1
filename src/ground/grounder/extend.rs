//! Incremental grounding: continue the relaxed fixpoint of a previous
//! grounding instead of starting again.
//!
//! Adding objects and facts only grows the relaxed-reachable set (for
//! conditions whose truth can only grow with it), so the previous reached
//! atoms, reached bindings and their instantiations stay valid: the
//! fixpoint continues from them, and conjunctive schemas only join
//! bindings that use a new tuple or a new object (semi-naive evaluation).
//! A carried-over binding is instantiated again only when something its
//! instantiation looked up and did not find (an unreached atom, a false
//! static atom, a missing static value) is now there, or when it
//! quantifies over a type whose objects changed. Goals, the metric,
//! relevance and mutexes are computed afresh, so goals may change freely.
//!
//! Quantified conditions over new objects are extended, not refused: an
//! `exists` only gains disjuncts, and a `forall` whose body the relaxation
//! always allows (negated fluent atoms: the ADL pickup's "holds nothing")
//! only gains conjuncts that hold; the schemas that quantify over a type
//! with a new or departed object are instantiated again, so their exact
//! conditions cover the new object.
//!
//! When the new task is not such an extension — another domain, a static
//! fact or value removed or changed, a negated static condition or a
//! universally quantified condition that new facts or objects could make
//! false, timed literals — [`extend`] grounds from scratch and says why
//! ([`GroundStats::fallback`]).
//!
//! Two kinds of change are accepted as sound over-approximations rather
//! than refused ([`GroundStats::over_approximate`]): facts of the previous
//! initial state that no longer hold (the robot moved), and removed
//! objects (a runtime object that left; everything over it is dropped).
//! The reached set may then hold atoms no longer reachable: the ground
//! task has more actions than a cold grounding would keep before the mutex
//! analysis (which reasons from the real initial state) prunes them, never
//! fewer, so every plan of the cold task is a plan of the extended one.

use super::keep::NotKept;
use super::schema::{effects_of, join_atoms, schema_conditions};
use super::{
    Fixpoint, GroundOptions, GroundStats, Grounder, Miss, check_supported, ground_keeping, run,
};
use crate::diag::Diagnostic;
use crate::ground::GroundTask;
use crate::pddl::{self, GroundAtom, GroundFluent, ObjectId, Task, TypeId};
use rustc_hash::FxHashSet;
use std::fmt;
use std::sync::Arc;

/// A grounder's state right after instantiation, kept so that a later
/// grounding of an extended task can continue from it ([`extend`]).
#[derive(Clone, Debug)]
pub struct Reusable {
    /// The task the state was grounded from.
    task: Task,
    /// Its static atoms.
    static_atoms: FxHashSet<GroundAtom>,
    /// The fixpoint and instantiations (without `seen`, which an
    /// extension rebuilds from `order`).
    fix: Fixpoint,
    /// The ground task it gave, which a task that only removes can keep
    /// ([`super::keep`]); `None` until [`ground_keeping`] sets it.
    output: Option<Arc<GroundTask>>,
}

/// Why [`extend`] grounded from scratch instead of continuing the previous
/// grounding: the new task is not an extension of the old one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Fallback {
    /// Predicates, functions or action schemas differ.
    DomainChanged,
    /// Either task has timed initial literals.
    TimedLiterals,
    /// A type of the old task is not in the new one.
    TypeRemoved(String),
    /// A type has another parent.
    TypeReparented(String),
    /// An object kept its name but not its types.
    ObjectRetyped(String),
    /// A static atom over surviving objects no longer holds.
    StaticFactRemoved,
    /// A new static atom could falsify a negated static condition.
    StaticFactFalsifiesNegation,
    /// A static value of surviving objects was removed or changed.
    StaticValueChanged,
    /// A static value was added for objects the old task had.
    StaticValueAdded,
    /// A universally quantified condition that new objects could make
    /// false ranges over a new object.
    QuantifierOverNewObject,
    /// A changing numeric fluent is over an object that left.
    FluentOfRemovedObject,
    /// Too many facts of objects that left: regrounding compacts the
    /// fact table.
    TooManyStaleFacts,
}

impl fmt::Display for Fallback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fallback::DomainChanged => f.write_str("the domain changed"),
            Fallback::TimedLiterals => f.write_str("timed initial literals"),
            Fallback::TypeRemoved(t) => write!(f, "type `{t}` was removed"),
            Fallback::TypeReparented(t) => write!(f, "type `{t}` has a new parent"),
            Fallback::ObjectRetyped(o) => write!(f, "object `{o}` changed its type"),
            Fallback::StaticFactRemoved => f.write_str("a static fact was removed"),
            Fallback::StaticFactFalsifiesNegation => {
                f.write_str("a new static fact could falsify a negated static condition")
            }
            Fallback::StaticValueChanged => f.write_str("a static value was removed or changed"),
            Fallback::StaticValueAdded => f.write_str("a static value was added for known objects"),
            Fallback::QuantifierOverNewObject => {
                f.write_str("a universally quantified condition ranges over a new object")
            }
            Fallback::FluentOfRemovedObject => f.write_str("a numeric fluent of a removed object"),
            Fallback::TooManyStaleFacts => {
                f.write_str("too many facts of removed objects (compacting)")
            }
        }
    }
}

impl serde::Serialize for Fallback {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl Reusable {
    /// The state of `g` after instantiation.
    pub(super) fn keep(g: Grounder<'_>) -> Reusable {
        let mut fix = g.fix;
        fix.seen = FxHashSet::default();
        Reusable {
            task: g.task.clone(),
            static_atoms: g.statics.atoms,
            fix,
            output: None,
        }
    }

    /// Keeps `output`, the ground task this state gave, for
    /// [`super::keep`].
    pub(super) fn with_output(mut self, output: Arc<GroundTask>) -> Reusable {
        self.output = Some(output);
        self
    }

    /// Reached bindings (one per ground action before DNF splitting).
    pub fn bindings(&self) -> usize {
        self.fix.order.len()
    }
}

/// Share of the fact table that may be stale before an extension grounds
/// from scratch instead (the table only grows across extensions)…
const MAX_STALE_SHARE: f64 = 0.25;

/// …once more than this many facts are stale.
const MIN_STALE_COMPACT: usize = 256;

/// Grounds `task` from `previous`, the cheapest way that is sound: keeping
/// `previous`'s ground task when `task` only removes ([`super::keep`]),
/// else continuing its fixpoint when `task` extends the task `previous`
/// was made from (see the module docs), else from scratch. Why it did not
/// keep is [`GroundStats::not_kept`], why it grounded from scratch
/// [`GroundStats::fallback`]; a kept task returns `previous` itself, so
/// the next call compares with the last grounding that ran. The result equals
/// [`super::ground`]'s up to the order of actions and fact ids when `task`
/// only adds objects and facts.
pub fn extend(
    previous: Reusable,
    task: &Task,
    options: &GroundOptions,
) -> Result<(GroundTask, GroundStats, Vec<Diagnostic>, Reusable), Diagnostic> {
    check_supported(task)?;
    let map = match extension_map(&previous, task) {
        Ok(map) => map,
        Err(reason) => {
            let (out, mut stats, warnings, reusable) = ground_keeping(task, options)?;
            stats.fallback = Some(reason);
            return Ok((out, stats, warnings, reusable));
        }
    };
    let started = std::time::Instant::now();
    let kept = match &previous.output {
        Some(output) => {
            super::keep::keep(&previous.task, &previous.static_atoms, output, task, &map)
        }
        None => Err(NotKept::NoPreviousTask),
    };
    let not_kept = match kept {
        Ok((out, retired)) => {
            let stats = GroundStats {
                incremental: true,
                kept: true,
                actions_retired: retired,
                over_approximate: true,
                schemas: task.actions.len(),
                actions: out.actions.len(),
                facts: out.facts.len(),
                fluents: out.fluents.len(),
                phases: vec![("total".into(), started.elapsed().as_secs_f64())],
                ..GroundStats::default()
            };
            let warnings = previous.fix.warnings.clone();
            return Ok((out, stats, warnings, previous));
        }
        Err(reason) => reason,
    };
    let mut g = Grounder::new(task, *options);
    let mut stats = GroundStats {
        incremental: true,
        not_kept: Some(not_kept),
        ..GroundStats::default()
    };
    if let Err(reason) = carry_over(previous, &map, &mut g, &mut stats) {
        let (out, mut stats, warnings, reusable) = ground_keeping(task, options)?;
        stats.fallback = Some(reason);
        stats.not_kept = Some(not_kept);
        return Ok((out, stats, warnings, reusable));
    }
    let requantify = requantified_schemas(task, &g.new_objects, map.removed);
    run(g, stats, move |g, stats| {
        let carried = g.fix.instances.len();
        for k in 0..carried {
            let stale = requantify[g.fix.instances[k].schema]
                || g.fix.instances[k].misses.iter().any(|m| found_now(g, m));
            if stale {
                let (schema, args) = (g.fix.instances[k].schema, g.fix.instances[k].args.clone());
                g.fix.instances[k] = g.instantiate_one(schema, args)?;
                stats.reinstantiated += 1;
            }
        }
        stats.bindings_reused = carried;
        g.instantiate(carried, stats)
    })
    .map(super::with_output)
}

/// Whether what an instantiation missed is there now.
fn found_now(g: &Grounder<'_>, m: &Miss) -> bool {
    match m {
        Miss::Atom(a) => g.fix.reached.contains(a) || g.statics.atoms.contains(a),
        Miss::Value(k) => g.statics.values.contains_key(k),
    }
}

/// Old object ids → new ones (`None`: the object left).
pub(super) struct ObjectMap {
    pub(super) to_new: Vec<Option<ObjectId>>,
    pub(super) removed: bool,
    /// Every object kept its id and none was added.
    pub(super) identity: bool,
}

impl ObjectMap {
    pub(super) fn atom(&self, a: &GroundAtom) -> Option<GroundAtom> {
        Some(GroundAtom {
            predicate: a.predicate,
            args: self.args(&a.args)?,
        })
    }

    pub(super) fn fluent(&self, f: &GroundFluent) -> Option<GroundFluent> {
        Some(GroundFluent {
            function: f.function,
            args: self.args(&f.args)?,
        })
    }

    pub(super) fn args(&self, args: &[ObjectId]) -> Option<Vec<ObjectId>> {
        args.iter()
            .map(|o| self.to_new.get(o.index()).copied().flatten())
            .collect()
    }
}

/// Checks that `task` extends `previous.task` (module docs) and maps the
/// old objects to the new ids.
fn extension_map(previous: &Reusable, task: &Task) -> Result<ObjectMap, Fallback> {
    let old = &previous.task;
    if old.domain_name != task.domain_name
        || old.predicates != task.predicates
        || old.functions != task.functions
        || old.actions != task.actions
    {
        return Err(Fallback::DomainChanged);
    }
    if !old.init.timed.is_empty() || !task.init.timed.is_empty() {
        return Err(Fallback::TimedLiterals);
    }
    let type_name = |t: &Task, id: TypeId| t.types.get(id.index()).map(|d| d.name.clone());
    for d in &old.types {
        let Some(new) = task.type_id(&d.name) else {
            return Err(Fallback::TypeRemoved(d.name.clone()));
        };
        let parent =
            |t: &Task, id: TypeId| t.types[id.index()].parent.and_then(|p| type_name(t, p));
        let old_id = old.type_id(&d.name).unwrap_or(new);
        if parent(old, old_id) != parent(task, new) {
            return Err(Fallback::TypeReparented(d.name.clone()));
        }
    }
    let mut to_new = Vec::with_capacity(old.objects.len());
    let mut removed = false;
    for o in &old.objects {
        match task.object_id(&o.name) {
            Some(id) => {
                let names = |t: &Task, ts: &[TypeId]| {
                    let mut v: Vec<Option<String>> = ts.iter().map(|x| type_name(t, *x)).collect();
                    v.sort();
                    v
                };
                if names(old, &o.types) != names(task, &task.object(id).types) {
                    return Err(Fallback::ObjectRetyped(o.name.clone()));
                }
                to_new.push(Some(id));
            }
            None => {
                removed = true;
                to_new.push(None);
            }
        }
    }
    let identity = to_new.len() == task.objects.len()
        && to_new
            .iter()
            .enumerate()
            .all(|(i, o)| *o == Some(ObjectId(i as u32)));
    Ok(ObjectMap {
        to_new,
        removed,
        identity,
    })
}

/// Moves `previous`'s state into `g` (set up for the new task), checking
/// what the extension must not change.
fn carry_over(
    previous: Reusable,
    map: &ObjectMap,
    g: &mut Grounder<'_>,
    stats: &mut GroundStats,
) -> Result<(), Fallback> {
    let task = g.task;
    let mut known = vec![false; task.objects.len()];
    for id in map.to_new.iter().flatten() {
        known[id.index()] = true;
    }
    g.new_objects = known.iter().map(|k| !k).collect();
    let any_new = g.new_objects.iter().any(|n| *n);

    // Static atoms and values: the old ones over surviving objects must
    // stay, and new ones must not falsify a negated static condition.
    let old_static: FxHashSet<GroundAtom> = previous
        .static_atoms
        .iter()
        .filter_map(|a| map.atom(a))
        .collect();
    if !old_static.iter().all(|a| g.statics.atoms.contains(a)) {
        return Err(Fallback::StaticFactRemoved);
    }
    let negated = negated_static_predicates(task, &g.statics.pred);
    if g.statics
        .atoms
        .iter()
        .any(|a| negated[a.predicate.index()] && !old_static.contains(a))
    {
        return Err(Fallback::StaticFactFalsifiesNegation);
    }
    let old_task = &previous.task;
    for (k, v) in &old_task.init.values {
        if !g.statics.func[k.function.index()] {
            continue;
        }
        if let Some(nk) = map.fluent(k)
            && g.statics
                .values
                .get(&nk)
                .is_none_or(|n| n.to_bits() != v.to_bits())
        {
            return Err(Fallback::StaticValueChanged);
        }
    }
    let old_keys: FxHashSet<GroundFluent> = old_task
        .init
        .values
        .keys()
        .filter(|k| g.statics.func[k.function.index()])
        .filter_map(|k| map.fluent(k))
        .collect();
    for k in g.statics.values.keys() {
        let over_old = k.args.iter().all(|o| known[o.index()]);
        if over_old && !old_keys.contains(k) {
            return Err(Fallback::StaticValueAdded);
        }
    }
    if any_new
        && shrinking_quantifier_types(task, &g.statics.pred)
            .iter()
            .any(|types| {
                (0..task.objects.len())
                    .filter(|o| g.new_objects[*o])
                    .any(|o| task.object_has_type(ObjectId(o as u32), types))
            })
    {
        return Err(Fallback::QuantifierOverNewObject);
    }
    if previous
        .fix
        .fluent_keys
        .iter()
        .any(|k| map.fluent(k).is_none())
    {
        return Err(Fallback::FluentOfRemovedObject);
    }

    // Reached atoms, kept in order so the schemas' join lengths still
    // split old tuples from new ones.
    let mut reached: FxHashSet<GroundAtom> = previous
        .fix
        .reached
        .iter()
        .filter_map(|a| map.atom(a))
        .collect();
    let old_init: FxHashSet<GroundAtom> = old_task
        .init
        .facts
        .iter()
        .filter(|a| !g.statics.pred[a.predicate.index()])
        .filter_map(|a| map.atom(a))
        .collect();
    stats.over_approximate = map.removed || old_init.iter().any(|a| !task.init.facts.contains(a));
    let mut by_pred = Vec::with_capacity(previous.fix.by_pred.len());
    let mut survivors: Vec<Vec<usize>> = Vec::with_capacity(previous.fix.by_pred.len());
    for (p, tuples) in previous.fix.by_pred.iter().enumerate() {
        let mut list = Vec::with_capacity(tuples.len());
        let mut prefix = Vec::with_capacity(tuples.len() + 1);
        prefix.push(0);
        for t in tuples {
            if let Some(args) = map.args(t) {
                list.push(args);
            }
            prefix.push(list.len());
        }
        let fresh = g.fix.by_pred.get(p).cloned().unwrap_or_default();
        for args in fresh {
            let atom = GroundAtom {
                predicate: pddl::PredicateId(p as u32),
                args,
            };
            let new = if g.statics.pred[p] {
                !old_static.contains(&atom)
            } else {
                reached.insert(atom.clone())
            };
            if new {
                list.push(atom.args);
            }
        }
        by_pred.push(list);
        survivors.push(prefix);
    }
    g.fix.reached = reached;
    g.fix.by_pred = by_pred;
    g.fix.joined = previous
        .fix
        .joined
        .iter()
        .zip(&task.actions)
        .map(|(lengths, a)| {
            let lengths = lengths.as_ref()?;
            let atoms = join_predicates(a);
            Some(
                lengths
                    .iter()
                    .zip(&atoms)
                    .map(|(&n, &p)| survivors[p].get(n).copied().unwrap_or(0))
                    .collect(),
            )
        })
        .collect();
    g.object_pass = vec![any_new; task.actions.len()];

    // Facts, fluents, bindings and their instantiations.
    let mut stale = previous.fix.stale_facts;
    for (a, id) in previous.fix.facts {
        match map.atom(&a) {
            Some(a) => {
                g.fix.facts.insert(a, id);
            }
            None => stale += 1,
        }
    }
    if stale > MIN_STALE_COMPACT
        && stale as f64 > MAX_STALE_SHARE * previous.fix.fact_table.len().max(1) as f64
    {
        return Err(Fallback::TooManyStaleFacts);
    }
    g.fix.fact_table = previous.fix.fact_table;
    for fact in &mut g.fix.fact_table {
        fact.atom = fact.atom.as_ref().and_then(|a| map.atom(a));
    }
    for (k, id) in previous.fix.fluents {
        if let Some(k) = map.fluent(&k) {
            g.fix.fluents.insert(k, id);
        }
    }
    g.fix.fluent_keys = previous
        .fix
        .fluent_keys
        .iter()
        .filter_map(|k| map.fluent(k))
        .collect();
    g.fix.warnings = previous.fix.warnings;
    for (ai, args) in previous.fix.order {
        if let Some(args) = map.args(&args) {
            g.fix.seen.insert((ai, args.clone()));
            g.fix.order.push((ai, args));
        }
    }
    for mut i in previous.fix.instances {
        let Some(args) = map.args(&i.args) else {
            continue;
        };
        for action in &mut i.actions {
            if let Some(call) = &mut action.call {
                call.args.clone_from(&args);
            }
        }
        i.args = args;
        i.misses = i
            .misses
            .iter()
            .filter_map(|m| match m {
                Miss::Atom(a) => map.atom(a).map(Miss::Atom),
                Miss::Value(k) => map.fluent(k).map(Miss::Value),
            })
            .collect();
        g.fix.instances.push(i);
    }
    g.fix.stale_facts = stale;
    Ok(())
}

/// The predicate of each join atom of `a`, in join-atom order.
fn join_predicates(a: &pddl::Action) -> Vec<usize> {
    join_atoms(a)
        .iter()
        .map(|at| at.predicate.index())
        .collect()
}

/// Static predicates that occur negated (or under an implication) in a
/// schema condition: a new fact over one could make a condition false.
fn negated_static_predicates(task: &Task, static_pred: &[bool]) -> Vec<bool> {
    fn walk(c: &pddl::Condition, negated: bool, out: &mut Vec<bool>, statics: &[bool]) {
        use pddl::Condition as C;
        match c {
            C::Atom(a) => {
                if negated && statics[a.predicate.index()] {
                    out[a.predicate.index()] = true;
                }
            }
            C::Not(x) => walk(x, !negated, out, statics),
            C::Imply(x, y) => {
                walk(x, !negated, out, statics);
                walk(y, negated, out, statics);
            }
            C::And(ps) | C::Or(ps) => ps.iter().for_each(|p| walk(p, negated, out, statics)),
            C::Forall(_, x) | C::Exists(_, x) | C::Preference(_, x) | C::Timed(_, x) => {
                walk(x, negated, out, statics)
            }
            C::True | C::Equal(..) | C::Compare(..) => {}
        }
    }
    let mut out = vec![false; task.predicates.len()];
    for a in &task.actions {
        for c in schema_conditions(a) {
            walk(c, false, &mut out, static_pred);
        }
        for e in effects_of(a) {
            walk(&e.condition, false, &mut out, static_pred);
        }
    }
    out
}

/// The types of the quantifiers in schema conditions whose relaxed truth a
/// new object could make false.
///
/// Under the delete relaxation a new object only adds disjuncts to an
/// `exists` (and to a negated `forall`), so those can only become true,
/// and the joins of a quantified (non-conjunctive) schema run in full each
/// time, so bindings they newly allow are found. A `forall` (or a negated
/// `exists`) gains a conjunct per new object: harmless when its body is
/// relaxed-true whatever is reached (only negated fluent atoms, which the
/// relaxation always allows — the ADL pickup's `(forall (?j - item) (not
/// (holding ?r ?j)))`), else a binding reached before might not be
/// reachable any more, and the extension falls back.
fn shrinking_quantifier_types(task: &Task, static_pred: &[bool]) -> Vec<Vec<TypeId>> {
    struct Walk<'a> {
        vars: &'a [pddl::Variable],
        static_pred: &'a [bool],
        out: Vec<Vec<TypeId>>,
    }
    impl Walk<'_> {
        fn walk(&mut self, c: &pddl::Condition, positive: bool) {
            use pddl::Condition as C;
            match c {
                C::Forall(qs, x) | C::Exists(qs, x) => {
                    let conjunctive = matches!(c, C::Forall(..)) == positive;
                    if conjunctive && !self.relaxed_true(x, positive) {
                        for q in qs {
                            if let Some(v) = self.vars.get(q.index()) {
                                self.out.push(v.types.clone());
                            }
                        }
                    }
                    self.walk(x, positive);
                }
                C::Not(x) => self.walk(x, !positive),
                C::Preference(_, x) | C::Timed(_, x) => self.walk(x, positive),
                C::Imply(x, y) => {
                    self.walk(x, !positive);
                    self.walk(y, positive);
                }
                C::And(ps) | C::Or(ps) => ps.iter().for_each(|p| self.walk(p, positive)),
                C::True | C::Atom(_) | C::Equal(..) | C::Compare(..) => {}
            }
        }

        /// Whether `c` (read with `positive`) holds under the relaxation
        /// whatever is reached: built only from negated fluent atoms.
        fn relaxed_true(&self, c: &pddl::Condition, positive: bool) -> bool {
            use pddl::Condition as C;
            match c {
                C::True => positive,
                C::Atom(a) => !positive && !self.static_pred[a.predicate.index()],
                C::Not(x) => self.relaxed_true(x, !positive),
                C::And(ps) | C::Or(ps) => ps.iter().all(|p| self.relaxed_true(p, positive)),
                C::Imply(x, y) => self.relaxed_true(x, !positive) && self.relaxed_true(y, positive),
                C::Forall(_, x) | C::Exists(_, x) | C::Timed(_, x) => {
                    self.relaxed_true(x, positive)
                }
                C::Preference(..) | C::Equal(..) | C::Compare(..) => false,
            }
        }
    }
    let mut out = Vec::new();
    for a in &task.actions {
        let mut w = Walk {
            vars: &a.vars,
            static_pred,
            out: Vec::new(),
        };
        for c in schema_conditions(a) {
            w.walk(c, true);
        }
        out.extend(w.out);
    }
    out
}

/// Per schema: whether its carried instantiations must be redone because
/// it quantifies (conditions, `forall` effects, effect conditions) and the
/// objects its quantified variables range over changed — a new object of
/// such a type, or any object removed — so that each quantifier's
/// expansion covers exactly the objects there are now.
fn requantified_schemas(task: &Task, new_objects: &[bool], removed: bool) -> Vec<bool> {
    task.actions
        .iter()
        .map(|a| {
            let quantifies = schema_conditions(a).into_iter().any(has_quantifier)
                || effects_of(a)
                    .iter()
                    .any(|e| !e.forall.is_empty() || has_quantifier(&e.condition));
            if !quantifies {
                return false;
            }
            if removed {
                return true;
            }
            a.vars
                .iter()
                .enumerate()
                .filter(|(v, _)| !a.params.iter().any(|p| p.index() == *v))
                .any(|(_, var)| {
                    new_objects.iter().enumerate().any(|(o, new)| {
                        *new && task.object_has_type(ObjectId(o as u32), &var.types)
                    })
                })
        })
        .collect()
}

fn has_quantifier(c: &pddl::Condition) -> bool {
    use pddl::Condition as C;
    match c {
        C::Forall(..) | C::Exists(..) => true,
        C::Not(x) | C::Preference(_, x) | C::Timed(_, x) => has_quantifier(x),
        C::Imply(x, y) => has_quantifier(x) || has_quantifier(y),
        C::And(ps) | C::Or(ps) => ps.iter().any(has_quantifier),
        C::True | C::Atom(_) | C::Equal(..) | C::Compare(..) => false,
    }
}

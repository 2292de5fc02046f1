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

use super::grounder::{
    GroundOptions, GroundStats, Grounder, Instance, Miss, check_supported, ground_keeping, run,
    schema_conditions,
};
use super::task::{FactId, FluentId, GroundTask};
use crate::diag::Diagnostic;
use crate::pddl::{self, GroundAtom, GroundFluent, ObjectId, Task, TypeId};
use rustc_hash::{FxHashMap, FxHashSet};

/// A grounder's state right after instantiation, kept so that a later
/// grounding of an extended task can continue from it ([`extend`]).
#[derive(Clone, Debug)]
pub struct Reusable {
    task: Task,
    reached: FxHashSet<GroundAtom>,
    static_atoms: FxHashSet<GroundAtom>,
    by_pred: Vec<Vec<Vec<ObjectId>>>,
    facts: FxHashMap<GroundAtom, FactId>,
    fact_names: Vec<String>,
    fluents: FxHashMap<GroundFluent, FluentId>,
    fluent_keys: Vec<GroundFluent>,
    warnings: Vec<Diagnostic>,
    order: Vec<(usize, Vec<ObjectId>)>,
    joined: Vec<Option<Vec<usize>>>,
    instances: Vec<Instance>,
    /// Facts in `fact_names` over objects that have left.
    stale_facts: usize,
}

impl Reusable {
    pub(super) fn keep(g: Grounder<'_>) -> Reusable {
        Reusable {
            task: g.task.clone(),
            reached: g.reached,
            static_atoms: g.static_atoms,
            by_pred: g.by_pred,
            facts: g.facts,
            fact_names: g.fact_names,
            fluents: g.fluents,
            fluent_keys: g.fluent_keys,
            warnings: g.warnings,
            order: g.order,
            joined: g.joined,
            instances: g.instances,
            stale_facts: g.stale_facts,
        }
    }

    /// Reached bindings (one per ground action before DNF splitting).
    pub fn bindings(&self) -> usize {
        self.order.len()
    }
}

/// Share of the fact table that may be stale before an extension grounds
/// from scratch instead (the table only grows across extensions)…
const MAX_STALE_SHARE: f64 = 0.25;

/// …once more than this many facts are stale.
const MIN_STALE_COMPACT: usize = 256;

/// Grounds `task`, continuing from `previous` when `task` extends the task
/// `previous` was made from (see the module docs); otherwise from scratch,
/// with the reason in [`GroundStats::fallback`]. The result equals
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
    let mut g = Grounder::new(task, *options);
    let mut stats = GroundStats {
        incremental: true,
        ..GroundStats::default()
    };
    if let Err(reason) = carry_over(previous, &map, &mut g, &mut stats) {
        let (out, mut stats, warnings, reusable) = ground_keeping(task, options)?;
        stats.fallback = Some(reason);
        return Ok((out, stats, warnings, reusable));
    }
    let requantify = requantified_schemas(task, &g.new_objects, map.removed);
    run(g, stats, move |g, stats| {
        let carried = g.instances.len();
        for k in 0..carried {
            let stale = requantify[g.instances[k].schema]
                || g.instances[k].misses.iter().any(|m| found_now(g, m));
            if stale {
                let (schema, args) = (g.instances[k].schema, g.instances[k].args.clone());
                g.instances[k] = g.instantiate_one(schema, args)?;
                stats.reinstantiated += 1;
            }
        }
        stats.bindings_reused = carried;
        g.instantiate(carried, stats)
    })
}

/// Whether what an instantiation missed is there now.
fn found_now(g: &Grounder<'_>, m: &Miss) -> bool {
    match m {
        Miss::Atom(a) => g.reached.contains(a) || g.static_atoms.contains(a),
        Miss::Value(k) => g.static_values.contains_key(k),
    }
}

/// Old object ids → new ones (`None`: the object left).
struct ObjectMap {
    to_new: Vec<Option<ObjectId>>,
    removed: bool,
}

impl ObjectMap {
    fn atom(&self, a: &GroundAtom) -> Option<GroundAtom> {
        Some(GroundAtom {
            predicate: a.predicate,
            args: self.args(&a.args)?,
        })
    }

    fn fluent(&self, f: &GroundFluent) -> Option<GroundFluent> {
        Some(GroundFluent {
            function: f.function,
            args: self.args(&f.args)?,
        })
    }

    fn args(&self, args: &[ObjectId]) -> Option<Vec<ObjectId>> {
        args.iter()
            .map(|o| self.to_new.get(o.index()).copied().flatten())
            .collect()
    }
}

/// Checks that `task` extends `previous.task` (module docs) and maps the
/// old objects to the new ids.
fn extension_map(previous: &Reusable, task: &Task) -> Result<ObjectMap, String> {
    let old = &previous.task;
    if old.domain_name != task.domain_name
        || old.predicates != task.predicates
        || old.functions != task.functions
        || old.actions != task.actions
    {
        return Err("the domain changed".into());
    }
    if !old.init.timed.is_empty() || !task.init.timed.is_empty() {
        return Err("timed initial literals".into());
    }
    let type_name = |t: &Task, id: TypeId| t.types.get(id.index()).map(|d| d.name.clone());
    for d in &old.types {
        let Some(new) = task.type_id(&d.name) else {
            return Err(format!("type `{}` was removed", d.name));
        };
        let parent =
            |t: &Task, id: TypeId| t.types[id.index()].parent.and_then(|p| type_name(t, p));
        let old_id = old.type_id(&d.name).unwrap_or(new);
        if parent(old, old_id) != parent(task, new) {
            return Err(format!("type `{}` has a new parent", d.name));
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
                    return Err(format!("object `{}` changed its type", o.name));
                }
                to_new.push(Some(id));
            }
            None => {
                removed = true;
                to_new.push(None);
            }
        }
    }
    Ok(ObjectMap { to_new, removed })
}

/// Moves `previous`'s state into `g` (set up for the new task), checking
/// what the extension must not change.
fn carry_over(
    previous: Reusable,
    map: &ObjectMap,
    g: &mut Grounder<'_>,
    stats: &mut GroundStats,
) -> Result<(), String> {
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
    if !old_static.iter().all(|a| g.static_atoms.contains(a)) {
        return Err("a static fact was removed".into());
    }
    let negated = negated_static_predicates(task, &g.static_pred);
    if g.static_atoms
        .iter()
        .any(|a| negated[a.predicate.index()] && !old_static.contains(a))
    {
        return Err("a new static fact could falsify a negated static condition".into());
    }
    let old_task = &previous.task;
    for (k, v) in &old_task.init.values {
        if !g.static_func[k.function.index()] {
            continue;
        }
        if let Some(nk) = map.fluent(k)
            && g.static_values
                .get(&nk)
                .is_none_or(|n| n.to_bits() != v.to_bits())
        {
            return Err("a static value was removed or changed".into());
        }
    }
    let old_keys: FxHashSet<GroundFluent> = old_task
        .init
        .values
        .keys()
        .filter(|k| g.static_func[k.function.index()])
        .filter_map(|k| map.fluent(k))
        .collect();
    for k in g.static_values.keys() {
        let over_old = k.args.iter().all(|o| known[o.index()]);
        if over_old && !old_keys.contains(k) {
            return Err("a static value was added for known objects".into());
        }
    }
    if any_new
        && shrinking_quantifier_types(task, &g.static_pred)
            .iter()
            .any(|types| {
                (0..task.objects.len())
                    .filter(|o| g.new_objects[*o])
                    .any(|o| task.object_has_type(ObjectId(o as u32), types))
            })
    {
        return Err("a universally quantified condition ranges over a new object".into());
    }
    if previous.fluent_keys.iter().any(|k| map.fluent(k).is_none()) {
        return Err("a numeric fluent of a removed object".into());
    }

    // Reached atoms, kept in order so the schemas' join lengths still
    // split old tuples from new ones.
    let mut reached: FxHashSet<GroundAtom> = previous
        .reached
        .iter()
        .filter_map(|a| map.atom(a))
        .collect();
    let old_init: FxHashSet<GroundAtom> = old_task
        .init
        .facts
        .iter()
        .filter(|a| !g.static_pred[a.predicate.index()])
        .filter_map(|a| map.atom(a))
        .collect();
    stats.over_approximate = map.removed || old_init.iter().any(|a| !task.init.facts.contains(a));
    let mut by_pred = Vec::with_capacity(previous.by_pred.len());
    let mut survivors: Vec<Vec<usize>> = Vec::with_capacity(previous.by_pred.len());
    for (p, tuples) in previous.by_pred.iter().enumerate() {
        let mut list = Vec::with_capacity(tuples.len());
        let mut prefix = Vec::with_capacity(tuples.len() + 1);
        prefix.push(0);
        for t in tuples {
            if let Some(args) = map.args(t) {
                list.push(args);
            }
            prefix.push(list.len());
        }
        let fresh = g.by_pred.get(p).cloned().unwrap_or_default();
        for args in fresh {
            let atom = GroundAtom {
                predicate: pddl::PredicateId(p as u32),
                args,
            };
            let new = if g.static_pred[p] {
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
    g.reached = reached;
    g.by_pred = by_pred;
    g.joined = previous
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
    let mut stale = previous.stale_facts;
    for (a, id) in previous.facts {
        match map.atom(&a) {
            Some(a) => {
                g.facts.insert(a, id);
            }
            None => stale += 1,
        }
    }
    if stale > MIN_STALE_COMPACT
        && stale as f64 > MAX_STALE_SHARE * previous.fact_names.len().max(1) as f64
    {
        return Err("too many facts of removed objects (compacting)".into());
    }
    g.fact_names = previous.fact_names;
    for (k, id) in previous.fluents {
        if let Some(k) = map.fluent(&k) {
            g.fluents.insert(k, id);
        }
    }
    g.fluent_keys = previous
        .fluent_keys
        .iter()
        .filter_map(|k| map.fluent(k))
        .collect();
    g.warnings = previous.warnings;
    for (ai, args) in previous.order {
        if let Some(args) = map.args(&args) {
            g.seen.insert((ai, args.clone()));
            g.order.push((ai, args));
        }
    }
    for mut i in previous.instances {
        let Some(args) = map.args(&i.args) else {
            continue;
        };
        i.args = args;
        i.misses = i
            .misses
            .iter()
            .filter_map(|m| match m {
                Miss::Atom(a) => map.atom(a).map(Miss::Atom),
                Miss::Value(k) => map.fluent(k).map(Miss::Value),
            })
            .collect();
        g.instances.push(i);
    }
    g.stale_facts = stale;
    Ok(())
}

/// The predicate of each join atom of `a`, in join-atom order.
fn join_predicates(a: &pddl::Action) -> Vec<usize> {
    Grounder::join_atoms(a)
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
        for e in effects(a) {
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
                || effects(a)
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

fn effects(a: &pddl::Action) -> Vec<&pddl::Effect> {
    match &a.body {
        pddl::ActionBody::Instant { effects, .. } => effects.iter().collect(),
        pddl::ActionBody::Durative(d) => d.start_effects.iter().chain(&d.end_effects).collect(),
    }
}

//! Grounding the open-world problem into the planner's [`GroundTask`].
//!
//! Static predicates (no action changes them: `connected`, `doorcolor`) are
//! compiled away, and drive the enumeration of parameter bindings by a join
//! over their facts, so `move` on a map with `n` locations costs its
//! passages, not `n²`. Durations read from functions are folded to numbers.
//!
//! Two open-world rules shape the actions:
//! - a sensing action (one that adds a closure predicate) is grounded only
//!   for an open OWQG instance's runtime object and exactly its closure:
//!   `medkit!1` stands for "a medkit in room1", so looking for it elsewhere
//!   would let optimism conjure it anywhere;
//! - the metric is net benefit with time as cost: minimise
//!   `(total-time) + Σ reward·(is-violated goal)`.
//!
//! Replanning reuses grounding: each schema's instances are cached under a
//! hash of exactly what they depend on (the objects of its parameter types,
//! the static facts and function values it reads, the open closures), so an
//! observation that only changes dynamic facts regrounds nothing, and a
//! closed OWQG instance regrounds only the schemas over its sense type.

use super::domain::{Domain, DurationSpec, Literal, Part, Schema};
use super::problem::{Binding, GoalId, OpenProblem, Template};
use crate::ground::{
    Condition, DurationBounds, Effect, FactId, GoalDeadline, GroundAction, GroundTask, Metric,
    MetricExpr, Snap, SoftGoal,
};
use crate::world::{Atom, Command};
use std::collections::hash_map::DefaultHasher;
use std::collections::{BTreeMap, BTreeSet};
use std::hash::{Hash, Hasher};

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
}

/// A ground action in atoms (before fact ids), kept so the executive can
/// apply an executed action's expected effects to the problem.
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

/// Counters of grounding work, for reports and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct GroundStats {
    /// Schemas whose cached instances were reused.
    pub schemas_reused: u32,
    /// Schemas instantiated afresh.
    pub schemas_grounded: u32,
    /// Ground actions in the task.
    pub actions: u32,
    /// Facts in the task.
    pub facts: u32,
}

/// Why a goal is not in the ground task.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Excluded {
    /// It already holds.
    Holds,
    /// Its deadline has passed.
    DeadlinePassed,
    /// It is over a static predicate and false: nothing can make it true.
    StaticFalse,
}

/// A grounded problem: the task and the maps back to the problem.
#[derive(Clone, Debug)]
pub struct Grounded {
    /// The task the planner searches (times relative to the problem's
    /// `now`).
    pub task: GroundTask,
    /// Ground actions by plan name.
    pub actions: BTreeMap<String, AtomAction>,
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

/// A grounder with a per-schema cache (see the module docs).
#[derive(Clone, Debug)]
pub struct Grounder {
    domain: Domain,
    statics: BTreeSet<String>,
    closure_predicates: BTreeSet<String>,
    cache: Vec<Option<(u64, Vec<AtomAction>)>>,
}

impl Grounder {
    /// A grounder for `domain`.
    pub fn new(domain: Domain) -> Grounder {
        let statics = domain.static_predicates();
        let n = domain.schemas.len();
        Grounder {
            domain,
            statics,
            closure_predicates: BTreeSet::new(),
            cache: vec![None; n],
        }
    }

    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// Grounds `problem` as it stands.
    pub fn ground(&mut self, problem: &OpenProblem) -> Grounded {
        self.closure_predicates = problem
            .owqgs
            .iter()
            .map(|o| o.closure.predicate.clone())
            .collect();
        let closures = problem.open_closures();
        let mut stats = GroundStats::default();
        let mut all = Vec::new();
        for k in 0..self.domain.schemas.len() {
            let key = self.schema_key(k, problem, &closures);
            match &self.cache[k] {
                Some((h, actions)) if *h == key => {
                    stats.schemas_reused += 1;
                    all.extend(actions.iter().cloned());
                }
                _ => {
                    stats.schemas_grounded += 1;
                    let actions = self.instantiate(&self.domain.schemas[k], problem, &closures);
                    all.extend(actions.iter().cloned());
                    self.cache[k] = Some((key, actions));
                }
            }
        }
        let mut grounded = self.assemble(problem, all);
        grounded.closures = closures
            .iter()
            .filter_map(|(a, id)| Some((a.to_string(), problem.instances.get(id)?.runtime.clone())))
            .collect();
        stats.actions = grounded.task.actions.len() as u32;
        stats.facts = grounded.task.facts.len() as u32;
        grounded.stats = stats;
        grounded
    }

    /// A hash of everything schema `k`'s instances depend on.
    fn schema_key(
        &self,
        k: usize,
        problem: &OpenProblem,
        closures: &BTreeMap<Atom, super::problem::InstanceId>,
    ) -> u64 {
        let schema = &self.domain.schemas[k];
        let mut h = DefaultHasher::new();
        for (_, t) in &schema.params {
            t.hash(&mut h);
            for o in problem.objects_of(t) {
                o.hash(&mut h);
                problem.objects[o].type_name.hash(&mut h);
            }
        }
        let reads: BTreeSet<&str> = schema
            .conditions()
            .map(|l| l.template.predicate.as_str())
            .filter(|p| self.statics.contains(*p))
            .collect();
        for a in problem
            .facts
            .iter()
            .filter(|a| reads.contains(a.predicate.as_str()))
        {
            a.hash(&mut h);
        }
        if let DurationSpec::Function(f) = &schema.duration {
            for (a, v) in problem
                .values
                .iter()
                .filter(|(a, _)| a.predicate == f.predicate)
            {
                a.hash(&mut h);
                v.to_bits().hash(&mut h);
            }
        }
        if self.is_sensing(schema) {
            for a in closures.keys() {
                a.hash(&mut h);
            }
        }
        h.finish()
    }

    fn is_sensing(&self, schema: &Schema) -> bool {
        schema
            .end
            .add
            .iter()
            .chain(&schema.start.add)
            .any(|t| self.closure_predicates.contains(&t.predicate))
    }

    /// All ground instances of one schema.
    fn instantiate(
        &self,
        schema: &Schema,
        problem: &OpenProblem,
        closures: &BTreeMap<Atom, super::problem::InstanceId>,
    ) -> Vec<AtomAction> {
        let sensing = self.is_sensing(schema);
        let mut bindings = vec![Binding::new()];
        let types: BTreeMap<&str, &str> = schema
            .params
            .iter()
            .map(|(v, t)| (v.as_str(), t.as_str()))
            .collect();
        let fits = |var: &str, obj: &str| {
            problem.objects.get(obj).is_some_and(|o| {
                types
                    .get(var)
                    .is_some_and(|t| problem.is_subtype(&o.type_name, t))
            })
        };
        // Sensing actions: bind through the open closures first.
        if sensing {
            let closure_adds: Vec<&Template> = schema
                .end
                .add
                .iter()
                .chain(&schema.start.add)
                .filter(|t| self.closure_predicates.contains(&t.predicate))
                .collect();
            bindings = join(&bindings, closure_adds[0], closures.keys(), &fits);
        }
        for lit in schema.conditions() {
            if lit.positive && self.statics.contains(&lit.template.predicate) {
                let facts = problem
                    .facts
                    .iter()
                    .filter(|a| a.predicate == lit.template.predicate);
                bindings = join(&bindings, &lit.template, facts, &fits);
            }
        }
        for (var, type_name) in &schema.params {
            let objects: Vec<&str> = problem.objects_of(type_name).collect();
            bindings = bindings
                .into_iter()
                .flat_map(|b| {
                    if b.contains_key(var) {
                        vec![b]
                    } else {
                        objects
                            .iter()
                            .map(|o| {
                                let mut b = b.clone();
                                b.insert(var.clone(), o.to_string());
                                b
                            })
                            .collect()
                    }
                })
                .collect();
        }
        let mut out = Vec::new();
        for b in bindings {
            if let Some(a) = self.build(schema, &b, problem, sensing) {
                out.push(a);
            }
        }
        out
    }

    /// One ground action, or `None` if a static condition fails or the
    /// duration is undefined.
    fn build(
        &self,
        schema: &Schema,
        b: &Binding,
        problem: &OpenProblem,
        sensing: bool,
    ) -> Option<AtomAction> {
        for lit in schema.conditions() {
            if self.statics.contains(&lit.template.predicate) {
                let atom = lit.template.instantiate(b)?;
                if problem.facts.contains(&atom) != lit.positive {
                    return None;
                }
            }
        }
        let duration = match &schema.duration {
            DurationSpec::Const(d) => *d,
            DurationSpec::Function(f) => *problem.values.get(&f.instantiate(b)?)?,
        };
        let args = schema
            .params
            .iter()
            .map(|(v, _)| b.get(v).cloned())
            .collect::<Option<Vec<_>>>()?;
        let part = |p: &Part| -> Option<AtomPart> {
            let mut out = self.conditions(&p.pre, b)?;
            out.add = p
                .add
                .iter()
                .map(|t| t.instantiate(b))
                .collect::<Option<_>>()?;
            out.del = p
                .del
                .iter()
                .map(|t| t.instantiate(b))
                .collect::<Option<_>>()?;
            Some(out)
        };
        Some(AtomAction {
            command: Command {
                name: schema.name.clone(),
                args,
            },
            duration,
            start: part(&schema.start)?,
            over_all: self.conditions(&schema.over_all, b)?,
            end: part(&schema.end)?,
            sensing,
        })
    }

    /// The dynamic literals of a condition list.
    fn conditions(&self, lits: &[Literal], b: &Binding) -> Option<AtomPart> {
        let mut out = AtomPart::default();
        for l in lits {
            if self.statics.contains(&l.template.predicate) {
                continue;
            }
            let atom = l.template.instantiate(b)?;
            if l.positive {
                out.pos.push(atom);
            } else {
                out.neg.push(atom);
            }
        }
        Some(out)
    }

    /// Fact ids, init, goals and metric around the ground actions.
    fn assemble(&self, problem: &OpenProblem, actions: Vec<AtomAction>) -> Grounded {
        let mut names: BTreeSet<Atom> = BTreeSet::new();
        for a in &actions {
            for p in [&a.start, &a.over_all, &a.end] {
                names.extend(
                    p.pos
                        .iter()
                        .chain(&p.neg)
                        .chain(&p.add)
                        .chain(&p.del)
                        .cloned(),
                );
            }
        }
        names.extend(
            problem
                .facts
                .iter()
                .filter(|a| !self.statics.contains(&a.predicate))
                .cloned(),
        );
        let mut excluded = BTreeMap::new();
        let mut goal_atoms = Vec::new();
        for (id, g) in &problem.goals {
            if problem.facts.contains(&g.atom) {
                excluded.insert(*id, Excluded::Holds);
            } else if g.deadline.is_some_and(|d| d <= problem.now) {
                excluded.insert(*id, Excluded::DeadlinePassed);
            } else if self.statics.contains(&g.atom.predicate) {
                excluded.insert(*id, Excluded::StaticFalse);
            } else {
                names.insert(g.atom.clone());
                goal_atoms.push((*id, g));
            }
        }
        let ids: BTreeMap<&Atom, FactId> = names
            .iter()
            .enumerate()
            .map(|(i, a)| (a, FactId(i as u32)))
            .collect();
        let id = |a: &Atom| ids[a];
        let cond = |p: &AtomPart| Condition {
            pos: p.pos.iter().map(id).collect(),
            neg: p.neg.iter().map(id).collect(),
            num: Vec::new(),
        };
        let eff = |p: &AtomPart| Effect {
            add: p.add.iter().map(id).collect(),
            del: p.del.iter().map(id).collect(),
            num: Vec::new(),
        };
        let snap = |p: &AtomPart| {
            let mut s = Snap {
                pre: cond(p),
                eff: eff(p),
                cond_eff: Vec::new(),
            };
            s.pre.normalize();
            s.eff.normalize();
            s
        };
        let mut task = GroundTask {
            domain: self.domain.name.clone(),
            problem: problem.name.clone(),
            facts: names.iter().map(|a| a.to_string()).collect(),
            ..GroundTask::default()
        };
        task.init = problem
            .facts
            .iter()
            .filter_map(|a| ids.get(a).copied())
            .collect();
        let mut by_name = BTreeMap::new();
        for a in actions {
            task.actions.push(GroundAction {
                name: a.plan_name(),
                duration: Some(DurationBounds::fixed(a.duration)),
                start: snap(&a.start),
                over_all: {
                    let mut c = cond(&a.over_all);
                    c.normalize();
                    c
                },
                end: snap(&a.end),
                cost: a.duration,
                artificial: false,
            });
            by_name.insert(a.plan_name(), a);
        }
        let (mut soft, mut hard) = (Vec::new(), Vec::new());
        let mut metric = MetricExpr::TotalTime;
        for (gid, g) in goal_atoms {
            let fact = id(&g.atom);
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
                    task.soft_goals.push(SoftGoal {
                        name: format!("g{}", gid.0),
                        condition: Condition {
                            pos: vec![fact],
                            neg: Vec::new(),
                            num: Vec::new(),
                        },
                        alternatives: Vec::new(),
                        reward,
                        deadline: relative,
                    });
                    soft.push(gid);
                }
                None => {
                    task.goal.pos.push(fact);
                    if let Some(deadline) = relative {
                        task.goal_deadlines.push(GoalDeadline { fact, deadline });
                    }
                    hard.push(gid);
                }
            }
        }
        task.goal.normalize();
        task.metric = Some(Metric {
            minimize: true,
            expr: metric,
        });
        Grounded {
            task,
            actions: by_name,
            soft,
            hard,
            excluded,
            closures: BTreeMap::new(),
            stats: GroundStats::default(),
        }
    }
}

/// Extends each binding by every fact that matches `template` consistently
/// (constants equal, variables bound alike, objects of the right type).
fn join<'a>(
    bindings: &[Binding],
    template: &Template,
    facts: impl Iterator<Item = &'a Atom> + Clone,
    fits: &dyn Fn(&str, &str) -> bool,
) -> Vec<Binding> {
    use super::problem::Term;
    let mut out = Vec::new();
    for b in bindings {
        'fact: for fact in facts.clone() {
            if fact.predicate != template.predicate || fact.args.len() != template.args.len() {
                continue;
            }
            let mut nb = b.clone();
            for (t, v) in template.args.iter().zip(&fact.args) {
                match t {
                    Term::Const(c) if c != v => continue 'fact,
                    Term::Const(_) => {}
                    Term::Var(x) => match nb.get(x) {
                        Some(old) if old != v => continue 'fact,
                        Some(_) => {}
                        None => {
                            if !fits(x, v) {
                                continue 'fact;
                            }
                            nb.insert(x.clone(), v.clone());
                        }
                    },
                }
            }
            out.push(nb);
        }
    }
    out
}

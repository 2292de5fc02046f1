//! The open-world planning problem as it stands: typed objects (known,
//! sensed, or system-generated runtime objects), true facts, numeric values,
//! goals with rewards and deadlines, and the OWQGs with their instances.
//!
//! This is the lifted, name-based state the executive keeps between plans.
//! Every change goes through the update methods here, so OWQG bookkeeping
//! (new runtime objects for newly known objects of a quantified type) never
//! falls out of step with the objects.

use super::formula::GoalFormula;
use crate::world::Atom;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// An argument of a template atom.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Term {
    /// A variable (`?mk`), written without the `?`.
    Var(String),
    /// An object name.
    Const(String),
}

/// An atom with variables, e.g. `(lookedfor ?mk ?r)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Template {
    /// The predicate.
    pub predicate: String,
    /// The arguments.
    pub args: Vec<Term>,
}

/// Variable bindings, variable name → object name.
pub type Binding = BTreeMap<String, String>;

impl Template {
    /// A template from text arguments: `?x` is a variable, anything else a
    /// constant.
    pub fn parse(predicate: &str, args: &[&str]) -> Template {
        let args = args
            .iter()
            .map(|a| match a.strip_prefix('?') {
                Some(v) => Term::Var(v.to_string()),
                None => Term::Const(a.to_string()),
            })
            .collect();
        Template {
            predicate: predicate.to_string(),
            args,
        }
    }

    /// The atom under `binding`; `None` if a variable is unbound.
    pub fn instantiate(&self, binding: &Binding) -> Option<Atom> {
        let mut args = Vec::with_capacity(self.args.len());
        for t in &self.args {
            match t {
                Term::Const(c) => args.push(c.clone()),
                Term::Var(v) => args.push(binding.get(v)?.clone()),
            }
        }
        Some(Atom {
            predicate: self.predicate.clone(),
            args,
        })
    }
}

impl fmt::Display for Template {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.predicate)?;
        for t in &self.args {
            match t {
                Term::Var(v) => write!(f, " ?{v}")?,
                Term::Const(c) => write!(f, " {c}")?,
            }
        }
        write!(f, ")")
    }
}

/// Where an object comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// Known from the start (the problem, the map).
    Known,
    /// Perceived by the robot during execution.
    Sensed,
    /// System-generated runtime object of OWQG instance `instance` (paper
    /// §5.2.2): it stands for an object that may exist.
    Runtime {
        /// The instance it belongs to.
        instance: InstanceId,
    },
}

/// A typed object.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Object {
    /// Its type.
    pub type_name: String,
    /// Where it comes from.
    pub origin: Origin,
}

/// Stable identity of a goal across updates (the executive reports status
/// by it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct GoalId(pub u32);

/// The identity of a submitted OWQG: its place in [`OpenProblem::owqgs`].
/// OWQGs are never removed from a problem (a withdrawn one keeps its place
/// with no goals), so an id is never reused and stays valid for the whole
/// run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct OwqgId(pub usize);

/// Stable identity of an OWQG instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct InstanceId(pub u32);

/// Where a goal comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GoalSource {
    /// Given directly (the problem, an instruction).
    Given,
    /// Instantiated from OWQG instance `instance`'s goal template, on its
    /// runtime object or on a real object sensed for it.
    Owqg {
        /// The instance.
        instance: InstanceId,
    },
}

/// A goal: hard (`reward: None`) or soft with a reward.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// What must hold: an atom, or a formula over the problem's objects
    /// ([`GoalFormula`], quantifiers re-expanded every round).
    pub formula: GoalFormula,
    /// The reward of a soft goal; `None` for a hard goal.
    pub reward: Option<f64>,
    /// Absolute deadline in seconds since the start of the run.
    pub deadline: Option<f64>,
    /// Where it comes from.
    pub source: GoalSource,
}

/// `forall` (every object of the quantified type may hold one) or `exists`
/// (exactly one object is sought among the candidates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantifier {
    /// Universal: each candidate place is sensed and each find is rewarded.
    Forall,
    /// Existential: once one object is found, the other instances go.
    Exists,
}

/// A goal template of an OWQG: `(:goal (found ?mk ?r) [100] - soft)`.
#[derive(Clone, Debug, PartialEq)]
pub struct GoalTemplate {
    /// The atom over the block's variables.
    pub template: Template,
    /// Reward (`None`: hard).
    pub reward: Option<f64>,
    /// Absolute deadline.
    pub deadline: Option<f64>,
}

/// An open world quantified goal (paper §5.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Owqg {
    /// How the block quantifies.
    pub quantifier: Quantifier,
    /// Quantified variables with their types (`?r - room`); empty for a
    /// block restricted to named objects (S1: "the room you are in").
    pub over: Vec<(String, String)>,
    /// The sensed variable and its type (`?mk - medkit`).
    pub sense: (String, String),
    /// The closure condition (`(lookedfor ?mk ?r)`).
    pub closure: Template,
    /// Known facts a binding of the quantified variables must make true to
    /// be an instance (`(at ?c kitchen)`: only the containers in the
    /// kitchen a hint named); empty for every binding.
    pub within: Vec<Template>,
    /// What holds of a sensed object (`(hascolor ?mk white)`): the visual
    /// descriptor a real object must match.
    pub facts: Vec<Template>,
    /// The goals each instance adds.
    pub goals: Vec<GoalTemplate>,
}

/// Where an OWQG instance stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InstanceState {
    /// Its runtime object is in the problem; sensing has not happened.
    Open,
    /// The closure condition became true; these real objects were found.
    Closed {
        /// Objects found (empty: nothing there).
        found: Vec<String>,
    },
    /// Removed without sensing: an existential OWQG was satisfied elsewhere
    /// or its quantified object left the problem.
    Dropped {
        /// Why.
        reason: String,
    },
}

/// One OWQG instance: a binding of the quantified variables and its
/// runtime object.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// The OWQG it instantiates.
    pub owqg: OwqgId,
    /// The quantified variables' values.
    pub binding: Binding,
    /// The runtime object's name (`medkit!1`).
    pub runtime: String,
    /// Where it stands.
    pub state: InstanceState,
}

/// A fact known to change at a fixed time (a PDDL timed initial literal:
/// a door that closes, a window that opens).
#[derive(Clone, Debug, PartialEq)]
pub struct TimedFact {
    /// When, in seconds since the start of the run.
    pub at: f64,
    /// Which fact.
    pub atom: Atom,
    /// Made true (`true`) or false.
    pub value: bool,
}

/// The sensed type a runtime object's name carries: runtime objects are
/// named `type!n` ([`OpenProblem`] makes them so), which tells the type of
/// one made after a caller took its copy of the objects.
pub fn runtime_type(name: &str) -> Option<&str> {
    let (type_name, n) = name.rsplit_once('!')?;
    (!type_name.is_empty() && !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        .then_some(type_name)
}

/// The problem as the executive believes it now.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OpenProblem {
    /// Problem name.
    pub name: String,
    /// Type → parent type (`object` is the root and not listed).
    pub types: BTreeMap<String, String>,
    /// Objects by name.
    pub objects: BTreeMap<String, Object>,
    /// True facts (closed world over the known objects).
    pub facts: BTreeSet<Atom>,
    /// Numeric values, e.g. `(distance r1 h1)` → 4.
    pub values: BTreeMap<Atom, f64>,
    /// Current goals.
    pub goals: BTreeMap<GoalId, Goal>,
    /// OWQGs.
    pub owqgs: Vec<Owqg>,
    /// OWQG instances, by id.
    pub instances: BTreeMap<InstanceId, Instance>,
    /// Current time in seconds since the start of the run.
    pub now: f64,
    /// Facts that change at known future times, in time order; each is
    /// applied when the clock passes it ([`OpenProblem::advance_to`]).
    pub timed: Vec<TimedFact>,
    /// Every closure the robot has made true (the places it has sensed),
    /// so no OWQG senses there again ([`super::sensed`]).
    pub sensed: BTreeSet<super::sensed::Sensed>,
    next_goal: u32,
    next_instance: u32,
    runtime_counter: BTreeMap<String, u32>,
}

impl OpenProblem {
    /// An empty problem named `name`.
    pub fn new(name: &str) -> OpenProblem {
        OpenProblem {
            name: name.to_string(),
            ..OpenProblem::default()
        }
    }

    /// Declares `name` as a subtype of `parent` (cindy extension: problems
    /// may add types under existing ones, e.g. `extinguisher - item`).
    pub fn add_type(&mut self, name: &str, parent: &str) {
        if name != "object" && !self.types.contains_key(name) {
            self.types.insert(name.to_string(), parent.to_string());
        }
    }

    /// Whether `sub` is `sup` or one of its subtypes.
    pub fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        let mut t = sub;
        for _ in 0..=self.types.len() {
            if t == sup {
                return true;
            }
            match self.types.get(t) {
                Some(p) => t = p,
                None => return sup == "object",
            }
        }
        false
    }

    /// Objects of type `type_name` (or a subtype), in name order.
    pub fn objects_of<'a>(&'a self, type_name: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.objects
            .iter()
            .filter(move |(_, o)| self.is_subtype(&o.type_name, type_name))
            .map(|(n, _)| n.as_str())
    }

    /// Adds a known or sensed object; for every universally quantified OWQG
    /// (and every unsatisfied existential one) over its type, a new
    /// instance with a runtime object is created. Returns the new
    /// instances.
    pub fn add_object(&mut self, name: &str, type_name: &str, origin: Origin) -> Vec<InstanceId> {
        if self.objects.contains_key(name) {
            return Vec::new();
        }
        if !self.types.contains_key(type_name) && type_name != "object" {
            self.add_type(type_name, "object");
        }
        self.objects.insert(
            name.to_string(),
            Object {
                type_name: type_name.to_string(),
                origin,
            },
        );
        self.instantiate_for(name, type_name)
    }

    /// Narrows a known object's type to its subtype `type_name` (sensing
    /// showed which room ends the hallway: `room4` is an `endroom`); every
    /// OWQG over the narrower type gets an instance for it, as for a new
    /// object. Returns the new instances; nothing when `type_name` is not
    /// strictly below the object's type.
    pub fn refine_type(&mut self, name: &str, type_name: &str) -> Vec<InstanceId> {
        let Some(current) = self.objects.get(name).map(|o| o.type_name.clone()) else {
            return Vec::new();
        };
        if current == type_name || !self.is_subtype(type_name, &current) {
            return Vec::new();
        }
        if let Some(o) = self.objects.get_mut(name) {
            o.type_name = type_name.to_string();
        }
        self.instantiate_for(name, type_name)
    }

    /// New instances, with `name` as their runtime object, of every OWQG
    /// quantified over `type_name` or a supertype (an existential one only
    /// while unsatisfied).
    fn instantiate_for(&mut self, name: &str, type_name: &str) -> Vec<InstanceId> {
        let mut created = Vec::new();
        for k in (0..self.owqgs.len()).map(OwqgId) {
            if self.owqgs[k.0]
                .over
                .iter()
                .any(|(_, t)| self.is_subtype(type_name, t))
                && !self.existential_satisfied(k)
            {
                created.extend(self.instantiate_owqg(k, Some(name)));
            }
        }
        created
    }

    /// New instances of every OWQG whose `within` facts a newly `learned`
    /// fact may have made true for a binding that had none (a room seen to
    /// have the door a search is restricted to); a withdrawn OWQG (no goals
    /// left) and a satisfied existential one make none.
    pub fn instantiate_within(&mut self, learned: &[Atom]) -> Vec<InstanceId> {
        let mut created = Vec::new();
        for k in (0..self.owqgs.len()).map(OwqgId) {
            let o = &self.owqgs[k.0];
            let touched = o
                .within
                .iter()
                .any(|t| learned.iter().any(|a| a.predicate == t.predicate));
            if touched && !o.goals.is_empty() && !self.existential_satisfied(k) {
                created.extend(self.instantiate_owqg(k, None));
            }
        }
        created
    }

    /// Removes an object with every fact, value and goal that mentions it;
    /// OWQG instances quantified over it are dropped.
    pub fn remove_object(&mut self, name: &str) {
        if self.objects.remove(name).is_none() {
            return;
        }
        let mentions = |a: &Atom| a.args.iter().any(|x| x == name);
        self.facts.retain(|a| !mentions(a));
        self.values.retain(|a, _| !mentions(a));
        self.goals.retain(|_, g| !g.formula.mentions(name));
        self.timed.retain(|t| !mentions(&t.atom));
        let quantified: Vec<InstanceId> = self
            .instances
            .iter()
            .filter(|(_, i)| {
                i.state == InstanceState::Open && i.binding.values().any(|v| v == name)
            })
            .map(|(id, _)| *id)
            .collect();
        for id in quantified {
            self.drop_instance(id, &format!("{name} left the problem"));
        }
    }

    /// Makes a fact true.
    pub fn add_fact(&mut self, atom: Atom) {
        self.facts.insert(atom);
    }

    /// Makes a fact false.
    pub fn remove_fact(&mut self, atom: &Atom) {
        self.facts.remove(atom);
    }

    /// Sets a numeric value.
    pub fn set_value(&mut self, atom: Atom, value: f64) {
        self.values.insert(atom, value);
    }

    /// Adds a goal and returns its id.
    pub fn add_goal(&mut self, goal: Goal) -> GoalId {
        let id = GoalId(self.next_goal);
        self.next_goal += 1;
        self.goals.insert(id, goal);
        id
    }

    /// Removes a goal; returns it if it was there.
    pub fn remove_goal(&mut self, id: GoalId) -> Option<Goal> {
        self.goals.remove(&id)
    }

    /// Changes a goal's reward (`None` makes it hard). False if unknown.
    pub fn set_reward(&mut self, id: GoalId, reward: Option<f64>) -> bool {
        self.goals.get_mut(&id).map(|g| g.reward = reward).is_some()
    }

    /// Changes a goal's absolute deadline. False if unknown.
    pub fn set_deadline(&mut self, id: GoalId, deadline: Option<f64>) -> bool {
        self.goals
            .get_mut(&id)
            .map(|g| g.deadline = deadline)
            .is_some()
    }

    /// Moves the clock forward to `time` (never backwards), applying the
    /// timed facts due by then.
    pub fn advance_to(&mut self, time: f64) {
        if time > self.now {
            self.now = time;
        }
        let due = self.timed.partition_point(|t| t.at <= self.now + 1e-9);
        for t in self.timed.drain(..due) {
            if t.value {
                self.facts.insert(t.atom);
            } else {
                self.facts.remove(&t.atom);
            }
        }
    }

    /// Adds a fact that becomes true (`value`) or false at absolute time
    /// `at`; one already due applies at once.
    pub fn add_timed(&mut self, at: f64, atom: Atom, value: bool) {
        let k = self.timed.partition_point(|t| t.at <= at);
        self.timed.insert(k, TimedFact { at, atom, value });
        self.advance_to(self.now);
    }

    /// The timed facts still to come, for the dump.
    fn fmt_timed(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.timed.is_empty() {
            return Ok(());
        }
        writeln!(f, "timed:")?;
        for t in &self.timed {
            let lit = if t.value {
                t.atom.to_string()
            } else {
                format!("(not {})", t.atom)
            };
            writeln!(f, "  at {:.3} {lit}", t.at)?;
        }
        Ok(())
    }

    /// Adds an OWQG and compiles it into instances over the objects known
    /// now (paper §5.2.2). Returns the new instances.
    pub fn add_owqg(&mut self, owqg: Owqg) -> Vec<InstanceId> {
        self.add_type(&owqg.sense.1, "object");
        self.owqgs.push(owqg);
        self.instantiate_owqg(OwqgId(self.owqgs.len() - 1), None)
    }

    /// Whether an existential OWQG already found its object.
    pub fn existential_satisfied(&self, owqg: OwqgId) -> bool {
        self.owqgs[owqg.0].quantifier == Quantifier::Exists
            && self.instances.values().any(|i| {
                i.owqg == owqg
                    && matches!(&i.state, InstanceState::Closed { found } if !found.is_empty())
            })
    }

    /// Creates instances of OWQG `k` for every binding of its quantified
    /// variables (restricted to bindings that use `with`, when given).
    fn instantiate_owqg(&mut self, k: OwqgId, with: Option<&str>) -> Vec<InstanceId> {
        let mut bindings = vec![Binding::new()];
        for (var, type_name) in &self.owqgs[k.0].over {
            let objects: Vec<String> = self
                .objects
                .iter()
                .filter(|(_, o)| !matches!(o.origin, Origin::Runtime { .. }))
                .filter(|(_, o)| self.is_subtype(&o.type_name, type_name))
                .map(|(n, _)| n.clone())
                .collect();
            bindings = bindings
                .into_iter()
                .flat_map(|b| {
                    objects.iter().map(move |o| {
                        let mut b = b.clone();
                        b.insert(var.clone(), o.clone());
                        b
                    })
                })
                .collect();
        }
        if let Some(name) = with {
            bindings.retain(|b| b.values().any(|v| v == name));
        }
        let within = &self.owqgs[k.0].within;
        bindings.retain(|b| {
            within
                .iter()
                .all(|t| t.instantiate(b).is_some_and(|a| self.facts.contains(&a)))
        });
        let mut created = Vec::new();
        for binding in bindings {
            let exists = self
                .instances
                .values()
                .any(|i| i.owqg == k && i.binding == binding);
            if !exists {
                created.push(self.create_instance(k, binding));
            }
        }
        created
    }

    /// One instance: a runtime object `type!n`, its sense facts and its
    /// goals.
    fn create_instance(&mut self, k: OwqgId, binding: Binding) -> InstanceId {
        let id = InstanceId(self.next_instance);
        self.next_instance += 1;
        let (var, sense_type) = self.owqgs[k.0].sense.clone();
        let counter = self.runtime_counter.entry(sense_type.clone()).or_insert(0);
        *counter += 1;
        let runtime = format!("{sense_type}!{counter}");
        self.objects.insert(
            runtime.clone(),
            Object {
                type_name: sense_type,
                origin: Origin::Runtime { instance: id },
            },
        );
        let mut full = binding.clone();
        full.insert(var, runtime.clone());
        let owqg = self.owqgs[k.0].clone();
        for fact in &owqg.facts {
            if let Some(a) = fact.instantiate(&full) {
                self.facts.insert(a);
            }
        }
        self.add_template_goals(&owqg, &full, id);
        self.instances.insert(
            id,
            Instance {
                owqg: k,
                binding,
                runtime,
                state: InstanceState::Open,
            },
        );
        id
    }

    /// Instantiates the goal templates of `owqg` under `binding`.
    pub(crate) fn add_template_goals(&mut self, owqg: &Owqg, binding: &Binding, id: InstanceId) {
        for g in &owqg.goals {
            if let Some(atom) = g.template.instantiate(binding) {
                self.add_goal(Goal {
                    formula: GoalFormula::atom(&atom),
                    reward: g.reward,
                    deadline: g.deadline,
                    source: GoalSource::Owqg { instance: id },
                });
            }
        }
    }

    /// Removes an open instance's runtime object, its facts and goals.
    pub(crate) fn retire_runtime(&mut self, id: InstanceId) {
        let Some(runtime) = self.instances.get(&id).map(|i| i.runtime.clone()) else {
            return;
        };
        self.objects.remove(&runtime);
        let mentions = |a: &Atom| a.args.contains(&runtime);
        self.facts.retain(|a| !mentions(a));
        self.values.retain(|a, _| !mentions(a));
        self.goals.retain(|_, g| !g.formula.mentions(&runtime));
    }

    /// Drops an open instance without sensing.
    pub fn drop_instance(&mut self, id: InstanceId, reason: &str) {
        if self.instances.get(&id).map(|i| &i.state) != Some(&InstanceState::Open) {
            return;
        }
        self.retire_runtime(id);
        if let Some(i) = self.instances.get_mut(&id) {
            i.state = InstanceState::Dropped {
                reason: reason.to_string(),
            };
        }
    }

    /// The open instance whose runtime object is `name`.
    pub fn instance_of_runtime(&self, name: &str) -> Option<InstanceId> {
        self.instances
            .iter()
            .find(|(_, i)| i.runtime == name && i.state == InstanceState::Open)
            .map(|(id, _)| *id)
    }

    /// The ground closure condition of an instance.
    pub fn closure_of(&self, id: InstanceId) -> Option<Atom> {
        let i = self.instances.get(&id)?;
        let o = self.owqgs.get(i.owqg.0)?;
        let mut b = i.binding.clone();
        b.insert(o.sense.0.clone(), i.runtime.clone());
        o.closure.instantiate(&b)
    }

    /// Ground closure conditions of the open instances.
    pub fn open_closures(&self) -> BTreeMap<Atom, InstanceId> {
        self.instances
            .iter()
            .filter(|(_, i)| i.state == InstanceState::Open)
            .filter_map(|(id, _)| Some((self.closure_of(*id)?, *id)))
            .collect()
    }
}

impl fmt::Display for OpenProblem {
    /// A stable dump: objects (runtime ones marked `[runtime]`), facts,
    /// values, goals and instances.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "problem {} at {:.3}", self.name, self.now)?;
        writeln!(f, "objects:")?;
        for (n, o) in &self.objects {
            let mark = match o.origin {
                Origin::Known => "",
                Origin::Sensed => " [sensed]",
                Origin::Runtime { .. } => " [runtime]",
            };
            writeln!(f, "  {n} - {}{mark}", o.type_name)?;
        }
        writeln!(f, "facts:")?;
        for a in &self.facts {
            writeln!(f, "  {a}")?;
        }
        for (a, v) in &self.values {
            writeln!(f, "  (= {a} {v})")?;
        }
        writeln!(f, "goals:")?;
        for (id, g) in &self.goals {
            write!(f, "  g{} {}", id.0, g.formula)?;
            match g.reward {
                Some(r) => write!(f, " [{r}] soft")?,
                None => write!(f, " hard")?,
            }
            if let Some(d) = g.deadline {
                write!(f, " by {d:.3}")?;
            }
            writeln!(f)?;
        }
        self.fmt_timed(f)?;
        writeln!(f, "owqg instances:")?;
        for (id, i) in &self.instances {
            let binding: Vec<String> = i.binding.iter().map(|(k, v)| format!("?{k}={v}")).collect();
            let state = match &i.state {
                InstanceState::Open => "open".to_string(),
                InstanceState::Closed { found } if found.is_empty() => {
                    "closed, nothing found".into()
                }
                InstanceState::Closed { found } => format!("closed, found {}", found.join(" ")),
                InstanceState::Dropped { reason } => format!("dropped: {reason}"),
            };
            writeln!(f, "  i{} {} {} {state}", id.0, i.runtime, binding.join(" "))?;
        }
        Ok(())
    }
}

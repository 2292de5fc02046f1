//! The typed planning task: what grounding, search, validation and the
//! open-world machinery work on.
//!
//! Nothing here depends on PDDL syntax. Every name is interned once and
//! referred to by a small id ([`TypeId`], [`ObjectId`], [`PredicateId`],
//! [`FunctionId`]); variables are indices into the [`Variable`] table of
//! their scope (an action, an axiom, the goals, an open goal). Names are
//! matched case-insensitively and displayed with the spelling of their first
//! declaration (`cmdrZ` stays `cmdrZ`).

use crate::source::Span;
use std::collections::{BTreeMap, BTreeSet};

pub use crate::syntax::pddl::ast::{AssignOp, BinOp, CompareOp, Quantifier, TimeSpec};

mod task;
pub use task::*;

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub u32);
        impl $name {
            /// The id as an index into its table.
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}

id_type!(
    /// A type; `TypeId(0)` is `object`.
    TypeId
);
id_type!(
    /// An object or constant.
    ObjectId
);
id_type!(
    /// A predicate.
    PredicateId
);
id_type!(
    /// A numeric (or object) function.
    FunctionId
);
id_type!(
    /// A variable of one scope.
    VarId
);

/// Where a type or object comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Origin {
    /// Built into PDDL (`object`).
    Builtin,
    /// The domain (`:types`, `:constants`).
    Domain,
    /// The problem (`:objects`, cindy's problem `:types`).
    Problem,
    /// Created while running (OWQG runtime objects such as `medkit!1`, types
    /// learnt from a human).
    Runtime,
}

/// A type and its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeDef {
    /// Display name.
    pub name: String,
    /// The parent type; `None` only for `object`.
    pub parent: Option<TypeId>,
    /// Who declared it.
    pub origin: Origin,
}

/// An object or constant.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Display name.
    pub name: String,
    /// Its declared types (usually one; an object declared twice with two
    /// types has both).
    pub types: Vec<TypeId>,
    /// Domain constant, problem object or runtime object.
    pub origin: Origin,
}

impl Object {
    /// Whether the system created this object at run time (OWQG).
    pub fn is_runtime(&self) -> bool {
        self.origin == Origin::Runtime
    }
}

/// A typed parameter of a predicate or function.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Name without `?`.
    pub name: String,
    /// Accepted types (more than one for `(either …)`).
    pub types: Vec<TypeId>,
}

/// A predicate.
#[derive(Clone, Debug, PartialEq)]
pub struct Predicate {
    /// Display name.
    pub name: String,
    /// Parameters.
    pub params: Vec<Param>,
    /// Whether an axiom (`:derived`) defines it.
    pub derived: bool,
}

/// A function.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// Display name.
    pub name: String,
    /// Parameters.
    pub params: Vec<Param>,
    /// `None` for numeric functions, the type for object fluents.
    pub object_type: Option<TypeId>,
}

/// A variable of one scope.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name without `?`.
    pub name: String,
    /// Accepted types.
    pub types: Vec<TypeId>,
}

/// An argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    /// A constant or object.
    Object(ObjectId),
    /// A variable of the enclosing scope.
    Var(VarId),
}

/// A lifted atom.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Atom {
    /// The predicate.
    pub predicate: PredicateId,
    /// Its arguments.
    pub args: Vec<Term>,
}

impl Atom {
    /// The ground atom under a binding of the scope's variables; `None` if a
    /// variable is unbound.
    pub fn ground(&self, bind: impl Fn(VarId) -> Option<ObjectId>) -> Option<GroundAtom> {
        let args = self
            .args
            .iter()
            .map(|t| match t {
                Term::Object(o) => Some(*o),
                Term::Var(v) => bind(*v),
            })
            .collect::<Option<Vec<_>>>()?;
        Some(GroundAtom {
            predicate: self.predicate,
            args,
        })
    }
}

/// A lifted function application.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FluentRef {
    /// The function.
    pub function: FunctionId,
    /// Its arguments.
    pub args: Vec<Term>,
}

/// A numeric expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant.
    Number(f64),
    /// A function value.
    Fluent(FluentRef),
    /// `?duration` of the enclosing durative action.
    Duration,
    /// `(total-time)` in a metric.
    TotalTime,
    /// `(is-violated p)` in a metric: how many times `p` is violated.
    IsViolated(String),
    /// `(- e)`.
    Neg(Box<Expr>),
    /// `(op a b)`.
    Op(BinOp, Box<Expr>, Box<Expr>),
}

/// A condition (precondition, goal, effect condition).
#[derive(Clone, Debug, PartialEq)]
pub enum Condition {
    /// Always true (an empty precondition).
    True,
    /// A predicate holds.
    Atom(Atom),
    /// Two terms denote the same object.
    Equal(Term, Term),
    /// Negation.
    Not(Box<Condition>),
    /// Conjunction.
    And(Vec<Condition>),
    /// Disjunction.
    Or(Vec<Condition>),
    /// `a → b`.
    Imply(Box<Condition>, Box<Condition>),
    /// Universal quantification over variables of the scope.
    Forall(Vec<VarId>, Box<Condition>),
    /// Existential quantification over variables of the scope.
    Exists(Vec<VarId>, Box<Condition>),
    /// Numeric comparison.
    Compare(CompareOp, Expr, Expr),
    /// A named preference (in a precondition; goal preferences live in
    /// [`Goals::preferences`]).
    Preference(String, Box<Condition>),
    /// A condition at a time point of a durative action (only inside
    /// conditional effects of durative actions).
    Timed(TimeSpec, Box<Condition>),
}

/// One simple effect, with the `forall` variables and `when` condition that
/// guard it (nested `and`/`forall`/`when` are flattened when lowering).
#[derive(Clone, Debug, PartialEq)]
pub struct Effect {
    /// Universally quantified variables (from enclosing `forall`s).
    pub forall: Vec<VarId>,
    /// The `when` condition (`Condition::True` when unconditional).
    pub condition: Condition,
    /// What happens.
    pub kind: EffectKind,
}

/// What a simple effect does.
#[derive(Clone, Debug, PartialEq)]
pub enum EffectKind {
    /// Makes an atom true.
    Add(Atom),
    /// Makes an atom false.
    Delete(Atom),
    /// Changes a function value.
    Numeric {
        /// `assign`, `increase`, ….
        op: AssignOp,
        /// The changed function.
        fluent: FluentRef,
        /// The operand (may use `?duration`).
        value: Expr,
    },
}

/// `(op ?duration value)`.
#[derive(Clone, Debug, PartialEq)]
pub struct DurationConstraint {
    /// `=`, `<=`, `>=`, `<`, `>`.
    pub op: CompareOp,
    /// The bound.
    pub value: Expr,
}

/// An action schema.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    /// Display name.
    pub name: String,
    /// The parameters, in order (indices into `vars`).
    pub params: Vec<VarId>,
    /// Every variable of the action: parameters first, then quantified ones.
    pub vars: Vec<Variable>,
    /// Conditions and effects.
    pub body: ActionBody,
}

/// Instantaneous or durative.
#[derive(Clone, Debug, PartialEq)]
pub enum ActionBody {
    /// A classical action.
    Instant {
        /// Precondition.
        precondition: Condition,
        /// Effects.
        effects: Vec<Effect>,
    },
    /// A PDDL 2.1 durative action.
    Durative(Box<DurativeBody>),
}

/// The parts of a durative action.
#[derive(Clone, Debug, PartialEq)]
pub struct DurativeBody {
    /// Duration constraints (all must hold); empty means any duration.
    pub duration: Vec<DurationConstraint>,
    /// `at start` conditions.
    pub at_start: Condition,
    /// `over all` conditions.
    pub over_all: Condition,
    /// `at end` conditions.
    pub at_end: Condition,
    /// `at start` effects.
    pub start_effects: Vec<Effect>,
    /// `at end` effects.
    pub end_effects: Vec<Effect>,
}

impl Action {
    /// Whether this is a durative action.
    pub fn is_durative(&self) -> bool {
        matches!(self.body, ActionBody::Durative(_))
    }
}

/// Where a construct was written, when it was read from a file, so that
/// a stage after lowering (the open-world planner refusing a goal form,
/// say) can point at it. Not part of what a task means: equality ignores
/// it, so a task printed and read back, or built in memory, equals the one
/// it came from.
#[derive(Clone, Copy, Debug, Default)]
pub struct Loc(pub Option<Span>);

impl Loc {
    /// Written at `span`.
    pub fn at(span: Span) -> Loc {
        Loc(Some(span))
    }

    /// Where it was written, if it was.
    pub fn span(self) -> Option<Span> {
        self.0
    }

    /// `d` pointing here with `label`, for a stage after lowering that
    /// refuses the construct (when it was read from a file and `d` points
    /// nowhere yet).
    pub fn point(self, d: crate::diag::Diagnostic, label: &str) -> crate::diag::Diagnostic {
        match self.0 {
            Some(span) if d.primary_span().is_none() => d.with_primary(span, label),
            _ => d,
        }
    }
}

impl PartialEq for Loc {
    fn eq(&self, _: &Loc) -> bool {
        true
    }
}

/// A derived predicate's rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Axiom {
    /// The derived predicate.
    pub predicate: PredicateId,
    /// Its parameters (indices into `vars`).
    pub params: Vec<VarId>,
    /// Parameters, then quantified variables.
    pub vars: Vec<Variable>,
    /// When it holds.
    pub body: Condition,
    /// The `(:derived …)` it was read from.
    pub loc: Loc,
}

/// A ground atom.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundAtom {
    /// The predicate.
    pub predicate: PredicateId,
    /// The objects.
    pub args: Vec<ObjectId>,
}

/// A ground function application.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundFluent {
    /// The function.
    pub function: FunctionId,
    /// The objects.
    pub args: Vec<ObjectId>,
}

/// What a timed initial literal does.
#[derive(Clone, Debug, PartialEq)]
pub enum TimedEvent {
    /// The atom becomes true.
    Add(GroundAtom),
    /// The atom becomes false.
    Delete(GroundAtom),
    /// The function takes the value.
    Assign(GroundFluent, f64),
}

/// `(at 10 (p a))`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedLiteral {
    /// When, in time units from the start.
    pub time: f64,
    /// What happens.
    pub event: TimedEvent,
    /// The `(at T …)` it was read from.
    pub loc: Loc,
}

/// The initial state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Init {
    /// True atoms (closed world: everything else is false).
    pub facts: BTreeSet<GroundAtom>,
    /// Function values (undefined when absent).
    pub values: BTreeMap<GroundFluent, f64>,
    /// Timed initial literals, in time order.
    pub timed: Vec<TimedLiteral>,
}

/// A goal with its reward and deadline.
#[derive(Clone, Debug, PartialEq)]
pub struct GoalItem {
    /// The formula, over the variables of its scope.
    pub condition: Condition,
    /// `Some(r)` for a soft goal worth `r` (`[100] - soft`); `None` for a
    /// hard goal.
    pub reward: Option<f64>,
    /// The goal must hold by this time (`(within 300 …)`).
    pub deadline: Option<f64>,
    /// The goal it was read from (for the problem's merged hard goal, from
    /// its first hard goal to its last).
    pub loc: Loc,
}

impl GoalItem {
    /// Whether the plan may skip this goal.
    pub fn is_soft(&self) -> bool {
        self.reward.is_some()
    }
}

/// A PDDL3 goal preference.
#[derive(Clone, Debug, PartialEq)]
pub struct Preference {
    /// Its name (`p0`, or `anonymous` when unnamed).
    pub name: String,
    /// Variables of enclosing `forall`s (one preference per binding).
    pub forall: Vec<VarId>,
    /// The preferred condition.
    pub condition: Condition,
    /// The `(preference …)` it was read from.
    pub loc: Loc,
}

/// Everything the problem asks for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Goals {
    /// Variables bound by quantifiers in goal formulas.
    pub vars: Vec<Variable>,
    /// Hard and reward-carrying soft goals, in file order.
    pub items: Vec<GoalItem>,
    /// PDDL3 preferences (their costs are in [`Task::preference_costs`]).
    pub preferences: Vec<Preference>,
}

/// An open-world quantified goal (paper, section 5.1).
#[derive(Clone, Debug, PartialEq)]
pub struct OpenGoal {
    /// `forall` (every object of the quantified type) or `exists` (one).
    /// A block without a quantifier is a `forall` over no variables.
    pub quantifier: Quantifier,
    /// The block's variables: quantified ones first, then the sensed one.
    pub vars: Vec<Variable>,
    /// The quantified variables (`?r - room`).
    pub quantified: Vec<VarId>,
    /// The sensed variable (`?mk`).
    pub sense_var: VarId,
    /// The sensed type (`medkit`); runtime objects get this type.
    pub sense_type: TypeId,
    /// The closure condition (`(lookedfor ?mk ?r)`): once true, sensing is done.
    pub closure: Atom,
    /// What holds of a sensed object (`(hascolor ?mk white)`).
    pub facts: Vec<Atom>,
    /// The goals each instance adds.
    pub goals: Vec<GoalItem>,
    /// The `(:open …)` block it was read from.
    pub loc: Loc,
}

/// The metric.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// `maximize` or `minimize`.
    pub maximize: bool,
    /// The expression.
    pub expr: Expr,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> Task {
        let mut t = Task::empty();
        let item = t.add_type("item", TypeId(0), Origin::Domain).unwrap();
        let medkit = t.add_type("medkit", item, Origin::Domain).unwrap();
        let room = t.add_type("room", TypeId(0), Origin::Domain).unwrap();
        t.add_object("Room1", room, Origin::Problem).unwrap();
        t.add_object("kit", medkit, Origin::Problem).unwrap();
        t.add_predicate(Predicate {
            name: "in".into(),
            params: vec![
                Param {
                    name: "i".into(),
                    types: vec![item],
                },
                Param {
                    name: "r".into(),
                    types: vec![room],
                },
            ],
            derived: false,
        })
        .unwrap();
        t
    }

    #[test]
    fn names_are_case_insensitive_and_keep_their_spelling() {
        let t = task();
        let r = t.object_id("ROOM1").unwrap();
        assert_eq!(t.object(r).name, "Room1");
        assert!(t.type_id("MedKit").is_some());
    }

    #[test]
    fn subtypes_and_objects_of() {
        let t = task();
        let (item, medkit, room) = (
            t.type_id("item").unwrap(),
            t.type_id("medkit").unwrap(),
            t.type_id("room").unwrap(),
        );
        assert!(t.is_subtype(medkit, item));
        assert!(t.is_subtype(medkit, TypeId(0)));
        assert!(!t.is_subtype(item, medkit));
        assert_eq!(t.objects_of(&[item]), vec![t.object_id("kit").unwrap()]);
        assert_eq!(t.objects_of(&[room, item]).len(), 2);
    }

    #[test]
    fn runtime_objects_get_fresh_names() {
        let mut t = task();
        let medkit = t.type_id("medkit").unwrap();
        let a = t.add_runtime_object("medkit", medkit).unwrap();
        let b = t.add_runtime_object("medkit", medkit).unwrap();
        assert_eq!(t.object(a).name, "medkit!1");
        assert_eq!(t.object(b).name, "medkit!2");
        assert!(t.object(b).is_runtime());
        assert_eq!(
            t.add_object("KIT", medkit, Origin::Runtime),
            Err(AddError::Exists("KIT".into()))
        );
    }

    #[test]
    fn ground_atoms_by_name_are_type_checked() {
        let t = task();
        assert!(t.ground_atom("in", &["kit", "room1"]).is_ok());
        assert!(
            t.ground_atom("in", &["room1", "kit"])
                .unwrap_err()
                .contains("does not fit")
        );
        assert!(
            t.ground_atom("in", &["kit"])
                .unwrap_err()
                .contains("takes 2")
        );
        assert!(t.ground_atom("on", &[]).is_err());
    }

    #[test]
    fn lifted_atoms_ground_under_a_binding() {
        let t = task();
        let kit = t.object_id("kit").unwrap();
        let room = t.object_id("room1").unwrap();
        let atom = Atom {
            predicate: PredicateId(0),
            args: vec![Term::Var(VarId(0)), Term::Object(room)],
        };
        let g = atom.ground(|v| (v == VarId(0)).then_some(kit)).unwrap();
        assert_eq!(t.show_ground_atom(&g), "(in kit Room1)");
        assert!(atom.ground(|_| None).is_none());
    }
}

//! The ground task: facts and numeric fluents as dense ids, ground durative
//! and instantaneous actions with at-start / over-all / at-end parts, timed
//! initial literals, hard goals, soft goals with rewards, and the metric.
//!
//! This is the only form the planner and the validator see. It is built by
//! the grounder from the typed task model, or by hand in tests; it knows
//! nothing of PDDL syntax.

use super::expr::{NumCond, NumEffect, NumExpr};
use crate::pddl::{GroundAtom, ObjectId};
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;
use std::fmt;

/// Index of a ground fact (a ground atom that can change, or an artificial
/// fact the grounder introduced).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactId(pub u32);

/// Index of a numeric fluent that changes during planning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FluentId(pub u32);

/// Index of a ground action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ActionId(pub u32);

/// A conjunction of fact literals and numeric comparisons: the one condition
/// shape the search evaluates (the grounder splits disjunctions).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Condition {
    /// Facts that must hold.
    pub pos: Vec<FactId>,
    /// Facts that must not hold.
    pub neg: Vec<FactId>,
    /// Numeric comparisons that must hold.
    pub num: Vec<NumCond>,
}

impl Condition {
    /// Whether the condition is trivially true.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty() && self.neg.is_empty() && self.num.is_empty()
    }

    /// Sorts and deduplicates the literal lists, so dumps are stable.
    pub fn normalize(&mut self) {
        self.pos.sort();
        self.pos.dedup();
        self.neg.sort();
        self.neg.dedup();
    }

    /// Whether the condition holds for a fact membership test and fluent
    /// values.
    pub fn holds(&self, has: impl Fn(FactId) -> bool, values: &[f64], duration: f64) -> bool {
        self.pos.iter().all(|&f| has(f))
            && self.neg.iter().all(|&f| !has(f))
            && self.num.iter().all(|c| c.holds(values, duration))
    }
}

/// An effect that fires only when its condition holds (in the state before
/// the happening).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConditionalEffect {
    /// When the effect fires.
    pub when: Condition,
    /// The effect.
    pub effect: Effect,
}

/// What one happening changes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Effect {
    /// Facts made true.
    pub add: Vec<FactId>,
    /// Facts made false (applied before `add`).
    pub del: Vec<FactId>,
    /// Numeric updates, all evaluated in the state before the happening.
    pub num: Vec<NumEffect>,
}

impl Effect {
    /// Whether the effect changes nothing.
    pub fn is_empty(&self) -> bool {
        self.add.is_empty() && self.del.is_empty() && self.num.is_empty()
    }

    /// Sorts and deduplicates the literal lists.
    pub fn normalize(&mut self) {
        self.add.sort();
        self.add.dedup();
        self.del.sort();
        self.del.dedup();
    }
}

/// One instant of an action: the condition checked just before it and the
/// effects it has (unconditional and conditional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snap {
    /// Checked in the state just before the happening.
    pub pre: Condition,
    /// Unconditional effects.
    pub eff: Effect,
    /// Conditional effects (`when`).
    pub cond_eff: Vec<ConditionalEffect>,
}

/// How long a durative action takes: bounds evaluated in the state where it
/// starts. `min == max` for the common `(= ?duration …)`.
#[derive(Clone, Debug, PartialEq)]
pub struct DurationBounds {
    /// Lower bound (inclusive), if any.
    pub min: Option<NumExpr>,
    /// Upper bound (inclusive), if any.
    pub max: Option<NumExpr>,
}

impl DurationBounds {
    /// A fixed duration.
    pub fn fixed(value: f64) -> DurationBounds {
        DurationBounds {
            min: Some(NumExpr::Const(value)),
            max: Some(NumExpr::Const(value)),
        }
    }

    /// The duration the planner chooses in a state: the lower bound when
    /// there is one (short actions keep makespans short), else the upper
    /// bound, else one time unit. `None` when the bounds are undefined or
    /// contradictory.
    pub fn choose(&self, values: &[f64]) -> Option<f64> {
        let lo = self.min.as_ref().map(|e| e.eval(values, 0.0));
        let hi = self.max.as_ref().map(|e| e.eval(values, 0.0));
        let chosen = match (lo, hi) {
            (Some(l), Some(h)) if l.is_finite() && h.is_finite() && l <= h + 1e-9 => l.max(0.0),
            (Some(l), None) if l.is_finite() => l.max(0.0),
            (None, Some(h)) if h.is_finite() && h >= 0.0 => h.min(1.0),
            (None, None) => 1.0,
            _ => return None,
        };
        Some(chosen)
    }

    /// Whether `d` satisfies the bounds (with tolerance `tol`).
    pub fn admits(&self, values: &[f64], d: f64, tol: f64) -> bool {
        let lo_ok = self
            .min
            .as_ref()
            .is_none_or(|e| e.eval(values, 0.0).is_finite() && d >= e.eval(values, 0.0) - tol);
        let hi_ok = self
            .max
            .as_ref()
            .is_none_or(|e| e.eval(values, 0.0).is_finite() && d <= e.eval(values, 0.0) + tol);
        lo_ok && hi_ok
    }
}

/// Which schema a ground action instantiates and with which objects, by
/// their ids in the typed task it was grounded from: what later stages
/// (the open-world wrapper, the executive) read instead of the name.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ActionCall {
    /// The schema's index in [`crate::pddl::Task::actions`].
    pub schema: u32,
    /// The objects bound to its parameters, in order.
    pub args: Vec<ObjectId>,
}

/// A ground action. Instantaneous actions use only `start`; durative ones
/// have all three parts and a duration.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundAction {
    /// The action's name and arguments, e.g. `move cindy r1 h1` (for
    /// printing plans).
    pub name: String,
    /// Its schema and arguments as ids; `None` for artificial actions and
    /// actions built by hand.
    pub call: Option<ActionCall>,
    /// `Some` for durative actions.
    pub duration: Option<DurationBounds>,
    /// At start (or the whole action, when instantaneous).
    pub start: Snap,
    /// Must hold over the open interval between start and end.
    pub over_all: Condition,
    /// At end.
    pub end: Snap,
    /// Estimated cost in the metric (static part of the metric's increase),
    /// used by partial-satisfaction goal selection.
    pub cost: f64,
    /// Introduced by the grounder (e.g. to reach a disjunctive goal); never
    /// printed in plans.
    pub artificial: bool,
}

impl GroundAction {
    /// Whether the action is durative.
    pub fn is_durative(&self) -> bool {
        self.duration.is_some()
    }

    /// The artificial actions `reach-NAME-k`, one per alternative, each
    /// making `fact` true when its alternative holds: how the search reaches
    /// a goal with several alternatives (the grounder's disjunctive goals,
    /// owq's compound problem goals).
    pub fn reaching(name: &str, fact: FactId, alternatives: &[Condition]) -> Vec<GroundAction> {
        alternatives
            .iter()
            .enumerate()
            .map(|(k, alt)| GroundAction {
                name: format!("reach-{name}-{k}"),
                duration: None,
                start: Snap {
                    pre: alt.clone(),
                    eff: Effect {
                        add: vec![fact],
                        ..Effect::default()
                    },
                    cond_eff: Vec::new(),
                },
                call: None,
                over_all: Condition::default(),
                end: Snap::default(),
                cost: 0.0,
                artificial: true,
            })
            .collect()
    }
}

/// A literal that becomes true or false at a fixed time (PDDL 2.2).
#[derive(Clone, Debug, PartialEq)]
pub struct TimedLiteral {
    /// When.
    pub time: f64,
    /// Which fact.
    pub fact: FactId,
    /// Made true (`true`) or false.
    pub value: bool,
}

/// A goal that may be skipped, worth `reward` when reached (paper §5.1:
/// `(:goal (found ?mk ?r) [100] - soft)`; PDDL3 preferences with their
/// `is-violated` weight).
#[derive(Clone, Debug, PartialEq)]
pub struct SoftGoal {
    /// The preference name, or a generated one.
    pub name: String,
    /// What must hold at the end of the plan, as the search sees it (for a
    /// disjunctive goal: the artificial fact its achievers add).
    pub condition: Condition,
    /// The exact goal as alternatives (any one suffices); empty when
    /// `condition` is exact.
    pub alternatives: Vec<Condition>,
    /// Net-benefit gain when it holds.
    pub reward: f64,
    /// The goal counts only if reached by this time.
    pub deadline: Option<f64>,
}

impl SoftGoal {
    /// Whether the goal holds (exactly, by its alternatives when it has them).
    pub fn holds(&self, has: impl Fn(FactId) -> bool + Copy, values: &[f64]) -> bool {
        if self.alternatives.is_empty() {
            self.condition.holds(has, values, 0.0)
        } else {
            self.alternatives.iter().any(|c| c.holds(has, values, 0.0))
        }
    }
}

/// A hard goal literal with an optional deadline (reached by then and kept
/// to the end of the plan).
#[derive(Clone, Debug, PartialEq)]
pub struct GoalDeadline {
    /// The fact.
    pub fact: FactId,
    /// Latest time at which it must first hold.
    pub deadline: f64,
}

/// Terms of the plan metric.
#[derive(Clone, Debug, PartialEq)]
pub enum MetricExpr {
    /// A number.
    Const(f64),
    /// A changing fluent's final value.
    Fluent(FluentId),
    /// The makespan.
    TotalTime,
    /// 1 when soft goal `i` is not reached, else 0.
    Violated(usize),
    /// Sum.
    Add(Box<MetricExpr>, Box<MetricExpr>),
    /// Difference.
    Sub(Box<MetricExpr>, Box<MetricExpr>),
    /// Product.
    Mul(Box<MetricExpr>, Box<MetricExpr>),
    /// Quotient.
    Div(Box<MetricExpr>, Box<MetricExpr>),
}

impl MetricExpr {
    /// Evaluates the metric for final fluent values, a makespan and which
    /// soft goals are violated.
    pub fn eval(&self, values: &[f64], makespan: f64, violated: &[bool]) -> f64 {
        match self {
            MetricExpr::Const(c) => *c,
            MetricExpr::Fluent(f) => values.get(f.0 as usize).copied().unwrap_or(f64::NAN),
            MetricExpr::TotalTime => makespan,
            MetricExpr::Violated(i) => {
                if violated.get(*i).copied().unwrap_or(false) {
                    1.0
                } else {
                    0.0
                }
            }
            MetricExpr::Add(a, b) => {
                a.eval(values, makespan, violated) + b.eval(values, makespan, violated)
            }
            MetricExpr::Sub(a, b) => {
                a.eval(values, makespan, violated) - b.eval(values, makespan, violated)
            }
            MetricExpr::Mul(a, b) => {
                a.eval(values, makespan, violated) * b.eval(values, makespan, violated)
            }
            MetricExpr::Div(a, b) => {
                a.eval(values, makespan, violated) / b.eval(values, makespan, violated)
            }
        }
    }
}

impl fmt::Display for MetricExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MetricExpr::Const(c) => write!(f, "{}", super::expr::fmt_num(*c)),
            MetricExpr::Fluent(id) => write!(f, "f{}", id.0),
            MetricExpr::TotalTime => f.write_str("(total-time)"),
            MetricExpr::Violated(i) => write!(f, "(is-violated #{i})"),
            MetricExpr::Add(a, b) => write!(f, "(+ {a} {b})"),
            MetricExpr::Sub(a, b) => write!(f, "(- {a} {b})"),
            MetricExpr::Mul(a, b) => write!(f, "(* {a} {b})"),
            MetricExpr::Div(a, b) => write!(f, "(/ {a} {b})"),
        }
    }
}

/// What the plan should optimise.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// `true` for `minimize`.
    pub minimize: bool,
    /// The expression.
    pub expr: MetricExpr,
}

/// One ground fact: its typed atom, what later stages read, and its
/// printed name, for dumps, plans and messages only.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GroundFact {
    /// Predicate and object ids in the task it was grounded from; `None`
    /// for artificial facts (`(goal-0-reached)`), facts over objects that
    /// left, and facts of tasks built by hand.
    pub atom: Option<GroundAtom>,
    /// `(at cindy r1)`.
    pub name: String,
}

impl GroundFact {
    /// A fact with no typed atom: an artificial one, or one of a task built
    /// by hand.
    pub fn named(name: impl Into<String>) -> GroundFact {
        GroundFact {
            atom: None,
            name: name.into(),
        }
    }
}

impl From<&str> for GroundFact {
    fn from(name: &str) -> GroundFact {
        GroundFact::named(name)
    }
}

impl From<String> for GroundFact {
    fn from(name: String) -> GroundFact {
        GroundFact::named(name)
    }
}

/// A fully ground planning task.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroundTask {
    /// The domain's name.
    pub domain: String,
    /// The problem's name.
    pub problem: String,
    /// The facts, indexed by [`FactId`]: typed atoms with their printed
    /// names ([`GroundTask::atom`], [`GroundTask::fact_name`]).
    pub facts: Vec<GroundFact>,
    /// Fluent names, `(fuel plane1)`, indexed by [`FluentId`].
    pub fluents: Vec<String>,
    /// Facts true initially.
    pub init: Vec<FactId>,
    /// Initial fluent values (NaN = undefined).
    pub init_values: Vec<f64>,
    /// The actions, indexed by [`ActionId`].
    pub actions: Vec<GroundAction>,
    /// Timed initial literals, sorted by time.
    pub timed_literals: Vec<TimedLiteral>,
    /// What must hold at the end, as the search sees it (disjunctive parts
    /// replaced by artificial facts).
    pub goal: Condition,
    /// Disjunctive parts of the hard goal, exactly: each entry must have one
    /// alternative that holds.
    pub goal_disjunctions: Vec<Vec<Condition>>,
    /// Facts the grounder introduced (made true only by artificial actions);
    /// the validator ignores them and checks the exact goals instead.
    pub artificial_facts: Vec<FactId>,
    /// Deadlines on some hard goal facts.
    pub goal_deadlines: Vec<GoalDeadline>,
    /// Goals worth a reward.
    pub soft_goals: Vec<SoftGoal>,
    /// The metric, if the problem has one.
    pub metric: Option<Metric>,
    /// PDDL3 state-trajectory constraints, ground; checked by the
    /// validator through [`super::constraints::evaluate`].
    pub constraints: Vec<super::constraints::GroundConstraint>,
}

impl GroundTask {
    /// A typed atom → fact index, for looking facts up by their atoms.
    pub fn atom_index(&self) -> FxHashMap<&GroundAtom, FactId> {
        self.facts
            .iter()
            .enumerate()
            .filter_map(|(i, f)| Some((f.atom.as_ref()?, FactId(i as u32))))
            .collect()
    }

    /// A name → action index (names as in plans, without parentheses,
    /// lower case). A name has several actions when the grounder split a
    /// disjunctive precondition.
    pub fn action_index(&self) -> BTreeMap<String, Vec<ActionId>> {
        let mut index: BTreeMap<String, Vec<ActionId>> = BTreeMap::new();
        for (i, a) in self.actions.iter().enumerate() {
            if !a.artificial {
                index
                    .entry(a.name.to_lowercase())
                    .or_default()
                    .push(ActionId(i as u32));
            }
        }
        index
    }

    /// Whether any action is durative (else plans are sequential).
    pub fn is_temporal(&self) -> bool {
        self.actions.iter().any(GroundAction::is_durative)
    }

    /// The action with id `id`.
    pub fn action(&self, id: ActionId) -> &GroundAction {
        &self.actions[id.0 as usize]
    }

    /// The metric expressed as "lower is better" (negated for `maximize`).
    pub fn metric_to_minimize(&self, values: &[f64], makespan: f64, violated: &[bool]) -> f64 {
        match &self.metric {
            None => {
                if self.is_temporal() {
                    makespan
                } else {
                    0.0
                }
            }
            Some(m) => {
                let v = m.expr.eval(values, makespan, violated);
                if m.minimize { v } else { -v }
            }
        }
    }

    /// The net benefit of an outcome: rewards of the reached soft goals
    /// minus the action-cost part of the metric ([`GroundTask::cost`]).
    pub fn net_benefit(&self, values: &[f64], makespan: f64, violated: &[bool]) -> f64 {
        let rewards: f64 = self
            .soft_goals
            .iter()
            .zip(violated)
            .filter(|(_, v)| !**v)
            .map(|(g, _)| g.reward)
            .sum();
        // `+ 0.0` turns the -0.0 of an empty sum into 0.
        rewards - self.cost(values, makespan) + 0.0
    }

    /// The action-cost part of the metric: the metric ("lower is better")
    /// with every soft goal reached, minus its value for the empty plan, so
    /// a plan of no actions costs 0 and a metric of only `(total-time)`
    /// costs nothing.
    pub fn cost(&self, values: &[f64], makespan: f64) -> f64 {
        let none = vec![false; self.soft_goals.len()];
        match &self.metric {
            None => 0.0,
            Some(m) if m.expr == MetricExpr::TotalTime => 0.0,
            Some(_) => {
                let empty = self.metric_to_minimize(&self.init_values, 0.0, &none);
                let v = self.metric_to_minimize(values, makespan, &none);
                if empty.is_finite() { v - empty } else { v }
            }
        }
    }

    /// The typed atom of a fact, if it has one (see [`GroundFact::atom`]).
    pub fn atom(&self, f: FactId) -> Option<&GroundAtom> {
        self.facts.get(f.0 as usize).and_then(|f| f.atom.as_ref())
    }

    /// The printed name of a fact.
    pub fn fact_name(&self, f: FactId) -> &str {
        self.facts
            .get(f.0 as usize)
            .map_or("?", |f| f.name.as_str())
    }

    /// The printed name of a fluent.
    pub fn fluent_name(&self, f: FluentId) -> &str {
        self.fluents.get(f.0 as usize).map_or("?", String::as_str)
    }
}

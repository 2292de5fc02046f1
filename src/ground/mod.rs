//! Grounding a typed planning task by relaxed reachability.
//!
//! The output, [`GroundTask`], is what the planner searches and the
//! validator checks: facts and changing numeric fluents are dense ids,
//! static predicates and functions are compiled away (durations and costs
//! folded to numbers where they are static), and only actions reachable in
//! the delete-relaxation survive.
//!
//! Public API:
//! - [`GroundTask`] and its parts ([`GroundAction`], [`Snap`], [`Condition`],
//!   [`Effect`], [`SoftGoal`], [`TimedLiteral`], [`Metric`]); `Display` is the
//!   stable dump that `cindy ground` prints.
//! - [`ground`]`(task: &pddl::Task, &GroundOptions) -> Result<(GroundTask,
//!   GroundStats, Vec<Diagnostic>), Diagnostic>`: relaxed-reachability
//!   grounding with counts and phase times; warnings for ignored parts.
//! - [`earliest_times`]`(&GroundTask) -> Vec<f64>`: per fact, a lower bound
//!   on the time any plan can make it true (temporal relaxed reachability).
//! - [`ground_keeping`]: the same, also keeping the grounder's state
//!   ([`Reusable`]); [`extend`]`(previous: Reusable, task, &GroundOptions)`
//!   continues that grounding for a task that adds objects and facts
//!   (incremental grounding; from scratch, with the reason, otherwise).
//! - [`Nnf`]`<L>`: a ground formula in negation normal form over literals
//!   `L`, simplified as it is built, and its disjunctive normal form
//!   ([`Nnf::alternatives`], [`Nnf::conditions`]); the grounder's conditions
//!   and open-world goals (`owq`) are both one.

pub mod constraints;
mod dump;
pub mod earliest;
pub mod expr;
pub mod grounder;
mod mutex;
pub mod nnf;
mod relevance;
mod task;
mod tuples;

pub use constraints::{
    ConstraintOutcome, Formula, GroundConstraint, StateAt, evaluate, unenforced_constraints,
};
pub use earliest::earliest_times;
pub use grounder::{
    Fallback, GroundOptions, GroundStats, NotKept, Reusable, extend, ground, ground_keeping,
};

pub use expr::{Cmp, NumCond, NumEffect, NumExpr, UpdateOp};
pub use nnf::{GroundLit, Nnf, Resolved};
pub use task::{
    ActionCall, ActionId, Condition, ConditionalEffect, DurationBounds, Effect, FactId, FluentId,
    GoalDeadline, GroundAction, GroundFact, GroundTask, Metric, MetricExpr, Snap, SoftGoal,
    TimedLiteral,
};

//! Keeping the previous ground task: the cheapest incremental grounding,
//! tried by [`super::extend`] before it continues the fixpoint.
//!
//! When the new task only removes objects and static facts, changes the
//! initial state to facts the previous ground task has, and asks for
//! goal literals it already grounded for, relaxed reachability from the
//! new task reaches no more than before: the previous ground actions stay
//! valid, minus those over a removed object and those whose precondition
//! needed a removed static fact. Only the initial state and the goals are
//! rebuilt; relevance and mutexes are not run again (the previous goals'
//! relevance covers the new ones, and the new initial state is one the
//! previous could reach). Anything else is a [`NotKept`] reason, and the
//! fixpoint is continued or grounded from scratch instead.
//!
//! A removed static fact retires an action only where the grounder could
//! have used it in one known way: as a positive conjunct of a schema's
//! precondition over parameters and constants, instantiated with the
//! action's arguments. A static predicate with a removed fact that occurs
//! anywhere else (negated, in an effect condition, under a quantifier)
//! is [`NotKept::StaticFactRemoved`].

use super::Statics;
use super::extend::ObjectMap;
use super::schema::{conjunct_atoms, effects_of, predicates_in, schema_conditions};
use crate::ground::{Condition, FactId, GroundTask};
use crate::pddl::{self, GroundAtom, ObjectId, Task, Term};
use rustc_hash::{FxHashMap, FxHashSet};
use std::fmt;

/// Why [`super::extend`] could not keep the previous ground task (it then
/// continues the previous fixpoint, or grounds from scratch).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NotKept {
    /// The previous grounding did not keep its ground task.
    NoPreviousTask,
    /// The task has an object the previous one did not.
    NewObject,
    /// A static fact that did not hold before holds now.
    StaticFactAdded,
    /// A static fact was removed whose uses cannot be traced to actions
    /// (see the module docs).
    StaticFactRemoved,
    /// An initial value changed, appeared or went.
    ValueChanged,
    /// A fact of the initial state is not a fact of the previous task.
    InitOutsideTask,
    /// A goal that is not a literal the previous task was grounded for.
    NewGoal,
    /// The metric, the preferences or the constraints changed.
    ObjectiveChanged,
}

impl fmt::Display for NotKept {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NotKept::NoPreviousTask => "no previous ground task",
            NotKept::NewObject => "a new object",
            NotKept::StaticFactAdded => "a static fact was added",
            NotKept::StaticFactRemoved => "a static fact was removed where its uses are not traced",
            NotKept::ValueChanged => "an initial value changed",
            NotKept::InitOutsideTask => "an initial fact the previous task does not have",
            NotKept::NewGoal => "a goal the previous task was not grounded for",
            NotKept::ObjectiveChanged => "the metric, preferences or constraints changed",
        })
    }
}

/// The previous ground task, kept for `task`: its actions minus the
/// retired ones (ids in the new task's objects), with the new initial
/// state and goals, and how many actions were retired.
pub(super) fn keep(
    old: &Task,
    old_static: &FxHashSet<GroundAtom>,
    output: &GroundTask,
    task: &Task,
    map: &ObjectMap,
) -> Result<(GroundTask, usize), NotKept> {
    if map.to_new.iter().flatten().count() != task.objects.len() {
        return Err(NotKept::NewObject);
    }
    if old.metric != task.metric
        || !old.goals.preferences.is_empty()
        || !task.goals.preferences.is_empty()
        || !old.constraints.is_empty()
        || !task.constraints.is_empty()
    {
        return Err(NotKept::ObjectiveChanged);
    }
    let statics = Statics::of(task);
    let kept_static: FxHashSet<GroundAtom> =
        old_static.iter().filter_map(|a| map.atom(a)).collect();
    if statics.atoms.iter().any(|a| !kept_static.contains(a)) {
        return Err(NotKept::StaticFactAdded);
    }
    let removed: FxHashSet<&GroundAtom> = old_static
        .iter()
        .filter(|a| map.atom(a).is_none_or(|n| !statics.atoms.contains(&n)))
        .collect();
    same_values(old, task, map)?;
    let gates = traced_static_conditions(old, &removed)?;
    let mut out = output.clone();
    let retired = retire(&mut out, old, &gates, &removed, map);
    if !map.identity {
        remap(&mut out, map);
    }
    let index: FxHashMap<&GroundAtom, FactId> = out.atom_index();
    let mut init = Vec::with_capacity(task.init.facts.len());
    for a in task
        .init
        .facts
        .iter()
        .filter(|a| !statics.pred[a.predicate.index()])
    {
        init.push(*index.get(a).ok_or(NotKept::InitOutsideTask)?);
    }
    init.sort();
    let goal = literal_goals(old, task, map, &index)?;
    drop(index);
    out.init = init;
    out.goal = goal;
    out.goal_deadlines.clear();
    out.goal_disjunctions.clear();
    out.soft_goals.clear();
    out.problem.clone_from(&task.problem_name);
    Ok((out, retired))
}

/// Checks that the initial values are the previous ones (mapped).
fn same_values(old: &Task, task: &Task, map: &ObjectMap) -> Result<(), NotKept> {
    let mut kept = 0;
    for (k, v) in &old.init.values {
        let Some(nk) = map.fluent(k) else {
            continue;
        };
        kept += 1;
        if task
            .init
            .values
            .get(&nk)
            .is_none_or(|n| n.to_bits() != v.to_bits())
        {
            return Err(NotKept::ValueChanged);
        }
    }
    if kept != task.init.values.len() {
        return Err(NotKept::ValueChanged);
    }
    Ok(())
}

/// Per schema, the positive static atoms of its precondition's top-level
/// conjunction whose predicate has a removed fact: what the grounder
/// compiled away and a removed fact can falsify. An error when such a
/// predicate also occurs anywhere else.
fn traced_static_conditions<'t>(
    old: &'t Task,
    removed: &FxHashSet<&GroundAtom>,
) -> Result<Vec<Vec<&'t pddl::Atom>>, NotKept> {
    let mut touched = vec![false; old.predicates.len()];
    for a in removed {
        touched[a.predicate.index()] = true;
    }
    let mut gates = Vec::with_capacity(old.actions.len());
    for a in &old.actions {
        let mut top = Vec::new();
        let mut all = Vec::new();
        for c in schema_conditions(a) {
            conjunct_atoms(c, &mut top);
            predicates_in(c, &mut all);
        }
        for e in effects_of(a) {
            predicates_in(&e.condition, &mut all);
        }
        let mine: Vec<&pddl::Atom> = top
            .into_iter()
            .filter(|at| touched[at.predicate.index()])
            .collect();
        let traced = |at: &&pddl::Atom| {
            at.args.iter().all(|t| match t {
                Term::Object(_) => true,
                Term::Var(v) => a.params.contains(v),
            })
        };
        let occurrences = all.iter().filter(|p| touched[**p]).count();
        if occurrences != mine.len() || !mine.iter().all(traced) {
            return Err(NotKept::StaticFactRemoved);
        }
        gates.push(mine);
    }
    Ok(gates)
}

/// Drops from `out` the actions over a removed object and those whose
/// traced static condition (`gates`) is a removed fact; returns how many.
fn retire(
    out: &mut GroundTask,
    old: &Task,
    gates: &[Vec<&pddl::Atom>],
    removed: &FxHashSet<&GroundAtom>,
    map: &ObjectMap,
) -> usize {
    let before = out.actions.len();
    out.actions.retain(|action| {
        if action.artificial {
            return true;
        }
        let Some(call) = &action.call else {
            return true;
        };
        if call.args.iter().any(|o| map.to_new[o.index()].is_none()) {
            return false;
        }
        let gated = gates.get(call.schema as usize).is_some_and(|atoms| {
            atoms.iter().any(|at| {
                instance(at, &old.actions[call.schema as usize].params, &call.args)
                    .is_some_and(|g| removed.contains(&g))
            })
        });
        !gated
    });
    before - out.actions.len()
}

/// The ground atom of `at` with the schema's parameters `params` bound to
/// `args`.
fn instance(at: &pddl::Atom, params: &[pddl::VarId], args: &[ObjectId]) -> Option<GroundAtom> {
    let args = at
        .args
        .iter()
        .map(|t| match t {
            Term::Object(o) => Some(*o),
            Term::Var(v) => params
                .iter()
                .position(|p| p == v)
                .and_then(|k| args.get(k).copied()),
        })
        .collect::<Option<Vec<_>>>()?;
    Some(GroundAtom {
        predicate: at.predicate,
        args,
    })
}

/// Rewrites the typed atoms and action arguments of `out` in the new
/// task's object ids.
fn remap(out: &mut GroundTask, map: &ObjectMap) {
    for f in &mut out.facts {
        f.atom = f.atom.as_ref().and_then(|a| map.atom(a));
    }
    for a in &mut out.actions {
        if let Some(call) = &mut a.call
            && let Some(args) = map.args(&call.args)
        {
            call.args = args;
        }
    }
}

/// The new task's goals as one condition over `index`'s facts, when each
/// is a conjunction of hard literals (atoms or negated atoms over objects)
/// that the previous task's goals had too.
fn literal_goals(
    old: &Task,
    task: &Task,
    map: &ObjectMap,
    index: &FxHashMap<&GroundAtom, FactId>,
) -> Result<Condition, NotKept> {
    let mut before = FxHashSet::default();
    for item in &old.goals.items {
        for (a, positive) in literals(item).unwrap_or_default() {
            if let Some(a) = map.atom(&a) {
                before.insert((a, positive));
            }
        }
    }
    let mut goal = Condition::default();
    for item in &task.goals.items {
        for lit in literals(item).ok_or(NotKept::NewGoal)? {
            if !before.contains(&lit) {
                return Err(NotKept::NewGoal);
            }
            let fact = *index.get(&lit.0).ok_or(NotKept::NewGoal)?;
            if lit.1 {
                goal.pos.push(fact);
            } else {
                goal.neg.push(fact);
            }
        }
    }
    goal.normalize();
    Ok(goal)
}

/// The literals of a hard goal that is a conjunction of literals over
/// objects; `None` for any other goal.
fn literals(item: &pddl::GoalItem) -> Option<Vec<(GroundAtom, bool)>> {
    fn walk(c: &pddl::Condition, out: &mut Vec<(GroundAtom, bool)>) -> Option<()> {
        let (atom, positive) = match c {
            pddl::Condition::And(parts) => {
                return parts.iter().try_for_each(|p| walk(p, out));
            }
            pddl::Condition::Atom(a) => (a, true),
            pddl::Condition::Not(x) => match &**x {
                pddl::Condition::Atom(a) => (a, false),
                _ => return None,
            },
            _ => return None,
        };
        let args = atom
            .args
            .iter()
            .map(|t| match t {
                Term::Object(o) => Some(*o),
                Term::Var(_) => None,
            })
            .collect::<Option<Vec<_>>>()?;
        let atom = GroundAtom {
            predicate: atom.predicate,
            args,
        };
        out.push((atom, positive));
        Some(())
    }
    if item.reward.is_some() || item.deadline.is_some() {
        return None;
    }
    let mut out = Vec::new();
    walk(&item.condition, &mut out)?;
    Some(out)
}

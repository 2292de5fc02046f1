//! Ground actions in atoms: what the executive applies when an action
//! ran and the plan cut reads, translated from the ground task on demand.

use crate::ground::{self, ActionId, FactId, GroundTask};
use crate::world::{Atom, Command};
use std::collections::BTreeSet;
use std::sync::Arc;

/// One conditional effect of a ground action, in atoms.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WhenEffect {
    /// Facts that must hold for the effect to fire.
    pub pos: Vec<Atom>,
    /// Facts that must not hold.
    pub neg: Vec<Atom>,
    /// Made true when it fires.
    pub add: Vec<Atom>,
    /// Made false when it fires.
    pub del: Vec<Atom>,
}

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
    /// Conditional effects.
    pub when: Vec<WhenEffect>,
}

impl AtomPart {
    /// Every atom this instant may make true (unconditional and
    /// conditional adds).
    pub fn all_adds(&self) -> impl Iterator<Item = &Atom> {
        self.add.iter().chain(self.when.iter().flat_map(|w| &w.add))
    }
}

/// A ground action in atoms, kept so the executive can apply an executed
/// action's expected effects to the problem.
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

/// The ground actions of a grounding in atoms, built on demand by action
/// id ([`AtomActions::get`]): a plan uses a few dozen of the task's
/// actions, and translating every action into atoms each round cost more
/// than grounding them. Cloning is cheap (the task is shared with the
/// grounder's cache).
#[derive(Clone, Debug, Default)]
pub struct AtomActions {
    /// The ground task the actions come from (before goals were set).
    task: Arc<GroundTask>,
    /// When a reused grounding dropped actions (of retired objects and
    /// closures): the id in `task` of each action the round's task kept,
    /// indexed by the round's action id.
    kept: Option<Arc<Vec<u32>>>,
    /// Predicates of closure conditions: an action adding one senses.
    closure_predicates: Arc<BTreeSet<String>>,
}

impl AtomActions {
    pub(super) fn new(task: Arc<GroundTask>, closure_predicates: &BTreeSet<String>) -> AtomActions {
        AtomActions {
            task,
            kept: None,
            closure_predicates: Arc::new(closure_predicates.clone()),
        }
    }

    /// The same actions without those `retired` (sorted ids of `task`).
    pub(super) fn without(&self, retired: &[u32]) -> AtomActions {
        let kept = (0..self.task.actions.len() as u32)
            .filter(|id| retired.binary_search(id).is_err())
            .collect();
        AtomActions {
            kept: Some(Arc::new(kept)),
            ..self.clone()
        }
    }

    /// The ground action with id `id` in the round's task, in atoms;
    /// `None` for an artificial action or an id the task does not have.
    pub fn get(&self, id: ActionId) -> Option<AtomAction> {
        let index = match &self.kept {
            Some(kept) => *kept.get(id.0 as usize)? as usize,
            None => id.0 as usize,
        };
        let action = self.task.actions.get(index)?;
        if action.artificial {
            return None;
        }
        Some(atom_action(&self.task, action, &self.closure_predicates))
    }
}

/// `(at cindy r1)` → the atom.
fn atom_of(name: &str) -> Atom {
    let inner = name.trim_start_matches('(').trim_end_matches(')');
    let mut words = inner.split_whitespace();
    Atom {
        predicate: words.next().unwrap_or_default().to_string(),
        args: words.map(str::to_string).collect(),
    }
}

/// Ground action `a` of `task` in atoms.
fn atom_action(
    task: &GroundTask,
    a: &ground::GroundAction,
    closure_predicates: &BTreeSet<String>,
) -> AtomAction {
    let atoms = |ids: &[FactId]| -> Vec<Atom> {
        ids.iter()
            .filter_map(|f| task.facts.get(f.0 as usize).map(|n| atom_of(n)))
            .collect()
    };
    let part = |s: &ground::Snap| AtomPart {
        pos: atoms(&s.pre.pos),
        neg: atoms(&s.pre.neg),
        add: atoms(&s.eff.add),
        del: atoms(&s.eff.del),
        when: s
            .cond_eff
            .iter()
            .map(|c| WhenEffect {
                pos: atoms(&c.when.pos),
                neg: atoms(&c.when.neg),
                add: atoms(&c.effect.add),
                del: atoms(&c.effect.del),
            })
            .collect(),
    };
    let mut words = a.name.split_whitespace();
    let command = Command {
        name: words.next().unwrap_or_default().to_string(),
        args: words.map(str::to_string).collect(),
    };
    let duration = a
        .duration
        .as_ref()
        .and_then(|d| d.choose(&task.init_values))
        .unwrap_or(0.0);
    let start = part(&a.start);
    let end = part(&a.end);
    let sensing = start
        .all_adds()
        .chain(end.all_adds())
        .any(|f| closure_predicates.contains(&f.predicate));
    AtomAction {
        command,
        duration,
        start,
        over_all: AtomPart {
            pos: atoms(&a.over_all.pos),
            neg: atoms(&a.over_all.neg),
            ..AtomPart::default()
        },
        end,
        sensing,
    }
}

//! Ground actions in atoms: what the executive applies when an action
//! ran and the plan cut reads, translated from the ground task on demand.

use crate::ground::{self, ActionCall, ActionId, FactId, GroundTask};
use crate::pddl::{GroundAtom, ObjectId, Task};
use crate::world::{Atom, Command};
use std::collections::BTreeSet;
use std::sync::Arc;

/// The names of a lowered task's predicates, objects and action schemas,
/// by id: how the ground task's typed atoms and actions
/// ([`GroundTask::atom`], [`ground::GroundAction::call`]) become the
/// problem's atoms and commands, without reading printed names back.
#[derive(Clone, Debug, Default)]
pub(super) struct Names {
    predicates: Vec<String>,
    objects: Vec<String>,
    schemas: Vec<String>,
}

impl Names {
    /// The names of `task`'s tables.
    pub(super) fn of(task: &Task) -> Names {
        Names {
            predicates: task.predicates.iter().map(|p| p.name.clone()).collect(),
            objects: task.objects.iter().map(|o| o.name.clone()).collect(),
            schemas: task.actions.iter().map(|a| a.name.clone()).collect(),
        }
    }

    fn object(&self, o: ObjectId) -> String {
        self.objects.get(o.index()).cloned().unwrap_or_default()
    }

    /// The atom of a typed ground atom.
    pub(super) fn atom(&self, a: &GroundAtom) -> Atom {
        Atom {
            predicate: self
                .predicates
                .get(a.predicate.index())
                .cloned()
                .unwrap_or_default(),
            args: a.args.iter().map(|o| self.object(*o)).collect(),
        }
    }

    /// The command of a ground action's schema and arguments.
    fn command(&self, call: &ActionCall) -> Command {
        Command {
            name: self
                .schemas
                .get(call.schema as usize)
                .cloned()
                .unwrap_or_default(),
            args: call.args.iter().map(|o| self.object(*o)).collect(),
        }
    }

    /// The ids of the objects called any of `names`.
    pub(super) fn object_ids(&self, names: &BTreeSet<&str>) -> BTreeSet<ObjectId> {
        (0..self.objects.len())
            .filter(|&i| names.contains(self.objects[i].as_str()))
            .map(|i| ObjectId(i as u32))
            .collect()
    }

    /// Per predicate id: whether it is one of `predicates`.
    pub(super) fn predicate_mask(&self, predicates: &BTreeSet<String>) -> Vec<bool> {
        self.predicates
            .iter()
            .map(|p| predicates.contains(p))
            .collect()
    }
}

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
    /// The names behind the task's ids.
    names: Arc<Names>,
}

impl AtomActions {
    pub(super) fn new(
        task: Arc<GroundTask>,
        names: Arc<Names>,
        closure_predicates: &BTreeSet<String>,
    ) -> AtomActions {
        AtomActions {
            task,
            kept: None,
            closure_predicates: Arc::new(closure_predicates.clone()),
            names,
        }
    }

    /// The names behind the task's ids.
    pub(super) fn names(&self) -> &Names {
        &self.names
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
    /// `None` for an artificial action, one without schema and argument
    /// ids, or an id the task does not have.
    pub fn get(&self, id: ActionId) -> Option<AtomAction> {
        let index = match &self.kept {
            Some(kept) => *kept.get(id.0 as usize)? as usize,
            None => id.0 as usize,
        };
        let action = self.task.actions.get(index)?;
        if action.artificial {
            return None;
        }
        let call = action.call.as_ref()?;
        Some(self.atom_action(action, call))
    }

    /// Ground action `a` (schema and arguments `call`) in atoms.
    fn atom_action(&self, a: &ground::GroundAction, call: &ActionCall) -> AtomAction {
        let (task, names) = (&*self.task, &*self.names);
        let atoms = |ids: &[FactId]| -> Vec<Atom> {
            ids.iter()
                .filter_map(|f| task.atom(*f).map(|a| names.atom(a)))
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
        let command = names.command(call);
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
            .any(|f| self.closure_predicates.contains(&f.predicate));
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
}

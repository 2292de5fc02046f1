//! Ground actions in atoms: what the executive applies when an action
//! ran and the plan cut reads, translated from the ground task on demand.

use crate::ground::{self, ActionCall, ActionId, FactId, GroundTask};
use crate::pddl::{GroundAtom, ObjectId, PredicateId, Task};
use crate::world::{Atom, Command};
use rustc_hash::FxHashMap;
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
    /// The ids of `predicates` and `objects` by name: how a problem's
    /// atom becomes a typed one ([`Names::typed`]).
    predicate_ids: FxHashMap<String, PredicateId>,
    object_ids: FxHashMap<String, ObjectId>,
}

impl Names {
    /// The names of `task`'s tables.
    pub(super) fn of(task: &Task) -> Names {
        let ids = |names: &[String]| -> FxHashMap<String, u32> {
            names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), i as u32))
                .collect()
        };
        let predicates: Vec<String> = task.predicates.iter().map(|p| p.name.clone()).collect();
        let objects: Vec<String> = task.objects.iter().map(|o| o.name.clone()).collect();
        Names {
            predicate_ids: ids(&predicates)
                .into_iter()
                .map(|(n, i)| (n, PredicateId(i)))
                .collect(),
            object_ids: ids(&objects)
                .into_iter()
                .map(|(n, i)| (n, ObjectId(i)))
                .collect(),
            predicates,
            objects,
            schemas: task.actions.iter().map(|a| a.name.clone()).collect(),
        }
    }

    /// The typed atom of a problem's atom; `None` when the task has no
    /// such predicate or object.
    pub(super) fn typed(&self, a: &Atom) -> Option<GroundAtom> {
        Some(GroundAtom {
            predicate: *self.predicate_ids.get(&a.predicate)?,
            args: a
                .args
                .iter()
                .map(|x| self.object_ids.get(x).copied())
                .collect::<Option<_>>()?,
        })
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
}

/// A ground task's facts by typed atom, with the names that turn a
/// problem's atoms into typed ones: how the open-world wrapper finds the
/// fact of an atom without printing it.
#[derive(Clone, Debug, Default)]
pub(super) struct FactIds {
    names: Arc<Names>,
    by_atom: FxHashMap<GroundAtom, FactId>,
}

impl FactIds {
    /// The facts of `task`, whose ids `names` names.
    pub(super) fn of(task: &GroundTask, names: Arc<Names>) -> FactIds {
        FactIds {
            by_atom: task
                .atom_index()
                .into_iter()
                .map(|(a, f)| (a.clone(), f))
                .collect(),
            names,
        }
    }

    /// The fact of the problem's atom `a`, if the task has it.
    pub(super) fn get(&self, a: &Atom) -> Option<FactId> {
        self.by_atom.get(&self.names.typed(a)?).copied()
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
            closure_predicates: Arc::new(closure_predicates.clone()),
            names,
        }
    }

    /// The ground action with id `id` in the round's task, in atoms;
    /// `None` for an artificial action, one without schema and argument
    /// ids, or an id the task does not have.
    pub fn get(&self, id: ActionId) -> Option<AtomAction> {
        let action = self.task.actions.get(id.0 as usize)?;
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

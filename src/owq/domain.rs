//! The open-world planner's domain: the domain part of a typed task
//! ([`crate::pddl::Task`]: types, constants, predicates, functions and
//! action schemas with full PDDL formulas), which [`super::ground`] lowers
//! together with the problem as it stands and grounds through
//! [`crate::ground`].
//!
//! A domain comes from a domain file through the PDDL front end
//! ([`super::from_task`]); Rust holds no domain of its own.

use crate::pddl::{self as m, Task, TypeId};
use crate::world::{Atom, Command};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// A planning domain: a typed task holding only the domain's part.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// The domain's name.
    pub name: String,
    /// Type → parent, for every type but `object` (problems start from these).
    pub types: Vec<(String, String)>,
    task: Task,
}

impl Domain {
    /// The domain part of `task`: its types (ids kept), domain constants,
    /// predicates, functions, actions and axioms; no problem objects, init
    /// or goals.
    pub fn from_task(task: &Task) -> Domain {
        let mut t = Task::empty();
        t.domain_name = task.domain_name.clone();
        t.requirements = task.requirements.clone();
        // Types in id order (so every TypeId the actions use stays valid),
        // parents set once all exist.
        for ty in task.types.iter().skip(1) {
            let _ = t.add_type(&ty.name, TypeId(0), ty.origin);
        }
        for (i, ty) in task.types.iter().enumerate().skip(1) {
            if let Some(p) = ty.parent {
                t.set_type_parent(TypeId(i as u32), p);
            }
        }
        // Constants come first among a task's objects.
        for o in task
            .objects
            .iter()
            .take_while(|o| o.origin == m::Origin::Domain)
        {
            let ty = o.types.first().copied().unwrap_or(TypeId(0));
            let _ = t.add_object(&o.name, ty, m::Origin::Domain);
        }
        for p in &task.predicates {
            let _ = t.add_predicate(p.clone());
        }
        for f in &task.functions {
            let _ = t.add_function(f.clone());
        }
        for a in &task.actions {
            let _ = t.add_action(a.clone());
        }
        t.axioms = task.axioms.clone();
        let types = task
            .types
            .iter()
            .skip(1)
            .map(|ty| {
                let parent = ty
                    .parent
                    .map_or("object".to_string(), |p| task.types[p.index()].name.clone());
                (ty.name.clone(), parent)
            })
            .collect();
        Domain {
            name: task.domain_name.clone(),
            types,
            task: t,
        }
    }

    /// The domain as a typed task (no problem objects, init or goals).
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// Predicates no action changes (the grounder compiles them away).
    pub fn static_predicates(&self) -> BTreeSet<String> {
        let changed: BTreeSet<usize> = self
            .task
            .actions
            .iter()
            .flat_map(effects_of)
            .filter_map(|e| match &e.kind {
                m::EffectKind::Add(a) | m::EffectKind::Delete(a) => Some(a.predicate.index()),
                m::EffectKind::Numeric { .. } => None,
            })
            .collect();
        self.task
            .predicates
            .iter()
            .enumerate()
            .filter(|(i, _)| !changed.contains(i))
            .map(|(_, p)| p.name.clone())
            .collect()
    }

    /// For each predicate some action makes true, the types each argument
    /// position accepts there: the union, over the actions that add it, of
    /// the types of the parameter written at that position (a constant
    /// there adds nothing; an untyped parameter accepts `object`). Whether
    /// any action can make `(lookedfor X …)` or `(has … X)` true of an
    /// object of some type is read from it, with the type hierarchy.
    pub fn added_argument_types(&self) -> BTreeMap<String, Vec<BTreeSet<String>>> {
        let t = &self.task;
        let mut out: BTreeMap<String, Vec<BTreeSet<String>>> = BTreeMap::new();
        for a in &t.actions {
            for e in effects_of(a) {
                let m::EffectKind::Add(atom) = &e.kind else {
                    continue;
                };
                let name = &t.predicate(atom.predicate).name;
                let slots = out.entry(name.clone()).or_default();
                slots.resize(slots.len().max(atom.args.len()), BTreeSet::new());
                for (k, arg) in atom.args.iter().enumerate() {
                    let m::Term::Var(v) = arg else {
                        continue;
                    };
                    let types = &a.vars[v.index()].types;
                    if types.is_empty() {
                        slots[k].insert("object".to_string());
                    }
                    for ty in types {
                        slots[k].insert(t.type_def(*ty).name.clone());
                    }
                }
            }
        }
        out
    }

    /// How long `command` takes with the function values `values`: its
    /// action's `(= ?duration …)` evaluated (numbers, function values and
    /// arithmetic); `None` when the action is unknown, has no fixed
    /// duration, or a value is undefined. Instantaneous actions take 0.
    pub fn duration_of(&self, command: &Command, values: &BTreeMap<Atom, f64>) -> Option<f64> {
        let a = self.task.action(&command.name)?;
        let m::ActionBody::Durative(body) = &a.body else {
            return Some(0.0);
        };
        let c = body.duration.iter().find(|c| c.op == m::CompareOp::Eq)?;
        let arg = |t: &m::Term| -> Option<String> {
            match t {
                m::Term::Object(o) => Some(self.task.object(*o).name.clone()),
                m::Term::Var(v) => {
                    let k = a.params.iter().position(|p| p == v)?;
                    command.args.get(k).cloned()
                }
            }
        };
        eval(&self.task, &c.value, &arg, values)
    }
}

fn eval(
    task: &Task,
    e: &m::Expr,
    arg: &dyn Fn(&m::Term) -> Option<String>,
    values: &BTreeMap<Atom, f64>,
) -> Option<f64> {
    match e {
        m::Expr::Number(n) => Some(*n),
        m::Expr::Fluent(f) => {
            let args = f.args.iter().map(arg).collect::<Option<Vec<_>>>()?;
            let atom = Atom {
                predicate: task.function(f.function).name.clone(),
                args,
            };
            values.get(&atom).copied()
        }
        m::Expr::Neg(x) => eval(task, x, arg, values).map(|v| -v),
        m::Expr::Op(op, x, y) => {
            let (x, y) = (eval(task, x, arg, values)?, eval(task, y, arg, values)?);
            Some(match op {
                m::BinOp::Add => x + y,
                m::BinOp::Sub => x - y,
                m::BinOp::Mul => x * y,
                m::BinOp::Div => x / y,
            })
        }
        m::Expr::Duration | m::Expr::TotalTime | m::Expr::IsViolated(_) => None,
    }
}

/// Every effect of an action (start and end, or the instantaneous ones).
pub(crate) fn effects_of(a: &m::Action) -> Vec<&m::Effect> {
    match &a.body {
        m::ActionBody::Instant { effects, .. } => effects.iter().collect(),
        m::ActionBody::Durative(d) => d.start_effects.iter().chain(&d.end_effects).collect(),
    }
}

impl fmt::Display for Domain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "domain {}", self.name)?;
        for a in &self.task.actions {
            let ps: Vec<String> = a
                .params
                .iter()
                .map(|v| {
                    let var = &a.vars[v.index()];
                    let ty = var
                        .types
                        .first()
                        .map_or("object", |t| self.task.types[t.index()].name.as_str());
                    format!("?{} - {ty}", var.name.trim_start_matches('?'))
                })
                .collect();
            writeln!(f, "  {} ({})", a.name, ps.join(" "))?;
        }
        Ok(())
    }
}

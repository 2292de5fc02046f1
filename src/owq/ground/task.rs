//! The open-world problem as a typed task over the gated domain: what
//! [`crate::ground`] grounds.

use super::goals::Candidate;
use crate::owq::problem::{InstanceId, OpenProblem, Origin};
use crate::pddl::{self as m, Task, TypeId};
use crate::world::Atom;
use std::collections::{BTreeMap, BTreeSet};

/// Prefix of the gate predicate of closure predicate `P`.
const GATE: &str = "open!";

/// The domain task with each closing effect gated by `open!P`.
pub(super) fn gate(domain: &Task, closure_predicates: &BTreeSet<String>) -> Task {
    let mut t = domain.clone();
    let mut gates: BTreeMap<m::PredicateId, m::PredicateId> = BTreeMap::new();
    for p in closure_predicates {
        let Some(id) = t.predicate_id(p) else {
            continue;
        };
        let mut gate = t.predicate(id).clone();
        gate.name = format!("{GATE}{}", gate.name);
        gate.derived = false;
        if let Ok(g) = t.add_predicate(gate) {
            gates.insert(id, g);
        }
    }
    for a in &mut t.actions {
        let params = a.params.clone();
        let mut pre = Vec::new();
        let mut gate_effect = |e: &mut m::Effect| {
            let m::EffectKind::Add(atom) = &e.kind else {
                return;
            };
            let Some(&g) = gates.get(&atom.predicate) else {
                return;
            };
            let guard = m::Condition::Atom(m::Atom {
                predicate: g,
                args: atom.args.clone(),
            });
            let over_params = atom.args.iter().all(|t| match t {
                m::Term::Object(_) => true,
                m::Term::Var(v) => params.contains(v),
            });
            if over_params && e.forall.is_empty() {
                pre.push(guard);
            } else {
                let old = std::mem::replace(&mut e.condition, m::Condition::True);
                e.condition = m::Condition::And(vec![old, guard]);
            }
        };
        match &mut a.body {
            m::ActionBody::Instant {
                precondition,
                effects,
            } => {
                effects.iter_mut().for_each(&mut gate_effect);
                if !pre.is_empty() {
                    pre.insert(0, std::mem::replace(precondition, m::Condition::True));
                    *precondition = m::Condition::And(pre);
                }
            }
            m::ActionBody::Durative(body) => {
                body.start_effects.iter_mut().for_each(&mut gate_effect);
                body.end_effects.iter_mut().for_each(&mut gate_effect);
                if !pre.is_empty() {
                    pre.insert(0, std::mem::replace(&mut body.at_start, m::Condition::True));
                    body.at_start = m::Condition::And(pre);
                }
            }
        }
    }
    t
}

/// The typed task of `problem` over the gated domain `domain`: objects,
/// facts, values, the open closures' gate facts, goals (deadlines relative
/// to `now`) and the net-benefit metric.
pub(super) fn lower_problem(
    domain: &Task,
    problem: &OpenProblem,
    open: &BTreeMap<Atom, InstanceId>,
    goals: &[Candidate],
) -> Task {
    let mut t = domain.clone();
    t.problem_name = problem.name.clone();
    // Problem types, parents first.
    let mut pending: Vec<(&String, &String)> = problem
        .types
        .iter()
        .filter(|(n, _)| t.type_id(n).is_none())
        .collect();
    while !pending.is_empty() {
        let before = pending.len();
        pending.retain(|(n, parent)| match t.type_id(parent) {
            Some(p) => {
                let _ = t.add_type(n, p, m::Origin::Problem);
                false
            }
            None => true,
        });
        if pending.len() == before {
            for (n, _) in pending.drain(..) {
                let _ = t.add_type(n, TypeId(0), m::Origin::Problem);
            }
        }
    }
    for (name, o) in &problem.objects {
        if t.object_id(name).is_some() {
            continue;
        }
        let ty = t.type_id(&o.type_name).unwrap_or(TypeId(0));
        let origin = match o.origin {
            Origin::Runtime { .. } => m::Origin::Runtime,
            _ => m::Origin::Problem,
        };
        let _ = t.add_object(name, ty, origin);
    }
    let atom = |t: &Task, predicate: &str, args: &[String]| -> Option<m::GroundAtom> {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        t.ground_atom(predicate, &args).ok()
    };
    let mut init = BTreeSet::new();
    for a in &problem.facts {
        if let Some(g) = atom(&t, &a.predicate, &a.args) {
            init.insert(g);
        }
    }
    for c in open.keys() {
        if let Some(g) = atom(&t, &format!("{GATE}{}", c.predicate), &c.args) {
            init.insert(g);
        }
    }
    t.init.facts = init;
    for f in problem.timed.iter().filter(|f| f.at > problem.now) {
        if let Some(g) = atom(&t, &f.atom.predicate, &f.atom.args) {
            t.init.timed.push(m::TimedLiteral {
                time: f.at - problem.now,
                event: if f.value {
                    m::TimedEvent::Add(g)
                } else {
                    m::TimedEvent::Delete(g)
                },
                loc: m::Loc::default(),
            });
        }
    }
    for (a, v) in &problem.values {
        let Some(function) = t.function_id(&a.predicate) else {
            continue;
        };
        let Some(args) = a
            .args
            .iter()
            .map(|x| t.object_id(x))
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        t.init.values.insert(m::GroundFluent { function, args }, *v);
    }
    // One goal item per literal: the grounder makes a fact of each (an
    // unreachable one is reported by name) and relevance keeps what can
    // reach or delete it; the real goals are set on the ground task by
    // [`set_goals`].
    for (a, positive) in goals.iter().flat_map(Candidate::literals) {
        let Some(ga) = atom(&t, &a.predicate, &a.args) else {
            continue;
        };
        let lit = m::Condition::Atom(m::Atom {
            predicate: ga.predicate,
            args: ga.args.iter().map(|o| m::Term::Object(*o)).collect(),
        });
        t.goals.items.push(m::GoalItem {
            condition: if positive {
                lit
            } else {
                m::Condition::Not(Box::new(lit))
            },
            reward: None,
            deadline: None,
            loc: m::Loc::default(),
        });
    }
    let metric = m::Expr::TotalTime;
    t.metric = Some(m::Metric {
        maximize: false,
        expr: metric,
    });
    t
}

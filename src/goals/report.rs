//! Progress reports (paper, section 6): what an executed step gives to
//! say, by the goal mappings' `report` entries, as terms for the KB's `say`
//! templates: `report(found(medkit))` ("I found a medkit."),
//! `report(not_found(medkit))`, `report(handed(medkit, cmdrZ))`. A step
//! that found several new objects at once gives one report with their
//! number, `report(several(found(cup), 2))` ("I found two cups."), not the
//! same sentence again for each.

use super::mapping::{GoalMappings, ReportWhen, Sighting, parts, var_name};
use crate::nl::pattern::{Bindings, instantiate, match_term};
use crate::nl::sem::Sem;
use crate::syntax::kb::ast::{Term, TermKind};
use crate::world::{Observation, Outcome as StepOutcome, Step};

/// The reports one executed step gives. `type_of` names the type of an
/// object the robot knows (a runtime object, a sensed one).
pub fn reports(
    mappings: &GoalMappings,
    step: &Step,
    type_of: &dyn Fn(&str) -> Option<String>,
) -> Vec<Sem> {
    let mut out = Vec::new();
    if step.outcome != StepOutcome::Succeeded {
        return out;
    }
    let command = Sem::app(
        &step.command.name,
        step.command.args.iter().map(|a| Sem::sym(a)).collect(),
    );
    let type_name = |name: &str| type_of(name).unwrap_or_else(|| name.to_string());
    for r in &mappings.reports {
        let mut b = Bindings::new();
        if !match_term(&r.action, &command, &mut b) {
            continue;
        }
        let sought = |v: &str| {
            b.get(v)
                .and_then(Sem::as_sym)
                .map(&type_name)
                .unwrap_or_default()
        };
        let new_of = |t: &str| {
            step.observations
                .iter()
                .filter(|o| matches!(o, Observation::NewObject { type_name, .. } if type_name == t))
                .count()
        };
        let times = match &r.when {
            ReportWhen::Always => 1,
            ReportWhen::EachNew(v) => new_of(&sought(v)),
            ReportWhen::None(sightings) => {
                let any = sightings.iter().any(|s| match s {
                    Sighting::New(v) => new_of(&sought(v)) > 0,
                    Sighting::Seen(pattern) => step.observations.iter().any(|o| {
                        matches!(o, Observation::Holds { atom } if seen(pattern, atom, &b, &type_name))
                    }),
                });
                usize::from(!any)
            }
        };
        if times == 0 {
            continue;
        }
        let Some(term) = instantiate(&with_types(&r.term, &b, &type_name), &b) else {
            continue;
        };
        let said = match times {
            1 => term,
            n => Sem::app("several", vec![term, Sem::Int(n as i64)]),
        };
        out.push(Sem::app("report", vec![said]));
    }
    out
}

/// The single report a counted one stands for (`report(several(T, N))` →
/// `report(T)`), said instead by a KB without a template for the count:
/// once, never N times.
pub fn without_count(report: &Sem) -> Option<Sem> {
    let Sem::App(f, args) = report else {
        return None;
    };
    match (f.as_str(), args.as_slice()) {
        ("report", [Sem::App(several, inner)]) if several == "several" => match inner.as_slice() {
            [term, Sem::Int(_)] => Some(Sem::app("report", vec![term.clone()])),
            _ => None,
        },
        _ => None,
    }
}

/// Whether an observed atom matches `pattern`, a bound variable matching
/// any object of the same type.
fn seen(
    pattern: &Term,
    atom: &crate::world::Atom,
    b: &Bindings,
    type_name: &dyn Fn(&str) -> String,
) -> bool {
    let Some((predicate, args)) = parts(pattern) else {
        return false;
    };
    predicate == atom.predicate
        && args.len() == atom.args.len()
        && args.iter().zip(&atom.args).all(|(p, a)| match &p.kind {
            TermKind::Variable(v) => b
                .get(v)
                .and_then(Sem::as_sym)
                .is_none_or(|bound| type_name(bound) == type_name(a)),
            TermKind::Symbol(s) => s == a,
            _ => true,
        })
}

/// `type(X)` in a report term becomes the type of X's object.
fn with_types(term: &Term, b: &Bindings, type_name: &dyn Fn(&str) -> String) -> Term {
    match &term.kind {
        TermKind::Compound { functor, args } if functor.name == "type" && args.len() == 1 => {
            let name = var_name(&args[0])
                .and_then(|v| b.get(v))
                .and_then(Sem::as_sym)
                .map(type_name)
                .unwrap_or_default();
            Term {
                kind: TermKind::Symbol(name),
                span: term.span,
            }
        }
        TermKind::Compound { functor, args } => Term {
            kind: TermKind::Compound {
                functor: functor.clone(),
                args: args.iter().map(|a| with_types(a, b, type_name)).collect(),
            },
            span: term.span,
        },
        _ => term.clone(),
    }
}

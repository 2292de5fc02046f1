//! The map against the domain its world follows: every `object` type, `fact`
//! predicate (arity and argument types), `duration` action and `fault fail`
//! action must be the domain's (E0717, E0718), so the simulator never meets
//! a name it cannot interpret.

use super::map::codes;
use super::model::{Fault, MapModel};
use super::truth::Truth;
use crate::diag::Diagnostic;
use crate::pddl::Task;

/// Diagnostics for what in `model` does not fit `domain`.
pub fn check(model: &MapModel, domain: &Task) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let types: Vec<&str> = domain.types.iter().map(|t| t.name.as_str()).collect();
    for thing in &model.objects {
        if domain.type_id(&thing.type_name).is_none() {
            out.push(
                Diagnostic::error(
                    codes::NOT_IN_DOMAIN,
                    format!(
                        "`{}` is not a type of the domain `{}`",
                        thing.type_name, domain.domain_name
                    ),
                )
                .with_primary(thing.type_span, "unknown type")
                .with_help(format!("the domain's types: {}", types.join(", "))),
            );
        }
    }
    let truth = Truth::of_map(model, domain);
    for fact in &model.facts {
        let Some(p) = domain.predicate_id(&fact.atom.predicate) else {
            let names: Vec<&str> = domain.predicates.iter().map(|p| p.name.as_str()).collect();
            out.push(
                Diagnostic::error(
                    codes::NOT_IN_DOMAIN,
                    format!(
                        "`{}` is not a predicate of the domain `{}`",
                        fact.atom.predicate, domain.domain_name
                    ),
                )
                .with_primary(fact.span, "unknown predicate")
                .with_help(format!("the domain's predicates: {}", names.join(", "))),
            );
            continue;
        };
        let predicate = domain.predicate(p);
        if predicate.params.len() != fact.atom.args.len() {
            out.push(
                Diagnostic::error(
                    codes::NOT_IN_DOMAIN,
                    format!(
                        "`{}` takes {}, not {}",
                        predicate.name,
                        arguments(predicate.params.len()),
                        fact.atom.args.len()
                    ),
                )
                .with_primary(fact.span, "wrong number of arguments")
                .with_help(format!(
                    "write it as `fact {}{}`",
                    predicate.name,
                    predicate
                        .params
                        .iter()
                        .map(|p| format!(" {}", p.name.trim_start_matches('?').to_uppercase()))
                        .collect::<String>()
                )),
            );
            continue;
        }
        for (arg, param) in fact.atom.args.iter().zip(&predicate.params) {
            if !truth.has_type(domain, arg, &param.types) {
                let wanted: Vec<&str> = param
                    .types
                    .iter()
                    .map(|t| domain.type_def(*t).name.as_str())
                    .collect();
                out.push(
                    Diagnostic::error(
                        codes::FACT_TYPE,
                        format!(
                            "`{arg}` is a {}, but `?{}` of `{}` is a {}",
                            truth.type_of(arg).unwrap_or("thing"),
                            param.name.trim_start_matches('?'),
                            predicate.name,
                            wanted.join(" or ")
                        ),
                    )
                    .with_primary(fact.span, "argument of the wrong type")
                    .with_help(
                        "give the object a type of the parameter (its `object` or `item` line)",
                    ),
                );
            }
        }
    }
    let actions: Vec<&str> = domain.actions.iter().map(|a| a.name.as_str()).collect();
    let unknown_action = |name: &str, span| {
        Diagnostic::error(
            codes::NOT_IN_DOMAIN,
            format!(
                "`{name}` is not an action of the domain `{}`",
                domain.domain_name
            ),
        )
        .with_primary(span, "unknown action")
        .with_help(format!("the actions are {}", actions.join(", ")))
    };
    for (action, (_, span)) in &model.durations {
        if domain.action(action).is_none() {
            out.push(unknown_action(action, *span));
        }
    }
    for fault in &model.faults {
        if let Fault::Fail { action, .. } = fault
            && domain.action(&action.text).is_none()
        {
            out.push(unknown_action(&action.text, action.span));
        }
    }
    out
}

fn arguments(n: usize) -> String {
    if n == 1 {
        "1 argument".to_string()
    } else {
        format!("{n} arguments")
    }
}

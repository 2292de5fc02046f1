//! A goal mapping's terms against the planning problem: the atoms and
//! OWQG templates a mapping's clauses name, with its variables bound by the
//! belief goal they map, and matching them against the problem's facts.

use super::Context;
use super::mapping::{parts, var_name};
use crate::nl::pattern::Bindings;
use crate::nl::sem::Sem;
use crate::owq::Template;
use crate::syntax::kb::ast::{Term, TermKind};
use crate::world::Atom;
use std::collections::BTreeMap;

/// The name an argument of a mapping's atom stands for: a bound variable's
/// symbol, a constant (`self` is the robot).
fn name_of(t: &Term, b: &Bindings, robot: &str) -> Option<String> {
    let name = match &t.kind {
        TermKind::Variable(v) => b.get(v)?.as_sym()?.to_string(),
        TermKind::Symbol(s) => s.clone(),
        _ => return None,
    };
    Some(if name == "self" {
        robot.to_string()
    } else {
        name
    })
}

/// A mapping's atom as a problem atom; `None` when an argument is unbound.
pub(super) fn atom_of(t: &Term, b: &Bindings, robot: &str) -> Option<Atom> {
    let (predicate, args) = parts(t)?;
    let args = args
        .iter()
        .map(|a| name_of(a, b, robot))
        .collect::<Option<Vec<_>>>()?;
    Some(Atom {
        predicate: predicate.to_string(),
        args,
    })
}

/// A mapping's atom as an OWQG template: the variables in `vars` become
/// the OWQG's (`Mk` → `?mk`).
pub(super) fn template(
    t: &Term,
    b: &Bindings,
    vars: &BTreeMap<String, String>,
    robot: &str,
) -> Option<Template> {
    let (predicate, args) = parts(t)?;
    let args = args
        .iter()
        .map(|a| match var_name(a).and_then(|v| vars.get(v)) {
            Some(v) => Some(format!("?{v}")),
            None => name_of(a, b, robot),
        })
        .collect::<Option<Vec<_>>>()?;
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    Some(Template::parse(predicate, &args))
}

/// Matches a mapping's atom against a problem fact: `_` and unbound
/// variables match any argument (binding the variable), bound ones and
/// constants must be equal.
pub(super) fn match_fact(t: &Term, fact: &Atom, b: &mut Bindings, robot: &str) -> bool {
    let Some((predicate, args)) = parts(t) else {
        return false;
    };
    if predicate != fact.predicate || args.len() != fact.args.len() {
        return false;
    }
    args.iter().zip(&fact.args).all(|(a, value)| match &a.kind {
        TermKind::Wildcard => true,
        TermKind::Variable(v) => match b.get(v) {
            Some(bound) => {
                bound.as_sym().map(|s| if s == "self" { robot } else { s }) == Some(value)
            }
            None => {
                b.insert(v.clone(), Sem::sym(value));
                true
            }
        },
        TermKind::Symbol(s) => (if s == "self" { robot } else { s }) == value,
        _ => false,
    })
}

/// Whether some problem fact matches `t` under `b`.
pub(super) fn any_fact(t: &Term, b: &Bindings, ctx: &Context<'_>) -> bool {
    ctx.problem
        .facts
        .iter()
        .any(|f| match_fact(t, f, &mut b.clone(), ctx.robot))
}

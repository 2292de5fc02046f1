//! Matching rule-language patterns (from kb/) against semantic terms.
//!
//! Pragmatic rules and generation templates are written as terms with
//! variables; a match binds each variable to a whole subterm. A set pattern
//! `{really}` matches a set with exactly those members in any order; `_`
//! matches anything.

use super::sem::Sem;
use crate::syntax::kb::ast::{Term, TermKind};
use std::collections::BTreeMap;

/// Variable bindings of one match.
pub type Bindings = BTreeMap<String, Sem>;

/// Matches `pattern` against `value`, extending `b`. On failure `b` may hold
/// partial bindings; callers match on a copy.
pub fn match_term(pattern: &Term, value: &Sem, b: &mut Bindings) -> bool {
    match (&pattern.kind, value) {
        (TermKind::Wildcard, _) => true,
        (TermKind::Variable(v), _) => match b.get(v) {
            Some(bound) => bound == value,
            None => {
                b.insert(v.clone(), value.clone());
                true
            }
        },
        (TermKind::Symbol(s), Sem::Sym(t)) => s == t,
        (TermKind::Integer(i), Sem::Int(j)) => i == j,
        (TermKind::Decimal(x), Sem::Num(y)) => x == y,
        (TermKind::String(s), Sem::Str(t)) => s == t,
        (TermKind::Compound { functor, args }, Sem::App(f, vals)) => {
            functor.name == *f
                && args.len() == vals.len()
                && args.iter().zip(vals).all(|(p, v)| match_term(p, v, b))
        }
        (TermKind::Set(items), Sem::Set(vals)) => match_set(items, vals, false, b),
        _ => false,
    }
}

/// Matches set members in any order; `open` lets other members be present.
pub fn match_set(items: &[Term], vals: &[Sem], open: bool, b: &mut Bindings) -> bool {
    if items.len() > vals.len() || (!open && items.len() != vals.len()) {
        return false;
    }
    let Some((first, rest)) = items.split_first() else {
        return true;
    };
    for (i, v) in vals.iter().enumerate() {
        let mut trial = b.clone();
        if match_term(first, v, &mut trial) {
            let mut others = vals.to_vec();
            others.remove(i);
            if match_set(rest, &others, open, &mut trial) {
                *b = trial;
                return true;
            }
        }
    }
    false
}

/// Builds the term `term` with variables replaced from `b`. Unbound
/// variables stay variables.
pub fn instantiate(term: &Term, b: &Bindings) -> Option<Sem> {
    Some(match &term.kind {
        TermKind::Variable(v) => b.get(v).cloned().unwrap_or_else(|| Sem::Var(v.clone())),
        TermKind::Compound { functor, args } => Sem::App(
            functor.name.clone(),
            args.iter()
                .map(|a| instantiate(a, b))
                .collect::<Option<_>>()?,
        ),
        TermKind::Set(items) => Sem::Set(
            items
                .iter()
                .map(|a| instantiate(a, b))
                .collect::<Option<_>>()?,
        ),
        _ => Sem::from_ast(term)?,
    })
}

//! Repeated facts and rules (`W0208`).
//!
//! **What it finds.** A fact, belief rule or pragmatic rule that says exactly
//! what an earlier one says — the same text after renaming variables
//! consistently and ignoring rule names (`p(X) => q(X).` repeats
//! `p(Y) => q(Y).`).
//!
//! **Why it matters.** Repeats are usually left over from copying; if one
//! copy is later edited and the other is not, the KB quietly keeps the old
//! meaning. With confidences, a repeat may also count the same evidence
//! twice.

use super::program::Program;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::*;
use std::collections::{BTreeMap, HashMap};

/// The code.
pub const CODE: &str = "W0208";

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let mut first: HashMap<String, Span> = HashMap::new();
    let mut out = Vec::new();
    for item in program.kb.items() {
        let Some((what, key, span)) = canonical(item) else {
            continue;
        };
        match first.get(&key) {
            None => {
                first.insert(key, span);
            }
            Some(earlier) => out.push(
                Diagnostic::warning(CODE, format!("this {what} repeats an earlier one"))
                    .with_primary(span, "a repeat")
                    .with_secondary(*earlier, "first stated here")
                    .with_help(format!("delete one of the two copies of this {what}")),
            ),
        }
    }
    out
}

/// The item's text with its name removed and its variables renamed in order
/// of appearance.
fn canonical(item: &Item) -> Option<(&'static str, String, Span)> {
    let mut names = BTreeMap::new();
    match item {
        Item::Fact(f) => Some(("fact", item.to_string(), f.span)),
        Item::Rule(r) => {
            let mut r = r.clone();
            r.name = None;
            for l in &mut r.body {
                rename_literal(l, &mut names);
            }
            for a in &mut r.head {
                a.args.iter_mut().for_each(|t| rename(t, &mut names));
            }
            Some(("rule", r.to_string(), r.span))
        }
        Item::Pragmatic(p) => {
            let mut p = p.as_ref().clone();
            p.name = None;
            let u = &mut p.utterance;
            for t in [&mut u.speaker, &mut u.listener, &mut u.semantics] {
                rename(t, &mut names);
            }
            u.modifiers
                .items
                .iter_mut()
                .for_each(|t| rename(t, &mut names));
            for l in &mut p.context {
                rename_literal(l, &mut names);
            }
            for e in &mut p.effects {
                let (Effect::Assert { term } | Effect::Retract { term }) = e;
                rename(term, &mut names);
            }
            Some(("pragmatic rule", p.to_string(), p.span))
        }
        _ => None,
    }
}

fn rename_literal(literal: &mut Literal, names: &mut BTreeMap<String, String>) {
    match literal {
        Literal::Positive(a) | Literal::Negative { atom: a, .. } => {
            a.args.iter_mut().for_each(|t| rename(t, names));
        }
        Literal::Compare { lhs, rhs, .. } => {
            rename(lhs, names);
            rename(rhs, names);
        }
        Literal::Variable(t) => rename(t, names),
    }
}

fn rename(term: &mut Term, names: &mut BTreeMap<String, String>) {
    match &mut term.kind {
        TermKind::Variable(name) => {
            let next = format!("V{}", names.len());
            *name = names.entry(name.clone()).or_insert(next).clone();
        }
        TermKind::Compound { args: items, .. } | TermKind::Set(items) => {
            items.iter_mut().for_each(|t| rename(t, names));
        }
        TermKind::Arith { lhs, rhs, .. } => {
            rename(lhs, names);
            rename(rhs, names);
        }
        TermKind::Neg(t) => rename(t, names),
        _ => {}
    }
}

//! Unsafe variables (`E0201`, `E0202`).
//!
//! **What it finds.** A variable is *bound* when a positive condition
//! mentions it (`p(X)` in a rule body, the utterance pattern or a positive
//! context literal of a pragmatic rule), or when `X = expression` equates it
//! with something whose variables are all bound. `E0201` reports a variable
//! in a rule head or a pragmatic effect that nothing binds (and `_` there,
//! which never binds); `E0202` reports one that only occurs under `not`, in
//! a comparison such as `X < 3`, or alone as a condition.
//!
//! **Why it matters.** The engine derives facts by finding values for the
//! conditions; an unbound head variable would make it assert a fact about
//! "every possible value", and `not p(X)` with `X` unbound asks whether
//! nothing at all is `p` — almost never what the author meant.
//!
//! **Example.** `rank: commander(A) => outranks(A, B).` — `B` is unsafe; add
//! `crewman(B)` to the body.

use super::program::{Program, atom_vars, literal_vars, term_vars, utterance_vars};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::*;
use std::collections::BTreeSet;

/// Code for unbound variables in heads and effects.
pub const HEAD_CODE: &str = "E0201";
/// Code for unbound variables in negated and comparison conditions.
pub const CONDITION_CODE: &str = "E0202";

/// The variables bound by `positive` occurrences and by `=` conditions.
pub(crate) fn bound_vars<'t>(
    positive: &[(&'t str, Span)],
    conditions: &'t [Literal],
) -> BTreeSet<&'t str> {
    let mut bound: BTreeSet<&str> = positive.iter().map(|(n, _)| *n).collect();
    loop {
        let before = bound.len();
        for literal in conditions {
            let Literal::Compare {
                op: CompareOp::Eq,
                lhs,
                rhs,
                ..
            } = literal
            else {
                continue;
            };
            let (mut l, mut r) = (Vec::new(), Vec::new());
            term_vars(lhs, &mut l);
            term_vars(rhs, &mut r);
            if r.iter().all(|(n, _)| bound.contains(n)) {
                bound.extend(l.iter().map(|(n, _)| *n));
            }
            if l.iter().all(|(n, _)| bound.contains(n)) {
                bound.extend(r.iter().map(|(n, _)| *n));
            }
        }
        if bound.len() == before {
            return bound;
        }
    }
}

fn positive_vars(literals: &[Literal]) -> Vec<(&str, Span)> {
    let mut out = Vec::new();
    for literal in literals {
        if let Literal::Positive(atom) = literal {
            atom_vars(atom, &mut out);
        }
    }
    out
}

/// `E0201`: unbound variables (and `_`) in heads and effects.
pub fn check_heads(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for rule in program.rules() {
        let bound = bound_vars(&positive_vars(&rule.body), &rule.body);
        let mut head = Vec::new();
        let mut wildcards = Vec::new();
        for atom in &rule.head {
            atom_vars(atom, &mut head);
            for t in &atom.args {
                find_wildcards(t, &mut wildcards);
            }
        }
        report_unbound(&head, &bound, &wildcards, "head", &mut out);
    }
    for rule in program.pragmatics() {
        let mut positive = Vec::new();
        utterance_vars(&rule.utterance, &mut positive);
        positive.extend(positive_vars(&rule.context));
        let bound = bound_vars(&positive, &rule.context);
        let mut used = Vec::new();
        let mut wildcards = Vec::new();
        for effect in &rule.effects {
            let (Effect::Assert { term } | Effect::Retract { term }) = effect;
            term_vars(term, &mut used);
            find_wildcards(term, &mut wildcards);
        }
        report_unbound(&used, &bound, &wildcards, "effect", &mut out);
    }
    out
}

fn report_unbound(
    used: &[(&str, Span)],
    bound: &BTreeSet<&str>,
    wildcards: &[Span],
    place: &str,
    out: &mut Vec<Diagnostic>,
) {
    let mut reported = BTreeSet::new();
    for (name, span) in used {
        if bound.contains(name) || !reported.insert(*name) {
            continue;
        }
        out.push(
            Diagnostic::error(
                HEAD_CODE,
                format!("unsafe variable `{name}`: no condition binds it"),
            )
            .with_primary(*span, format!("used in the {place} but never bound"))
            .with_help(format!(
                "add a positive condition that mentions `{name}`, or replace it with a constant"
            )),
        );
    }
    for span in wildcards {
        out.push(
            Diagnostic::error(HEAD_CODE, format!("`_` in a {place} stands for nothing"))
                .with_primary(*span, "`_` matches anything but binds no value")
                .with_help("use a variable bound by a condition, or a constant"),
        );
    }
}

fn find_wildcards(term: &Term, out: &mut Vec<Span>) {
    match &term.kind {
        TermKind::Wildcard => out.push(term.span),
        TermKind::Compound { args: items, .. } | TermKind::Set(items) => {
            items.iter().for_each(|t| find_wildcards(t, out));
        }
        TermKind::Arith { lhs, rhs, .. } => {
            find_wildcards(lhs, out);
            find_wildcards(rhs, out);
        }
        TermKind::Neg(t) => find_wildcards(t, out),
        _ => {}
    }
}

/// `E0202`: unbound variables under `not`, in comparisons, or alone.
pub fn check_conditions(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for rule in program.rules() {
        let bound = bound_vars(&positive_vars(&rule.body), &rule.body);
        report_conditions(&rule.body, &bound, &mut out);
    }
    for rule in program.pragmatics() {
        let mut positive = Vec::new();
        utterance_vars(&rule.utterance, &mut positive);
        positive.extend(positive_vars(&rule.context));
        let bound = bound_vars(&positive, &rule.context);
        report_conditions(&rule.context, &bound, &mut out);
    }
    out
}

fn report_conditions(literals: &[Literal], bound: &BTreeSet<&str>, out: &mut Vec<Diagnostic>) {
    let mut reported = BTreeSet::new();
    for literal in literals {
        let (what, help) = match literal {
            Literal::Positive(_) => continue,
            Literal::Negative { .. } => (
                "under `not`",
                "bind it in a positive condition first: `not` can only test values it is given",
            ),
            Literal::Compare { .. } => (
                "in a comparison",
                "bind it in a positive condition, or with `X = …` from bound values",
            ),
            Literal::Variable(_) => (
                "as a condition",
                "bind it to a whole term first, e.g. `itk(self, G), G`",
            ),
        };
        let mut vars = Vec::new();
        literal_vars(literal, &mut vars);
        for (name, span) in vars {
            if bound.contains(name) || !reported.insert(name) {
                continue;
            }
            out.push(
                Diagnostic::error(CONDITION_CODE, format!("unsafe variable `{name}` {what}"))
                    .with_primary(span, "no positive condition binds it")
                    .with_help(help),
            );
        }
    }
}

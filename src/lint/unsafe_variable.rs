//! Unsafe variables (`E0201`, `E0202`) in the KB's text; the faults, their
//! codes and words are [`crate::logic::safety`]'s, which the rule compiler
//! reports too.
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

use super::program::{Program, RuleVars, literal_vars};
use crate::diag::Diagnostic;
use crate::logic::safety::{self, ConditionKind};
use crate::source::Span;
use crate::syntax::kb::ast::*;
use std::collections::BTreeSet;

/// Code for unbound variables in heads and effects.
pub const HEAD_CODE: &str = safety::UNSAFE_HEAD;
/// Code for unbound variables in negated and comparison conditions.
pub const CONDITION_CODE: &str = safety::UNSAFE_CONDITION;

/// `E0201`: unbound variables (and `_`) in heads and effects.
pub fn check_heads(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for vars in &program.rule_vars {
        report_unbound(
            &vars.conclusions,
            vars,
            &vars.conclusion_wildcards,
            vars.place,
            &mut out,
        );
    }
    out
}

fn report_unbound(
    used: &[(&str, Span)],
    bound: &RuleVars,
    wildcards: &[Span],
    place: &str,
    out: &mut Vec<Diagnostic>,
) {
    let mut reported = BTreeSet::new();
    for (name, span) in used {
        if bound.binds(name) || !reported.insert(*name) {
            continue;
        }
        out.push(safety::unsafe_head(name, place, Some(*span)));
    }
    for span in wildcards {
        out.push(safety::wildcard_in_head(place, Some(*span)));
    }
}

/// `E0202`: unbound variables under `not`, in comparisons, or alone.
pub fn check_conditions(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut vars_buffer = Vec::new();
    for vars in &program.rule_vars {
        report_conditions(vars, &mut vars_buffer, &mut out);
    }
    out
}

/// Reports the unbound variables of `bound`'s other conditions; `vars` is
/// a buffer reused across literals and rules.
fn report_conditions<'a>(
    bound: &RuleVars<'a>,
    vars: &mut Vec<(&'a str, Span)>,
    out: &mut Vec<Diagnostic>,
) {
    let mut reported = BTreeSet::new();
    for literal in bound.conditions {
        let kind = match literal {
            Literal::Positive(_) => continue,
            Literal::Negative { .. } => ConditionKind::Negated,
            Literal::Compare { .. } => ConditionKind::Comparison,
            Literal::Variable(_) => ConditionKind::Variable,
        };
        vars.clear();
        literal_vars(literal, vars);
        for &(name, span) in vars.iter() {
            if bound.binds(name) || !reported.insert(name) {
                continue;
            }
            out.push(safety::unsafe_condition(name, kind, Some(span)));
        }
    }
}

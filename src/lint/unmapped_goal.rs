//! Goal forms no mapping covers (`W0211`).
//!
//! **What it finds.** A goal `goal(_, G, _)` that a rule or pragmatic rule
//! can conclude (in a head or an effect, also inside `want(…)` or
//! `bel(…)`), whose form `G` (functor and arity) no `map(Form, {…})` entry
//! of `section goals` covers, in a KB that has goal mappings.
//!
//! **Why it matters.** The goal manager plans only for goals a mapping
//! covers; any other goal is believed and then never pursued, so the robot
//! would accept an instruction and do nothing.
//!
//! **How to fix it.** Add a `map(Form, {…})` entry for the form to
//! `section goals` (docs/kb-language.md), or `map(Form, {as(Other)})` when
//! another goal serves it.

use super::program::Program;
use crate::diag::Diagnostic;
use crate::syntax::kb::ast::{Effect, Item, Term, TermKind};
use std::collections::BTreeSet;

/// The code.
pub const CODE: &str = "W0211";

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    if !program.sections().iter().any(|s| s.name.name == "goals") {
        return Vec::new();
    }
    let mappings = program.goal_mappings();
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for item in program.kb.items() {
        let mut forms = Vec::new();
        match item {
            Item::Rule(r) => {
                for h in &r.head {
                    if h.predicate.name == "goal"
                        && let [_, g, _] = h.args.as_slice()
                    {
                        form(g, &mut forms);
                    }
                    for a in &h.args {
                        goal_forms(a, &mut forms);
                    }
                }
            }
            Item::Pragmatic(p) => {
                for e in &p.effects {
                    if let Effect::Assert { term } = e {
                        goal_forms(term, &mut forms);
                    }
                }
            }
            _ => {}
        }
        for (name, arity, term) in forms {
            if mappings.covers(&name, arity)
                || crate::executive::is_pause_form(&name, arity)
                || !seen.insert((name.clone(), arity))
            {
                continue;
            }
            out.push(
                Diagnostic::warning(
                    CODE,
                    format!("no goal mapping covers goals of the form `{name}/{arity}`"),
                )
                .with_primary(term.span, "this goal can be concluded")
                .with_help(format!(
                    "add `map({name}(…), {{ achieve(…) }})` to `section goals`, or `map({name}(…), {{ as(…) }})` when another goal serves it"
                )),
            );
        }
    }
    out
}

/// The forms `G` of every `goal(_, G, _)` inside `t`.
fn goal_forms<'t>(t: &'t Term, out: &mut Vec<(String, usize, &'t Term)>) {
    let TermKind::Compound { functor, args } = &t.kind else {
        return;
    };
    if functor.name == "goal"
        && let [_, g, _] = args.as_slice()
    {
        form(g, out);
    }
    for a in args {
        goal_forms(a, out);
    }
}

/// The form of one goal term (a variable has none).
fn form<'t>(g: &'t Term, out: &mut Vec<(String, usize, &'t Term)>) {
    match &g.kind {
        TermKind::Compound { functor, args } => out.push((functor.name.clone(), args.len(), g)),
        TermKind::Symbol(s) => out.push((s.clone(), 0, g)),
        _ => {}
    }
}

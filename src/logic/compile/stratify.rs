//! The compiled rules' strata, from the predicate dependency graph
//! ([`crate::logic::strata`], which the lints share): a cycle through
//! negation is [`crate::logic::safety::negation_cycle`] (`E0206`); otherwise a predicate's stratum is the highest over
//! its dependencies (+1 across a negation).

use super::{CRule, Expr, MPat, Plan, Step};
use crate::diag::Diagnostic;
use crate::logic::safety;
use crate::logic::strata::{Dependencies, NegativeCycle};
use crate::logic::term::{Pred, TermStore};
use rustc_hash::FxHashMap;
use std::collections::BTreeSet;

/// Assigns each rule its stratum and returns the rules of each stratum and
/// each predicate's stratum. Variable literals depend on the predicate
/// their variable is built with (`G = f(…)`), else on every predicate.
pub(super) fn stratify(
    store: &TermStore,
    rules: &mut [CRule],
    itk: Pred,
    errors: &mut Vec<Diagnostic>,
) -> (Vec<Vec<usize>>, FxHashMap<Pred, usize>) {
    let mut graph: Dependencies<Pred, usize> = Dependencies::new();
    let mut known: BTreeSet<Pred> = BTreeSet::from([itk]);
    graph.node(itk);
    let mut rule_edges: Vec<(usize, Vec<(Pred, bool)>)> = Vec::new();
    for (r, rule) in rules.iter().enumerate() {
        let mut deps = Vec::new();
        for step in rule.full.steps.iter() {
            match step {
                Step::Scan { pred, .. } => deps.push((*pred, false)),
                Step::Neg { pred, .. } => deps.push((*pred, true)),
                _ => {}
            }
        }
        for p in rule.head_preds.iter().chain(deps.iter().map(|(p, _)| p)) {
            graph.node(*p);
            known.insert(*p);
        }
        rule_edges.push((r, deps));
    }
    let all: Vec<Pred> = known.into_iter().collect();
    for (r, mut deps) in rule_edges {
        let rule = &rules[r];
        for step in &rule.full.steps {
            if let Step::Holds(v, _) = step {
                match built_pred(&rule.full, *v) {
                    Some(p) => deps.push((p, false)),
                    None => deps.extend(all.iter().map(|p| (*p, false))),
                }
            }
        }
        for (p, negative) in &deps {
            for h in &rule.head_preds {
                graph.depend(*p, *h, *negative, r);
            }
        }
    }
    for cycle in graph.negative_cycles(|rule| *rule) {
        errors.push(unstratifiable(store, rules, &cycle));
    }
    let pred_stratum = graph.strata();
    let top = pred_stratum.values().copied().max().unwrap_or(0);
    let mut strata = vec![Vec::new(); top + 1];
    for (r, rule) in rules.iter_mut().enumerate() {
        let s = rule
            .head_preds
            .iter()
            .map(|h| pred_stratum.get(h).copied().unwrap_or(0))
            .max()
            .unwrap_or(0);
        rule.stratum = s;
        strata[s].push(r);
    }
    (strata, pred_stratum)
}

/// `E0206`: `cycle.head` depends on `not cycle.body`, through the rule
/// that closes the cycle.
fn unstratifiable(
    store: &TermStore,
    rules: &[CRule],
    cycle: &NegativeCycle<Pred, usize>,
) -> Diagnostic {
    let show = |p: Pred| format!("{}/{}", store.name(p.name), p.arity);
    let chain: Vec<String> = cycle
        .path
        .iter()
        .map(|(from, to, _)| format!("{} depends on {}", show(*to), show(*from)))
        .collect();
    let rule = &rules[*cycle.negated];
    let d = safety::negation_cycle(&show(cycle.body), &show(cycle.head), &chain);
    match rule.span {
        Some(s) => d.with_primary(s, format!("rule `{}` closes the cycle", rule.name)),
        None => d,
    }
}

/// The predicate of a variable literal whose variable is bound by
/// `G = f(…)` in the plan, if so (then it depends on `f/n` only).
fn built_pred(plan: &Plan, v: u16) -> Option<Pred> {
    plan.steps.iter().find_map(|s| match s {
        Step::Unify(MPat::Bind(w), Expr::App(f, args)) if *w == v => Some(Pred {
            name: *f,
            arity: args.len() as u32,
        }),
        _ => None,
    })
}

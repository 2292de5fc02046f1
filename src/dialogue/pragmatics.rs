//! Pragmatic rules (paper 4.1): `[[Type(α, β, φ, M)]]_C := ψ1, …, ψn`.
//!
//! A rule applies to an utterance when its type, speaker, listener,
//! semantics and modifier set match and its context `C` holds; its effects
//! are the belief updates the utterance means. The context is checked
//! against the dialogue state (`pending(Q)` for each question asked and not
//! yet answered, `speaker(A)`, `addressee(B)`) and then against the beliefs.

use super::beliefs::Beliefs;
use crate::nl::pattern::{Bindings, instantiate, match_set, match_term};
use crate::nl::sem::Sem;
use crate::syntax::kb::ast::{CompareOp, Effect, Literal, PragmaticRule, Term, TermKind};
use std::fmt;

/// One belief update a rule made.
#[derive(Clone, Debug, PartialEq)]
pub struct Update {
    /// The rule's name (or its utterance type and line when unnamed).
    pub rule: String,
    /// Assert (`true`) or retract.
    pub assert: bool,
    /// The ground fact.
    pub fact: Sem,
}

impl fmt::Display for Update {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let op = if self.assert { "assert" } else { "retract" };
        write!(f, "{op} {} ({})", self.fact, self.rule)
    }
}

/// The utterance as rules see it.
#[derive(Clone, Copy)]
pub struct Heard<'a> {
    /// Utterance type.
    pub kind: &'a str,
    /// Speaker.
    pub speaker: &'a Sem,
    /// Listener.
    pub listener: &'a Sem,
    /// Semantics.
    pub semantics: &'a Sem,
    /// Modifiers.
    pub modifiers: &'a [Sem],
}

/// The updates every matching rule makes, in rule order. A conjunction
/// `and(P, Q)` means what `P` and `Q` each mean ("They are white in color
/// with a red cross on them").
pub fn apply(
    rules: &[PragmaticRule],
    heard: &Heard<'_>,
    state: &[Sem],
    beliefs: &mut dyn Beliefs,
) -> Vec<Update> {
    if let Some(("and", parts)) = heard.semantics.functor() {
        let mut updates = Vec::new();
        for part in parts {
            let sub = Heard {
                semantics: part,
                ..*heard
            };
            for u in apply(rules, &sub, state, beliefs) {
                if !updates.contains(&u) {
                    updates.push(u);
                }
            }
        }
        return updates;
    }
    let mut updates = Vec::new();
    for (i, rule) in rules.iter().enumerate() {
        let Some(b) = match_utterance(rule, heard) else {
            continue;
        };
        let name = rule.name.as_ref().map_or_else(
            || format!("{}#{}", rule.utterance.kind.name, i + 1),
            |n| n.name.clone(),
        );
        for b in contexts(&rule.context, b, state, beliefs) {
            for effect in &rule.effects {
                let (assert, term) = match effect {
                    Effect::Assert { term } => (true, term),
                    Effect::Retract { term } => (false, term),
                };
                if let Some(fact) = instantiate(term, &b).filter(|f| f.free_vars().is_empty()) {
                    let u = Update {
                        rule: name.clone(),
                        assert,
                        fact,
                    };
                    if !updates.contains(&u) {
                        updates.push(u);
                    }
                }
            }
        }
    }
    updates
}

fn match_utterance(rule: &PragmaticRule, heard: &Heard<'_>) -> Option<Bindings> {
    let u = &rule.utterance;
    if u.kind.name != heard.kind {
        return None;
    }
    let mut b = Bindings::new();
    let ok = match_term(&u.speaker, heard.speaker, &mut b)
        && match_term(&u.listener, heard.listener, &mut b)
        && match_term(&u.semantics, heard.semantics, &mut b)
        && match_set(
            &u.modifiers.items,
            heard.modifiers,
            u.modifiers.open,
            &mut b,
        );
    ok.then_some(b)
}

/// Every way the context literals hold, extending `b`.
fn contexts(
    literals: &[Literal],
    b: Bindings,
    state: &[Sem],
    beliefs: &mut dyn Beliefs,
) -> Vec<Bindings> {
    let mut current = vec![b];
    for lit in literals {
        let mut next = Vec::new();
        for b in current {
            match lit {
                Literal::Positive(atom) => {
                    let pattern = atom_term(atom);
                    for fact in candidates(&pattern, &b, state, beliefs) {
                        let mut trial = b.clone();
                        if match_term(&pattern, &fact, &mut trial) {
                            next.push(trial);
                        }
                    }
                }
                Literal::Negative { atom, .. } => {
                    let pattern = atom_term(atom);
                    let any = candidates(&pattern, &b, state, beliefs)
                        .iter()
                        .any(|f| match_term(&pattern, f, &mut b.clone()));
                    if !any {
                        next.push(b);
                    }
                }
                // `X = all(_)` matches the value of X against the pattern
                // (binding its variables); `X != all(_)` holds when it
                // does not match. Order comparisons belong to the engine.
                Literal::Compare { op, lhs, rhs, .. } => {
                    let Some(value) = instantiate(lhs, &b) else {
                        continue;
                    };
                    let mut trial = b.clone();
                    let matched = match_term(rhs, &value, &mut trial);
                    match op {
                        CompareOp::Eq if matched => next.push(trial),
                        CompareOp::Ne if !matched => next.push(b),
                        _ => {}
                    }
                }
                Literal::Variable(t) => {
                    if let Some(fact) = instantiate(t, &b)
                        && (state.contains(&fact)
                            || !beliefs.query(&as_pattern(&fact, t)).is_empty())
                    {
                        next.push(b);
                    }
                }
            }
        }
        current = next;
    }
    current
}

/// Dialogue-state facts first, then beliefs matching the pattern.
fn candidates(pattern: &Term, b: &Bindings, state: &[Sem], beliefs: &mut dyn Beliefs) -> Vec<Sem> {
    let mut out: Vec<Sem> = state
        .iter()
        .filter(|f| match_term(pattern, f, &mut b.clone()))
        .cloned()
        .collect();
    let bound = instantiate(pattern, b)
        .map(|s| as_pattern(&s, pattern))
        .unwrap_or_else(|| pattern.clone());
    out.extend(beliefs.query(&bound));
    out
}

fn atom_term(atom: &crate::syntax::kb::ast::Atom) -> Term {
    let kind = if atom.args.is_empty() {
        TermKind::Symbol(atom.predicate.name.clone())
    } else {
        TermKind::Compound {
            functor: atom.predicate.clone(),
            args: atom.args.clone(),
        }
    };
    Term {
        kind,
        span: atom.span,
    }
}

/// A rule-language term for a semantic term (variables stay variables).
pub fn as_pattern(sem: &Sem, like: &Term) -> Term {
    let span = like.span;
    let kind = match sem {
        Sem::Sym(s) => TermKind::Symbol(s.clone()),
        Sem::Var(v) if v == "_" => TermKind::Wildcard,
        Sem::Var(v) => TermKind::Variable(v.clone()),
        Sem::Int(i) => TermKind::Integer(*i),
        Sem::Num(n) => TermKind::Decimal(*n),
        Sem::Str(s) => TermKind::String(s.clone()),
        Sem::App(f, args) => TermKind::Compound {
            functor: crate::syntax::kb::ast::Ident {
                name: f.clone(),
                span,
            },
            args: args.iter().map(|a| as_pattern(a, like)).collect(),
        },
        Sem::Set(items) => TermKind::Set(items.iter().map(|a| as_pattern(a, like)).collect()),
        Sem::Lam(..) | Sem::Apply(..) => TermKind::Symbol(sem.canonical().to_string()),
    };
    Term { kind, span }
}

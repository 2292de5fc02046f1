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
use rustc_hash::FxHashMap;
use std::fmt::Write as _;

/// The code.
pub const CODE: &str = "W0208";

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let mut first: FxHashMap<String, Span> = FxHashMap::default();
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

/// A key for the item: its structure with its name removed and its
/// variables numbered in order of appearance (written without cloning the
/// item, since every rule of a large KB goes through here).
fn canonical(item: &Item) -> Option<(&'static str, String, Span)> {
    let mut key = Key::default();
    match item {
        Item::Fact(f) => {
            key.atom(&f.atom);
            key.confidence(&f.confidence);
            Some(("fact", key.out, f.span))
        }
        Item::Rule(r) => {
            key.confidence(&r.confidence);
            r.body.iter().for_each(|l| key.literal(l));
            key.out.push_str("=>");
            r.head.iter().for_each(|a| key.atom(a));
            Some(("rule", key.out, r.span))
        }
        Item::Pragmatic(p) => {
            let u = &p.utterance;
            key.out.push_str(&u.kind.name);
            for t in [&u.speaker, &u.listener, &u.semantics] {
                key.term(t);
            }
            key.out.push_str(if u.modifiers.open { "{|" } else { "{" });
            u.modifiers.items.iter().for_each(|t| key.term(t));
            key.out.push_str("when");
            p.context.iter().for_each(|l| key.literal(l));
            key.out.push_str(":=");
            for e in &p.effects {
                let (Effect::Assert { term } | Effect::Retract { term }) = e;
                key.out.push_str(if matches!(e, Effect::Retract { .. }) {
                    "-"
                } else {
                    "+"
                });
                key.term(term);
            }
            Some(("pragmatic rule", key.out, p.span))
        }
        _ => None,
    }
}

/// Writes an unambiguous key: every node is tagged and every list closed.
#[derive(Default)]
struct Key<'a> {
    out: String,
    variables: Vec<&'a str>,
}

impl<'a> Key<'a> {
    fn confidence(&mut self, c: &Option<Confidence>) {
        if let Some(c) = c {
            let _ = write!(self.out, "[{:?},{:?}]", c.lo, c.hi);
        }
    }

    fn atom(&mut self, atom: &'a Atom) {
        let _ = write!(self.out, "a{}(", atom.predicate.name);
        atom.args.iter().for_each(|t| self.term(t));
        self.out.push(')');
    }

    fn literal(&mut self, literal: &'a Literal) {
        match literal {
            Literal::Positive(a) => self.atom(a),
            Literal::Negative { atom, .. } => {
                self.out.push('!');
                self.atom(atom);
            }
            Literal::Compare { op, lhs, rhs, .. } => {
                let _ = write!(self.out, "c{op}");
                self.term(lhs);
                self.term(rhs);
            }
            Literal::Variable(t) => self.term(t),
        }
        self.out.push(';');
    }

    fn term(&mut self, term: &'a Term) {
        match &term.kind {
            TermKind::Variable(name) => {
                let index = match self.variables.iter().position(|v| v == name) {
                    Some(i) => i,
                    None => {
                        self.variables.push(name);
                        self.variables.len() - 1
                    }
                };
                let _ = write!(self.out, "V{index} ");
            }
            TermKind::Wildcard => self.out.push_str("_ "),
            TermKind::Symbol(s) => {
                let _ = write!(self.out, "s{s} ");
            }
            TermKind::Integer(n) => {
                let _ = write!(self.out, "i{n} ");
            }
            TermKind::Decimal(x) => {
                let _ = write!(self.out, "d{x:?} ");
            }
            TermKind::String(s) => {
                let _ = write!(self.out, "q{s:?} ");
            }
            TermKind::Compound { functor, args } => {
                let _ = write!(self.out, "f{}(", functor.name);
                args.iter().for_each(|t| self.term(t));
                self.out.push(')');
            }
            TermKind::Set(items) => {
                self.out.push('{');
                items.iter().for_each(|t| self.term(t));
                self.out.push('}');
            }
            TermKind::Arith { op, lhs, rhs } => {
                let _ = write!(self.out, "o{op}(");
                self.term(lhs);
                self.term(rhs);
                self.out.push(')');
            }
            TermKind::Neg(t) => {
                self.out.push_str("n(");
                self.term(t);
                self.out.push(')');
            }
        }
    }
}

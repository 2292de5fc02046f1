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
use rustc_hash::{FxHashMap, FxHasher};
use std::collections::hash_map::Entry;
use std::hash::{Hash, Hasher};

/// The code.
pub const CODE: &str = "W0208";

/// Runs the lint. Each item is reduced to a stream of [`Token`]s (its
/// structure with its name removed and its variables numbered in order of
/// appearance); the stream is hashed as it is produced, so no key is
/// written or allocated. Only items whose hashes meet are compared, by
/// producing both streams again.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let items: Vec<&Item> = program.kb.items().collect();
    // Hash of a stream → the first item with it, and the next item (in a
    // chain through `next`) with the same hash and a different stream.
    let mut first: FxHashMap<u64, usize> = FxHashMap::default();
    let mut next: FxHashMap<usize, usize> = FxHashMap::default();
    let mut variables = Vec::new();
    let mut out = Vec::new();
    for (index, item) in items.iter().enumerate() {
        let mut hasher = FxHasher::default();
        let Some((what, span)) = tokens(item, &mut variables, &mut |t| t.hash(&mut hasher)) else {
            continue;
        };
        let mut at = match first.entry(hasher.finish()) {
            Entry::Vacant(v) => {
                v.insert(index);
                continue;
            }
            Entry::Occupied(o) => *o.get(),
        };
        let earlier = loop {
            if same(items[at], item, &mut variables) {
                break Some(at);
            }
            match next.get(&at) {
                Some(&n) => at = n,
                None => break None,
            }
        };
        let Some(earlier) = earlier else {
            next.insert(at, index);
            continue;
        };
        let Some((_, earlier)) = tokens(items[earlier], &mut variables, &mut |_| {}) else {
            continue;
        };
        out.push(
            Diagnostic::warning(CODE, format!("this {what} repeats an earlier one"))
                .with_primary(span, "a repeat")
                .with_secondary(earlier, "first stated here")
                .with_help(format!("delete one of the two copies of this {what}")),
        );
    }
    out
}

/// Whether two items produce the same token stream.
fn same<'a>(a: &'a Item, b: &'a Item, variables: &mut Vec<&'a str>) -> bool {
    let mut left = Vec::new();
    let mut right = Vec::new();
    tokens(a, variables, &mut |t| left.push(t));
    tokens(b, variables, &mut |t| right.push(t));
    left == right
}

/// One piece of an item's key. Every node is tagged and every list closed,
/// so two different items never produce the same stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Token<'a> {
    /// A node kind or a list end.
    Tag(u8),
    /// A predicate, functor or symbol name.
    Name(&'a str),
    /// The number of a variable, in order of first appearance.
    Variable(usize),
    /// An integer.
    Integer(i64),
    /// A decimal or a confidence bound, by its bits.
    Bits(u64),
    /// A string literal.
    Text(&'a str),
    /// A comparison.
    Compare(CompareOp),
    /// An arithmetic operator.
    Arith(ArithOp),
}

/// Produces the key of `item` and says what it is; `None` for items that
/// cannot repeat one another (includes, declarations, sections).
fn tokens<'a>(
    item: &'a Item,
    variables: &mut Vec<&'a str>,
    emit: &mut dyn FnMut(Token<'a>),
) -> Option<(&'static str, Span)> {
    variables.clear();
    let mut key = Key { emit, variables };
    match item {
        Item::Fact(f) => {
            key.tag(b'F');
            key.atom(&f.atom);
            key.confidence(&f.confidence);
            Some(("fact", f.span))
        }
        Item::Rule(r) => {
            key.tag(b'R');
            key.confidence(&r.confidence);
            r.body.iter().for_each(|l| key.literal(l));
            key.tag(b'>');
            r.head.iter().for_each(|a| key.atom(a));
            Some(("rule", r.span))
        }
        Item::Pragmatic(p) => {
            let u = &p.utterance;
            key.tag(b'P');
            (key.emit)(Token::Name(&u.kind.name));
            for t in [&u.speaker, &u.listener, &u.semantics] {
                key.term(t);
            }
            key.tag(if u.modifiers.open { b'|' } else { b'{' });
            u.modifiers.items.iter().for_each(|t| key.term(t));
            key.tag(b'w');
            p.context.iter().for_each(|l| key.literal(l));
            key.tag(b'=');
            for e in &p.effects {
                let (Effect::Assert { term } | Effect::Retract { term }) = e;
                key.tag(if matches!(e, Effect::Retract { .. }) {
                    b'-'
                } else {
                    b'+'
                });
                key.term(term);
            }
            Some(("pragmatic rule", p.span))
        }
        _ => None,
    }
}

/// Walks an item, handing its tokens to `emit`.
struct Key<'k, 'a> {
    emit: &'k mut dyn FnMut(Token<'a>),
    variables: &'k mut Vec<&'a str>,
}

impl<'a> Key<'_, 'a> {
    fn tag(&mut self, tag: u8) {
        (self.emit)(Token::Tag(tag));
    }

    fn confidence(&mut self, c: &Option<Confidence>) {
        if let Some(c) = c {
            self.tag(b'[');
            (self.emit)(Token::Bits(c.lo.to_bits()));
            (self.emit)(Token::Bits(c.hi.to_bits()));
        }
    }

    fn atom(&mut self, atom: &'a Atom) {
        self.tag(b'a');
        (self.emit)(Token::Name(&atom.predicate.name));
        atom.args.iter().for_each(|t| self.term(t));
        self.tag(b')');
    }

    fn literal(&mut self, literal: &'a Literal) {
        match literal {
            Literal::Positive(a) => self.atom(a),
            Literal::Negative { atom, .. } => {
                self.tag(b'!');
                self.atom(atom);
            }
            Literal::Compare { op, lhs, rhs, .. } => {
                (self.emit)(Token::Compare(*op));
                self.term(lhs);
                self.term(rhs);
            }
            Literal::Variable(t) => self.term(t),
        }
        self.tag(b';');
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
                (self.emit)(Token::Variable(index));
            }
            TermKind::Wildcard => self.tag(b'_'),
            TermKind::Symbol(s) => {
                self.tag(b's');
                (self.emit)(Token::Name(s));
            }
            TermKind::Integer(n) => (self.emit)(Token::Integer(*n)),
            TermKind::Decimal(x) => (self.emit)(Token::Bits(x.to_bits())),
            TermKind::String(s) => (self.emit)(Token::Text(s)),
            TermKind::Compound { functor, args } => {
                self.tag(b'f');
                (self.emit)(Token::Name(&functor.name));
                args.iter().for_each(|t| self.term(t));
                self.tag(b')');
            }
            TermKind::Set(items) => {
                self.tag(b'{');
                items.iter().for_each(|t| self.term(t));
                self.tag(b'}');
            }
            TermKind::Arith { op, lhs, rhs } => {
                (self.emit)(Token::Arith(*op));
                self.term(lhs);
                self.term(rhs);
            }
            TermKind::Neg(t) => {
                self.tag(b'n');
                self.term(t);
            }
        }
    }
}

//! Rules and facts written as text, for tests and benchmarks only: the
//! text is the test's own, so malformed text is a programming error there
//! and these helpers panic. Not part of the engine's API (hidden from its
//! documentation); the KB front end ([`super::lower`]) is how programs are
//! built from text that users write.

use super::program::{BodyLit, Builtin, Pat, Rule, RuleBuilder};
use super::term::{TermId, TermStore};
use crate::syntax::kb::ast::CompareOp;

/// Text forms of [`RuleBuilder`]'s literals and heads, with capitalised
/// names as variables: `want(A, bel(self, X))`.
pub trait RuleText: Sized {
    /// Parses a pattern; panics on malformed text.
    fn pat(&mut self, text: &str) -> Pat;
    /// Adds a positive body atom (a variable alone is a variable literal,
    /// a built-in's name a built-in call).
    fn when(self, text: &str) -> Self;
    /// Adds `not atom`.
    fn unless(self, text: &str) -> Self;
    /// Adds a comparison `lhs op rhs`.
    fn cmp(self, lhs: &str, op: CompareOp, rhs: &str) -> Self;
    /// Adds a head atom.
    fn then(self, text: &str) -> Self;
}

impl RuleText for RuleBuilder<'_> {
    fn pat(&mut self, text: &str) -> Pat {
        let mut parser = super::text::PatParser::new(text);
        let term = match parser.term() {
            Ok(t) => t,
            Err(e) => panic!("bad pattern {text:?}: {e}"),
        };
        self.from_ast(&term)
    }

    fn when(mut self, text: &str) -> Self {
        let p = self.pat(text);
        let builtin = p
            .pred(self.store())
            .and_then(|q| Builtin::find(self.store().name(q.name), q.arity as usize));
        let lit = match (p, builtin) {
            (Pat::Var(v), _) => BodyLit::Holds(v),
            (Pat::App(_, args), Some(b)) => BodyLit::Builtin(b, args),
            (p, _) => BodyLit::Pos(p),
        };
        self.lit(lit)
    }

    fn unless(mut self, text: &str) -> Self {
        let p = self.pat(text);
        self.lit(BodyLit::Neg(p))
    }

    fn cmp(mut self, lhs: &str, op: CompareOp, rhs: &str) -> Self {
        let (l, r) = (self.pat(lhs), self.pat(rhs));
        self.lit(BodyLit::Cmp(op, l, r))
    }

    fn then(mut self, text: &str) -> Self {
        let p = self.pat(text);
        self.head(p)
    }
}

/// Parses a ground term; panics on malformed text or variables.
pub fn ground(store: &mut TermStore, text: &str) -> TermId {
    let mut b = RuleBuilder::new(store, "ground");
    match b.pat(text) {
        Pat::Const(t) => t,
        other => panic!("{text:?} is not ground: {other:?}"),
    }
}

/// The transitive-closure program `path(X, Y) :- edge(X, Y).` (rule
/// `base`) and `path(X, Z) :- path(X, Y), edge(Y, Z).` (rule `step`): the
/// one copy the engine's unit tests, the integration tests and the
/// benchmark build their graphs on.
pub fn transitive_closure(store: &mut TermStore) -> Vec<Rule> {
    vec![
        RuleBuilder::new(store, "base")
            .when("edge(X, Y)")
            .then("path(X, Y)")
            .build(),
        RuleBuilder::new(store, "step")
            .when("path(X, Y)")
            .when("edge(Y, Z)")
            .then("path(X, Z)")
            .build(),
    ]
}

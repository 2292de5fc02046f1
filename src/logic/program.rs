//! The engine's rule representation before compilation: patterns over
//! interned terms, rules with named variables, and a small builder that
//! tests and the KB lowering use alike.

use super::conf::Conf;
use super::term::{Pred, Sym, TermId, TermStore};
use crate::source::Span;
use crate::syntax::kb::ast::{ArithOp, CompareOp};

/// A variable of one rule, numbered from 0 in order of first appearance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(pub u16);

/// A term pattern: ground parts are interned, variables bind subterms at
/// any depth.
#[derive(Clone, Debug, PartialEq)]
pub enum Pat {
    /// A variable.
    Var(Var),
    /// `_`: matches anything.
    Wild,
    /// A ground term.
    Const(TermId),
    /// `f(p1, …, pn)` with at least one non-ground argument.
    App(Sym, Vec<Pat>),
    /// Arithmetic, evaluated once its variables are bound.
    Arith(ArithOp, Box<Pat>, Box<Pat>),
    /// Arithmetic negation.
    Neg(Box<Pat>),
}

impl Pat {
    /// The predicate this pattern denotes when used as an atom.
    pub fn pred(&self, store: &TermStore) -> Option<Pred> {
        match self {
            Pat::App(f, args) => Some(Pred {
                name: *f,
                arity: args.len() as u32,
            }),
            Pat::Const(t) => store.pred_of(*t),
            _ => None,
        }
    }

    /// Every variable in the pattern, in order, with repeats.
    pub fn vars(&self, out: &mut Vec<Var>) {
        match self {
            Pat::Var(v) => out.push(*v),
            Pat::Wild | Pat::Const(_) => {}
            Pat::App(_, args) => args.iter().for_each(|a| a.vars(out)),
            Pat::Arith(_, a, b) => {
                a.vars(out);
                b.vars(out);
            }
            Pat::Neg(a) => a.vars(out),
        }
    }

    /// Whether the pattern contains arithmetic.
    pub fn has_arith(&self) -> bool {
        match self {
            Pat::Arith(..) | Pat::Neg(_) => true,
            Pat::App(_, args) => args.iter().any(Pat::has_arith),
            _ => false,
        }
    }

    /// Builds `f(args)`, folding it to a constant when every argument is
    /// ground so that ground subterms are single ids.
    pub fn app(store: &mut TermStore, functor: &str, args: Vec<Pat>) -> Pat {
        let sym = store.sym(functor);
        Pat::app_sym(store, sym, args)
    }

    /// [`Pat::app`] with an interned functor.
    pub fn app_sym(store: &mut TermStore, functor: Sym, args: Vec<Pat>) -> Pat {
        let ground: Option<Vec<TermId>> = args
            .iter()
            .map(|a| match a {
                Pat::Const(t) => Some(*t),
                _ => None,
            })
            .collect();
        match ground {
            Some(ids) => Pat::Const(store.app_sym(functor, &ids)),
            None => Pat::App(functor, args),
        }
    }
}

/// Built-in predicates for term inspection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Builtin {
    /// `functor(T, F, N)`: T's functor and arity (T must be bound).
    Functor,
    /// `arg(N, T, A)`: A is T's N-th argument, from 1 (N and T bound).
    Arg,
    /// `compound(T)`.
    Compound,
    /// `symbol(T)`.
    Symbol,
    /// `number(T)`.
    Number,
    /// `string(T)`.
    String,
}

impl Builtin {
    /// The built-in with this name and arity, if any (from
    /// [`super::builtins::REGISTRY`]).
    pub fn find(name: &str, arity: usize) -> Option<Builtin> {
        match super::builtins::reserved(name, arity)?.kind {
            super::builtins::BuiltinKind::Predicate(b) => Some(b),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Builtin::Functor => "functor",
            Builtin::Arg => "arg",
            Builtin::Compound => "compound",
            Builtin::Symbol => "symbol",
            Builtin::Number => "number",
            Builtin::String => "string",
        }
    }
}

/// One body literal.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyLit {
    /// A positive atom: `p(X, f(Y))`.
    Pos(Pat),
    /// `not p(X)`.
    Neg(Pat),
    /// A comparison or unification `X < Y`, `N = M + 1`.
    Cmp(CompareOp, Pat, Pat),
    /// A variable standing for a whole atom: holds when its value is a fact.
    Holds(Var),
    /// A term-inspection built-in.
    Builtin(Builtin, Vec<Pat>),
}

/// A belief rule: `name [conf]: body => heads`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// Name used in explanations, dumps and diagnostics.
    pub name: String,
    /// Confidence of the inference step.
    pub conf: Conf,
    /// Conjunction of literals.
    pub body: Vec<BodyLit>,
    /// Head atoms, all derived together.
    pub heads: Vec<Pat>,
    /// Variable names by [`Var`] number.
    pub var_names: Vec<String>,
    /// Where the rule is written, when it comes from a file.
    pub span: Option<Span>,
}

/// A set of rules over one [`TermStore`]; compile it with
/// [`super::compile::compile`].
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// Rules in source order.
    pub rules: Vec<Rule>,
}

/// Builds one rule with named variables: the lowering builds its rules
/// through it ([`super::test_support::RuleText`] adds text forms for tests).
pub struct RuleBuilder<'a> {
    store: &'a mut TermStore,
    rule: Rule,
}

impl<'a> RuleBuilder<'a> {
    /// Starts a rule called `name` with confidence 1.
    pub fn new(store: &'a mut TermStore, name: &str) -> RuleBuilder<'a> {
        RuleBuilder {
            store,
            rule: Rule {
                name: name.to_string(),
                conf: Conf::ONE,
                body: Vec::new(),
                heads: Vec::new(),
                var_names: Vec::new(),
                span: None,
            },
        }
    }

    /// The store, for building patterns.
    pub fn store(&mut self) -> &mut TermStore {
        self.store
    }

    /// The variable called `name`, numbering it on first use.
    pub fn var(&mut self, name: &str) -> Pat {
        Pat::Var(self.var_id(name))
    }

    /// The number of the variable `name`.
    pub fn var_id(&mut self, name: &str) -> Var {
        if let Some(i) = self.rule.var_names.iter().position(|n| n == name) {
            return Var(i as u16);
        }
        self.rule.var_names.push(name.to_string());
        Var(self.rule.var_names.len() as u16 - 1)
    }

    /// A constant pattern.
    pub fn constant(&mut self, name: &str) -> Pat {
        Pat::Const(self.store.constant(name))
    }

    /// An integer pattern.
    pub fn int(&mut self, value: i64) -> Pat {
        Pat::Const(self.store.int(value))
    }

    /// `functor(args)`.
    pub fn app(&mut self, functor: &str, args: Vec<Pat>) -> Pat {
        Pat::app(self.store, functor, args)
    }

    /// Lowers an AST term, numbering its variables in this rule.
    pub fn from_ast(&mut self, term: &crate::syntax::kb::ast::Term) -> Pat {
        use crate::syntax::kb::ast::TermKind;
        match &term.kind {
            TermKind::Variable(v) => self.var(v),
            TermKind::Wildcard => Pat::Wild,
            TermKind::Symbol(s) => self.constant(s),
            TermKind::Integer(i) => self.int(*i),
            TermKind::Decimal(d) => Pat::Const(self.store.float(*d)),
            TermKind::String(s) => Pat::Const(self.store.string(s)),
            TermKind::Compound { functor, args } => {
                let args = args.iter().map(|a| self.from_ast(a)).collect();
                self.app(&functor.name, args)
            }
            TermKind::Arith { op, lhs, rhs } => {
                let (l, r) = (self.from_ast(lhs), self.from_ast(rhs));
                Pat::Arith(*op, Box::new(l), Box::new(r))
            }
            TermKind::Neg(a) => match a.kind {
                TermKind::Integer(i) => match i.checked_neg() {
                    Some(n) => self.int(n),
                    None => Pat::Neg(Box::new(self.from_ast(a))),
                },
                TermKind::Decimal(d) => Pat::Const(self.store.float(-d)),
                _ => Pat::Neg(Box::new(self.from_ast(a))),
            },
            TermKind::Set(items) => {
                let args = items.iter().map(|a| self.from_ast(a)).collect();
                self.app("set", args)
            }
        }
    }

    /// Sets the confidence.
    pub fn conf(mut self, conf: Conf) -> Self {
        self.rule.conf = conf;
        self
    }

    /// Adds any literal.
    pub fn lit(mut self, lit: BodyLit) -> Self {
        self.rule.body.push(lit);
        self
    }

    /// Adds a head pattern.
    pub fn head(mut self, pat: Pat) -> Self {
        self.rule.heads.push(pat);
        self
    }

    /// Sets where the rule is written.
    pub fn span(mut self, span: Span) -> Self {
        self.rule.span = Some(span);
        self
    }

    /// Variable names so far.
    pub fn var_names(&self) -> &[String] {
        &self.rule.var_names
    }

    /// The finished rule.
    pub fn build(self) -> Rule {
        self.rule
    }
}

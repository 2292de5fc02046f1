//! Lowering KB files (the AST of `syntax::kb::ast`) into an engine
//! program and base facts.
//!
//! Belief rules and facts are lowered; pragmatic rules, declarations,
//! includes and sections belong to other stages and are skipped (the
//! dialogue stage applies pragmatic rules and asserts or retracts the
//! facts they produce through [`super::Engine::update`]).

use super::conf::Conf;
use super::engine::Origin;
use super::program::{BodyLit, Builtin, Pat, Program, Rule, RuleBuilder};
use super::term::{TermId, TermStore};
use crate::diag::Diagnostic;
use crate::syntax::kb::ast::{self, Item, Literal, TermKind};

/// A program and the facts to load into it.
#[derive(Clone, Debug, Default)]
pub struct Lowered {
    /// Belief rules.
    pub program: Program,
    /// Base facts with confidence and origin, in file order.
    pub facts: Vec<(TermId, Conf, Origin)>,
}

/// Lowers every belief rule and fact of `files`. Errors are reported and
/// the offending item skipped, so one run reports every mistake.
pub fn lower(store: &mut TermStore, files: &[&ast::KbFile]) -> (Lowered, Vec<Diagnostic>) {
    let mut out = Lowered::default();
    let mut diags = Vec::new();
    let mut ordinal = 0usize;
    for file in files {
        for item in &file.items {
            match item {
                Item::Fact(fact) => match lower_fact(store, fact) {
                    Ok(f) => out.facts.push(f),
                    Err(d) => diags.push(d),
                },
                Item::Rule(rule) => {
                    ordinal += 1;
                    match lower_rule(store, rule, ordinal) {
                        Ok(r) => out.program.rules.push(r),
                        Err(d) => diags.extend(d),
                    }
                }
                _ => {}
            }
        }
    }
    (out, diags)
}

/// Lowers a confidence, checking `0 ≤ lo ≤ hi ≤ 1` ([`Conf::written`]).
pub fn lower_conf(c: Option<&ast::Confidence>) -> Result<Conf, Diagnostic> {
    c.map_or(Ok(Conf::ONE), Conf::written)
}

/// Lowers a ground fact.
pub fn lower_fact(
    store: &mut TermStore,
    fact: &ast::Fact,
) -> Result<(TermId, Conf, Origin), Diagnostic> {
    let conf = lower_conf(fact.confidence.as_ref())?;
    let mut b = RuleBuilder::new(store, "fact");
    let pat = atom(&mut b, &fact.atom)?;
    match pat {
        Pat::Const(t) => Ok((t, conf, Origin::Source { span: fact.span })),
        _ => Err(Diagnostic::error(
            super::codes::FACT_NOT_GROUND,
            format!("the fact `{}` is not ground", fact.atom.predicate.name),
        )
        .with_primary(fact.atom.span, "contains a variable, `_` or arithmetic")
        .with_help(
            "facts must be ground; write a rule (`body => head.`) to derive facts with variables",
        )),
    }
}

/// Lowers a pattern (e.g. a command-line query) and returns it with its
/// variable names.
pub fn lower_pattern(store: &mut TermStore, term: &ast::Term) -> (Pat, Vec<String>) {
    let mut b = RuleBuilder::new(store, "query");
    let p = b.from_ast(term);
    let names = b.var_names().to_vec();
    (p, names)
}

fn atom(b: &mut RuleBuilder<'_>, a: &ast::Atom) -> Result<Pat, Diagnostic> {
    let mut args = Vec::new();
    for t in &a.args {
        if let TermKind::Arith { .. } | TermKind::Neg(_) = t.kind
            && !is_ground_number(t)
        {
            return Err(Diagnostic::error(
                super::codes::ARITHMETIC_IN_ATOM,
                format!("arithmetic inside the atom `{}`", a.predicate.name),
            )
            .with_primary(t.span, "computed here")
            .with_help("bind the value with `=` first: `N = M + 1, p(N)`"));
        }
        args.push(b.from_ast(t));
    }
    Ok(b.app(&a.predicate.name, args))
}

fn is_ground_number(t: &ast::Term) -> bool {
    match &t.kind {
        TermKind::Neg(a) => matches!(a.kind, TermKind::Integer(_) | TermKind::Decimal(_)),
        _ => false,
    }
}

fn lower_rule(
    store: &mut TermStore,
    rule: &ast::BeliefRule,
    ordinal: usize,
) -> Result<Rule, Vec<Diagnostic>> {
    let mut errors = Vec::new();
    let conf = lower_conf(rule.confidence.as_ref()).unwrap_or_else(|d| {
        errors.push(d);
        Conf::ONE
    });
    let name = rule
        .name
        .as_ref()
        .map(|n| n.name.clone())
        .unwrap_or_else(|| format!("rule#{ordinal}"));
    let mut b = RuleBuilder::new(store, &name).conf(conf).span(rule.span);
    for lit in &rule.body {
        let lowered = match lit {
            Literal::Positive(a) => atom(&mut b, a).map(|p| positive(&mut b, p)),
            Literal::Negative { atom: a, .. } => atom(&mut b, a).map(BodyLit::Neg),
            Literal::Compare { op, lhs, rhs, .. } => {
                let (l, r) = (b.from_ast(lhs), b.from_ast(rhs));
                Ok(BodyLit::Cmp(*op, l, r))
            }
            Literal::Variable(t) => match &t.kind {
                TermKind::Variable(v) => Ok(BodyLit::Holds(b.var_id(v))),
                _ => Err(Diagnostic::error(
                    super::codes::BAD_LITERAL,
                    "this literal is not an atom or a variable",
                )
                .with_primary(
                    t.span,
                    "expected `name(args)` or a variable bound to an atom",
                )),
            },
        };
        match lowered {
            Ok(l) => b = b.lit(l),
            Err(d) => errors.push(d),
        }
    }
    for h in &rule.head {
        match atom(&mut b, h) {
            Ok(p) => b = b.head(p),
            Err(d) => errors.push(d),
        }
    }
    if errors.is_empty() {
        Ok(b.build())
    } else {
        Err(errors)
    }
}

fn positive(b: &mut RuleBuilder<'_>, p: Pat) -> BodyLit {
    let builtin = match &p {
        Pat::App(f, args) => Builtin::find(b.store().name(*f), args.len()),
        _ => None,
    };
    match (builtin, p) {
        (Some(bi), Pat::App(_, args)) => BodyLit::Builtin(bi, args),
        (_, p) => BodyLit::Pos(p),
    }
}

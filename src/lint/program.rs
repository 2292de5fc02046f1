//! The index every lint reads: each use of each predicate, and what the KB
//! produces.

use crate::source::Span;
use crate::syntax::kb::LoadedKb;
use crate::syntax::kb::ast::*;
use std::collections::BTreeSet;
use std::fmt;

/// A predicate: name and number of arguments (`goal/3`). It borrows the name
/// from the KB, so indexing a large KB copies no strings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PredicateKey<'a> {
    /// The name.
    pub name: &'a str,
    /// The number of arguments.
    pub arity: usize,
}

impl<'a> PredicateKey<'a> {
    /// The key of an atom.
    pub fn of(atom: &'a Atom) -> PredicateKey<'a> {
        PredicateKey {
            name: &atom.predicate.name,
            arity: atom.args.len(),
        }
    }

    /// The key of a term used as an atom (a compound or a bare symbol), if
    /// it is one.
    pub fn of_term(term: &'a Term) -> Option<PredicateKey<'a>> {
        match &term.kind {
            TermKind::Compound { functor, args } => Some(PredicateKey {
                name: &functor.name,
                arity: args.len(),
            }),
            TermKind::Symbol(name) => Some(PredicateKey { name, arity: 0 }),
            _ => None,
        }
    }
}

impl fmt::Display for PredicateKey<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.name, self.arity)
    }
}

/// How an item uses a predicate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Role {
    /// Asserted by a fact.
    Fact,
    /// Concluded by a belief rule.
    Head,
    /// Asserted or retracted by a pragmatic rule.
    Effect,
    /// Declared `external`.
    Declared,
    /// A positive condition of a belief rule.
    Body,
    /// A condition under `not` (in a rule or a pragmatic context).
    Negated,
    /// A positive condition of a pragmatic rule's context.
    Context,
}

impl Role {
    /// Whether this use makes facts of the predicate exist.
    pub fn produces(self) -> bool {
        matches!(
            self,
            Role::Fact | Role::Head | Role::Effect | Role::Declared
        )
    }
}

/// One use of a predicate.
#[derive(Clone, Debug)]
pub struct Use<'a> {
    /// Which predicate.
    pub key: PredicateKey<'a>,
    /// How it is used.
    pub role: Role,
    /// The atom (or declaration) that uses it.
    pub span: Span,
}

/// The variables of one belief or pragmatic rule, gathered once for every
/// lint that asks about variables.
#[derive(Clone, Debug)]
pub struct RuleVars<'a> {
    /// The rule's conditions: a belief rule's body, a pragmatic rule's
    /// context.
    pub conditions: &'a [Literal],
    /// Occurrences in positive conditions (and, for a pragmatic rule, in
    /// its utterance pattern first), in text order.
    pub positive: Vec<(&'a str, Span)>,
    /// Occurrences in the other conditions (`not`, comparisons, variables).
    pub other_conditions: Vec<(&'a str, Span)>,
    /// Occurrences in the heads or effects.
    pub conclusions: Vec<(&'a str, Span)>,
    /// Every `_` in the heads or effects.
    pub conclusion_wildcards: Vec<Span>,
    /// What the positive conditions bind, with what `=` binds from them:
    /// sorted and without repeats (a rule has few variables, so a sorted
    /// list is cheaper to build and search than a tree); see
    /// [`RuleVars::binds`].
    pub bound: Vec<&'a str>,
    /// What the conclusions are called: `head` or `effect`.
    pub place: &'static str,
}

/// A loaded KB with its predicate uses indexed.
pub struct Program<'a> {
    /// The KB itself.
    pub kb: &'a LoadedKb,
    /// Every predicate use, in load order.
    pub uses: Vec<Use<'a>>,
    /// Every predicate something produces.
    pub produced: BTreeSet<PredicateKey<'a>>,
    /// The variables of every belief rule (in load order), then of every
    /// pragmatic rule.
    pub rule_vars: Vec<RuleVars<'a>>,
    /// The planning domain goal mappings are checked against, if known.
    pub domain: Option<&'a super::DomainVocabulary>,
}

impl<'a> Program<'a> {
    /// Indexes `kb` in one walk over its items.
    pub fn new(kb: &'a LoadedKb) -> Program<'a> {
        let mut uses = Vec::new();
        let mut rule_vars = Vec::new();
        let mut pragmatic_vars = Vec::new();
        for item in kb.items() {
            collect_uses(item, &mut uses);
            match item {
                Item::Rule(r) => rule_vars.push(RuleVars::of_rule(r)),
                Item::Pragmatic(p) => pragmatic_vars.push(RuleVars::of_pragmatic(p)),
                _ => {}
            }
        }
        rule_vars.extend(pragmatic_vars);
        let mut produced: BTreeSet<PredicateKey> = uses
            .iter()
            .filter(|u| u.role.produces())
            .map(|u| u.key)
            .collect();
        let mut program = Program {
            kb,
            uses,
            produced: BTreeSet::new(),
            rule_vars,
            domain: None,
        };
        produced.extend(program.produced_through_variables());
        program.produced = produced;
        program
    }

    /// Every belief rule.
    pub fn rules(&self) -> impl Iterator<Item = &'a BeliefRule> {
        self.kb.items().filter_map(|i| match i {
            Item::Rule(r) => Some(r),
            _ => None,
        })
    }

    /// Every section, in load order.
    pub fn sections(&self) -> Vec<&'a Section> {
        self.kb
            .items()
            .filter_map(|i| match i {
                Item::Section(s) => Some(s),
                _ => None,
            })
            .collect()
    }

    /// The goal mappings of the KB's `section goals`, read as the goal
    /// manager reads them (its own diagnostics are the loader's, not the
    /// lints').
    pub fn goal_mappings(&self) -> crate::goals::GoalMappings {
        crate::goals::GoalMappings::load(&self.sections()).0
    }

    /// Every pragmatic rule.
    pub fn pragmatics(&self) -> impl Iterator<Item = &'a PragmaticRule> {
        self.kb.items().filter_map(|i| match i {
            Item::Pragmatic(p) => Some(p.as_ref()),
            _ => None,
        })
    }

    /// What a pragmatic rule asserts through a variable (`G` in `ack(_, B,
    /// yes, {}) when itk(B, G) := G`): the functors that the producers of
    /// the context atom put in that argument position.
    fn produced_through_variables(&self) -> Vec<PredicateKey<'a>> {
        let mut out = Vec::new();
        for rule in self.pragmatics() {
            for effect in &rule.effects {
                let Effect::Assert { term } = effect else {
                    continue;
                };
                let TermKind::Variable(name) = &term.kind else {
                    continue;
                };
                for literal in &rule.context {
                    let Literal::Positive(atom) = literal else {
                        continue;
                    };
                    for (index, arg) in atom.args.iter().enumerate() {
                        if matches!(&arg.kind, TermKind::Variable(v) if v == name) {
                            out.extend(self.functors_at(&PredicateKey::of(atom), index));
                        }
                    }
                }
            }
        }
        out
    }

    /// The functors that produced facts of `key` carry at argument `index`.
    fn functors_at(&self, key: &PredicateKey, index: usize) -> Vec<PredicateKey<'a>> {
        let mut out = Vec::new();
        let mut visit = |atom_args: &'a [Term]| {
            if let Some(k) = atom_args.get(index).and_then(PredicateKey::of_term) {
                out.push(k);
            }
        };
        for item in self.kb.items() {
            match item {
                Item::Fact(f) if PredicateKey::of(&f.atom) == *key => visit(&f.atom.args),
                Item::Rule(r) => {
                    for h in r.head.iter().filter(|h| PredicateKey::of(h) == *key) {
                        visit(&h.args);
                    }
                }
                Item::Pragmatic(p) => {
                    for e in &p.effects {
                        if let Effect::Assert { term } = e
                            && let TermKind::Compound { args, .. } = &term.kind
                            && PredicateKey::of_term(term).as_ref() == Some(key)
                        {
                            visit(args);
                        }
                    }
                }
                _ => {}
            }
        }
        out
    }
}

impl<'a> RuleVars<'a> {
    /// Whether the rule's positive conditions bind variable `name`.
    pub fn binds(&self, name: &str) -> bool {
        self.bound.binary_search(&name).is_ok()
    }

    fn of_rule(rule: &'a BeliefRule) -> RuleVars<'a> {
        let mut vars = RuleVars::new(&rule.body, "head", Vec::new());
        for atom in &rule.head {
            atom_vars(atom, &mut vars.conclusions);
            for t in &atom.args {
                wildcards(t, &mut vars.conclusion_wildcards);
            }
        }
        vars
    }

    fn of_pragmatic(rule: &'a PragmaticRule) -> RuleVars<'a> {
        let mut positive = Vec::new();
        utterance_vars(&rule.utterance, &mut positive);
        let mut vars = RuleVars::new(&rule.context, "effect", positive);
        for effect in &rule.effects {
            let (Effect::Assert { term } | Effect::Retract { term }) = effect;
            term_vars(term, &mut vars.conclusions);
            wildcards(term, &mut vars.conclusion_wildcards);
        }
        vars
    }

    /// The variables of `conditions`, after those of `positive`.
    fn new(
        conditions: &'a [Literal],
        place: &'static str,
        mut positive: Vec<(&'a str, Span)>,
    ) -> RuleVars<'a> {
        let mut other_conditions = Vec::new();
        for literal in conditions {
            match literal {
                Literal::Positive(a) => atom_vars(a, &mut positive),
                other => literal_vars(other, &mut other_conditions),
            }
        }
        let bound = bound_vars(&positive, conditions);
        RuleVars {
            conditions,
            positive,
            other_conditions,
            conclusions: Vec::new(),
            conclusion_wildcards: Vec::new(),
            bound,
            place,
        }
    }
}

/// The variables bound by `positive` occurrences and by `=` conditions
/// whose other side is bound, sorted and without repeats.
fn bound_vars<'t>(positive: &[(&'t str, Span)], conditions: &'t [Literal]) -> Vec<&'t str> {
    let mut bound: Vec<&str> = positive.iter().map(|(n, _)| *n).collect();
    bound.sort_unstable();
    bound.dedup();
    let equations: Vec<(&Term, &Term)> = conditions
        .iter()
        .filter_map(|literal| match literal {
            Literal::Compare {
                op: CompareOp::Eq,
                lhs,
                rhs,
                ..
            } => Some((lhs, rhs)),
            _ => None,
        })
        .collect();
    if equations.is_empty() {
        return bound;
    }
    let is_bound = |bound: &[&str], name: &str| bound.binary_search(&name).is_ok();
    loop {
        let before = bound.len();
        for (lhs, rhs) in &equations {
            let (mut l, mut r) = (Vec::new(), Vec::new());
            term_vars(lhs, &mut l);
            term_vars(rhs, &mut r);
            if r.iter().all(|(n, _)| is_bound(&bound, n)) {
                bound.extend(l.iter().map(|(n, _)| *n));
            }
            if l.iter().all(|(n, _)| is_bound(&bound, n)) {
                bound.extend(r.iter().map(|(n, _)| *n));
            }
            bound.sort_unstable();
            bound.dedup();
        }
        if bound.len() == before {
            return bound;
        }
    }
}

/// Every `_` in `term`.
fn wildcards(term: &Term, out: &mut Vec<Span>) {
    match &term.kind {
        TermKind::Wildcard => out.push(term.span),
        TermKind::Compound { args: items, .. } | TermKind::Set(items) => {
            items.iter().for_each(|t| wildcards(t, out));
        }
        TermKind::Arith { lhs, rhs, .. } => {
            wildcards(lhs, out);
            wildcards(rhs, out);
        }
        TermKind::Neg(t) => wildcards(t, out),
        _ => {}
    }
}

fn collect_uses<'a>(item: &'a Item, uses: &mut Vec<Use<'a>>) {
    let mut push = |key, role, span| uses.push(Use { key, role, span });
    match item {
        Item::Fact(f) => push(PredicateKey::of(&f.atom), Role::Fact, f.atom.span),
        Item::Rule(r) => {
            for literal in &r.body {
                if let Some((atom, negated)) = literal_atom(literal) {
                    let role = if negated { Role::Negated } else { Role::Body };
                    push(PredicateKey::of(atom), role, atom.span);
                }
            }
            for h in &r.head {
                push(PredicateKey::of(h), Role::Head, h.span);
            }
        }
        Item::Pragmatic(p) => {
            for literal in &p.context {
                if let Some((atom, negated)) = literal_atom(literal) {
                    let role = if negated {
                        Role::Negated
                    } else {
                        Role::Context
                    };
                    push(PredicateKey::of(atom), role, atom.span);
                }
            }
            for e in &p.effects {
                let (Effect::Assert { term } | Effect::Retract { term }) = e;
                if let Some(key) = PredicateKey::of_term(term) {
                    push(key, Role::Effect, term.span);
                }
            }
        }
        Item::Declaration(d) => push(
            PredicateKey {
                name: &d.predicate.name,
                arity: d.arity,
            },
            Role::Declared,
            d.span,
        ),
        Item::Include(_) | Item::Section(_) => {}
    }
}

/// The atom of a positive or negative literal, and whether it is negated.
pub fn literal_atom(literal: &Literal) -> Option<(&Atom, bool)> {
    match literal {
        Literal::Positive(a) => Some((a, false)),
        Literal::Negative { atom, .. } => Some((atom, true)),
        _ => None,
    }
}

/// Every variable occurrence in `term` (not `_`), in text order.
pub fn term_vars<'t>(term: &'t Term, out: &mut Vec<(&'t str, Span)>) {
    match &term.kind {
        TermKind::Variable(name) => out.push((name, term.span)),
        TermKind::Compound { args: items, .. } | TermKind::Set(items) => {
            for t in items {
                term_vars(t, out);
            }
        }
        TermKind::Arith { lhs, rhs, .. } => {
            term_vars(lhs, out);
            term_vars(rhs, out);
        }
        TermKind::Neg(t) => term_vars(t, out),
        TermKind::Wildcard
        | TermKind::Symbol(_)
        | TermKind::Integer(_)
        | TermKind::Decimal(_)
        | TermKind::String(_) => {}
    }
}

/// Every variable occurrence in an atom's arguments.
pub fn atom_vars<'t>(atom: &'t Atom, out: &mut Vec<(&'t str, Span)>) {
    for t in &atom.args {
        term_vars(t, out);
    }
}

/// Every variable occurrence in a literal.
pub fn literal_vars<'t>(literal: &'t Literal, out: &mut Vec<(&'t str, Span)>) {
    match literal {
        Literal::Positive(a) | Literal::Negative { atom: a, .. } => atom_vars(a, out),
        Literal::Compare { lhs, rhs, .. } => {
            term_vars(lhs, out);
            term_vars(rhs, out);
        }
        Literal::Variable(t) => term_vars(t, out),
    }
}

/// Every variable occurrence in an utterance pattern.
pub fn utterance_vars<'t>(u: &'t UtterancePattern, out: &mut Vec<(&'t str, Span)>) {
    term_vars(&u.speaker, out);
    term_vars(&u.listener, out);
    term_vars(&u.semantics, out);
    for t in &u.modifiers.items {
        term_vars(t, out);
    }
}

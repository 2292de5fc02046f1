//! The walk over one item's pairs: includes, declarations, sections,
//! facts, belief and pragmatic rules, their labels, confidences, utterance
//! patterns, effects, conditions and atoms. Terms are [`super::terms`]'.

use super::terms::{number_range, term_literal};
use super::{Builder, Built, Child, Kind, RESERVED, Syntax};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::*;
use crate::syntax::kb::codes;
use pest::iterators::Pair;

impl Builder {
    pub(super) fn span<R: Syntax>(&self, pair: &Pair<R>) -> Span {
        let s = pair.as_span();
        Span::new(self.source, self.offset + s.start(), self.offset + s.end())
    }

    pub(super) fn item<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Item> {
        Ok(match pair.as_rule().kind() {
            Kind::include => Item::Include(self.include(pair)?),
            Kind::declaration => Item::Declaration(self.declaration(pair)?),
            Kind::section => Item::Section(self.section(pair)?),
            Kind::fact => Item::Fact(self.fact(pair)?),
            Kind::belief_rule => Item::Rule(self.rule(pair)?),
            Kind::pragmatic => Item::Pragmatic(Box::new(self.pragmatic(pair)?)),
            other => return Err(self.internal(&pair, other)),
        })
    }

    /// A grammar/walker mismatch: a bug in cindy, reported rather than
    /// panicking.
    pub(super) fn internal<R: Syntax>(&self, pair: &Pair<R>, rule: Kind) -> Diagnostic {
        Diagnostic::error(
            codes::SYNTAX,
            "cindy could not read this item (internal parser error)",
        )
        .with_primary(self.span(pair), format!("unexpected {rule:?}"))
        .with_help("please report this as a bug in cindy")
    }

    pub(super) fn include<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Include> {
        let span = self.span(&pair);
        let string = pair
            .into_inner()
            .find(|p| p.as_rule().kind() == Kind::string)
            .ok_or_else(|| {
                Diagnostic::error(codes::SYNTAX, "include without a path").with_primary(span, "")
            })?;
        let path_span = self.span(&string);
        let path = self.string(string)?;
        Ok(Include {
            path,
            path_span,
            span,
        })
    }

    pub(super) fn declaration<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Declaration> {
        let span = self.span(&pair);
        let mut predicate = None;
        let mut sorts = None;
        let mut arity = 0;
        let mut origin = None;
        let mut after_from = false;
        for p in pair.into_inner() {
            match p.as_rule().kind() {
                Kind::symbol if after_from => origin = Some(self.ident(&p)?),
                Kind::pred_name => predicate = Some(self.ident(&p)?),
                Kind::kw_from => after_from = true,
                Kind::decl_sorts => {
                    let list: Vec<Ident> = p
                        .into_inner()
                        .filter(|s| s.as_rule().kind() == Kind::symbol)
                        .map(|s| self.ident(&s))
                        .collect::<Built<_>>()?;
                    arity = list.len();
                    sorts = Some(list);
                }
                Kind::decl_arity => {
                    if let Some(n) = p.into_inner().find(|n| n.as_rule().kind() == Kind::numeral) {
                        let s = self.span(&n);
                        arity = n.as_str().parse::<usize>().map_err(|_| number_range(s))?;
                    }
                }
                _ => {}
            }
        }
        let predicate = predicate.ok_or_else(|| {
            Diagnostic::error(codes::SYNTAX, "declaration without a name").with_primary(span, "")
        })?;
        Ok(Declaration {
            predicate,
            arity,
            sorts,
            origin,
            span,
        })
    }

    pub(super) fn section<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Section> {
        let span = self.span(&pair);
        let mut name = None;
        let mut entries = Vec::new();
        let mut inner = pair.into_inner().peekable();
        while let Some(child) = self.child(&mut inner) {
            match child? {
                Child::Term(t, _) => entries.push(t),
                Child::Pair(p) if p.as_rule().kind() == Kind::symbol => {
                    name = Some(self.ident(&p)?)
                }
                Child::Pair(_) => {}
            }
        }
        let name = name.ok_or_else(|| {
            Diagnostic::error(codes::SYNTAX, "section without a name").with_primary(span, "")
        })?;
        Ok(Section {
            name,
            entries,
            span,
        })
    }

    pub(super) fn fact<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Fact> {
        let span = self.span(&pair);
        let mut atom = None;
        let mut confidence = None;
        for p in pair.into_inner() {
            match p.as_rule().kind() {
                Kind::atom => atom = Some(self.atom(p)?),
                Kind::confidence => confidence = Some(self.confidence(p)?),
                _ => {}
            }
        }
        let atom = atom.ok_or_else(|| {
            Diagnostic::error(codes::SYNTAX, "fact without an atom").with_primary(span, "")
        })?;
        Ok(Fact {
            atom,
            confidence,
            span,
        })
    }

    pub(super) fn rule<R: Syntax>(&mut self, pair: Pair<R>) -> Built<BeliefRule> {
        let span = self.span(&pair);
        let (mut name, mut confidence) = (None, None);
        let (mut body, mut head) = (Vec::new(), Vec::new());
        for p in pair.into_inner() {
            match p.as_rule().kind() {
                Kind::rule_label => (name, confidence) = self.label(p)?,
                Kind::body => body = self.literals(p)?,
                Kind::heads => {
                    for a in p.into_inner().filter(|a| a.as_rule().kind() == Kind::atom) {
                        head.push(self.atom(a)?);
                    }
                }
                _ => {}
            }
        }
        Ok(BeliefRule {
            name,
            confidence,
            body,
            head,
            span,
        })
    }

    pub(super) fn pragmatic<R: Syntax>(&mut self, pair: Pair<R>) -> Built<PragmaticRule> {
        let span = self.span(&pair);
        let mut name = None;
        let mut utterance = None;
        let mut context = Vec::new();
        let mut effects = Vec::new();
        for p in pair.into_inner() {
            match p.as_rule().kind() {
                Kind::rule_label => {
                    let (n, confidence) = self.label(p)?;
                    name = n;
                    if let Some(c) = confidence {
                        return Err(Diagnostic::error(codes::SYNTAX, "pragmatic rules take no confidence")
                            .with_primary(c.span, "not allowed here")
                            .with_help(
                                "put the confidence on the belief rules that use what the utterance means",
                            ));
                    }
                }
                Kind::utterance => utterance = Some(self.utterance(p)?),
                Kind::context => context = self.literals(p)?,
                Kind::effects => {
                    for e in p
                        .into_inner()
                        .filter(|e| e.as_rule().kind() == Kind::effect)
                    {
                        effects.push(self.effect(e)?);
                    }
                }
                _ => {}
            }
        }
        let utterance = utterance.ok_or_else(|| {
            Diagnostic::error(codes::SYNTAX, "pragmatic rule without an utterance")
                .with_primary(span, "")
        })?;
        Ok(PragmaticRule {
            name,
            utterance,
            context,
            effects,
            span,
        })
    }

    pub(super) fn label<R: Syntax>(
        &mut self,
        pair: Pair<R>,
    ) -> Built<(Option<Ident>, Option<Confidence>)> {
        let (mut name, mut confidence) = (None, None);
        for p in pair.into_inner() {
            match p.as_rule().kind() {
                Kind::symbol => name = Some(self.ident(&p)?),
                Kind::confidence => confidence = Some(self.confidence(p)?),
                _ => {}
            }
        }
        Ok((name, confidence))
    }

    pub(super) fn confidence<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Confidence> {
        let span = self.span(&pair);
        let mut values = Vec::new();
        for p in pair
            .into_inner()
            .filter(|p| p.as_rule().kind() == Kind::number)
        {
            let s = self.span(&p);
            // `- 0.5` may have spaces after its sign; most numbers have none
            // and are read without a copy.
            let text = p.as_str();
            let value: f64 = if text.contains(' ') {
                let joined: String = text.chars().filter(|c| !c.is_whitespace()).collect();
                joined.parse()
            } else {
                text.parse()
            }
            .map_err(|_| number_range(s))?;
            if !value.is_finite() {
                return Err(number_range(s));
            }
            values.push(value);
        }
        let lo = values.first().copied().unwrap_or(1.0);
        let hi = values.get(1).copied().unwrap_or(lo);
        Ok(Confidence { lo, hi, span })
    }

    pub(super) fn utterance<R: Syntax>(&mut self, pair: Pair<R>) -> Built<UtterancePattern> {
        let span = self.span(&pair);
        let mut kind = None;
        let mut terms = Vec::new();
        let mut modifiers = None;
        let mut inner = pair.into_inner().peekable();
        while let Some(child) = self.child(&mut inner) {
            let p = match child? {
                Child::Term(t, _) => {
                    terms.push(t);
                    continue;
                }
                Child::Pair(p) => p,
            };
            match p.as_rule().kind() {
                Kind::pred_name => kind = Some(self.ident(&p)?),
                Kind::modifiers => modifiers = Some(self.modifiers(p)?),
                _ => {}
            }
        }
        let (Some(kind), Some(modifiers), 3) = (kind, modifiers, terms.len()) else {
            return Err(
                Diagnostic::error(codes::SYNTAX, "malformed utterance pattern")
                    .with_primary(span, ""),
            );
        };
        let mut terms = terms.into_iter();
        let (Some(speaker), Some(listener), Some(semantics)) =
            (terms.next(), terms.next(), terms.next())
        else {
            return Err(
                Diagnostic::error(codes::SYNTAX, "malformed utterance pattern")
                    .with_primary(span, ""),
            );
        };
        Ok(UtterancePattern {
            kind,
            speaker,
            listener,
            semantics,
            modifiers,
            span,
        })
    }

    pub(super) fn modifiers<R: Syntax>(&mut self, pair: Pair<R>) -> Built<ModifierSet> {
        let span = self.span(&pair);
        let mut items = Vec::new();
        let mut open = false;
        let mut inner = pair.into_inner().peekable();
        while let Some(child) = self.child(&mut inner) {
            match child? {
                Child::Term(t, _) => items.push(t),
                Child::Pair(p) => open |= p.as_rule().kind() == Kind::wildcard,
            }
        }
        Ok(ModifierSet { items, open, span })
    }

    pub(super) fn effect<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Effect> {
        let mut retract = false;
        let mut term = None;
        let mut inner = pair.into_inner().peekable();
        while let Some(child) = self.child(&mut inner) {
            match child? {
                Child::Term(t, _) => term = Some(t),
                Child::Pair(p) => retract |= p.as_rule().kind() == Kind::kw_retract,
            }
        }
        let Some(term) = term else {
            return Err(Diagnostic::error(codes::SYNTAX, "effect without a term"));
        };
        Ok(if retract {
            Effect::Retract { term }
        } else {
            Effect::Assert { term }
        })
    }

    pub(super) fn literals<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Vec<Literal>> {
        let mut out = Vec::new();
        for p in pair.into_inner() {
            let span = self.span(&p);
            match p.as_rule().kind() {
                Kind::atom => out.push(Literal::Positive(self.atom(p)?)),
                Kind::negative => {
                    let atom = p
                        .into_inner()
                        .find(|a| a.as_rule().kind() == Kind::atom)
                        .map(|a| self.atom(a))
                        .transpose()?;
                    let Some(atom) = atom else {
                        return Err(Diagnostic::error(codes::SYNTAX, "`not` without an atom")
                            .with_primary(span, ""));
                    };
                    out.push(Literal::Negative { atom, span });
                }
                Kind::condition => out.push(self.condition(p)?),
                _ => {}
            }
        }
        Ok(out)
    }

    /// `expr` or `expr op expr`. A lone term must be an atom (a name or a
    /// compound) or a variable.
    pub(super) fn condition<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Literal> {
        let span = self.span(&pair);
        let mut sides = Vec::new();
        let mut op = None;
        let mut inner = pair.into_inner().peekable();
        while let Some(child) = self.child(&mut inner) {
            match child? {
                Child::Term(t, _) => sides.push(t),
                Child::Pair(p) if p.as_rule().kind() == Kind::cmp_op => {
                    op = Some(match p.as_str() {
                        "!=" => CompareOp::Ne,
                        "<=" => CompareOp::Le,
                        ">=" => CompareOp::Ge,
                        "<" => CompareOp::Lt,
                        ">" => CompareOp::Gt,
                        _ => CompareOp::Eq,
                    })
                }
                Child::Pair(_) => {}
            }
        }
        let mut sides = sides.into_iter();
        match (sides.next(), op, sides.next()) {
            (Some(lhs), Some(op), Some(rhs)) => Ok(Literal::Compare { op, lhs, rhs, span }),
            (Some(term), None, None) => term_literal(term),
            _ => {
                Err(Diagnostic::error(codes::SYNTAX, "malformed condition").with_primary(span, ""))
            }
        }
    }

    pub(super) fn atom<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Atom> {
        let span = self.span(&pair);
        let mut predicate = None;
        let mut args = Vec::new();
        let mut inner = pair.into_inner().peekable();
        while let Some(child) = self.child(&mut inner) {
            match child? {
                Child::Term(t, _) => args.push(t),
                Child::Pair(p) if p.as_rule().kind() == Kind::pred_name => {
                    predicate = Some(self.ident(&p)?)
                }
                Child::Pair(_) => {}
            }
        }
        let predicate = predicate.ok_or_else(|| {
            Diagnostic::error(codes::SYNTAX, "atom without a name").with_primary(span, "")
        })?;
        Ok(Atom {
            predicate,
            args,
            span,
        })
    }

    /// A name; reserved words are rejected here rather than in the grammar,
    /// which keeps the grammar from testing every name against them.
    pub(super) fn ident<R: Syntax>(&self, pair: &Pair<R>) -> Built<Ident> {
        let name = pair.as_str();
        let span = self.span(pair);
        if RESERVED.contains(&name) {
            let help = if name == "not" {
                "write `not p(X)`, without parentheses around the atom".to_string()
            } else {
                format!("`{name}` is a reserved word; choose another name")
            };
            return Err(Diagnostic::error(
                codes::SYNTAX,
                format!("`{name}` cannot be used as a name"),
            )
            .with_primary(span, "a reserved word")
            .with_help(help));
        }
        Ok(Ident {
            name: name.to_string(),
            span,
        })
    }

    pub(super) fn variable<R: Syntax>(&self, pair: &Pair<R>) -> Term {
        let kind = match pair.as_str() {
            "_" => TermKind::Wildcard,
            name => TermKind::Variable(name.to_string()),
        };
        Term {
            kind,
            span: self.span(pair),
        }
    }
}

//! KB text → [`KbFile`]: the pest grammar plus the walk that turns pest's
//! pairs into owned, spanned AST values at once.
//!
//! The text is first split into items by [`super::scan`]; each item is parsed
//! on its own, so a file with three mistakes gets three diagnostics and the
//! other items still reach the linter.
//!
//! Two parsers come from one grammar: [`FastKbParser`] (punctuation silent)
//! reads runs of items in one call; a run it rejects is read again item by
//! item by [`KbParser`] (punctuation named), whose errors name the token that
//! was expected. One walk ([`Builder`], generic over the two `Rule` enums
//! through [`Kind`]) builds the AST from either.

use super::ast::*;
use super::codes;
use super::expected::syntax_error;
use super::scan;
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use pest::Parser as _;
use pest::iterators::{Pair, Pairs};
use std::iter::Peekable;

mod named {
    //! The parser whose errors name every token.
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/kb.pest"]
    #[grammar = "../grammar/kb_tokens.pest"]
    pub(crate) struct KbParser;
}

mod fast {
    //! The same grammar with silent punctuation, for runs of items.
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/kb.pest"]
    #[grammar = "../grammar/kb_tokens_fast.pest"]
    pub(crate) struct FastKbParser;
}

use fast::FastKbParser;
pub(crate) use named::{KbParser, Rule};

/// Declares [`Kind`], the grammar rules the walk looks at, and maps both
/// parsers' `Rule` enums onto it (a rule missing from either grammar does
/// not compile).
macro_rules! kinds {
    ($($rule:ident),* $(,)?) => {
        /// A grammar rule the walk distinguishes; `Other` is punctuation
        /// (named only in [`KbParser`]) and entry rules.
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        enum Kind { $($rule,)* Other }

        impl Syntax for named::Rule {
            fn kind(self) -> Kind {
                match self { $(Self::$rule => Kind::$rule,)* _ => Kind::Other }
            }
        }

        impl Syntax for fast::Rule {
            fn kind(self) -> Kind {
                match self { $(Self::$rule => Kind::$rule,)* _ => Kind::Other }
            }
        }
    };
}

/// A `Rule` enum of one of the two parsers.
trait Syntax: pest::RuleType {
    fn kind(self) -> Kind;
}

kinds!(
    include,
    declaration,
    section,
    fact,
    belief_rule,
    pragmatic,
    rule_label,
    confidence,
    number,
    body,
    heads,
    utterance,
    modifiers,
    context,
    effects,
    effect,
    negative,
    condition,
    atom,
    expr,
    group,
    compound,
    set,
    symbol,
    pred_name,
    wildcard,
    variable,
    numeral,
    string,
    string_body,
    kw_from,
    kw_retract,
    decl_sorts,
    decl_arity,
    neg,
    bin_op,
    cmp_op,
);

/// Limits for parsing one KB text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParseOptions {
    /// Deepest nesting of brackets (and of operator chains) in one item. The
    /// check runs before the recursive parser, so deeper input gets a
    /// diagnostic instead of overflowing the stack.
    pub max_depth: usize,
    /// Threads that parse runs of items at once in a large text (0: one per
    /// core). Items and diagnostics come out in text order whatever the
    /// number, so the result does not depend on it.
    pub threads: usize,
}

impl ParseOptions {
    /// The default nesting limit: far beyond any hand-written term, and safe
    /// on a 2 MiB thread stack.
    pub const DEFAULT_MAX_DEPTH: usize = 128;
}

impl Default for ParseOptions {
    fn default() -> ParseOptions {
        ParseOptions {
            max_depth: ParseOptions::DEFAULT_MAX_DEPTH,
            threads: 0,
        }
    }
}

/// Parses one KB text.
///
/// Never panics and never stops at the first mistake: every item that parses
/// is in the returned file, and every one that does not has a diagnostic.
pub fn parse(text: &str, source: SourceId, options: &ParseOptions) -> (KbFile, Vec<Diagnostic>) {
    let (chunks, mut diagnostics) = scan::split(text, source, options.max_depth);
    let blanked = scan::for_parser(text);
    let texts = Texts {
        original: text,
        parsed: &blanked,
    };
    let parseable: Vec<&scan::Chunk> = chunks
        .iter()
        .filter(|c| c.has_content && !c.broken)
        .collect();
    let runs = runs(&parseable);
    let builder = Builder {
        source,
        offset: 0,
        max_depth: options.max_depth,
    };
    let mut items = Vec::new();
    for (part_items, part_diagnostics) in parse_runs_in_parallel(&texts, &runs, &builder, options) {
        items.extend(part_items);
        diagnostics.extend(part_diagnostics);
    }
    if items.is_empty() && diagnostics.is_empty() {
        diagnostics.push(
            Diagnostic::warning(codes::EMPTY_FILE, "this file defines nothing")
                .with_primary(Span::new(source, 0, 0), "no facts, rules or declarations")
                .with_help("add items, or delete the file"),
        );
    }
    (KbFile { source, items }, diagnostics)
}

/// Below this many runs of items a text is parsed on the calling thread: a
/// thread costs more than the few items it would take over.
const PARALLEL_MIN_RUNS: usize = 256;

/// Parses `runs` split into one contiguous share per thread and returns each
/// share's items and diagnostics in text order. Runs are independent (each
/// one is a separate pest call), so splitting them changes nothing but the
/// wall time of a large file.
fn parse_runs_in_parallel(
    texts: &Texts,
    runs: &[&[&scan::Chunk]],
    builder: &Builder,
    options: &ParseOptions,
) -> Vec<(Vec<Item>, Vec<Diagnostic>)> {
    let threads = match options.threads {
        0 => crate::threads::cores(),
        n => n,
    };
    if threads < 2 || runs.len() < PARALLEL_MIN_RUNS {
        return vec![parse_share(texts, runs, builder.clone())];
    }
    let shares: Vec<_> = runs.chunks(runs.len().div_ceil(threads)).collect();
    crate::threads::map_in_order(&shares, |share| parse_share(texts, share, builder.clone()))
}

/// Parses consecutive runs: each in one fast call, or item by item (for the
/// diagnostics) when the fast parser rejects it.
fn parse_share(
    texts: &Texts,
    runs: &[&[&scan::Chunk]],
    mut builder: Builder,
) -> (Vec<Item>, Vec<Diagnostic>) {
    let mut items = Vec::new();
    let mut diagnostics = Vec::new();
    for run in runs {
        if run.len() > 1 && parse_run(texts, run, &mut builder, &mut items, &mut diagnostics) {
            continue;
        }
        for chunk in run.iter() {
            parse_chunk(texts, chunk, &mut builder, &mut items, &mut diagnostics);
        }
    }
    (items, diagnostics)
}

/// The author's text, for diagnostics, and the text pest parses (comments
/// and whitespace blanked, same offsets: see [`scan::for_parser`]).
struct Texts<'t> {
    original: &'t str,
    parsed: &'t str,
}

/// The entry rule for one chunk, chosen from what the scanner saw in it.
fn entry_rule(chunk: &scan::Chunk) -> Rule {
    if chunk.has_assign {
        Rule::pragmatic_only
    } else if chunk.has_arrow {
        Rule::rule_only
    } else {
        Rule::item_only
    }
}

/// Most items parsed in one pest call: bounds the token queue's memory (a
/// small queue stays in the cache and grows without large copies).
const RUN_LENGTH: usize = 32;

/// Splits chunks into runs of adjacent chunks of one kind (belief rules, or
/// facts and other items; pragmatic rules stay alone).
fn runs<'c>(chunks: &'c [&'c scan::Chunk]) -> Vec<&'c [&'c scan::Chunk]> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=chunks.len() {
        let split = i == chunks.len()
            || i - start == RUN_LENGTH
            || chunks[i].start != chunks[i - 1].end
            || entry_rule(chunks[i]) != entry_rule(chunks[i - 1])
            || entry_rule(chunks[i]) == Rule::pragmatic_only;
        if split {
            out.push(&chunks[start..i]);
            start = i;
        }
    }
    out
}

/// The fast path: parses a whole run in one call. Returns false (having
/// added nothing) when the run has a syntax error somewhere.
fn parse_run(
    texts: &Texts,
    run: &[&scan::Chunk],
    builder: &mut Builder,
    items: &mut Vec<Item>,
    diagnostics: &mut Vec<Diagnostic>,
) -> bool {
    let (Some(first), Some(last)) = (run.first(), run.last()) else {
        return false;
    };
    let rule = if entry_rule(first) == Rule::rule_only {
        fast::Rule::rules_only
    } else {
        fast::Rule::items_only
    };
    let Ok(pairs) = FastKbParser::parse(rule, &texts.parsed[first.start..last.end]) else {
        return false;
    };
    builder.offset = first.start;
    for pair in pairs.filter(|p| p.as_rule() != fast::Rule::EOI) {
        match builder.item(pair) {
            Ok(item) => items.push(item),
            Err(d) => diagnostics.push(d),
        }
    }
    true
}

/// Parses one chunk, reporting its syntax error if it has one.
fn parse_chunk(
    texts: &Texts,
    chunk: &scan::Chunk,
    builder: &mut Builder,
    items: &mut Vec<Item>,
    diagnostics: &mut Vec<Diagnostic>,
) {
    let slice = &texts.parsed[chunk.start..chunk.end];
    match KbParser::parse(entry_rule(chunk), slice) {
        Ok(mut pairs) => {
            builder.offset = chunk.start;
            if let Some(pair) = pairs.next() {
                match builder.item(pair) {
                    Ok(item) => items.push(item),
                    Err(d) => diagnostics.push(d),
                }
            }
        }
        Err(error) => diagnostics.push(syntax_error(
            &error,
            texts.original,
            chunk.start,
            chunk.end,
            builder.source,
        )),
    }
}

type Built<T> = Result<T, Diagnostic>;

/// A child of a node, as [`Builder::child`] reads it: a whole term (with
/// its height), or another pair.
enum Child<'i, R: Syntax> {
    Term(Term, usize),
    Pair(Pair<'i, R>),
}

/// Whether a pair of this kind begins a term's pieces: a prefix `-` or a
/// primary (a `group` is a parenthesised term of the fast parser).
fn starts_operand(kind: Kind) -> bool {
    matches!(
        kind,
        Kind::neg
            | Kind::compound
            | Kind::variable
            | Kind::numeral
            | Kind::string
            | Kind::set
            | Kind::group
    )
}

/// Words the grammar uses as keywords; never names.
const RESERVED: [&str; 8] = [
    "not", "mod", "include", "external", "from", "section", "when", "retract",
];

/// Walks the pairs of one item. `offset` is where the item starts in the
/// whole text, so spans point into the author's file.
#[derive(Clone)]
struct Builder {
    source: SourceId,
    offset: usize,
    max_depth: usize,
}

impl Builder {
    fn span<R: Syntax>(&self, pair: &Pair<R>) -> Span {
        let s = pair.as_span();
        Span::new(self.source, self.offset + s.start(), self.offset + s.end())
    }

    fn item<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Item> {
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
    fn internal<R: Syntax>(&self, pair: &Pair<R>, rule: Kind) -> Diagnostic {
        Diagnostic::error(
            codes::SYNTAX,
            "cindy could not read this item (internal parser error)",
        )
        .with_primary(self.span(pair), format!("unexpected {rule:?}"))
        .with_help("please report this as a bug in cindy")
    }

    fn include<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Include> {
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

    fn declaration<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Declaration> {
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

    fn section<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Section> {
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

    fn fact<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Fact> {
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

    fn rule<R: Syntax>(&mut self, pair: Pair<R>) -> Built<BeliefRule> {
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

    fn pragmatic<R: Syntax>(&mut self, pair: Pair<R>) -> Built<PragmaticRule> {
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

    fn label<R: Syntax>(&mut self, pair: Pair<R>) -> Built<(Option<Ident>, Option<Confidence>)> {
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

    fn confidence<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Confidence> {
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

    fn utterance<R: Syntax>(&mut self, pair: Pair<R>) -> Built<UtterancePattern> {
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

    fn modifiers<R: Syntax>(&mut self, pair: Pair<R>) -> Built<ModifierSet> {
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

    fn effect<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Effect> {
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

    fn literals<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Vec<Literal>> {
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
    fn condition<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Literal> {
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

    fn atom<R: Syntax>(&mut self, pair: Pair<R>) -> Built<Atom> {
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
    fn ident<R: Syntax>(&self, pair: &Pair<R>) -> Built<Ident> {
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

    fn variable<R: Syntax>(&self, pair: &Pair<R>) -> Term {
        let kind = match pair.as_str() {
            "_" => TermKind::Wildcard,
            name => TermKind::Variable(name.to_string()),
        };
        Term {
            kind,
            span: self.span(pair),
        }
    }

    /// An `expr` pair: see [`Builder::flat_expr`].
    fn expr_with_height<R: Syntax>(&mut self, pair: Pair<R>) -> Built<(Term, usize)> {
        let span = self.span(&pair);
        self.flat_expr(&mut pair.into_inner().peekable(), span)
    }

    /// The next child of a node: a whole term, or any other pair. A term is
    /// one `expr` pair from [`KbParser`]; [`FastKbParser`]'s `expr` is
    /// silent, so there its pieces (operands, prefix `-`s, operators) lie
    /// flat among the node's other children, and one term ends at an
    /// operand that no operator follows.
    fn child<'i, R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'i, R>>,
    ) -> Option<Built<Child<'i, R>>> {
        let next = inner.peek()?;
        let kind = next.as_rule().kind();
        if kind == Kind::expr {
            let pair = inner.next()?;
            return Some(self.expr_with_height(pair).map(|(t, h)| Child::Term(t, h)));
        }
        if !starts_operand(kind) {
            return inner.next().map(|p| Ok(Child::Pair(p)));
        }
        let span = self.span(next);
        Some(self.flat_expr(inner, span).map(|(t, h)| Child::Term(t, h)))
    }

    /// One term from `inner` (an `expr` pair's children, a `group`'s, or
    /// the fast parser's flat pieces among a node's children): operands
    /// with prefix `-`s, joined by operators, with precedence applied:
    /// `* / mod` first, then `+ -`, each to the left. `span` is where the
    /// term starts, for the (internal) error when it is malformed.
    fn flat_expr<R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'_, R>>,
        span: Span,
    ) -> Built<(Term, usize)> {
        let first = self.operand(inner, span)?;
        let mut ops: Vec<ArithOp> = Vec::new();
        // Most terms are a single operand: no lists to build.
        if !self.operator(inner, &mut ops) {
            return Ok(first);
        }
        let mut operands = vec![first];
        loop {
            operands.push(self.operand(inner, span)?);
            if !self.operator(inner, &mut ops) {
                break;
            }
        }
        if operands.len() != ops.len() + 1 {
            return Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""));
        }
        // Fold products into sums' operands, then fold the sums.
        let mut operands = operands.into_iter();
        let Some(first) = operands.next() else {
            return Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""));
        };
        let mut sum_terms = vec![first];
        let mut sum_ops = Vec::new();
        for (op, operand) in ops.into_iter().zip(operands) {
            if matches!(op, ArithOp::Add | ArithOp::Sub) {
                sum_ops.push(op);
                sum_terms.push(operand);
            } else if let Some(lhs) = sum_terms.pop() {
                sum_terms.push(self.arith(op, lhs, operand)?);
            }
        }
        let mut terms = sum_terms.into_iter();
        let Some(mut acc) = terms.next() else {
            return Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""));
        };
        for (op, operand) in sum_ops.into_iter().zip(terms) {
            acc = self.arith(op, acc, operand)?;
        }
        Ok(acc)
    }

    /// One operand under its prefix `-`s. Punctuation pairs (the named
    /// parser's parentheses around a nested `expr`) are skipped.
    fn operand<R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'_, R>>,
        span: Span,
    ) -> Built<(Term, usize)> {
        let mut negs = Vec::new();
        for p in inner.by_ref() {
            match p.as_rule().kind() {
                Kind::Other => {}
                Kind::neg => negs.push(self.span(&p)),
                _ => return self.negated(negs, p),
            }
        }
        Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""))
    }

    /// Takes the operator after an operand, if one follows (skipping the
    /// named parser's closing parenthesis of a nested `expr`).
    fn operator<R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'_, R>>,
        ops: &mut Vec<ArithOp>,
    ) -> bool {
        while inner
            .peek()
            .is_some_and(|p| p.as_rule().kind() == Kind::Other)
        {
            inner.next();
        }
        let Some(p) = inner.next_if(|p| p.as_rule().kind() == Kind::bin_op) else {
            return false;
        };
        ops.push(match p.as_str() {
            "+" => ArithOp::Add,
            "-" => ArithOp::Sub,
            "*" => ArithOp::Mul,
            "/" => ArithOp::Div,
            _ => ArithOp::Mod,
        });
        true
    }

    fn arith(&self, op: ArithOp, lhs: (Term, usize), rhs: (Term, usize)) -> Built<(Term, usize)> {
        let height = lhs.1.max(rhs.1) + 1;
        let span = lhs.0.span.to(rhs.0.span);
        self.check_depth(height, span)?;
        let kind = TermKind::Arith {
            op,
            lhs: Box::new(lhs.0),
            rhs: Box::new(rhs.0),
        };
        Ok((Term { kind, span }, height))
    }

    fn check_depth(&self, height: usize, span: Span) -> Built<()> {
        if height > self.max_depth {
            return Err(Diagnostic::error(codes::TOO_DEEP, "terms nest too deeply")
                .with_primary(
                    span,
                    format!(
                        "this term nests {height} levels deep (the limit is {})",
                        self.max_depth
                    ),
                )
                .with_help("split the expression, or raise the nesting limit (`--max-depth`)"));
        }
        Ok(())
    }

    /// A primary term under the `-`s written before it. A `-` directly on
    /// a number literal folds into the literal (`-3` is the integer −3).
    fn negated<R: Syntax>(
        &mut self,
        mut negs: Vec<Span>,
        primary: Pair<R>,
    ) -> Built<(Term, usize)> {
        let negated_literal = !negs.is_empty() && primary.as_rule().kind() == Kind::numeral;
        let (mut term, mut height) = if negated_literal {
            let primary_span = self.span(&primary);
            let minus = negs.pop().unwrap_or(primary_span);
            let (t, h) = self.number(&primary, true)?;
            (
                Term {
                    span: minus.to(t.span),
                    ..t
                },
                h,
            )
        } else {
            self.primary(primary)?
        };
        while let Some(minus) = negs.pop() {
            height += 1;
            let span = minus.to(term.span);
            self.check_depth(height, span)?;
            term = Term {
                kind: TermKind::Neg(Box::new(term)),
                span,
            };
        }
        Ok((term, height))
    }

    fn primary<R: Syntax>(&mut self, pair: Pair<R>) -> Built<(Term, usize)> {
        let span = self.span(&pair);
        let leaf = |kind| Ok((Term { kind, span }, 1));
        match pair.as_rule().kind() {
            Kind::numeral => self.number(&pair, false),
            Kind::string => leaf(TermKind::String(self.string(pair)?)),
            Kind::wildcard => leaf(TermKind::Wildcard),
            Kind::variable => Ok((self.variable(&pair), 1)),
            Kind::expr => self.expr_with_height(pair),
            Kind::group => {
                let span = self.span(&pair);
                self.flat_expr(&mut pair.into_inner().peekable(), span)
            }
            Kind::compound => {
                let mut functor = None;
                let mut args = Vec::new();
                let mut height = 0;
                let mut inner = pair.into_inner().peekable();
                while let Some(child) = self.child(&mut inner) {
                    match child? {
                        Child::Term(t, h) => {
                            height = height.max(h);
                            args.push(t);
                        }
                        Child::Pair(p) if p.as_rule().kind() == Kind::symbol => {
                            functor = Some(self.ident(&p)?)
                        }
                        Child::Pair(_) => {}
                    }
                }
                let Some(functor) = functor else {
                    return Err(
                        Diagnostic::error(codes::SYNTAX, "compound term without a name")
                            .with_primary(span, ""),
                    );
                };
                if args.is_empty() {
                    return leaf(TermKind::Symbol(functor.name));
                }
                self.check_depth(height + 1, span)?;
                Ok((
                    Term {
                        kind: TermKind::Compound { functor, args },
                        span,
                    },
                    height + 1,
                ))
            }
            Kind::set => {
                let mut items = Vec::new();
                let mut height = 0;
                let mut inner = pair.into_inner().peekable();
                while let Some(child) = self.child(&mut inner) {
                    if let Child::Term(t, h) = child? {
                        height = height.max(h);
                        items.push(t);
                    }
                }
                self.check_depth(height + 1, span)?;
                Ok((
                    Term {
                        kind: TermKind::Set(items),
                        span,
                    },
                    height + 1,
                ))
            }
            other => Err(self.internal(&pair, other)),
        }
    }

    fn number<R: Syntax>(&self, pair: &Pair<R>, negative: bool) -> Built<(Term, usize)> {
        let span = self.span(pair);
        let text = pair.as_str();
        let kind = if !text.contains('.') {
            let value: i128 = text.parse().map_err(|_| number_range(span))?;
            let value = if negative { -value } else { value };
            TermKind::Integer(i64::try_from(value).map_err(|_| number_range(span))?)
        } else {
            let value: f64 = text.parse().map_err(|_| number_range(span))?;
            if !value.is_finite() {
                return Err(number_range(span));
            }
            TermKind::Decimal(if negative { -value } else { value })
        };
        Ok((Term { kind, span }, 1))
    }

    /// Decodes a string literal's escapes: `\"`, `\\`, `\n`, `\t`, `\r`,
    /// `\u{…}`.
    fn string<R: Syntax>(&self, pair: Pair<R>) -> Built<String> {
        let body = pair
            .into_inner()
            .find(|p| p.as_rule().kind() == Kind::string_body);
        let Some(body) = body else {
            return Ok(String::new());
        };
        let start = self.offset + body.as_span().start();
        decode_escapes(body.as_str()).map_err(|(at, len)| {
            Diagnostic::error(codes::BAD_ESCAPE, "unknown escape in a string")
                .with_primary(
                    Span::new(self.source, start + at, start + at + len),
                    "not a known escape",
                )
                .with_help("the escapes are `\\\"`, `\\\\`, `\\n`, `\\t`, `\\r` and `\\u{…}`")
        })
    }
}

/// A lone term used as a condition: an atom (name or compound) or a
/// variable.
fn term_literal(term: Term) -> Built<Literal> {
    let span = term.span;
    match term.kind {
        TermKind::Compound { functor, args } => Ok(Literal::Positive(Atom {
            predicate: functor,
            args,
            span,
        })),
        TermKind::Symbol(name) => Ok(Literal::Positive(Atom {
            predicate: Ident { name, span },
            args: Vec::new(),
            span,
        })),
        TermKind::Variable(_) | TermKind::Wildcard => Ok(Literal::Variable(term)),
        _ => Err(Diagnostic::error(codes::SYNTAX, "this is not a condition")
            .with_primary(span, "a term on its own")
            .with_help("a condition is an atom such as `p(X)`, `not p(X)`, a comparison such as `X < 3`, or a variable bound to an atom")),
    }
}

/// Decodes escapes; on failure returns the byte offset and length of the bad
/// escape within `body`.
fn decode_escapes(body: &str) -> Result<String, (usize, usize)> {
    let mut out = String::with_capacity(body.len());
    let mut chars = body.char_indices();
    while let Some((i, c)) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let Some((_, e)) = chars.next() else {
            return Err((i, 1));
        };
        match e {
            '"' => out.push('"'),
            '\\' => out.push('\\'),
            'n' => out.push('\n'),
            't' => out.push('\t'),
            'r' => out.push('\r'),
            'u' => {
                let rest = &body[i + 2..];
                let close = rest.find('}');
                let code = close
                    .filter(|_| rest.starts_with('{'))
                    .and_then(|end| u32::from_str_radix(&rest[1..end], 16).ok())
                    .and_then(char::from_u32);
                match (code, close) {
                    (Some(ch), Some(end)) => {
                        out.push(ch);
                        // Skip `{…}`.
                        for _ in 0..rest[..=end].chars().count() {
                            chars.next();
                        }
                    }
                    _ => return Err((i, 2)),
                }
            }
            other => return Err((i, 1 + other.len_utf8())),
        }
    }
    Ok(out)
}

fn number_range(span: Span) -> Diagnostic {
    Diagnostic::error(codes::NUMBER_RANGE, "number out of range")
        .with_primary(span, "too large")
        .with_help("integers are 64-bit (up to 9223372036854775807); decimals must be finite")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_decode() {
        assert_eq!(
            decode_escapes(r#"a\"b\\\n\u{e9}"#),
            Ok("a\"b\\\né".to_string())
        );
        assert_eq!(decode_escapes(r"x\q"), Err((1, 2)));
        assert_eq!(decode_escapes(r"x\u{zz}"), Err((1, 2)));
    }

    /// Every `.kb` text under `dir`.
    fn kb_texts(dir: &std::path::Path, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for path in entries.flatten().map(|e| e.path()) {
            if path.is_dir() {
                kb_texts(&path, out);
            } else if path.extension().is_some_and(|e| e == "kb")
                && let Ok(text) = std::fs::read_to_string(&path)
            {
                out.push(text);
            }
        }
    }

    /// One parser's verdict on a text: the items built, or `None` when it
    /// rejected the text.
    type Verdict = Option<Vec<Built<Item>>>;

    /// Both parsers' verdicts on `piece` (a chunk of a blanked text).
    fn both(piece: &str) -> (Verdict, Verdict) {
        let mut builder = Builder {
            source: SourceId(0),
            offset: 0,
            max_depth: ParseOptions::DEFAULT_MAX_DEPTH,
        };
        let named = KbParser::parse(Rule::items_only, piece).ok().map(|pairs| {
            let items = pairs.filter(|p| p.as_rule() != Rule::EOI);
            items.map(|p| builder.item(p)).collect()
        });
        let fast = FastKbParser::parse(fast::Rule::items_only, piece)
            .ok()
            .map(|pairs| {
                let items = pairs.filter(|p| p.as_rule() != fast::Rule::EOI);
                items.map(|p| builder.item(p)).collect()
            });
        (named, fast)
    }

    /// The two grammars differ only in whether punctuation is named, so they
    /// must accept the same items and build the same trees: checked on every
    /// item of the shipped KB and the fixtures, and on each with any one
    /// character deleted.
    #[test]
    fn the_fast_and_the_named_parser_agree() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut texts = Vec::new();
        kb_texts(&root.join("kb"), &mut texts);
        kb_texts(&root.join("tests/fixtures/kb"), &mut texts);
        assert!(texts.len() > 20);
        let mut checked = 0;
        for text in &texts {
            let (chunks, _) = scan::split(text, SourceId(0), ParseOptions::DEFAULT_MAX_DEPTH);
            let blank = scan::for_parser(text);
            for chunk in chunks.iter().filter(|c| c.has_content && !c.broken) {
                let piece = &blank[chunk.start..chunk.end];
                let cuts = piece.char_indices().map(|(i, c)| (i, i + c.len_utf8()));
                for (a, b) in std::iter::once((0, 0)).chain(cuts) {
                    let mutated = format!("{}{}", &piece[..a], &piece[b..]);
                    let (named, fast) = both(&mutated);
                    assert_eq!(named, fast, "{mutated:?}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
    }
}

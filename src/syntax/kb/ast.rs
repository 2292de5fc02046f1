//! The KB abstract syntax tree.
//!
//! This is the contract between the KB parser and everything that consumes
//! knowledge bases (the linter, the formatter, the belief engine, the dialogue
//! and language stages). Every node keeps its [`Span`] so later stages can
//! point back at the author's text.

use crate::source::{SourceId, Span};
use serde::Serialize;

/// An identifier as written (predicate, functor, constant or variable name).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Ident {
    /// The text.
    pub name: String,
    /// Where it is.
    #[serde(skip)]
    pub span: Span,
}

/// One parsed `.kb` file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KbFile {
    /// The text it came from.
    #[serde(skip)]
    pub source: SourceId,
    /// Top-level items in file order.
    pub items: Vec<Item>,
}

/// A top-level item.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "item", rename_all = "snake_case")]
pub enum Item {
    /// `include "other.kb".`
    Include(Include),
    /// `commander(cmdrX).` (optionally with a confidence).
    Fact(Fact),
    /// `name [0.8]: body => heads.`
    Rule(BeliefRule),
    /// `stmt(A, B, needs(G, X), {really}) := beliefs.`
    Pragmatic(Box<PragmaticRule>),
    /// `external want(agent, term) from dialogue.`
    Declaration(Declaration),
    /// `section lexicon { … }` — content interpreted by a later stage.
    Section(Section),
}

/// `include "path".` — resolved relative to the including file, never outside
/// the KB root.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Include {
    /// The path as written (without quotes).
    pub path: String,
    /// The span of the string literal.
    #[serde(skip)]
    pub path_span: Span,
    /// The whole item.
    #[serde(skip)]
    pub span: Span,
}

/// A confidence in `[0, 1]`: a point `[0.8]` or a Dempster–Shafer interval
/// `[0.6, 0.9]` (belief, plausibility). The parser accepts any number; the
/// checker reports values outside `[0, 1]` or `lo > hi`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Confidence {
    /// Lower bound (belief).
    pub lo: f64,
    /// Upper bound (plausibility); equal to `lo` for a point confidence.
    pub hi: f64,
    /// The bracketed text.
    #[serde(skip)]
    pub span: Span,
}

/// A ground or non-ground atom asserted as true.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fact {
    /// The atom.
    pub atom: Atom,
    /// Optional confidence (default 1).
    pub confidence: Option<Confidence>,
    /// The whole item.
    #[serde(skip)]
    pub span: Span,
}

/// A belief inference rule: `name [conf]: body => head1, head2.`
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BeliefRule {
    /// Optional rule name (used in explanations and diagnostics).
    pub name: Option<Ident>,
    /// Optional confidence of the inference step (default 1).
    pub confidence: Option<Confidence>,
    /// Conjunction of body literals.
    pub body: Vec<Literal>,
    /// One or more head atoms.
    pub head: Vec<Atom>,
    /// The whole item.
    #[serde(skip)]
    pub span: Span,
}

/// A pragmatic rule of the dialogue component:
/// `[[UtteranceType(speaker, listener, semantics, {modifiers})]]_C := effects.`
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PragmaticRule {
    /// Optional rule name.
    pub name: Option<Ident>,
    /// The utterance pattern.
    pub utterance: UtterancePattern,
    /// The context condition `C` (empty: applies in every context). Literals
    /// are evaluated against the current beliefs and dialogue state.
    pub context: Vec<Literal>,
    /// The belief updates the utterance means.
    pub effects: Vec<Effect>,
    /// The whole item.
    #[serde(skip)]
    pub span: Span,
}

/// `stmt(A, B, needs(G, X), {really})`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UtterancePattern {
    /// Utterance type: `stmt`, `instr`, `ack`, `question`, `reply`…
    pub kind: Ident,
    /// Speaker pattern.
    pub speaker: Term,
    /// Listener pattern.
    pub listener: Term,
    /// Surface semantics pattern.
    pub semantics: Term,
    /// Modifier set pattern; `{}` matches only an utterance without modifiers.
    pub modifiers: ModifierSet,
    /// The whole pattern.
    #[serde(skip)]
    pub span: Span,
}

/// `{really, should}` — matched as a set (order does not matter).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModifierSet {
    /// The modifiers listed.
    pub items: Vec<Term>,
    /// `{really | _}`-style open set: other modifiers may also be present.
    pub open: bool,
    /// The braces.
    #[serde(skip)]
    pub span: Span,
}

/// One belief update on the right of `:=`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "effect", rename_all = "snake_case")]
pub enum Effect {
    /// Assert the term as a fact (it may be a variable bound to a whole term,
    /// e.g. the goal inside a pending `itk`).
    Assert {
        /// The term to assert.
        term: Term,
    },
    /// Retract the term (e.g. "No." withdraws the pending `itk`).
    Retract {
        /// The term to retract.
        term: Term,
    },
}

/// `external want(agent, term) from dialogue.` — a predicate whose facts
/// arrive from outside the KB, so lints know it is produced.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Declaration {
    /// Predicate name.
    pub predicate: Ident,
    /// Number of arguments.
    pub arity: usize,
    /// Argument sorts, when given (`agent`, `term`, `number`…).
    pub sorts: Option<Vec<Ident>>,
    /// Where its facts come from (`dialogue`, `perception`…), when given.
    pub origin: Option<Ident>,
    /// The whole item.
    #[serde(skip)]
    pub span: Span,
}

/// `section NAME { entry. entry. … }` — reserved for the lexicon and
/// generation templates; each entry is a term in the rule language's syntax
/// whose meaning the section's consumer defines.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Section {
    /// Section kind, e.g. `lexicon` or `generation`.
    pub name: Ident,
    /// Entries in order.
    pub entries: Vec<Term>,
    /// The whole section.
    #[serde(skip)]
    pub span: Span,
}

/// A predicate applied to arguments, or a bare name (zero arguments).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Atom {
    /// Predicate name.
    pub predicate: Ident,
    /// Arguments.
    pub args: Vec<Term>,
    /// The whole atom.
    #[serde(skip)]
    pub span: Span,
}

/// A body literal.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "literal", rename_all = "snake_case")]
pub enum Literal {
    /// `p(X)`.
    Positive(Atom),
    /// `not p(X)` — negation as failure.
    Negative {
        /// The negated atom.
        atom: Atom,
        /// Span of the whole literal including `not`.
        #[serde(skip)]
        span: Span,
    },
    /// A comparison or binding built-in: `X < Y`, `N = M + 1`, `X != Y`.
    Compare {
        /// The operator.
        op: CompareOp,
        /// Left side.
        lhs: Term,
        /// Right side.
        rhs: Term,
        /// The whole literal.
        #[serde(skip)]
        span: Span,
    },
    /// A variable standing for a whole atom bound earlier, e.g. `G` in
    /// `itk(self, G), G` — holds when the bound term is a fact.
    Variable(Term),
}

/// Comparison operators. `=` unifies (and so binds an unbound side to the
/// value of the other, evaluating arithmetic).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CompareOp {
    /// `=`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
}

/// Arithmetic operators inside terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ArithOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `mod`
    Mod,
}

/// A term with its span.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Term {
    /// What kind of term.
    pub kind: TermKind,
    /// Where it is.
    #[serde(skip)]
    pub span: Span,
}

/// The kinds of term. Compound terms nest to any depth (the parser enforces a
/// configurable depth limit with a clear diagnostic instead of overflowing
/// the stack).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "term", content = "value", rename_all = "snake_case")]
pub enum TermKind {
    /// A capitalised name or one starting with `_` (but not `_` alone).
    Variable(String),
    /// `_` — matches anything, binds nothing.
    Wildcard,
    /// A lower-case constant (`cmdrZ`, `self`, `high`).
    Symbol(String),
    /// An integer.
    Integer(i64),
    /// A decimal number such as `0.8`.
    Decimal(f64),
    /// A double-quoted string (escapes already decoded).
    String(String),
    /// `f(t1, …, tn)` with n ≥ 1.
    Compound {
        /// Functor name.
        functor: Ident,
        /// Arguments.
        args: Vec<Term>,
    },
    /// `{a, b}` — a modifier set used as a term (in utterances and sections).
    Set(Vec<Term>),
    /// `lhs op rhs` — arithmetic, evaluated by the engine's built-ins.
    Arith {
        /// Operator.
        op: ArithOp,
        /// Left operand.
        lhs: Box<Term>,
        /// Right operand.
        rhs: Box<Term>,
    },
    /// `-t` — arithmetic negation.
    Neg(Box<Term>),
}

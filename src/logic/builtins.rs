//! The registry of everything the belief engine evaluates itself rather than
//! looks up among facts: the term-inspection predicates, the comparisons and
//! the arithmetic of conditions.
//!
//! [`REGISTRY`] is the one list: [`Builtin::find`] resolves a condition's
//! predicate through it, the KB lint `E0213` refuses facts and rules for a
//! reserved name in it, `cindy why` marks premises it proves as built-in,
//! and docs/kb-language.md documents every entry (a test keeps the two
//! equal).

use super::program::Builtin;

/// Code for a fact, rule or declaration of a built-in predicate: the KB
/// lint reports it in the text, the rule compiler for a rule it is given.
pub const RESERVED: &str = "E0213";

/// What kind of built-in an entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuiltinKind {
    /// A predicate with a reserved name (`symbol/1`): a KB may use it as a
    /// condition but not define it.
    Predicate(Builtin),
    /// A comparison operator of conditions (`X < Y`).
    Comparison,
    /// An arithmetic operator of `=` conditions and heads (`N = M + 1`).
    Arithmetic,
}

/// One built-in: how it is written, what it means, an example.
#[derive(Clone, Copy, Debug)]
pub struct BuiltinInfo {
    /// The name (a predicate's) or the operator as written.
    pub name: &'static str,
    /// Number of arguments (operands, for operators).
    pub arity: usize,
    /// Predicate, comparison or arithmetic.
    pub kind: BuiltinKind,
    /// What it means, in one sentence.
    pub meaning: &'static str,
    /// A condition using it.
    pub example: &'static str,
}

impl BuiltinInfo {
    /// `symbol/1` for predicates, the operator itself otherwise.
    pub fn signature(&self) -> String {
        match self.kind {
            BuiltinKind::Predicate(_) => format!("{}/{}", self.name, self.arity),
            _ => self.name.to_string(),
        }
    }
}

const fn predicate(
    builtin: Builtin,
    name: &'static str,
    arity: usize,
    meaning: &'static str,
    example: &'static str,
) -> BuiltinInfo {
    BuiltinInfo {
        name,
        arity,
        kind: BuiltinKind::Predicate(builtin),
        meaning,
        example,
    }
}

const fn operator(
    kind: BuiltinKind,
    name: &'static str,
    meaning: &'static str,
    example: &'static str,
) -> BuiltinInfo {
    BuiltinInfo {
        name,
        arity: 2,
        kind,
        meaning,
        example,
    }
}

/// Every built-in of the belief engine.
pub const REGISTRY: &[BuiltinInfo] = &[
    predicate(
        Builtin::Symbol,
        "symbol",
        1,
        "holds when the bound term is a symbol (`redcross`, `self`), not a number, string or compound",
        "goal(self, G, _), arg(2, G, X), symbol(X)",
    ),
    predicate(
        Builtin::Number,
        "number",
        1,
        "holds when the bound term is an integer or a decimal",
        "deadline(G, T), number(T)",
    ),
    predicate(
        Builtin::String,
        "string",
        1,
        "holds when the bound term is a string literal",
        "said(H, W), string(W)",
    ),
    predicate(
        Builtin::Compound,
        "compound",
        1,
        "holds when the bound term has a functor and arguments (`on(a, b)`)",
        "goal(self, G, _), compound(G)",
    ),
    predicate(
        Builtin::Functor,
        "functor",
        3,
        "`functor(T, F, N)`: T (bound) has functor F and N arguments; a symbol is its own functor with 0, a number or string too",
        "goal(self, G, _), functor(G, have, 2)",
    ),
    predicate(
        Builtin::Arg,
        "arg",
        3,
        "`arg(N, T, A)`: A is the N-th argument of T, counting from 1 (N and T bound); fails past the last",
        "goal(self, G, _), arg(1, G, Who)",
    ),
    operator(
        BuiltinKind::Comparison,
        "<",
        "less than, on bound numbers (or terms in the engine's term order)",
        "urgency(G, U), U < 3",
    ),
    operator(
        BuiltinKind::Comparison,
        "<=",
        "less than or equal",
        "confidence(X, C), C <= 0.5",
    ),
    operator(
        BuiltinKind::Comparison,
        ">",
        "greater than",
        "count(X, N), N > 1",
    ),
    operator(
        BuiltinKind::Comparison,
        ">=",
        "greater than or equal",
        "count(X, N), N >= 2",
    ),
    operator(
        BuiltinKind::Comparison,
        "!=",
        "the two bound terms differ",
        "at(A, P), at(B, P), A != B",
    ),
    operator(
        BuiltinKind::Comparison,
        "=",
        "unification: binds an unbound side to the (evaluated) other side, or compares two bound sides",
        "count(X, N), M = N + 1",
    ),
    operator(
        BuiltinKind::Arithmetic,
        "+",
        "sum of two numbers",
        "M = N + 1",
    ),
    operator(
        BuiltinKind::Arithmetic,
        "-",
        "difference (before one operand, negation: `-N`)",
        "M = N - 1",
    ),
    operator(BuiltinKind::Arithmetic, "*", "product", "M = N * 2"),
    operator(
        BuiltinKind::Arithmetic,
        "/",
        "quotient (integer division on integers; no result for a zero divisor)",
        "M = N / 2",
    ),
    operator(
        BuiltinKind::Arithmetic,
        "mod",
        "remainder of integer division (no result for a zero divisor)",
        "M = N mod 2",
    ),
];

/// The reserved predicate `name/arity`, if it is one.
pub fn reserved(name: &str, arity: usize) -> Option<&'static BuiltinInfo> {
    REGISTRY
        .iter()
        .find(|b| matches!(b.kind, BuiltinKind::Predicate(_)) && b.name == name && b.arity == arity)
}

/// The registry entry of a built-in predicate.
pub fn info(builtin: Builtin) -> &'static BuiltinInfo {
    REGISTRY
        .iter()
        .find(|b| b.kind == BuiltinKind::Predicate(builtin))
        .expect("every built-in predicate is registered")
}

/// The registry as the Markdown table docs/kb-language.md shows.
pub fn markdown_table() -> String {
    let mut out = String::from("| built-in | kind | meaning | example |\n|---|---|---|---|\n");
    for b in REGISTRY {
        let kind = match b.kind {
            BuiltinKind::Predicate(_) => "predicate",
            BuiltinKind::Comparison => "comparison",
            BuiltinKind::Arithmetic => "arithmetic",
        };
        out.push_str(&format!(
            "| `{}` | {kind} | {} | `{}` |\n",
            b.signature(),
            b.meaning,
            b.example
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_language_reference_lists_every_builtin() {
        let doc = include_str!("../../docs/kb-language.md");
        assert!(
            doc.contains(&markdown_table()),
            "docs/kb-language.md must contain this table (from logic::builtins::REGISTRY):\n{}",
            markdown_table()
        );
    }

    #[test]
    fn every_reserved_predicate_resolves_to_its_builtin() {
        for b in REGISTRY {
            if let BuiltinKind::Predicate(builtin) = b.kind {
                assert_eq!(Builtin::find(b.name, b.arity), Some(builtin), "{b:?}");
                assert_eq!(builtin.name(), b.name);
                assert_eq!(info(builtin).name, b.name);
            }
        }
        assert_eq!(Builtin::find("symbol", 2), None);
    }
}

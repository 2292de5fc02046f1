//! Rule safety and stratification: the one definition of the three faults
//! that make a rule set meaningless to the engine, with their codes and
//! their words, for both places that find them.
//!
//! - `E0201` ([`UNSAFE_HEAD`]): a variable in a conclusion (a rule head, a
//!   pragmatic effect) that no positive condition binds, or `_` there.
//! - `E0202` ([`UNSAFE_CONDITION`]): a variable under `not`, in a
//!   comparison or built-in, or alone as a condition, that no positive
//!   condition binds.
//! - `E0206` ([`NEGATION_CYCLE`]): a predicate that depends on its own
//!   negation through the rules, so no stratum order exists.
//!
//! The KB lints (`cindy check`, the language server) find them in the
//! text, where every variable has its own span; the rule compiler finds
//! them again while it orders the joins and assigns strata (the command
//! that loads a KB without checking it first, and what the text-level
//! check cannot see: a built-in's inputs, a variable literal that may
//! stand for any predicate). Both report the same fault under the same
//! code with the same message through the constructors below, and both
//! build the dependency graph with [`crate::logic::strata`].

use crate::diag::Diagnostic;
use crate::source::Span;
use std::fmt::Display;

/// Code for an unbound variable (or `_`) in a head or effect.
pub const UNSAFE_HEAD: &str = "E0201";
/// Code for an unbound variable in a negated, comparison or built-in
/// condition, or alone as a condition.
pub const UNSAFE_CONDITION: &str = "E0202";
/// Code for a predicate that depends on its own negation.
pub const NEGATION_CYCLE: &str = "E0206";

/// Where an unbound variable of a condition occurs; chooses the words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConditionKind {
    /// `not p(X)`.
    Negated,
    /// `X < 3`, `X = Y + 1` with `Y` unbound.
    Comparison,
    /// A built-in such as `string(X)`, which tests a value it is given.
    Builtin,
    /// `G` alone, testing whether the term `G` holds.
    Variable,
}

impl ConditionKind {
    fn place(self) -> &'static str {
        match self {
            ConditionKind::Negated => "under `not`",
            ConditionKind::Comparison => "in a comparison",
            ConditionKind::Builtin => "in a built-in",
            ConditionKind::Variable => "as a condition",
        }
    }

    fn help(self) -> &'static str {
        match self {
            ConditionKind::Negated => {
                "bind it in a positive condition first: `not` can only test values it is given"
            }
            ConditionKind::Comparison => {
                "bind it in a positive condition, or with `X = …` from bound values"
            }
            ConditionKind::Builtin => {
                "bind it in a positive condition first: a built-in tests values it is given"
            }
            ConditionKind::Variable => "bind it to a whole term first, e.g. `itk(self, G), G`",
        }
    }
}

/// `E0201`: `name`, used in the `place` (a rule head, an effect) at `at`,
/// is bound by no condition.
pub fn unsafe_head(name: &str, place: &str, at: Option<Span>) -> Diagnostic {
    let d = Diagnostic::error(
        UNSAFE_HEAD,
        format!("unsafe variable `{name}`: no condition binds it"),
    )
    .with_help(format!(
        "add a positive condition that mentions `{name}`, or replace it with a constant"
    ));
    match at {
        Some(span) => d.with_primary(span, format!("used in the {place} but never bound")),
        None => d,
    }
}

/// `E0201`: `_` in the `place` at `at`, which binds nothing.
pub fn wildcard_in_head(place: &str, at: Option<Span>) -> Diagnostic {
    let d = Diagnostic::error(UNSAFE_HEAD, format!("`_` in a {place} stands for nothing"))
        .with_help("use a variable bound by a condition, or a constant");
    match at {
        Some(span) => d.with_primary(span, "`_` matches anything but binds no value"),
        None => d,
    }
}

/// `E0202`: `name` occurs `kind` at `at` and no positive condition binds it.
pub fn unsafe_condition(name: &str, kind: ConditionKind, at: Option<Span>) -> Diagnostic {
    let d = Diagnostic::error(
        UNSAFE_CONDITION,
        format!("unsafe variable `{name}` {}", kind.place()),
    )
    .with_help(kind.help());
    match at {
        Some(span) => d.with_primary(span, "no positive condition binds it"),
        None => d,
    }
}

/// `E0206`: `head` depends on `not body` and `body` on `head`; `chain`
/// lists the other dependencies of the cycle (`x depends on y`), and the
/// caller adds the spans it knows.
pub fn negation_cycle(body: &dyn Display, head: &dyn Display, chain: &[String]) -> Diagnostic {
    let mut links = vec![format!("{head} depends on not {body}")];
    links.extend(chain.iter().cloned());
    Diagnostic::error(
        NEGATION_CYCLE,
        format!("`{body}` depends on its own negation"),
    )
    .with_note(format!("cycle: {}", links.join(", ")))
    .with_help(
        "negation needs an order: what `not` asks about must not depend on the rule's own conclusion",
    )
}

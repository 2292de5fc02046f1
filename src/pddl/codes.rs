//! The registry of PDDL diagnostic codes (range E03xx / W03xx).
//!
//! Codes are stable: tests, editors and `--deny` lists refer to them. Syntax
//! errors (E0301–E0309) come from [`crate::syntax::pddl`]; the rest from
//! lowering and checking in this module. [`REGISTRY`] lists every code with
//! a one-line summary; a test keeps it free of duplicates.

/// A bracket that is never closed, closes nothing, or is of the wrong kind.
pub const E_UNBALANCED: &str = "E0301";
/// Something other than what the grammar needs at this place.
pub const E_UNEXPECTED: &str = "E0302";
/// Expressions nested deeper than the configured limit.
pub const E_TOO_DEEP: &str = "E0303";
/// The file is not one `(define (domain …))` or `(define (problem …))`.
pub const E_NOT_DEFINE: &str = "E0304";
/// A section or action field given twice.
pub const E_DUPLICATE_SECTION: &str = "E0305";
/// The file is not UTF-8 text.
pub const E_NOT_UTF8: &str = "E0306";
/// An undefined type.
pub const E_UNDEFINED_TYPE: &str = "E0310";
/// An undefined predicate.
pub const E_UNDEFINED_PREDICATE: &str = "E0311";
/// An undefined function.
pub const E_UNDEFINED_FUNCTION: &str = "E0312";
/// An undefined object or constant.
pub const E_UNDEFINED_OBJECT: &str = "E0313";
/// A variable that no parameter or quantifier binds.
pub const E_UNBOUND_VARIABLE: &str = "E0314";
/// A predicate or function applied to the wrong number of arguments.
pub const E_ARITY: &str = "E0315";
/// An argument whose type cannot be the parameter's type.
pub const E_TYPE_MISMATCH: &str = "E0316";
/// A name defined twice (type, predicate, function, action, object).
pub const E_DUPLICATE: &str = "E0317";
/// A problem whose domain is missing or named differently.
pub const E_DOMAIN_MISMATCH: &str = "E0318";
/// An open-world quantified goal that is malformed.
pub const E_OPEN_GOAL: &str = "E0319";
/// `is-violated` of a preference no goal or action names.
pub const E_UNKNOWN_PREFERENCE: &str = "E0320";
/// `?duration` outside a durative action's duration or effects.
pub const E_DURATION_MISUSE: &str = "E0321";
/// The type hierarchy has a cycle.
pub const E_TYPE_CYCLE: &str = "E0322";
/// A construct in a place where it means nothing (timed condition in an
/// instantaneous action, preference inside an effect …).
pub const E_MISPLACED: &str = "E0323";
/// A function with an object type (PDDL 3.1 object fluents), which cindy
/// does not support.
pub const E_OBJECT_FLUENT: &str = "E0324";
/// A requirement used but not declared.
pub const W_UNDECLARED_REQUIREMENT: &str = "W0301";
/// A requirement cindy does not know.
pub const W_UNKNOWN_REQUIREMENT: &str = "W0302";
/// A predicate no action, axiom or goal uses.
pub const W_UNUSED_PREDICATE: &str = "W0303";
/// An action whose precondition needs a fact nothing can make true.
pub const W_UNUSABLE_ACTION: &str = "W0304";
/// A section cindy reads but ignores (unknown sections).
pub const W_IGNORED_SECTION: &str = "W0305";
/// An object declared twice, or a fact given twice in `:init`.
pub const W_REDUNDANT: &str = "W0306";

/// Every code with a one-line summary, in code order.
pub const REGISTRY: &[(&str, &str)] = &[
    (E_UNBALANCED, "unbalanced brackets"),
    (
        E_UNEXPECTED,
        "unexpected text: the grammar needs something else here",
    ),
    (E_TOO_DEEP, "expressions nested deeper than the limit"),
    (
        E_NOT_DEFINE,
        "a file must hold one (define (domain …)) or (define (problem …))",
    ),
    (E_DUPLICATE_SECTION, "a section or action field given twice"),
    (E_NOT_UTF8, "the file is not UTF-8 text"),
    (E_UNDEFINED_TYPE, "undefined type"),
    (E_UNDEFINED_PREDICATE, "undefined predicate"),
    (E_UNDEFINED_FUNCTION, "undefined function"),
    (E_UNDEFINED_OBJECT, "undefined object or constant"),
    (
        E_UNBOUND_VARIABLE,
        "variable not bound by a parameter or quantifier",
    ),
    (E_ARITY, "wrong number of arguments"),
    (E_TYPE_MISMATCH, "argument type does not fit the parameter"),
    (E_DUPLICATE, "name defined twice"),
    (
        E_DOMAIN_MISMATCH,
        "problem and domain do not belong together",
    ),
    (E_OPEN_GOAL, "malformed open-world quantified goal"),
    (E_UNKNOWN_PREFERENCE, "is-violated of an unknown preference"),
    (
        E_DURATION_MISUSE,
        "?duration used outside a durative action",
    ),
    (E_TYPE_CYCLE, "cycle in the type hierarchy"),
    (E_MISPLACED, "construct used where it has no meaning"),
    (E_OBJECT_FLUENT, "object fluents are not supported"),
    (
        W_UNDECLARED_REQUIREMENT,
        "requirement used but not declared",
    ),
    (W_UNKNOWN_REQUIREMENT, "unknown requirement"),
    (W_UNUSED_PREDICATE, "predicate never used"),
    (W_UNUSABLE_ACTION, "action can never be applied"),
    (W_IGNORED_SECTION, "section read but ignored"),
    (W_REDUNDANT, "redundant declaration or fact"),
];

#[cfg(test)]
mod tests {
    #[test]
    fn codes_are_unique_and_in_range() {
        let mut seen = std::collections::BTreeSet::new();
        for (code, _) in super::REGISTRY {
            assert!(code.starts_with("E03") || code.starts_with("W03"), "{code}");
            assert!(seen.insert(*code), "duplicate code {code}");
        }
    }
}

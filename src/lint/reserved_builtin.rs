//! Facts and rules for a built-in predicate (`E0213`).
//!
//! **What it finds.** A fact, a rule conclusion, a pragmatic effect or an
//! `external` declaration for a predicate the belief engine evaluates
//! itself: `symbol/1`, `number/1`, `string/1`, `compound/1`, `functor/3`,
//! `arg/3` (every entry of `logic::builtins::REGISTRY`; listed in
//! docs/kb-language.md).
//!
//! **Why it matters.** A condition `symbol(S)` is answered by the engine
//! (is `S` a symbol?), never by the KB's facts, so `symbol(redcross).`
//! has no effect: every symbol passes, not only the ones listed. Name the
//! KB's own predicate differently, e.g. `visual_symbol(redcross).` and
//! `visual_symbol(S)` in the rules that mean it.

use super::program::Program;
use crate::diag::Diagnostic;
use crate::logic::builtins;

/// The code.
pub const CODE: &str = crate::logic::builtins::RESERVED;

/// Runs the lint: one error per defining use.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    program
        .uses
        .iter()
        .filter(|u| u.role.produces())
        .filter_map(|u| {
            let builtin = builtins::reserved(u.key.name, u.key.arity)?;
            Some(
                Diagnostic::error(
                    CODE,
                    format!(
                        "`{}` is a built-in predicate; a knowledge base cannot define it",
                        u.key
                    ),
                )
                .with_primary(u.span, "defines a built-in")
                .with_note(format!("`{}` {}", builtin.signature(), builtin.meaning))
                .with_help(format!(
                    "rename your predicate (e.g. `my_{0}/{1}`) here and in the conditions that mean it; a condition `{0}(…)` is answered by the engine, not by facts",
                    u.key.name, u.key.arity
                )),
            )
        })
        .collect()
}

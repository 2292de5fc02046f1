//! Nouns whose type the planning domain cannot plan for (`W0214`).
//!
//! **What it finds.** A lexicon entry `word(Phrase, noun, Type)` whose
//! `Type` the planning domain does not declare, when the KB's goal
//! mappings have no `new_types(T)` entry to make such a type a runtime
//! subtype. Checked when a domain is known (`cindy check KB --domain
//! FILE`).
//!
//! **Why it matters.** A noun's type is what the goal manager quantifies
//! over and senses for. A type the domain lacks is planned for only as a
//! runtime subtype of the `new_types` supertype; without one, a goal over
//! it is refused ("I do not know how to look for a radio.").
//!
//! **How to fix it.** Name a domain type (the hint names the closest), add
//! the type to the domain's `:types`, or declare `new_types(item).` in
//! `section goals` (the supertype some action senses and carries).

use super::edit_distance;
use super::program::Program;
use crate::diag::Diagnostic;
use crate::syntax::kb::ast::TermKind;

/// The code.
pub const CODE: &str = "W0214";

/// Runs the lint (nothing without a domain).
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let Some(domain) = program.domain else {
        return Vec::new();
    };
    let sections = program.sections();
    if program.goal_mappings().new_types.is_some() {
        return Vec::new();
    }
    let mut out = Vec::new();
    for entry in sections
        .iter()
        .filter(|s| s.name.name == "lexicon")
        .flat_map(|s| &s.entries)
    {
        let TermKind::Compound { functor, args } = &entry.kind else {
            continue;
        };
        let [_, category, ty] = args.as_slice() else {
            continue;
        };
        let (TermKind::Symbol(c), TermKind::Symbol(t)) = (&category.kind, &ty.kind) else {
            continue;
        };
        if functor.name != "word" || c != "noun" || domain.types.contains(t) {
            continue;
        }
        let help = domain
            .types
            .iter()
            .min_by_key(|k| edit_distance(k, t))
            .filter(|k| edit_distance(k, t) <= 3)
            .map(|k| format!("did you mean the domain's type `{k}`?"))
            .unwrap_or_else(|| {
                format!(
                    "add `{t}` to the domain's `:types`, or declare `new_types(T).` in `section goals` to plan for it as a new kind of T"
                )
            });
        out.push(
            Diagnostic::warning(
                CODE,
                format!(
                    "the noun names the type `{t}`, which the planning domain lacks, and no `new_types` entry makes it a runtime type"
                ),
            )
            .with_primary(ty.span, "this type")
            .with_help(help),
        );
    }
    out
}

//! Unknown sections (`W0210`).
//!
//! **What it finds.** A `section NAME { … }` whose name no stage reads. The
//! known sections are `lexicon` (words the robot understands),
//! `generation` (templates for what it says) and `goals` (how believed
//! goals become planner goals).
//!
//! **Why it matters.** A misspelt section (`section lexicn`) is silently
//! ignored: the robot would not know the words it defines.

use super::edit_distance;
use super::program::Program;
use crate::diag::Diagnostic;
use crate::syntax::kb::ast::Item;

/// The code.
pub const CODE: &str = "W0210";

/// Section names that some stage reads.
pub const KNOWN_SECTIONS: &[&str] = &["lexicon", "generation", "goals"];

/// Runs the lint.
pub fn check(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for item in program.kb.items() {
        let Item::Section(s) = item else { continue };
        if KNOWN_SECTIONS.contains(&s.name.name.as_str()) {
            continue;
        }
        let closest = KNOWN_SECTIONS
            .iter()
            .min_by_key(|k| edit_distance(k, &s.name.name))
            .filter(|k| edit_distance(k, &s.name.name) <= 3);
        let d = Diagnostic::warning(CODE, format!("no stage reads section `{}`", s.name.name))
            .with_primary(s.name.span, "unknown section");
        out.push(match closest {
            Some(k) => d
                .with_help(format!("did you mean `{k}`?"))
                .with_fix(s.name.span, *k),
            None => d.with_help(format!(
                "the known sections are {}",
                KNOWN_SECTIONS.join(", ")
            )),
        });
    }
    out
}

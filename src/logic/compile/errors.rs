//! The compiler's diagnostics for a rule it cannot run: a structural
//! fault under its own code, and an unsafe variable as
//! [`crate::logic::safety`] words it.

use super::{lit_text, lit_vars, pat_text, var_name};
use crate::diag::Diagnostic;
use crate::logic::program::{BodyLit, Pat, Rule};
use crate::logic::safety::{self, ConditionKind};
use crate::logic::term::TermStore;
use rustc_hash::FxHashSet;

/// A rule the engine cannot run, under `code`, pointing at the rule.
pub(super) fn rule_error(
    code: &'static str,
    rule: &Rule,
    message: String,
    help: &str,
) -> Diagnostic {
    let d = Diagnostic::error(code, message).with_help(help.to_string());
    match rule.span {
        Some(span) => d.with_primary(span, "in this rule"),
        None => d,
    }
}

/// `E0405`: arithmetic written inside an atom of `rule` (`place` says
/// which: its head or a body atom), which the engine cannot match.
pub(super) fn arithmetic_in_atom(
    store: &TermStore,
    rule: &Rule,
    atom: &Pat,
    place: &str,
    help: &str,
) -> Diagnostic {
    rule_error(
        crate::logic::codes::ARITHMETIC_IN_ATOM,
        rule,
        format!(
            "arithmetic inside the {place} `{}` of rule `{}`",
            pat_text(store, rule, atom),
            rule.name
        ),
        help,
    )
}

/// `E0202`: the body literal `j` of `rule` uses a variable nothing bound
/// before it.
pub(super) fn unsafe_literal(
    store: &TermStore,
    rule: &Rule,
    j: usize,
    bound: &FxHashSet<u16>,
) -> Diagnostic {
    let lit = &rule.body[j];
    let mut vars = Vec::new();
    lit_vars(lit, &mut vars);
    let unbound = vars.iter().find(|v| !bound.contains(&v.0)).copied();
    let kind = match lit {
        BodyLit::Neg(_) => ConditionKind::Negated,
        BodyLit::Cmp(..) => ConditionKind::Comparison,
        BodyLit::Holds(_) => ConditionKind::Variable,
        BodyLit::Builtin(..) | BodyLit::Pos(_) => ConditionKind::Builtin,
    };
    let name = unbound.map_or("?", |v| var_name(rule, v));
    safety::unsafe_condition(name, kind, rule.span).with_note(format!(
        "in rule `{}`: `{}`",
        rule.name,
        lit_text(store, rule, lit)
    ))
}

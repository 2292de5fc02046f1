//! Lints over knowledge bases: one file per lint, one registry table of codes.
//!
//! [`check`] runs every lint of [`REGISTRY`] over a loaded KB. A lint is a
//! function from the shared [`Program`] index to diagnostics; its module's
//! doc comment says, for a KB author, what it finds, why it matters and how
//! to fix it. Codes are stable: `E02xx` errors, `W02xx` warnings (the KB
//! front end owns `E01xx`, see [`crate::syntax::kb::codes`]).

mod arity;
mod confidence_range;
mod duplicate_name;
mod duplicate_rule;
mod mapping_domain;
mod noun_type;
mod program;
mod reserved_builtin;
mod singleton;
mod unknown_section;
mod unmapped_goal;
mod unproduced;
mod unsafe_variable;
mod unstratifiable;

pub use mapping_domain::{DomainVocabulary, check_mappings};
pub use program::{PredicateKey, Program, Role};

use crate::diag::{Diagnostic, Severity};
use crate::syntax::kb::LoadedKb;

/// One lint: its stable code, a short name, its severity, a one-line summary
/// and the function that runs it.
#[derive(Clone, Copy)]
pub struct Lint {
    /// Stable code (`E0201`…).
    pub code: &'static str,
    /// Kebab-case name, as in the docs.
    pub name: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// What it finds, in one line.
    pub summary: &'static str,
    /// Runs the lint.
    pub run: fn(&Program) -> Vec<Diagnostic>,
}

impl std::fmt::Debug for Lint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} ({})", self.code, self.name, self.severity)
    }
}

/// Every lint, by code. Add a lint here and nowhere else.
pub const REGISTRY: &[Lint] = &[
    Lint {
        code: unsafe_variable::HEAD_CODE,
        name: "unsafe-head-variable",
        severity: Severity::Error,
        summary: "a variable in a head or effect that no positive condition binds",
        run: unsafe_variable::check_heads,
    },
    Lint {
        code: unsafe_variable::CONDITION_CODE,
        name: "unsafe-condition-variable",
        severity: Severity::Error,
        summary: "a variable under `not` or in a comparison that no positive condition binds",
        run: unsafe_variable::check_conditions,
    },
    Lint {
        code: singleton::CODE,
        name: "singleton-variable",
        severity: Severity::Warning,
        summary: "a variable that occurs only once in its rule",
        run: singleton::check,
    },
    Lint {
        code: arity::CODE,
        name: "arity-mismatch",
        severity: Severity::Warning,
        summary: "one predicate name used with different numbers of arguments",
        run: arity::check,
    },
    Lint {
        code: unproduced::CODE,
        name: "unproduced-predicate",
        severity: Severity::Warning,
        summary: "a condition on a predicate that no fact, rule or declaration produces",
        run: unproduced::check,
    },
    Lint {
        code: unstratifiable::CODE,
        name: "negation-through-recursion",
        severity: Severity::Error,
        summary: "a predicate that depends on its own negation",
        run: unstratifiable::check,
    },
    Lint {
        code: duplicate_name::CODE,
        name: "duplicate-rule-name",
        severity: Severity::Error,
        summary: "two rules with the same name",
        run: duplicate_name::check,
    },
    Lint {
        code: duplicate_rule::CODE,
        name: "duplicate-item",
        severity: Severity::Warning,
        summary: "a fact or rule that repeats an earlier one",
        run: duplicate_rule::check,
    },
    Lint {
        code: confidence_range::CODE,
        name: "confidence-out-of-range",
        severity: Severity::Error,
        summary: "a confidence outside [0, 1], or an interval whose lower bound exceeds its upper",
        run: confidence_range::check,
    },
    Lint {
        code: reserved_builtin::CODE,
        name: "reserved-builtin",
        severity: Severity::Error,
        summary: "a fact, rule or declaration for a built-in predicate (`symbol/1` …)",
        run: reserved_builtin::check,
    },
    Lint {
        code: unknown_section::CODE,
        name: "unknown-section",
        severity: Severity::Warning,
        summary: "a section whose name no stage reads",
        run: unknown_section::check,
    },
    Lint {
        code: unmapped_goal::CODE,
        name: "unmapped-goal-form",
        severity: Severity::Warning,
        summary: "a goal form the rules can conclude that no goal mapping covers",
        run: unmapped_goal::check,
    },
    Lint {
        code: mapping_domain::CODE,
        name: "mapping-outside-domain",
        severity: Severity::Error,
        summary: "a goal mapping names a predicate, type or action the domain lacks",
        run: mapping_domain::check,
    },
    Lint {
        code: noun_type::CODE,
        name: "noun-type-outside-domain",
        severity: Severity::Warning,
        summary: "a noun names a type the domain lacks and no `new_types` entry makes it a runtime type",
        run: noun_type::check,
    },
];

/// Runs every lint over a loaded knowledge base. The result is unsorted;
/// callers sort with [`crate::diag::sort`].
pub fn check(kb: &LoadedKb) -> Vec<Diagnostic> {
    check_on(kb, 0)
}

/// [`check`] with a say in threading: 1 runs every lint on the calling
/// thread; any other number lets a large KB's lints run on one scoped thread
/// each (0 only when the machine has more than one core). The result is the
/// same either way.
pub fn check_on(kb: &LoadedKb, threads: usize) -> Vec<Diagnostic> {
    check_against(kb, None, threads)
}

/// [`check_on`] with the planning domain the KB's goal mappings are
/// checked against (`E0212`).
pub fn check_against<'a>(
    kb: &'a LoadedKb,
    domain: Option<&'a DomainVocabulary>,
    threads: usize,
) -> Vec<Diagnostic> {
    let mut program = Program::new(kb);
    program.domain = domain;
    let cores = crate::threads::cores();
    if threads == 1 || threads == 0 && cores < 2 || program.uses.len() < PARALLEL_MIN_USES {
        return REGISTRY
            .iter()
            .flat_map(|lint| (lint.run)(&program))
            .collect();
    }
    run_in_parallel(&program)
}

/// Below this many predicate uses the lints run on the calling thread: the
/// shipped KB checks in well under a millisecond, a thread costs more.
const PARALLEL_MIN_USES: usize = 50_000;

/// Runs every lint of [`REGISTRY`] on its own scoped thread (the lints only
/// read the shared index) and returns their findings in registry order, as
/// the sequential loop does, so the output does not depend on scheduling.
fn run_in_parallel(program: &Program) -> Vec<Diagnostic> {
    crate::threads::map_in_order(REGISTRY, |lint| (lint.run)(program))
        .into_iter()
        .flatten()
        .collect()
}

/// The lint with code `code`, if any.
pub fn lookup(code: &str) -> Option<&'static Lint> {
    REGISTRY.iter().find(|l| l.code == code)
}

/// Levenshtein distance, for "did you mean …?".
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitute = previous + usize::from(ca != *cb);
            previous = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(previous + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_match_severity() {
        let mut codes: Vec<&str> = REGISTRY.iter().map(|l| l.code).collect();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), REGISTRY.len());
        for lint in REGISTRY {
            let letter = if lint.severity == Severity::Error {
                'E'
            } else {
                'W'
            };
            assert!(lint.code.starts_with(letter), "{lint:?}");
            assert!(lint.code.starts_with(&format!("{letter}02")), "{lint:?}");
        }
    }

    #[test]
    fn edit_distance_counts_edits() {
        assert_eq!(edit_distance("commander", "comander"), 1);
        assert_eq!(edit_distance("robot", "robto"), 2);
        assert_eq!(edit_distance("", "abc"), 3);
    }
}

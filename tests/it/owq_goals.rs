//! Problem goals beyond atoms through `cindy execute`: conjunctions,
//! disjunctions, negations, implications, `exists` with a numeric
//! comparison, a `forall` over medkits that covers each medkit found
//! mid-task, a PDDL3 preference and a timed initial literal
//! (tests/fixtures/owq/goals: `<name>.pddl` runs against `<name>.obs`).
//! The command validates every round's prefix against the task it was made
//! for (a failure prints `; invalid` and exits non-zero); each timeline,
//! with the goals' final statuses, is snapshotted. What stays unsupported
//! (tests/fixtures/owq/goals-unsupported, and a domain with a derived
//! predicate) is diagnosed with E0860 at the file, line and column of the
//! construct.
use crate::common::cases::{Cases, files, stem};
use crate::common::{cindy, execute_usar};

#[test]
fn compound_goals_run_to_valid_timelines() {
    let mut cases = Cases::new();
    cases.each(&files("tests/fixtures/owq/goals", "pddl"), |path| {
        let name = stem(path);
        let pddl = format!("tests/fixtures/owq/goals/{name}.pddl");
        let obs = format!("tests/fixtures/owq/goals/{name}.obs");
        let out = execute_usar(&name, &pddl, &obs);
        assert!(
            out.contains("]: achieved at"),
            "{name}: the compound goal is not achieved\n{out}"
        );
        insta::assert_snapshot!(name, out);
    });
    cases.finish(6);
}

#[test]
fn warm_and_cold_replanning_give_valid_timelines() {
    // The forall fixture replans six times; both ways every prefix
    // validates (the command checks) and every medkit is delivered.
    for cold in [false, true] {
        let mut args = vec![
            "execute",
            "domains/usar/domain.pddl",
            "tests/fixtures/owq/goals/forall-found.pddl",
            "--observations",
            "tests/fixtures/owq/goals/forall-found.obs",
        ];
        if cold {
            args.push("--cold");
        }
        let (code, out, err) = cindy(&args);
        assert_eq!(code, 0, "cold={cold}: {err}\n{out}");
        assert!(!out.contains("; invalid"), "{out}");
        assert!(
            out.contains("(forall (?m - medkit) (has cmdrZ ?m)) [300]: achieved"),
            "{out}"
        );
    }
}

#[test]
fn unsupported_goal_forms_are_diagnosed() {
    let mut cases = Cases::new();
    cases.each(
        &files("tests/fixtures/owq/goals-unsupported", "pddl"),
        |path| unsupported_is_diagnosed(&stem(path)),
    );
    cases.finish(4);
}

/// `name.pddl` of goals-unsupported is refused with E0860 at its place.
fn unsupported_is_diagnosed(name: &str) {
    let pddl = format!("tests/fixtures/owq/goals-unsupported/{name}.pddl");
    let (code, out, err) = cindy(&[
        "execute",
        "domains/usar/domain.pddl",
        &pddl,
        "--observations",
        "tests/fixtures/owq/goals-unsupported/none.obs",
    ]);
    assert_ne!(code, 0, "{name}: accepted\n{out}");
    assert!(
        err.contains("E0860") || out.contains("E0860"),
        "{name}: {err}"
    );
    let at = format!("{name}.pddl:");
    assert!(err.contains(&at), "{name}: no file:line:column\n{err}");
    insta::assert_snapshot!(format!("unsupported-{name}"), format!("{out}{err}"));
}

/// The open-world planner refuses derived predicates at the `(:derived …)`
/// that defines one, and so does the grounder behind `cindy plan`.
#[test]
fn derived_predicates_are_diagnosed_where_written() {
    let (domain, problem) = (
        "tests/fixtures/owq/derived/domain.pddl",
        "tests/fixtures/owq/derived/problem.pddl",
    );
    let obs = "tests/fixtures/owq/goals-unsupported/none.obs";
    let (code, out, err) = cindy(&["execute", domain, problem, "--observations", obs]);
    assert_ne!(code, 0, "accepted\n{out}");
    assert!(
        err.contains("E0860") && err.contains("domain.pddl:6:3"),
        "{err}"
    );
    insta::assert_snapshot!("unsupported-derived-execute", format!("{out}{err}"));
    let (code, out, err) = cindy(&["plan", domain, problem]);
    assert_ne!(code, 0, "planned\n{out}");
    assert!(err.contains("domain.pddl:6:3"), "{err}");
    insta::assert_snapshot!("unsupported-derived-plan", format!("{out}{err}"));
}

//! `cindy check` on PDDL files, run as a process: pairing problems with
//! domains, `--domain`, exit status and output.
use crate::common::cindy;

#[test]
fn usar_domain_and_problems_are_clean() {
    for args in [
        vec!["check", "domains/usar"],
        vec!["check", "domains/usar/domain.pddl"],
        vec![
            "check",
            "domains/usar/problems/s1.pddl",
            "domains/usar/problems/s4.pddl",
        ],
        vec!["check", "--deny", "warnings", "domains/usar"],
    ] {
        let (code, _, stderr) = cindy(&args);
        assert_eq!(code, 0, "cindy {args:?}:\n{stderr}");
        assert!(stderr.is_empty(), "cindy {args:?}:\n{stderr}");
    }
}

#[test]
fn explicit_domain_is_used_for_every_problem() {
    let (code, _, stderr) = cindy(&[
        "check",
        "--domain",
        "tests/fixtures/pddl/bad/_domain.pddl",
        "tests/fixtures/pddl/bad/wrong-domain-name.pddl",
    ]);
    assert_eq!(code, 1);
    insta::assert_snapshot!(stderr);
}

#[test]
fn missing_domain_is_reported() {
    let (code, _, stderr) = cindy(&["check", "tests/fixtures/pddl/bad/wrong-domain-name.pddl"]);
    assert_eq!(code, 1);
    insta::assert_snapshot!(stderr);
}

#[test]
fn json_output() {
    let (code, stdout, _) = cindy(&[
        "check",
        "--format",
        "json",
        "tests/fixtures/pddl/bad/type-cycle.pddl",
    ]);
    assert_eq!(code, 1);
    insta::assert_snapshot!(stdout);
}

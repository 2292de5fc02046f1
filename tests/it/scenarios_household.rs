//! The second domain, domains/household/ (its own PDDL, maps and KB, no
//! Rust of its own), end to end: each scenario's `expect` lines must hold
//! and its transcript must match the stored `.expected`, as `cindy test`
//! checks.

use crate::common::cases::{Cases, files};
use crate::common::scenario::{assert_expected, play_checked};

#[test]
fn every_scenario_meets_its_expectations_and_its_transcript() {
    let mut cases = Cases::new();
    cases.each(&files("domains/household/scenarios", "scenario"), |path| {
        assert_expected(path, &play_checked(path))
    });
    cases.finish(10);
}

#[test]
fn the_household_kb_passes_check_against_its_domain() {
    let (code, stdout, stderr) = crate::common::cindy(&[
        "check",
        "domains/household/kb",
        "--domain",
        "domains/household/domain.pddl",
        "--deny",
        "warnings",
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
}

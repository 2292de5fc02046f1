//! The second domain, domains/household/ (its own PDDL, maps and KB, no
//! Rust of its own), end to end: each scenario's `expect` lines must hold
//! and its transcript must match the stored `.expected`, as `cindy test`
//! checks.

#[test]
fn every_scenario_meets_its_expectations_and_its_transcript() {
    crate::common::play_every_scenario("domains/household/scenarios", 10);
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

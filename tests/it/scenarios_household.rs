//! The second domain, domains/household/ (its own PDDL, maps and KB, no
//! Rust of its own), end to end: each scenario's `expect` lines must hold
//! and its transcript must match the stored `.expected`, as `cindy test`
//! checks.

use cindy::agent::RunConfig;
use cindy::cli::DiskLoader;
use cindy::play;
use cindy::source::Sources;
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains/household/scenarios")
}

fn play_scenario(name: &str) {
    let mut sources = Sources::new();
    let path = dir().join(format!("{name}.scenario"));
    let (prepared, diagnostics) = play::prepare(&path, &DiskLoader, &mut sources);
    let errors: Vec<String> = diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect();
    assert!(errors.is_empty(), "{name}: {errors:?}");
    let prepared = prepared.unwrap_or_else(|| panic!("{name} did not load"));
    let t = play::run(prepared, &RunConfig::default()).0;
    assert!(
        t.outcome.failed_expectations.is_empty(),
        "{name}: {:?}\n{t}",
        t.outcome.failed_expectations
    );
    let expected =
        std::fs::read_to_string(dir().join(format!("{name}.expected"))).unwrap_or_default();
    assert_eq!(
        expected,
        t.to_string(),
        "{name}: run `cindy test --bless` after checking the diff"
    );
}

macro_rules! scenario {
    ($test:ident, $name:expr) => {
        #[test]
        fn $test() {
            play_scenario($name);
        }
    };
}

scenario!(flat_cup, "flat-cup");
scenario!(flat_blue_cup, "flat-blue-cup");
scenario!(flat_second_request, "flat-second-request");
scenario!(flat_sticky_cupboard, "flat-sticky-cupboard");
scenario!(flat_towel_absent, "flat-towel-absent");
scenario!(flat_go_to_kitchen, "flat-go-to-kitchen");
scenario!(flat_wait_continue, "flat-wait-continue");
scenario!(office_kitchenette_blocked, "office-kitchenette-blocked");
scenario!(office_plate, "office-plate");
scenario!(office_towel, "office-towel");
scenario!(office_spoon, "office-spoon");
scenario!(flat_new_goal_mid_task, "flat-new-goal-mid-task");

#[test]
fn every_scenario_of_the_directory_is_played_here() {
    let mut names: Vec<String> = std::fs::read_dir(dir())
        .expect("the scenarios directory")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "scenario"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    names.sort();
    let played = [
        "flat-blue-cup",
        "flat-cup",
        "flat-go-to-kitchen",
        "flat-new-goal-mid-task",
        "flat-second-request",
        "flat-sticky-cupboard",
        "flat-towel-absent",
        "flat-wait-continue",
        "office-kitchenette-blocked",
        "office-plate",
        "office-spoon",
        "office-towel",
    ];
    assert_eq!(names, played);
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

/// Every scenario of both domains: no submitted goal ends neither reached
/// nor said to have failed (skipped for the planner's limits or its cost,
/// failed, unreachable, too late: each is said).
#[test]
fn no_goal_ends_without_a_word_in_any_scenario() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains");
    let mut played = 0;
    for domain in ["usar", "household"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join(domain).join("scenarios"))
            .expect("the scenarios directory")
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "scenario"))
            .collect();
        paths.sort();
        for path in paths {
            let mut sources = Sources::new();
            let (prepared, _) = play::prepare(&path, &DiskLoader, &mut sources);
            let prepared = prepared.unwrap_or_else(|| panic!("{} did not load", path.display()));
            let t = play::run(prepared, &RunConfig::default()).0;
            assert!(
                t.outcome.unreported.is_empty(),
                "{}: {:?}\n{t}",
                path.display(),
                t.outcome.unreported
            );
            played += 1;
        }
    }
    assert!(played > 30, "only {played} scenarios found");
}

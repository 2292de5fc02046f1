//! `cindy execute` on the USAR problems (domains/usar/problems) against the
//! observation files of tests/fixtures/execute: `<problem>--<case>.obs` runs
//! `<problem>.pddl`. Each timeline is snapshotted; the command itself
//! validates every plan prefix and exits non-zero if one is invalid.
use crate::common::cases::{Cases, files, stem};
use crate::common::{cindy, execute_usar};

#[test]
fn every_observation_fixture_runs_to_a_valid_timeline() {
    let mut cases = Cases::new();
    cases.each(&files("tests/fixtures/execute", "obs"), |path| {
        let name = stem(path);
        let problem = name.split("--").next().unwrap_or_default();
        let obs = format!("tests/fixtures/execute/{name}.obs");
        let pddl = format!("domains/usar/problems/{problem}.pddl");
        let out = execute_usar(&name, &pddl, &obs);
        insta::assert_snapshot!(name, out);
    });
    cases.finish(8);
}

#[test]
fn json_timeline_has_events_goals_and_stop() {
    let (code, out, _) = cindy(&[
        "execute",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
        "--observations",
        "tests/fixtures/execute/s1--found.obs",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["stop"]["cause"], "nothing-to-do");
    assert_eq!(v["goals"]["g1"]["status"]["status"], "achieved");
    assert!(v["events"].as_array().unwrap().len() > 5);
}

#[test]
fn malformed_observation_files_are_diagnosed_with_positions() {
    let (code, out, err) = cindy(&[
        "execute",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
        "--observations",
        "tests/fixtures/execute/err/bad.obs",
    ]);
    assert_eq!(code, 1, "{out}");
    insta::assert_snapshot!(err);
}

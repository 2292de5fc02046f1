//! `cindy plan` and `cindy validate` as a user runs them: output, exit
//! codes, and the diagnostic for an invalid plan.
use crate::common::cindy;

use std::path::PathBuf;

const DOMAIN: &str = "domains/usar/domain.pddl";
const PROBLEM: &str = "tests/fixtures/planner/usar/unprofitable.pddl";

#[test]
fn plan_prints_an_ipc_plan_that_validate_accepts() {
    let dir = std::env::temp_dir().join(format!("cindy-plan-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let plan_file: PathBuf = dir.join("plan");
    let plan_path = plan_file.to_string_lossy().to_string();
    let (code, stdout, _) = cindy(&[
        "plan", DOMAIN, PROBLEM, "--nodes", "20000", "--output", &plan_path,
    ]);
    assert_eq!(code, 0);
    let plan_lines: Vec<&str> = stdout.lines().filter(|l| !l.starts_with(';')).collect();
    assert_eq!(
        plan_lines,
        [
            "0.000: (lookfor cindy mk1 room1) [5.000]",
            "5.001: (pickup cindy mk1 room1) [2.000]",
            "7.002: (handover cindy mk1 cmdrX room1) [2.000]"
        ]
    );
    assert!(stdout.contains("; makespan 9.002, cost 9.002, net benefit -9.002"));
    assert!(stdout.contains("; soft goal goal-1 [5] skipped: unprofitable"));
    let (code, stdout, _) = cindy(&["validate", DOMAIN, PROBLEM, &plan_path]);
    assert_eq!(code, 0, "{stdout}");
    assert_eq!(
        stdout,
        "valid: 3 steps, makespan 9.002, cost 9.002, net benefit -9.002, metric -9.002\nsoft goals not reached: goal-1\n"
    );
    // Break the plan: hand over before picking up.
    std::fs::write(
        &plan_file,
        "0.000: (lookfor cindy mk1 room1) [5.000]\n5.001: (handover cindy mk1 cmdrX room1) [2.000]\n",
    )
    .expect("write");
    let (code, _, stderr) = cindy(&["validate", DOMAIN, PROBLEM, &plan_path]);
    assert_eq!(code, 1);
    let stderr = stderr.replace(&plan_path, "PLAN");
    insta::assert_snapshot!("invalid_plan", stderr);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_says_why_a_task_is_unsolvable() {
    let (code, stdout, _) = cindy(&[
        "plan",
        DOMAIN,
        "tests/fixtures/planner/usar/unreachable.pddl",
    ]);
    assert_eq!(code, 1);
    assert!(
        stdout.contains("; unsolvable: goal (has cmdrZ mk1) is unreachable"),
        "{stdout}"
    );
    assert!(stdout.contains("; no plan found: unsolvable"), "{stdout}");
}

#[test]
fn plan_json_has_the_outcome() {
    let (code, stdout, _) = cindy(&[
        "plan", DOMAIN, PROBLEM, "--nodes", "20000", "--format", "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("json");
    assert_eq!(
        v["outcome"]["best"]["plan"]["steps"][0]["name"],
        "lookfor cindy mk1 room1"
    );
    assert_eq!(v["outcome"]["skipped"][0]["reason"], "unprofitable");
}

#[test]
fn validate_reads_bare_sequential_plans() {
    let Some(ipc) = crate::common::ipc_benchmarks("validate_reads_bare_sequential_plans") else {
        return;
    };
    let dir = ipc.join("classical/gripper-1998");
    let plan = std::env::temp_dir().join(format!("cindy-bare-plan-{}", std::process::id()));
    std::fs::write(
        &plan,
        "; cost = 3\n(pick ball1 rooma left)\n(move rooma roomb)\n(drop ball1 roomb left)\n",
    )
    .expect("write");
    let d = dir.join("domain.pddl").to_string_lossy().to_string();
    let p = dir.join("p01.pddl").to_string_lossy().to_string();
    let (code, _, stderr) = cindy(&["validate", &d, &p, &plan.to_string_lossy()]);
    // Valid steps, but p01 wants every ball in roomb: the goal fails.
    assert_eq!(code, 1);
    assert!(
        stderr.contains("not reached at the end of the plan"),
        "{stderr}"
    );
    let _ = std::fs::remove_file(&plan);
}

#[test]
fn plan_warns_that_hard_constraints_are_checked_not_enforced() {
    let domain = "tests/fixtures/pddl/ok/constraints.domain.pddl";
    let problem = "tests/fixtures/pddl/ok/constraints.pddl";
    let dir = std::env::temp_dir().join(format!("cindy-plan-constraints-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let plan_path = dir.join("plan").to_string_lossy().to_string();
    let (code, _, stderr) = cindy(&["plan", domain, problem, "--output", &plan_path]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("[W0901] warning"), "{stderr}");
    // The plan it prints respects every constraint: validate agrees.
    let (code, stdout, _) = cindy(&["validate", domain, problem, &plan_path]);
    assert_eq!(code, 0, "{stdout}");
    let (_, json, stderr) = cindy(&["plan", domain, problem, "--format", "json"]);
    assert!(
        !stderr.contains("W0901"),
        "JSON output has no human warning"
    );
    assert!(json.trim_start().starts_with('{'), "{json}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `cindy plan` polishes its first plan unless `--no-polish`: on
/// elevators p02 the polished plan is shorter and both validate.
#[test]
fn plan_polishes_by_default_and_no_polish_turns_it_off() {
    let Some(ipc) =
        crate::common::ipc_benchmarks("plan_polishes_by_default_and_no_polish_turns_it_off")
    else {
        return;
    };
    let dir = ipc.join("temporal/elevators-2008");
    let (d, p) = (dir.join("domain.pddl"), dir.join("p02.pddl"));
    let (d, p) = (d.to_string_lossy(), p.to_string_lossy());
    let makespan = |extra: &[&str]| {
        let mut args = vec!["plan", &d, &p, "--format", "json"];
        args.extend_from_slice(extra);
        let (code, json, stderr) = cindy(&args);
        assert_eq!(code, 0, "{stderr}");
        let v: serde_json::Value = serde_json::from_str(&json).expect("json");
        v["outcome"]["best"]["value"]["makespan"]
            .as_f64()
            .expect("a makespan")
    };
    let polished = makespan(&[]);
    let first = makespan(&["--no-polish"]);
    assert!(
        polished < first - 1.0,
        "{polished} not shorter than {first}"
    );
}

//! `cindy plan` on USAR problems with `:open` blocks: runtime objects are
//! created, the plan relies on them optimistically, and the output says
//! where execution stops to sense.

use std::process::Command;

#[test]
fn plan_understands_open_blocks() {
    for problem in ["s1", "s2", "s3", "s3-deadline", "s4"] {
        let out = Command::new(env!("CARGO_BIN_EXE_cindy"))
            .args([
                "plan",
                "domains/usar/domain.pddl",
                &format!("domains/usar/problems/{problem}.pddl"),
            ])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{problem}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            text.contains("runtime object medkit!1"),
            "{problem}\n{text}"
        );
        assert!(
            text.contains("; execute up to and including")
                && text.contains("(lookfor cindy medkit!"),
            "{problem}\n{text}"
        );
        insta::assert_snapshot!(format!("plan_{problem}"), text);
    }
}

/// `cindy plan` on the open-world problem S1 with `extra` flags, as JSON.
fn plan_s1_json(extra: &[&str]) -> (i32, serde_json::Value) {
    let mut args = vec![
        "plan",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    let (code, out, err) = crate::common::cindy(&args);
    let json = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}{err}"));
    (code, json)
}

/// The round's search stopped by a limit before it found the medkit: the
/// plan is empty and the OWQG's soft goal is skipped as not found.
fn assert_stopped_early(json: &serde_json::Value, expansions: u64) {
    let outcome = &json["outcome"];
    assert_eq!(
        outcome["best"]["plan"]["steps"],
        serde_json::json!([]),
        "{json}"
    );
    assert_eq!(outcome["skipped"][0]["reason"], "not-found", "{json}");
    let expanded = outcome["stats"]["expanded"].as_u64().unwrap_or(u64::MAX);
    assert!(expanded <= expansions, "{json}");
}

#[test]
fn open_world_plan_honours_the_node_limit() {
    let (_, unlimited) = plan_s1_json(&[]);
    assert_ne!(
        unlimited["outcome"]["best"]["plan"]["steps"],
        serde_json::json!([])
    );
    let (code, json) = plan_s1_json(&["--nodes", "1"]);
    assert_eq!(code, 0, "{json}");
    assert_stopped_early(&json, 1);
}

#[test]
fn open_world_plan_honours_the_memory_limit() {
    let (code, json) = plan_s1_json(&["--memory", "1"]);
    assert_eq!(code, 0, "{json}");
    assert_stopped_early(&json, 0);
}

#[test]
fn open_world_plan_honours_eager_evaluation() {
    let (_, lazy) = plan_s1_json(&[]);
    let (code, eager) = plan_s1_json(&["--eager"]);
    assert_eq!(code, 0, "{eager}");
    let evaluated = |j: &serde_json::Value| j["outcome"]["stats"]["evaluated"].clone();
    // Lazy search evaluates a node when it is expanded, eager when it is
    // generated: the counts differ on any search that branches.
    assert_ne!(evaluated(&lazy), evaluated(&eager), "{lazy}\n{eager}");
}

#[test]
fn open_world_plan_writes_the_output_file() {
    let dir = std::env::temp_dir().join(format!("cindy-owq-output-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s1.plan");
    let path_text = path.to_string_lossy().into_owned();
    let (code, out, err) = crate::common::cindy(&[
        "plan",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
        "--output",
        &path_text,
    ]);
    assert_eq!(code, 0, "{err}");
    let written = std::fs::read_to_string(&path).unwrap();
    let printed: String = out
        .lines()
        .filter(|l| !l.starts_with(';'))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(!written.is_empty());
    assert_eq!(written, printed);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn open_world_plan_refuses_anytime() {
    let (code, out, err) = crate::common::cindy(&[
        "plan",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
        "--anytime",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("error: --anytime:") && err.contains("`:open` blocks"),
        "{err}"
    );
}

#[test]
fn open_world_plan_is_never_polished_and_length_only_plans() {
    let plain = crate::common::cindy(&[
        "plan",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
    ]);
    let unpolished = crate::common::cindy(&[
        "plan",
        "domains/usar/domain.pddl",
        "domains/usar/problems/s1.pddl",
        "--no-polish",
    ]);
    assert_eq!(plain, unpolished);
    let (code, json) = plan_s1_json(&["--length-only"]);
    assert_eq!(code, 0, "{json}");
    assert!(json["outcome"]["best"].is_object(), "{json}");
}

//! `cindy sim` end to end: whole command output snapshotted.
use crate::common::cindy;

#[test]
fn sim_runs_a_plan_and_prints_trace_and_renderings() {
    let (code, stdout, stderr) = cindy(&[
        "sim",
        "domains/usar/maps/s1.map",
        "--plan",
        "domains/usar/maps/s1.plan",
        "--render-every",
        "7.5",
    ]);
    assert_eq!(code, 0, "{stderr}");
    insta::assert_snapshot!(stdout);
}

#[test]
fn sim_prints_json_lines() {
    let (code, stdout, _) = cindy(&[
        "sim",
        "domains/usar/maps/s2-faulted.map",
        "--plan",
        "domains/usar/maps/s2.plan",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    for line in stdout.lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect(line);
        assert!(v["event"].is_string());
    }
    assert!(stdout.contains("\"reason\":\"blocked\""));
}

#[test]
fn sim_reports_bad_maps_and_plans() {
    let (code, _, stderr) = cindy(&[
        "sim",
        "tests/fixtures/maps/err/unknown_location.map",
        "--plan",
        "tests/fixtures/maps/bad.plan",
    ]);
    assert_eq!(code, 1);
    insta::assert_snapshot!(stderr);
    let (code, _, stderr) = cindy(&["sim", "no/such.map"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("cannot read no/such.map"));
}

#[test]
fn sim_warns_about_plan_steps_it_will_reject() {
    let (code, stdout, stderr) = cindy(&[
        "sim",
        "domains/usar/maps/s1.map",
        "--plan",
        "tests/fixtures/maps/rejected.plan",
    ]);
    assert_eq!(code, 0, "warnings do not stop the run");
    assert!(stdout.contains("rejected:"));
    insta::assert_snapshot!(stderr);
}

#[test]
fn sim_writes_an_html_page_of_svg_frames() {
    let path = std::env::temp_dir().join(format!("cindy-sim-{}.html", std::process::id()));
    let path_text = path.to_string_lossy().into_owned();
    let (code, _, stderr) = cindy(&[
        "sim",
        "domains/usar/maps/s3.map",
        "--plan",
        "domains/usar/maps/s3.plan",
        "--render-every",
        "20",
        "--html",
        &path_text,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let page = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(
        page.matches("<svg").count() >= 5,
        "a frame at 0, 20, 40, 60, 80 and the end"
    );
}

#[test]
fn sim_topology_respects_what_the_robot_does_not_know() {
    let (code, stdout, _) = cindy(&[
        "sim",
        "domains/usar/maps/s1.map",
        "--topology",
        "--unknown",
        "endroom",
    ]);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("room1 room2 room3 room4 - room"),
        "{stdout}"
    );
    assert!(!stdout.contains("- endroom"));
    assert!(stdout.contains("room2: the room with the green door"));
}

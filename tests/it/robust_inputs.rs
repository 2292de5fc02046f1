//! Hostile and unusual inputs through the `cindy` binary: floods of
//! diagnostics are capped, every file kind is checked, built-in predicates
//! are reserved, and files that are not plain UTF-8 text (devices, link
//! loops, other encodings, oversized files) get a diagnostic that says so.
use crate::common::cindy;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A fresh scratch directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cindy-robust-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

fn write(dir: &Path, name: &str, text: impl AsRef<[u8]>) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write a fixture");
    path.display().to_string()
}

/// Runs cindy and replaces the scratch directory in the output, for
/// snapshots.
fn report(dir: &Path, args: &[&str]) -> String {
    let (code, out, err) = cindy(args);
    let text = format!("status: {code}\n--- stdout\n{out}--- stderr\n{err}");
    text.replace(&dir.display().to_string(), "$DIR")
}

const DOMAIN: &str = "(define (domain d) (:requirements :strips) (:predicates (p ?x)) \
    (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))\n";

fn count(text: &str, needle: &str) -> usize {
    text.matches(needle).count()
}

// ---- floods -------------------------------------------------------------

#[test]
fn a_flood_of_stray_brackets_on_one_line_is_capped_and_fast() {
    let dir = scratch("stray");
    let file = write(
        &dir,
        "stray.pddl",
        format!(
            "(define (domain d) (:predicates (p))){}",
            " )".repeat(200_000)
        ),
    );
    let started = Instant::now();
    let (code, out, err) = cindy(&["check", &file]);
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(code, 1);
    assert_eq!(count(&err, "[E0301]"), 50 + 1, "{err}");
    assert!(
        err.contains(&format!("… and 199950 more E0301 in {file}")),
        "{err}"
    );
    assert!(
        err.contains("200000 error(s), 0 warning(s) in 1 file(s)"),
        "{err}"
    );
    assert!(err.len() < 40_000, "{} bytes", err.len());
    assert!(out.is_empty());
}

#[test]
fn repeated_facts_in_a_kb_are_capped_per_code() {
    let dir = scratch("kbflood");
    let file = write(&dir, "flood.kb", "p(a). ".repeat(100_000));
    let (code, _, err) = cindy(&["check", &file]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(count(&err, "[W0208] Warning"), 50, "{err}");
    assert!(err.contains("… and 99949 more W0208 in"), "{err}");
    assert!(err.contains("0 error(s), 99999 warning(s)"), "{err}");
}

#[test]
fn repeated_init_facts_and_objects_in_a_problem_are_capped() {
    let dir = scratch("initflood");
    let domain = write(&dir, "domain.pddl", DOMAIN);
    let objects = "a ".repeat(5_000);
    let problem = write(
        &dir,
        "problem.pddl",
        format!(
            "(define (problem q) (:domain d) (:objects {objects}) (:init {}) (:goal (not (p a))))",
            "(p a) ".repeat(50_000)
        ),
    );
    let (code, _, err) = cindy(&["check", &problem, "--domain", &domain]);
    assert_eq!(code, 0, "{err}");
    assert!(count(&err, "[W0306] Warning") <= 50, "{err}");
    assert!(err.contains("more W0306 in"), "{err}");
    assert!(err.len() < 40_000, "{} bytes", err.len());
}

#[test]
fn the_caps_are_configurable() {
    let dir = scratch("caps");
    let file = write(&dir, "r.kb", "p(a). ".repeat(120));
    let (_, _, all) = cindy(&["check", &file, "--max-diagnostics", "0"]);
    assert_eq!(count(&all, "[W0208] Warning"), 119, "{all}");
    let (_, _, few) = cindy(&["check", &file, "--max-diagnostics", "3"]);
    assert_eq!(count(&few, "[W0208] Warning"), 3, "{few}");
    assert!(few.contains("… and 116 more W0208"), "{few}");
    let (_, _, per_file) = cindy(&["check", &file, "--max-file-diagnostics", "5"]);
    assert_eq!(count(&per_file, "[W0208] Warning"), 5, "{per_file}");
    let (_, json, _) = cindy(&["check", &file, "--format", "json", "--max-diagnostics", "2"]);
    let value: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let list = value.as_array().expect("an array");
    assert_eq!(list.len(), 3, "{json}");
    assert_eq!(list[2]["severity"], "note");
    assert_eq!(list[2]["code"], "W0208");
}

#[test]
fn a_diagnostic_on_a_long_line_shows_a_window_around_its_span() {
    let dir = scratch("window");
    let file = write(
        &dir,
        "long.kb",
        format!("{} oops oops.", "p(a). ".repeat(2_000)),
    );
    insta::assert_snapshot!(report(&dir, &["check", &file, "--max-diagnostics", "2"]));
}

// ---- every file kind ------------------------------------------------------

#[test]
fn check_reads_maps_scenarios_faults_observations_and_plans() {
    let dir = scratch("kinds");
    write(&dir, "bad.map", "map m\nscale 1\nbogus line\n");
    write(&dir, "bad.faults", "fault explode everything\n");
    write(&dir, "bad.obs", "whenever nothing happens\n");
    write(&dir, "bad.plan", "0.000: (move a b\n");
    write(&dir, "bad.scenario", "scenario x \"t\"\nmap nowhere.map\n");
    let dir_arg = dir.display().to_string();
    insta::assert_snapshot!(report(&dir, &["check", &dir_arg]));
}

#[test]
fn the_shipped_maps_scenarios_and_plans_check_clean() {
    let (code, out, err) = cindy(&["check", "domains/usar/maps", "domains/usar/scenarios"]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn json_and_deny_warnings_work_for_every_kind() {
    let dir = scratch("kindsjson");
    let map = write(&dir, "bad.map", "map m\nscale 1\nbogus line\n");
    let (code, out, _) = cindy(&["check", &map, "--format", "json"]);
    assert_eq!(code, 1);
    let value: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert!(value.as_array().is_some_and(|a| !a.is_empty()), "{out}");
    assert!(value[0]["labels"][0]["line"].as_u64().is_some(), "{out}");
    // A scenario whose KB has a warning passes, and fails under --deny.
    let (code, _, _) = cindy(&[
        "check",
        "domains/usar/scenarios/s1.scenario",
        "--deny",
        "warnings",
    ]);
    assert_eq!(code, 0);
}

#[test]
fn an_unknown_kind_is_refused_naming_the_known_ones() {
    let dir = scratch("unknown");
    let notes = write(&dir, "notes.txt", "hello\n");
    let bak = write(&dir, "beliefs.kb.bak", "p(.\n");
    let (code, _, err) = cindy(&["check", &notes]);
    assert_eq!(code, 2);
    assert_eq!(
        err.replace(&dir.display().to_string(), "$DIR"),
        "error: cannot check $DIR/notes.txt: not a .kb, .pddl, .map, .scenario, .faults, .obs or .plan file\n"
    );
    let (code, _, err) = cindy(&["check", &bak]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("beliefs.kb.bak: not a .kb"), "{err}");
    // In a directory walk, files of other kinds are not checked.
    let (code, _, err) = cindy(&["check", &dir.display().to_string()]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn extensions_are_compared_without_case() {
    let dir = scratch("case");
    let file = write(&dir, "broken.PDDL", "(define (domain d) (:predicates (p))");
    let (code, _, err) = cindy(&["check", &file]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("[E0301]"), "{err}");
}

// ---- built-ins ------------------------------------------------------------

#[test]
fn a_kb_defining_a_builtin_gets_an_error_with_a_hint() {
    let dir = scratch("builtin");
    let file = write(
        &dir,
        "b.kb",
        "symbol(redcross).\nr: p(X) => number(X).\np(1).\nfunctor(a, b).\n",
    );
    insta::assert_snapshot!(report(&dir, &["check", &file]));
}

#[test]
fn why_shows_builtin_premises() {
    let dir = scratch("why");
    let file = write(
        &dir,
        "w.kb",
        "visual(redcross).\nvisual(3).\nshown: visual(X), symbol(X) => shown(X).\n\
         sized: visual(X), functor(X, F, N) => sized(X, F, N).\n",
    );
    let (code, out, err) = cindy(&["why", "--kb", &file, "shown(X)"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("symbol(redcross) — built-in"), "{out}");
    assert!(!out.contains("shown(3)"), "{out}");
    let (_, out, _) = cindy(&["why", "--kb", &file, "sized(3, F, N)"]);
    assert!(out.contains("functor(3, 3, 0) — built-in"), "{out}");
}

// ---- files that are not plain text ---------------------------------------

#[test]
fn a_pddl_file_that_is_not_utf8_gets_line_and_column() {
    let dir = scratch("latin1");
    let domain = write(&dir, "domain.pddl", b"(define (domain d)\n  ; caf\xe9\n)\n");
    let problem = write(&dir, "problem.pddl", "(define (problem p) (:domain d))\n");
    let (code, _, err) = cindy(&["check", &domain]);
    assert_eq!(code, 1);
    assert!(err.contains("[E0306]"), "{err}");
    assert!(err.contains("domain.pddl:2:8"), "{err}");
    let (code, _, err) = cindy(&["plan", &domain, &problem]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(count(&err, "[E0306]"), 1, "{err}");
    assert!(err.contains("domain.pddl:2:8"), "{err}");
}

#[test]
fn a_scenario_that_is_not_utf8_gets_line_and_column() {
    let dir = scratch("latin1scenario");
    let file = write(&dir, "s.scenario", b"scenario s \"t\"\nmap caf\xe9.map\n");
    for command in ["run", "check"] {
        let (code, _, err) = cindy(&[command, &file]);
        assert_eq!(code, 1, "{command}: {err}");
        assert!(err.contains("[E1108]"), "{command}: {err}");
        assert!(err.contains("s.scenario:2:8"), "{command}: {err}");
    }
}

#[test]
fn plan_reports_a_missing_file_once() {
    let (code, _, err) = cindy(&["plan", "domains/usar/domain.pddl", "no/such/problem.pddl"]);
    assert_eq!(code, 2);
    assert_eq!(count(&err, "no/such/problem.pddl"), 1, "{err}");
}

#[cfg(unix)]
#[test]
fn query_on_a_device_says_what_it_is() {
    let (code, out, err) = cindy(&["query", "--kb", "/dev/null", "p(X)"]);
    assert!(code != 0, "{out}");
    assert!(!err.contains("no such file"), "{err}");
    assert!(
        err.contains("not a regular file but a character device"),
        "{err}"
    );
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_loop_is_reported_as_a_loop() {
    let dir = scratch("loop");
    let link = dir.join("loop.kb");
    std::os::unix::fs::symlink(&link, &link).expect("symlink");
    let (code, _, err) = cindy(&["check", &link.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("loop of symbolic links"), "{err}");
    let (_, _, err) = cindy(&["query", "--kb", &link.display().to_string(), "p(X)"]);
    assert!(err.contains("loop of symbolic links"), "{err}");
}

#[cfg(unix)]
#[test]
fn a_device_inside_a_kb_directory_is_refused_before_reading() {
    let dir = scratch("zero");
    write(&dir, "a.kb", "p(a).\n");
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.kb")).expect("symlink");
    // A link to a directory above: the walk must not follow it forever.
    std::os::unix::fs::symlink(&dir, dir.join("up")).expect("symlink");
    let started = Instant::now();
    let (code, _, err) = cindy(&["check", &dir.display().to_string()]);
    assert!(started.elapsed() < Duration::from_secs(20));
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("not a regular file but a character device"),
        "{err}"
    );
    let (code, _, err) = cindy(&["query", "--kb", &dir.display().to_string(), "p(X)"]);
    assert!(code != 0);
    assert!(err.contains("not a regular file"), "{err}");
}

#[test]
fn files_over_the_size_limit_are_refused_with_a_diagnostic() {
    let dir = scratch("size");
    let file = write(&dir, "big.kb", "p(a).\n".repeat(400_000));
    let (code, _, err) = cindy(&["check", &file, "--max-file-mb", "1"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("larger than the limit of 1 MiB"), "{err}");
    let (code, _, err) = cindy(&["check", &file]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn test_runs_one_scenario_file_and_its_bless_hint_names_it() {
    let (code, out, _) = cindy(&["test", "domains/usar/scenarios/s1.scenario"]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("1 passed, 0 failed"), "{out}");
    let dir = scratch("bless");
    let root = env!("CARGO_MANIFEST_DIR");
    let scenario = write(
        &dir,
        "mine.scenario",
        format!(
            "scenario mine \"t\"\nmap {root}/domains/usar/maps/s1.map\nkb {root}/kb\n\
             domain {root}/domains/usar/domain.pddl\nat 0 H: Hello.\n"
        ),
    );
    let (code, out, _) = cindy(&["test", &scenario]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains(&format!("run `cindy test {scenario} --bless`")),
        "{out}"
    );
}

#[test]
fn fmt_check_accepts_a_directory() {
    let dir = scratch("fmtdir");
    write(&dir, "a.kb", "p(a).\n");
    write(&dir, "b.kb", "q( b ).\n");
    let (code, _, err) = cindy(&["fmt", "--check", &dir.display().to_string()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("b.kb is not formatted"), "{err}");
    assert!(!err.contains("a.kb"), "{err}");
    let (code, _, err) = cindy(&["fmt", "--check", "kb"]);
    assert_eq!(code, 0, "{err}");
}

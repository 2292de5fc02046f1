//! Data-driven PDDL fixtures, walked by one helper.
//!
//! `tests/fixtures/pddl/bad/NAME.pddl`: each must give at least one
//! diagnostic; the snapshot holds the input and the rendered diagnostics
//! (colour off). A problem is checked against `NAME.domain.pddl` when it
//! exists, else against the folder's `_domain.pddl` (whose own warnings are
//! left out of the snapshot).
//! `tests/fixtures/pddl/ok/NAME.pddl`: each must load without errors; the
//! snapshot holds the task dump (and any warnings). Problems there without
//! their own domain are checked against `domains/usar/domain.pddl`.

use cindy::diag::{Diagnostic, render, to_json};
use cindy::pddl::Task;
use cindy::source::Sources;
use cindy::syntax::pddl::{ParseLimits, ast::PddlFile, parse};
use std::path::{Path, PathBuf};

fn fixture_dir(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/pddl")
        .join(kind)
}

/// The fixtures of `kind`, without the helper domains.
fn fixtures(kind: &str) -> Vec<PathBuf> {
    crate::common::cases::files(fixture_dir(kind), "pddl")
        .into_iter()
        .filter(|p| is_fixture(p))
        .collect()
}

/// Whether `path` is a fixture, not a helper domain (`_domain.pddl`,
/// `NAME.domain.pddl`).
fn is_fixture(path: &Path) -> bool {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    name.ends_with(".pddl") && !name.starts_with('_') && !name.ends_with(".domain.pddl")
}

/// Loads a fixture (with its domain if it is a problem).
fn check(kind: &str, path: &Path) -> (Sources, Option<Task>, Vec<Diagnostic>) {
    let mut sources = Sources::new();
    let name = format!("{kind}/{}", path.file_name().unwrap().to_string_lossy());
    let text = std::fs::read_to_string(path).unwrap();
    let id = sources.add(name, text.clone());
    let (file, _) = parse(&text, id, &ParseLimits::default());
    if let Some(PddlFile::Problem(_)) = file {
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let own = path.with_file_name(format!("{stem}.domain.pddl"));
        let shared = path.with_file_name("_domain.pddl");
        let usar = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/usar/domain.pddl");
        let domain = [own, shared]
            .into_iter()
            .find(|p| p.exists())
            .unwrap_or(usar);
        let dtext = std::fs::read_to_string(&domain).unwrap();
        let dname = match domain.strip_prefix(env!("CARGO_MANIFEST_DIR")) {
            Ok(rel) if rel.starts_with("domains") => rel.display().to_string(),
            _ => format!("{kind}/{}", domain.file_name().unwrap().to_string_lossy()),
        };
        let did = sources.add(dname, dtext.clone());
        let (task, mut diags) = cindy::pddl::load(&dtext, did, &text, id);
        // Warnings about the shared helper domain are not the fixture's point.
        if domain.file_name().is_some_and(|n| n == "_domain.pddl") {
            diags.retain(|d| d.is_error() || d.primary_span().is_none_or(|s| s.source != did));
        }
        (sources, task, diags)
    } else {
        let (task, diags) = cindy::pddl::load_domain(&text, id);
        (sources, task, diags)
    }
}

fn snapshot(kind: &str, path: &Path, body: &str) {
    let name = path.file_stem().unwrap().to_string_lossy().to_string();
    let input = std::fs::read_to_string(path).unwrap();
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(format!("snapshots/pddl_{kind}"));
    settings.set_prepend_module_to_snapshot(false);
    settings.set_input_file(path);
    settings
        .bind(|| insta::assert_snapshot!(name, format!("--- input\n{input}\n--- output\n{body}")));
}

#[test]
fn bad_fixtures_report_their_mistakes() {
    let files = fixtures("bad");
    assert!(files.len() >= 20, "only {} bad fixtures", files.len());
    // Each fixture is its own case: failures are collected, the walk goes on.
    let mut failures = Vec::new();
    crate::common::cases::each_fixture(fixtures("bad"), |path| {
        if !is_fixture(path) {
            return;
        }
        let (sources, _, diagnostics) = check("bad", path);
        if diagnostics.is_empty() {
            failures.push(format!("{} gives no diagnostic", path.display()));
        }
        snapshot("bad", path, &render(&diagnostics, &sources, false));
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn ok_fixtures_load_cleanly() {
    assert!(!fixtures("ok").is_empty(), "no ok fixtures");
    let mut failures = Vec::new();
    crate::common::cases::each_fixture(fixtures("ok"), |path| {
        if !is_fixture(path) {
            return;
        }
        let (sources, task, diagnostics) = check("ok", path);
        let errors: Vec<Diagnostic> = diagnostics
            .iter()
            .filter(|d| d.is_error())
            .cloned()
            .collect();
        let Some(task) = task.filter(|_| errors.is_empty()) else {
            let why = render(&errors, &sources, false);
            failures.push(format!("{}: {why}", path.display()));
            return;
        };
        snapshot(
            "ok",
            path,
            &format!("{task}{}", render(&diagnostics, &sources, false)),
        );
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn diagnostics_as_json() {
    let path = fixture_dir("bad").join("open-bad-closure.pddl");
    let (sources, _, diagnostics) = check("bad", &path);
    insta::assert_json_snapshot!(to_json(&diagnostics, &sources));
}

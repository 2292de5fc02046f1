//! Authoring mistakes: every entry of `tests/fixtures/kb/bad/` is checked by
//! the real `cindy check` binary, and its source with the rendered output is
//! snapshotted. `expected.txt` names the code each fixture must produce, so
//! a fixture that stops finding its mistake fails even if someone accepts
//! the snapshot. Everything in `tests/fixtures/kb/ok/` must check clean.
use crate::common::cindy_in;

use std::path::{Path, PathBuf};

fn fixtures(dir: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/kb")
        .join(dir)
}

/// Every file of a fixture (a file, or a directory's files), with its text.
fn fixture_sources(path: &Path, base: &Path) -> String {
    let mut files = Vec::new();
    collect(path, &mut files);
    files.sort();
    let mut out = String::new();
    for file in files {
        let name = file
            .strip_prefix(base)
            .unwrap_or(&file)
            .display()
            .to_string();
        let bytes = std::fs::read(&file).expect("read fixture");
        out.push_str(&format!(
            "── {name} ──\n{}",
            String::from_utf8_lossy(&bytes)
        ));
        if !out.ends_with('\n') {
            out.push_str("⏎ (no newline at end of file)\n");
        }
    }
    out
}

fn collect(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).expect("read dir").flatten() {
            collect(&entry.path(), out);
        }
    } else {
        out.push(path.to_path_buf());
    }
}

/// `name code...` lines of `expected.txt`.
fn expectations() -> Vec<(String, Vec<String>)> {
    let text = std::fs::read_to_string(fixtures("bad").join("expected.txt")).expect("expected.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut words = l.split_whitespace().map(String::from);
            let name = words.next().unwrap_or_default();
            (name, words.collect())
        })
        .collect()
}

#[test]
fn every_bad_fixture_is_diagnosed() {
    let dir = fixtures("bad");
    let expected = expectations();
    let mut entries: Vec<String> = std::fs::read_dir(&dir)
        .expect("bad fixtures")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "expected.txt")
        .collect();
    entries.sort();
    assert!(entries.len() >= 30, "only {} fixtures", entries.len());
    let listed: Vec<&str> = expected.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        entries, listed,
        "expected.txt must list every fixture, sorted"
    );
    // Each fixture is its own case: a failure is collected and the walk
    // goes on, so one broken fixture does not hide the others.
    let mut failures = Vec::new();
    crate::common::cases::each_fixture(
        crate::common::cases::files("tests/fixtures/kb/bad", "*"),
        |path| {
            let name = path
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            // Only the fixtures expected.txt lists (checked above to be every
            // one): not expected.txt itself, nor what other tests create here.
            let Some((_, codes)) = expected.iter().find(|(n, _)| *n == name) else {
                return;
            };
            let (status, _, stderr) = cindy_in(&dir, &["check", &name]);
            for code in codes {
                if !stderr.contains(&format!("[{code}]")) {
                    failures.push(format!("{name}: no {code} in\n{stderr}"));
                }
            }
            let wants_error = codes.iter().any(|c| c.starts_with('E'));
            if status != if wants_error { 1 } else { 0 } {
                failures.push(format!("{name}: exit status {status}\n{stderr}"));
            }
            let snapshot = format!(
                "{}── $ cindy check {name} (exit {status}) ──\n{stderr}",
                fixture_sources(&dir.join(&name), &dir)
            );
            // The snapshot keeps its name: no `@file` suffix from the glob.
            let mut settings = insta::Settings::clone_current();
            settings.remove_snapshot_suffix();
            settings.bind(|| insta::assert_snapshot!(name.trim_end_matches(".kb"), snapshot));
        },
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn json_output_has_positions() {
    let dir = fixtures("bad");
    let (status, stdout, _) = cindy_in(
        &dir,
        &["check", "--format", "json", "misspelt_predicate.kb"],
    );
    assert_eq!(status, 0);
    let value: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    insta::assert_json_snapshot!("misspelt_predicate_json", value);
}

#[test]
fn warnings_fail_under_deny_warnings() {
    let dir = fixtures("bad");
    let (status, _, _) = cindy_in(&dir, &["check", "--deny", "warnings", "singleton_typo.kb"]);
    assert_eq!(status, 1);
}

#[test]
fn good_fixtures_and_the_shipped_kb_check_clean() {
    let (status, stdout, stderr) = cindy_in(&fixtures("ok"), &["check", "."]);
    assert_eq!((stdout.as_str(), stderr.as_str(), status), ("", "", 0));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (status, stdout, stderr) = cindy_in(root, &["check", "kb"]);
    assert_eq!((stdout.as_str(), stderr.as_str(), status), ("", "", 0));
}

#[test]
fn a_missing_path_is_a_usage_error() {
    let (status, _, stderr) = cindy_in(&fixtures("bad"), &["check", "no-such-file.kb"]);
    assert_eq!(status, 2, "{stderr}");
}

#[test]
fn fmt_prints_checks_and_writes() {
    let ok = fixtures("ok");
    let (status, stdout, stderr) = cindy_in(&ok, &["fmt", "everything.kb"]);
    assert_eq!(status, 0, "{stderr}");
    let original = std::fs::read_to_string(ok.join("everything.kb")).expect("read");
    assert_eq!(stdout, original, "the good fixture is canonical");
    let (status, _, stderr) =
        cindy_in(&ok, &["fmt", "--check", "everything.kb", "parts/people.kb"]);
    assert_eq!((status, stderr.as_str()), (0, ""));

    let dir = std::env::temp_dir().join(format!("cindy-fmt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(
        dir.join("messy.kb"),
        "rank :commander( A ),crewman(B)=>outranks(A,B) .\n",
    )
    .expect("write");
    let (status, _, _) = cindy_in(&dir, &["fmt", "--check", "messy.kb"]);
    assert_eq!(status, 1);
    let (status, _, stderr) = cindy_in(&dir, &["fmt", "--write", "messy.kb"]);
    assert_eq!(status, 0, "{stderr}");
    let written = std::fs::read_to_string(dir.join("messy.kb")).expect("read");
    assert_eq!(
        written,
        "rank: commander(A), crewman(B) => outranks(A, B).\n"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fmt_refuses_files_with_syntax_errors() {
    let (status, stdout, stderr) = cindy_in(&fixtures("bad"), &["fmt", "missing_dot.kb"]);
    assert_eq!(status, 1);
    assert_eq!(stdout, "");
    assert!(stderr.contains("[E0101]"), "{stderr}");
}

/// A symbolic link inside the KB that points outside it is refused at the
/// include, on the real file system. The tree is made at test time (a fresh
/// clone has no links to trust), in a directory of its own.
#[cfg(unix)]
#[test]
fn an_include_through_a_link_out_of_the_kb_is_refused() {
    let base = std::env::temp_dir().join(format!("cindy-kb-link-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(base.join("kb/parts")).expect("make kb");
    std::fs::create_dir_all(base.join("elsewhere")).expect("make elsewhere");
    std::fs::write(
        base.join("kb/main.kb"),
        "include \"parts/people.kb\".\ncommander(cmdrX).\n",
    )
    .expect("write main");
    std::fs::write(base.join("elsewhere/secret.kb"), "crewman(self).\n").expect("write secret");
    std::os::unix::fs::symlink("../../elsewhere/secret.kb", base.join("kb/parts/people.kb"))
        .expect("make link");
    // A link that stays inside the KB is followed as usual.
    std::fs::write(base.join("kb/inner.kb"), "crewman(self).\n").expect("write inner");

    let (status, _, stderr) = cindy_in(&base, &["check", "kb/main.kb"]);
    let real = std::fs::canonicalize(base.join("elsewhere/secret.kb")).expect("real path");
    let shown = stderr.replace(&real.display().to_string(), "<elsewhere>/secret.kb");
    assert_eq!(status, 1, "{stderr}");
    insta::assert_snapshot!("include_through_link", shown);

    std::fs::remove_file(base.join("kb/parts/people.kb")).expect("remove link");
    std::os::unix::fs::symlink("../inner.kb", base.join("kb/parts/people.kb"))
        .expect("make inner link");
    let (status, _, stderr) = cindy_in(&base, &["check", "kb/main.kb"]);
    assert_eq!((status, stderr.as_str()), (0, ""));
    let _ = std::fs::remove_dir_all(&base);
}

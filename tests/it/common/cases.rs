//! One test case per fixture inside one `#[test]`: [`Cases::each`] runs a
//! case for every fixture of a folder, so that a failing fixture (a
//! snapshot that differs or a plain assertion) is reported by name after
//! every other fixture has run, instead of hiding the rest.
//!
//! The walk is ours rather than `insta::glob!`'s: that macro keeps its
//! failure count in one process-wide stack, so two tests walking fixtures
//! at once (the test threads) count each other's failures. Here a case's
//! snapshot assertion panics as any other and is caught for its fixture.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// The fixtures run so far and those that failed.
#[derive(Default)]
pub struct Cases {
    ran: usize,
    failed: Vec<String>,
}

impl Cases {
    /// A walk with no case run yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Runs `case` for each of `fixtures`, in order.
    pub fn each(&mut self, fixtures: &[PathBuf], mut case: impl FnMut(&Path)) {
        for path in fixtures {
            self.run(path, || case(path));
        }
    }

    /// Runs `case` for the fixture at `path`, keeping a panic to report in
    /// [`Self::finish`].
    pub fn run(&mut self, path: &Path, case: impl FnOnce()) {
        self.ran += 1;
        if catch_unwind(AssertUnwindSafe(case)).is_err() {
            self.failed.push(shown(path));
        }
    }

    /// Fails when fewer than `at_least` fixtures ran (a moved folder must
    /// not pass as an empty walk) or when any case failed, naming each.
    pub fn finish(self, at_least: usize) {
        assert!(
            self.ran >= at_least,
            "only {} fixtures ran, expected at least {at_least}",
            self.ran
        );
        assert!(
            self.failed.is_empty(),
            "{} of {} fixtures failed (each failure is printed above):\n{}",
            self.failed.len(),
            self.ran,
            self.failed.join("\n")
        );
    }
}

/// `path` relative to the crate root when it is inside it.
fn shown(path: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    path.strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// The files directly in `dir` (relative to the crate root, or absolute)
/// whose extension is `ext` (any file for `*`), sorted; a missing folder
/// fails the test.
pub fn files(dir: impl AsRef<Path>, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    walk(&root_join(dir.as_ref()), ext, false, &mut out);
    out.sort();
    out
}

/// The files at any depth under `dir` whose extension is `ext`, sorted.
pub fn files_deep(dir: impl AsRef<Path>, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    walk(&root_join(dir.as_ref()), ext, true, &mut out);
    out.sort();
    out
}

fn root_join(dir: &Path) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(dir)
}

fn walk(dir: &Path, ext: &str, deep: bool, out: &mut Vec<PathBuf>) {
    let entries =
        std::fs::read_dir(dir).unwrap_or_else(|e| panic!("fixture folder {}: {e}", shown(dir)));
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            if deep {
                walk(&path, ext, deep, out);
            }
        } else if ext == "*" || path.extension().is_some_and(|e| e == ext) {
            out.push(path);
        }
    }
}

/// The file name of `path` without its extension.
pub fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Runs `case` for each of `fixtures` and fails afterwards, naming every
/// fixture whose case failed.
pub fn each_fixture(fixtures: Vec<PathBuf>, case: impl FnMut(&Path)) {
    let mut cases = Cases::new();
    cases.each(&fixtures, case);
    cases.finish(0);
}

/// The walk runs every case and names each that failed.
#[test]
fn every_failing_case_is_named_after_all_ran() {
    let fixtures: Vec<PathBuf> = ["a", "b", "c", "d"].map(PathBuf::from).into();
    let mut ran = Vec::new();
    let mut cases = Cases::new();
    cases.each(&fixtures, |path| {
        ran.push(path.display().to_string());
        match path.to_str() {
            Some("b") => panic!("b fails"),
            Some("c") => assert_eq!(1 + 1, 3, "c fails"),
            _ => {}
        }
    });
    assert_eq!(ran, ["a", "b", "c", "d"]);
    let failed = catch_unwind(AssertUnwindSafe(|| cases.finish(4)))
        .expect_err("two cases failed")
        .downcast::<String>()
        .map(|m| *m)
        .unwrap_or_default();
    assert!(failed.contains("2 of 4 fixtures failed"), "{failed}");
    assert!(failed.ends_with("\nb\nc"), "{failed}");
}

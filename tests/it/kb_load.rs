//! Include resolution through `FileLoader`: relative paths, the KB root,
//! cycles, missing files, directories and depth.

use cindy::diag::{Diagnostic, render};
use cindy::source::{FileLoader, LoadError, MemoryLoader, Sources};
use cindy::syntax::kb::{LoadOptions, LoadedKb, load};
use std::path::{Path, PathBuf};

/// A memory loader that also knows directories.
struct Tree {
    files: MemoryLoader,
    dirs: Vec<PathBuf>,
}

impl FileLoader for Tree {
    fn load(&self, path: &Path) -> Result<String, LoadError> {
        if self.dirs.iter().any(|d| d == path) {
            return Err(LoadError::IsDirectory);
        }
        self.files.load(path)
    }
}

fn tree(files: &[(&str, &str)]) -> Tree {
    let mut loader = MemoryLoader::default();
    for (path, text) in files {
        loader.files.insert(PathBuf::from(path), text.to_string());
    }
    Tree {
        files: loader,
        dirs: vec![PathBuf::from("kb/sub")],
    }
}

fn run(files: &[(&str, &str)], entries: &[&str]) -> (LoadedKb, Vec<Diagnostic>, String) {
    let loader = tree(files);
    let mut sources = Sources::new();
    let entries: Vec<PathBuf> = entries.iter().map(PathBuf::from).collect();
    let (kb, diags) = load(
        &entries,
        &loader,
        &mut sources,
        &LoadOptions::with_root("kb"),
    );
    let text = render(&diags, &sources, false);
    (kb, diags, text)
}

fn codes(diags: &[Diagnostic]) -> Vec<&str> {
    diags.iter().map(|d| d.code).collect()
}

#[test]
fn includes_resolve_relative_to_the_including_file() {
    let (kb, diags, _) = run(
        &[
            ("kb/main.kb", "include \"sub/a.kb\".\nx."),
            ("kb/sub/a.kb", "include \"b.kb\".\na."),
            ("kb/sub/b.kb", "b."),
        ],
        &["kb/main.kb"],
    );
    assert!(diags.is_empty(), "{diags:?}");
    let paths: Vec<_> = kb
        .files
        .iter()
        .map(|f| f.path.display().to_string())
        .collect();
    assert_eq!(paths, ["kb/main.kb", "kb/sub/a.kb", "kb/sub/b.kb"]);
    assert_eq!(kb.items().count(), 5);
}

#[test]
fn a_file_included_twice_is_loaded_once() {
    let (kb, diags, _) = run(
        &[
            ("kb/a.kb", "include \"c.kb\".\na."),
            ("kb/b.kb", "include \"./c.kb\".\nb."),
            ("kb/c.kb", "c."),
        ],
        &["kb/a.kb", "kb/b.kb", "kb/c.kb"],
    );
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(kb.files.len(), 3);
}

#[test]
fn self_include_is_a_cycle() {
    let (_, diags, text) = run(&[("kb/a.kb", "include \"a.kb\".\n")], &["kb/a.kb"]);
    assert_eq!(codes(&diags), ["E0112"], "{text}");
    assert!(text.contains("includes itself"), "{text}");
    assert!(text.contains("kb/a.kb:1:9"), "{text}");
}

#[test]
fn a_longer_cycle_shows_the_chain() {
    let (_, diags, text) = run(
        &[
            ("kb/a.kb", "include \"b.kb\".\n"),
            ("kb/b.kb", "include \"c.kb\".\n"),
            ("kb/c.kb", "include \"a.kb\".\n"),
        ],
        &["kb/a.kb"],
    );
    assert_eq!(codes(&diags), ["E0112"], "{text}");
    assert!(
        text.contains("kb/a.kb → kb/b.kb → kb/c.kb → kb/a.kb"),
        "{text}"
    );
}

#[test]
fn missing_directory_and_outside_root_are_diagnosed_at_the_include() {
    let (kb, diags, text) = run(
        &[(
            "kb/a.kb",
            "include \"nope.kb\".\ninclude \"sub\".\ninclude \"../secret.kb\".\ninclude \"/etc/passwd\".\na.",
        )],
        &["kb/a.kb"],
    );
    assert_eq!(
        codes(&diags),
        ["E0111", "E0114", "E0113", "E0113"],
        "{text}"
    );
    assert!(text.contains("kb/a.kb:2:9"), "{text}");
    assert_eq!(kb.files.len(), 1);
}

#[test]
fn a_missing_entry_is_reported_without_a_position() {
    let (_, diags, text) = run(&[], &["kb/none.kb"]);
    assert_eq!(codes(&diags), ["E0111"], "{text}");
    assert!(diags[0].primary_span().is_none());
}

#[test]
fn include_chains_have_a_depth_limit() {
    let mut files: Vec<(String, String)> = (0..40)
        .map(|i| {
            (
                format!("kb/f{i}.kb"),
                format!("include \"f{}.kb\".\nx{i}.", i + 1),
            )
        })
        .collect();
    files.push(("kb/f40.kb".into(), "end.".into()));
    let refs: Vec<(&str, &str)> = files
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let (kb, diags, text) = run(&refs, &["kb/f0.kb"]);
    assert_eq!(codes(&diags), ["E0115"], "{text}");
    assert_eq!(kb.files.len(), 32);
}

/// A KB large enough that parsing and linting use threads (≥ 256 runs of
/// items, ≥ 50,000 predicate uses), with a syntax error, an unknown
/// predicate, a singleton and an arity clash scattered through it.
fn large_kb_with_mistakes() -> String {
    let mut text = String::new();
    for i in 0..20_000 {
        match i % 4_999 {
            1_234 => text.push_str(&format!("broken{i}(a, => q(a).\n")),
            2_345 => text.push_str(&format!("r{i}: p{}(X, Y), nowhere(X) => q(X).\n", i % 50)),
            3_456 => text.push_str(&format!("r{i}: p{}(X, Lonely) => q(X, X, X).\n", i % 50)),
            _ => text.push_str(&format!(
                "p{}(c{i}, d{i}).\nr{i}: p{}(X, Y), p{}(Y, Z), not q(Z) => s(X, Z).\n",
                i % 50,
                i % 50,
                (i + 1) % 50
            )),
        }
    }
    text.push_str("q(a).\n");
    text
}

#[test]
fn the_thread_count_never_changes_what_parsing_and_linting_report() {
    let kb = tree(&[("kb/big.kb", &large_kb_with_mistakes())]);
    let run = |threads: usize| {
        let mut sources = Sources::new();
        let mut options = LoadOptions::with_root("kb");
        options.parse.threads = threads;
        let (loaded, diagnostics) =
            load(&[PathBuf::from("kb/big.kb")], &kb, &mut sources, &options);
        let lints = cindy::lint::check_on(&loaded, threads);
        (loaded, diagnostics, lints)
    };
    let one = run(1);
    assert!(!one.1.is_empty(), "the syntax errors are reported");
    assert!(!one.2.is_empty(), "the lints find the mistakes");
    for threads in [2, 3, 0] {
        assert!(run(threads) == one, "{threads} threads changed the result");
    }
}

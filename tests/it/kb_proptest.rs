//! The front end never panics or hangs: arbitrary bytes, and mutations of
//! the shipped KB, go through parse → load → lint → format; whenever a text
//! parses cleanly, formatting it and parsing again gives the same tree.
//!
//! Each property counts the cases it ran, prints the count (`--nocapture`)
//! and checks it, so a silently skipped property fails.

use cindy::source::{MemoryLoader, Sources};
use cindy::syntax::kb::format::format_file;
use cindy::syntax::kb::{LoadOptions, ParseOptions, load, parse};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

const CASES: u32 = 1500;

/// Runs every stage over `text` as `kb/main.kb` (which may include the
/// shipped files, also in memory).
fn exercise(text: &str) {
    let mut loader = MemoryLoader::default();
    for (path, shipped) in shipped_kb() {
        loader.files.insert(path.clone(), shipped.clone());
    }
    loader
        .files
        .insert(PathBuf::from("kb/main.kb"), text.to_string());
    let mut sources = Sources::new();
    let options = LoadOptions::with_root("kb");
    let (kb, diags) = load(
        &[PathBuf::from("kb/main.kb")],
        &loader,
        &mut sources,
        &options,
    );
    let mut all = diags;
    all.extend(cindy::lint::check(&kb));
    cindy::diag::sort(&mut all);
    let _ = cindy::diag::render(&all, &sources, false);
    let _ = cindy::diag::to_json(&all, &sources);

    let mut sources = Sources::new();
    let id = sources.add("main.kb", text.to_string());
    let (file, diags) = parse(text, id, &ParseOptions::default());
    if diags.iter().any(|d| d.is_error()) {
        return;
    }
    let printed = format_file(text, &file);
    let id = sources.add("printed.kb", printed.clone());
    let (again, diags) = parse(&printed, id, &ParseOptions::default());
    assert!(
        !diags.iter().any(|d| d.is_error()),
        "formatted text has errors:\n{printed}\n{diags:?}"
    );
    assert_eq!(
        serde_json::to_value(&file).ok(),
        serde_json::to_value(&again).ok(),
        "round trip changed the tree:\n{text}\n---\n{printed}"
    );
}

fn shipped_kb() -> &'static [(PathBuf, String)] {
    static KB: std::sync::OnceLock<Vec<(PathBuf, String)>> = std::sync::OnceLock::new();
    KB.get_or_init(read_shipped_kb)
}

fn read_shipped_kb() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut stack = vec![root.join("kb")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("kb dir").flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "kb") {
                let rel = path.strip_prefix(root).unwrap_or(&path).to_path_buf();
                out.push((rel, std::fs::read_to_string(&path).expect("read kb")));
            }
        }
    }
    out.sort();
    out
}

/// All shipped rules in one text, the seed for mutations.
fn seed() -> String {
    shipped_kb()
        .iter()
        .filter(|(_, t)| !t.contains("include"))
        .map(|(_, t)| t.as_str())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Fragments that matter to the grammar, to insert at random places.
const FRAGMENTS: &[&str] = &[
    ".",
    ",",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    "=>",
    ":=",
    ":",
    "not ",
    "when ",
    "retract ",
    "_",
    "X",
    "\"",
    "\\",
    "%",
    "/*",
    "*/",
    "-",
    "+",
    " mod ",
    "0.5",
    "99999999999999999999",
    "\n",
    "include \"robot.kb\".",
    "include \"../x.kb\".",
    "section lexicon {",
    "external p/2.",
    "é",
    "\u{0}",
];

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize, usize),
    Insert(usize, usize),
    Duplicate(usize, usize),
    Swap(usize, usize),
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for m in mutations {
        let n = bytes.len().max(1);
        match *m {
            Mutation::Delete(at, len) => {
                let at = at % n;
                let end = (at + len % 40).min(bytes.len());
                bytes.drain(at.min(bytes.len())..end);
            }
            Mutation::Insert(at, which) => {
                let at = (at % n).min(bytes.len());
                let fragment = FRAGMENTS[which % FRAGMENTS.len()].as_bytes();
                bytes.splice(at..at, fragment.iter().copied());
            }
            Mutation::Duplicate(at, len) => {
                let at = (at % n).min(bytes.len());
                let end = (at + len % 200).min(bytes.len());
                let copy = bytes[at..end].to_vec();
                bytes.splice(at..at, copy);
            }
            Mutation::Swap(a, b) => {
                if !bytes.is_empty() {
                    let (a, b) = (a % bytes.len(), b % bytes.len());
                    bytes.swap(a, b);
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Delete(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Insert(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Duplicate(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
    ]
}

/// Runs `property` on `CASES` inputs from `strategy`, then checks that it
/// really ran them all and says how many.
fn run_cases<S: Strategy>(name: &str, strategy: S, property: impl Fn(S::Value)) {
    let config = ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let mut runner = TestRunner::new(config);
    let count = AtomicUsize::new(0);
    let result = runner.run(&strategy, |value| {
        count.fetch_add(1, Ordering::Relaxed);
        property(value);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    let ran = count.load(Ordering::Relaxed);
    eprintln!("{name}: {ran} cases");
    assert_eq!(ran, CASES as usize, "{name} ran {ran} cases");
}

#[test]
fn arbitrary_bytes_never_crash() {
    run_cases(
        "arbitrary bytes",
        proptest::collection::vec(any::<u8>(), 0..400),
        |bytes| {
            exercise(&String::from_utf8_lossy(&bytes));
        },
    );
}

#[test]
fn mutations_of_the_shipped_kb_never_crash() {
    let seed = seed();
    run_cases(
        "mutations of the shipped KB",
        proptest::collection::vec(mutation(), 1..6),
        |mutations| {
            exercise(&apply(&seed, &mutations));
        },
    );
}

#[test]
fn token_soup_never_crashes() {
    let words = ["p", "q(X)", "a", " "];
    run_cases(
        "token soup",
        proptest::collection::vec(0..FRAGMENTS.len() + words.len(), 0..60),
        |tokens| {
            let text: String = tokens
                .iter()
                .map(|&i| {
                    if i < FRAGMENTS.len() {
                        FRAGMENTS[i]
                    } else {
                        words[i - FRAGMENTS.len()]
                    }
                })
                .collect();
            exercise(&text);
        },
    );
}

//! Shared helpers for the language and dialogue tests: load the shipped KB
//! from disk (tests may read files; the library does not) and run turns.

use cindy::cli::DiskLoader;
use cindy::dialogue::beliefs::EngineBeliefs;
use cindy::dialogue::{Dialogue, DialogueKb};
use cindy::logic::Config;
use cindy::nl::discourse::PlaceMap;
use cindy::nl::sem::Sem;
use cindy::source::Sources;
use cindy::syntax::kb::ast::{Item, KbFile};
use cindy::syntax::kb::{LoadOptions, load};
use std::path::{Path, PathBuf};

/// The crate root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped KB (kb/robot.kb and its includes), parsed; panics with the
/// diagnostics if anything is wrong.
pub fn shipped_files() -> Vec<KbFile> {
    kb_files("kb")
}

/// The KB whose `robot.kb` is in `dir` (relative to the crate root), with
/// its includes, parsed; panics with the diagnostics if anything is wrong.
pub fn kb_files(dir: &str) -> Vec<KbFile> {
    let kb = root().join(dir);
    let mut sources = Sources::new();
    let (loaded, diags) = load(
        &[kb.join("robot.kb")],
        &DiskLoader,
        &mut sources,
        &LoadOptions::with_root(&kb),
    );
    assert!(
        diags.iter().all(|d| !d.is_error()),
        "{}",
        cindy::diag::render(&diags, &sources, false)
    );
    loaded.files.into_iter().map(|f| f.ast).collect()
}

/// The dialogue KB and the loaded engine for some KB files.
pub fn build(files: &[KbFile]) -> (DialogueKb, EngineBeliefs) {
    let refs: Vec<&KbFile> = files.iter().collect();
    let (kb, diags) = DialogueKb::from_files(&refs);
    assert!(diags.is_empty(), "{diags:?}");
    let (beliefs, diags) = EngineBeliefs::from_files(
        &refs,
        Config {
            threshold: EngineBeliefs::kb_threshold(&refs).unwrap_or(0.5),
            ..Config::default()
        },
    );
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    (kb, beliefs.expect("the shipped KB compiles"))
}

/// Runs the human turns of a transcript (`H:` lines; `R:` and `#` lines
/// skipped) and returns the full trace of every turn.
pub fn run_transcript(
    kb: &DialogueKb,
    beliefs: EngineBeliefs,
    places: &dyn PlaceMap,
    text: &str,
) -> String {
    let mut dialogue = Dialogue::new(kb, places, beliefs);
    let mut sources = Sources::new();
    let mut out = String::new();
    for turn in cindy::cli::dialogue_turns(text) {
        let id = sources.add("<turn>", turn.clone());
        let report = dialogue.hear(&Sem::sym("cmdrX"), &turn, id);
        out.push_str(&format!("H: {turn}\n{report}\n"));
    }
    out
}

/// Every file in `dir` with extension `ext`, sorted.
pub fn fixtures(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == ext))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// Removes the facts with this predicate from the files (to show that a
/// conclusion depends on them).
pub fn without_facts(files: &[KbFile], predicate: &str) -> Vec<KbFile> {
    files
        .iter()
        .map(|f| {
            let mut f = f.clone();
            f.items.retain(
                |i| !matches!(i, Item::Fact(fact) if fact.atom.predicate.name == predicate),
            );
            f
        })
        .collect()
}

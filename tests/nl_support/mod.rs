//! Shared helpers for the language and dialogue tests: load the shipped KB
//! from disk (tests may read files; the library does not).

#![allow(dead_code)]

use cindy::dialogue::DialogueKb;
use cindy::nl::chart::ChartLimits;
use cindy::nl::discourse::{Discourse, NoMap, Participants, PlaceMap};
use cindy::nl::sem::Sem;
use cindy::nl::Understander;
use cindy::source::{SourceId, Sources};
use cindy::syntax::kb::{ParseOptions, parse};
use std::path::Path;

/// The shipped KB files the language stages read.
pub const KB_FILES: [&str; 3] = ["kb/lexicon.kb", "kb/generation.kb", "kb/dialogue.kb"];

/// Parses the named KB files (relative to the crate root) and builds the
/// dialogue KB; panics with the diagnostics if anything is wrong.
pub fn shipped_kb() -> DialogueKb {
    kb_from(&KB_FILES)
}

/// Parses the given files (skipping ones that do not exist) into a
/// dialogue KB.
pub fn kb_from(paths: &[&str]) -> DialogueKb {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut sources = Sources::new();
    let mut files = Vec::new();
    for p in paths {
        let Ok(text) = std::fs::read_to_string(root.join(p)) else {
            continue;
        };
        let id = sources.add(p.to_string(), text.clone());
        let (file, diags) = parse(&text, id, &ParseOptions::default());
        assert!(diags.is_empty(), "{p}: {diags:?}");
        files.push(file);
    }
    let refs: Vec<_> = files.iter().collect();
    let (kb, diags) = DialogueKb::from_files(&refs);
    assert!(diags.is_empty(), "{diags:?}");
    kb
}

/// Understands a sequence of human turns (speaker cmdrX) and returns the
/// trace of each.
pub fn understand_all(kb: &DialogueKb, places: &dyn PlaceMap, turns: &[&str]) -> String {
    let u = Understander { lexicon: &kb.lexicon, places, limits: ChartLimits::default() };
    let who = Participants { speaker: Sem::sym("cmdrX"), listener: Sem::sym("self") };
    let mut discourse = Discourse::default();
    let mut out = String::new();
    for t in turns {
        out.push_str(&format!("H: {t}\n"));
        out.push_str(&u.understand(t, SourceId(0), &who, &mut discourse).to_string());
        out.push('\n');
    }
    out
}

/// A map that knows nothing.
pub fn no_map() -> NoMap {
    NoMap
}

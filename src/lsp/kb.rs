//! A knowledge base as the editor sees it: every `.kb` file of one KB
//! directory, loaded with `syntax::kb::load`, linted with `lint::check`, and
//! indexed per file.
//!
//! An edit re-parses only the edited file (its text replaced in place in the
//! [`Sources`] table, so every other file's tree keeps valid spans) as long
//! as its includes stay the same; the lints then run over the whole KB again,
//! but only when diagnostics are asked for, so a burst of keystrokes lints
//! once. A changed include list reloads the KB.

use super::kb_symbols;
use super::symbols::FileSymbols;
use super::workspace::Overlay;
use crate::diag::Diagnostic;
use crate::source::{FileLoader, Sources};
use crate::syntax::kb::ast::{Item, KbFile};
use crate::syntax::kb::{LoadOptions, LoadedKb, codes, load, parse};
use std::path::{Path, PathBuf};

/// How many directories up from a file the server looks for the KB root.
const MAX_ROOT_LEVELS: usize = 8;
/// How deep under the root it looks for `.kb` files.
const MAX_DEPTH: usize = 8;

/// The KB directory `file` belongs to: the highest directory of an unbroken
/// chain of ancestors that hold `.kb` files (so `kb/variants/trust.kb`
/// belongs to `kb/`, as `cindy check kb` loads it).
pub fn root_of(file: &Path, files: &Overlay) -> PathBuf {
    let mut root = file.parent().map(Path::to_path_buf).unwrap_or_default();
    for _ in 0..MAX_ROOT_LEVELS {
        match root.parent() {
            Some(parent) if !files.files_in(parent, "kb").is_empty() => {
                root = parent.to_path_buf();
            }
            _ => break,
        }
    }
    root
}

/// One loaded KB directory.
pub struct KbState {
    /// The directory.
    pub root: PathBuf,
    /// Every text loaded.
    pub sources: Sources,
    /// The loaded files.
    pub kb: LoadedKb,
    /// Each file's symbols, parallel to `kb.files`.
    pub symbols: Vec<FileSymbols>,
    /// What loading and parsing reported.
    load_diagnostics: Vec<Diagnostic>,
    /// What the lints reported for the current trees, when they have run.
    lint_diagnostics: Option<Vec<Diagnostic>>,
    /// The stratum of each belief rule, by the rule's span, when asked for.
    strata: Option<Vec<(crate::source::Span, usize)>>,
    /// The texts as loaded, to tell which open documents changed.
    texts: Vec<(PathBuf, u64)>,
}

fn fingerprint(text: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = rustc_hash::FxHasher::default();
    text.hash(&mut hasher);
    hasher.finish()
}

fn is_load_code(code: &str) -> bool {
    [
        codes::INCLUDE_MISSING,
        codes::INCLUDE_CYCLE,
        codes::INCLUDE_OUTSIDE_ROOT,
        codes::INCLUDE_DIRECTORY,
        codes::INCLUDE_TOO_DEEP,
        codes::INCLUDE_THROUGH_LINK,
        codes::NOT_UTF8,
    ]
    .contains(&code)
}

fn includes(file: &KbFile) -> Vec<&str> {
    file.items
        .iter()
        .filter_map(|item| match item {
            Item::Include(include) => Some(include.path.as_str()),
            _ => None,
        })
        .collect()
}

impl KbState {
    /// Loads every `.kb` file under `root` (open documents as the editor has
    /// them).
    pub fn load(root: &Path, files: &Overlay) -> KbState {
        let entries = files.files_under(root, "kb", MAX_DEPTH);
        let mut sources = Sources::new();
        let options = LoadOptions::with_root(root);
        let (kb, load_diagnostics) = load(&entries, files, &mut sources, &options);
        let symbols = kb
            .files
            .iter()
            .map(|f| kb_symbols::index(&f.ast, &f.path))
            .collect();
        let texts = kb
            .files
            .iter()
            .map(|f| (f.path.clone(), fingerprint(&sources.get(f.ast.source).text)))
            .collect();
        KbState {
            root: root.to_path_buf(),
            sources,
            kb,
            symbols,
            load_diagnostics,
            lint_diagnostics: None,
            strata: None,
            texts,
        }
    }

    /// Brings the KB up to date with the open documents in `changed` (the
    /// documents edited since the last refresh): re-parses each, or reloads
    /// when that cannot be done in place.
    pub fn refresh(&mut self, files: &Overlay, changed: &[PathBuf]) {
        let mut edits = Vec::new();
        for path in changed {
            let text = match files.documents.get(path) {
                Some(document) => document.text.clone(),
                // Closed: the file on disk counts again.
                None => files.load(path).unwrap_or_default(),
            };
            match self.texts.iter().position(|(p, _)| p == path) {
                Some(i) if self.texts[i].1 != fingerprint(&text) => edits.push((i, text)),
                Some(_) => {}
                None => {
                    *self = KbState::load(&self.root.clone(), files);
                    return;
                }
            }
        }
        for (i, text) in edits {
            if !self.reparse(i, text) {
                *self = KbState::load(&self.root.clone(), files);
                return;
            }
        }
    }

    /// Re-parses file `i` with its new text; `false` when the KB must be
    /// reloaded instead (its includes changed, or an include diagnostic
    /// points into it).
    fn reparse(&mut self, i: usize, text: String) -> bool {
        let source = self.kb.files[i].ast.source;
        let involved = self
            .load_diagnostics
            .iter()
            .any(|d| is_load_code(d.code) && d.labels.iter().any(|l| l.span.source == source));
        if involved {
            return false;
        }
        self.texts[i].1 = fingerprint(&text);
        self.sources.replace(source, text);
        let options = LoadOptions::with_root(&self.root);
        let (ast, found) = parse(&self.sources.get(source).text, source, &options.parse);
        if includes(&ast) != includes(&self.kb.files[i].ast) {
            return false;
        }
        self.load_diagnostics
            .retain(|d| d.primary_span().is_none_or(|s| s.source != source));
        self.load_diagnostics.extend(found);
        self.symbols[i] = kb_symbols::index(&ast, &self.kb.files[i].path);
        self.kb.files[i].ast = ast;
        self.lint_diagnostics = None;
        self.strata = None;
        true
    }

    /// The index of the file at `path`.
    pub fn file(&self, path: &Path) -> Option<usize> {
        self.kb.files.iter().position(|f| f.path == path)
    }

    /// The text of file `i`.
    pub fn text(&self, i: usize) -> &str {
        &self.sources.get(self.kb.files[i].ast.source).text
    }

    /// Every diagnostic of the KB, as `cindy check` gives them (loading,
    /// parsing, then every lint), sorted.
    pub fn diagnostics(&mut self) -> Vec<Diagnostic> {
        let lints = self
            .lint_diagnostics
            .get_or_insert_with(|| crate::lint::check(&self.kb));
        let mut all: Vec<Diagnostic> = self
            .load_diagnostics
            .iter()
            .chain(lints.iter())
            .cloned()
            .collect();
        crate::diag::sort(&mut all);
        all
    }

    /// The stratum the belief engine evaluates the rule written at `span`
    /// in, if the KB's rules compile (strata are computed once per version).
    pub fn stratum(&mut self, span: crate::source::Span) -> Option<usize> {
        let strata = self.strata.get_or_insert_with(|| {
            let mut store = crate::logic::TermStore::new();
            let files: Vec<&KbFile> = self.kb.files.iter().map(|f| &f.ast).collect();
            let (lowered, _) = crate::logic::lower(&mut store, &files);
            match crate::logic::compile::compile(&mut store, &lowered.program) {
                Ok(compiled) => lowered
                    .program
                    .rules
                    .iter()
                    .zip(&compiled.rules)
                    .filter_map(|(rule, c)| Some((rule.span?, c.stratum)))
                    .collect(),
                Err(_) => Vec::new(),
            }
        });
        strata
            .iter()
            .find(|(s, _)| *s == span)
            .map(|(_, stratum)| *stratum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lsp::workspace::{Document, Documents, MemoryWorkspace};

    fn workspace() -> MemoryWorkspace {
        let mut disk = MemoryWorkspace::default();
        disk.files.insert(
            "/k/main.kb".into(),
            "include \"facts.kb\".\nr: robot(R) => busy(R).\n".into(),
        );
        disk.files
            .insert("/k/facts.kb".into(), "robot(cindy).\n".into());
        disk
    }

    #[test]
    fn an_edit_reparses_only_its_file_until_the_includes_change() {
        let disk = workspace();
        let mut documents = Documents::new();
        let overlay = Overlay {
            documents: &documents,
            disk: &disk,
        };
        let mut state = KbState::load(Path::new("/k"), &overlay);
        assert_eq!(state.kb.files.len(), 2);
        let facts = state.file(Path::new("/k/facts.kb")).unwrap();
        let facts_tree = state.kb.files[facts].ast.clone();
        assert!(state.diagnostics().is_empty());

        // A misspelt condition: only main.kb is parsed again.
        let text = "include \"facts.kb\".\nr: robt(R) => busy(R).\n";
        documents.insert("/k/main.kb".into(), Document::new(text.into(), 2));
        let overlay = Overlay {
            documents: &documents,
            disk: &disk,
        };
        state.refresh(&overlay, &["/k/main.kb".into()]);
        assert_eq!(state.sources.iter().count(), 2, "no new source was added");
        assert_eq!(state.kb.files[facts].ast, facts_tree);
        let found = state.diagnostics();
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].code, "W0205");
        assert_eq!(
            found[0].fix().map(|f| f.replacement.as_str()),
            Some("robot")
        );

        // A new include of an unsaved file: the KB is reloaded with it.
        let text =
            "include \"facts.kb\".\ninclude \"more.kb\".\nr: robot(R), fast(R) => busy(R).\n";
        documents.insert("/k/main.kb".into(), Document::new(text.into(), 3));
        documents.insert(
            "/k/more.kb".into(),
            Document::new("fast(cindy).\n".into(), 1),
        );
        let overlay = Overlay {
            documents: &documents,
            disk: &disk,
        };
        state.refresh(&overlay, &["/k/main.kb".into(), "/k/more.kb".into()]);
        assert_eq!(state.kb.files.len(), 3);
        assert!(state.diagnostics().is_empty(), "{:?}", state.diagnostics());
    }
}

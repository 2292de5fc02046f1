//! The files the server sees: the editor's open documents over the files on
//! disk.
//!
//! The server never touches the disk itself: the transport hands it a
//! [`Workspace`] (the real file system in `cindy lsp`, a map of strings in
//! tests), and [`Overlay`] serves an open document's unsaved text in place of
//! the file, so `include`s of unsaved files and problems of an unsaved domain
//! see what the author sees.

use super::position::LineIndex;
use crate::source::{FileLoader, LoadError};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The file system as the server needs it: files, links and directory
/// listings.
pub trait Workspace: FileLoader {
    /// The entries directly in `dir` (files and directories), sorted; empty
    /// when it cannot be read.
    fn list(&self, dir: &Path) -> Vec<PathBuf>;

    /// Whether `path` is a directory.
    fn is_dir(&self, path: &Path) -> bool;
}

/// One open document.
#[derive(Clone, Debug)]
pub struct Document {
    /// The editor's text.
    pub text: String,
    /// The editor's version number.
    pub version: i32,
    /// Its lines, for position conversions.
    pub lines: LineIndex,
}

impl Document {
    /// A document with `text`.
    pub fn new(text: String, version: i32) -> Document {
        let lines = LineIndex::new(&text);
        Document {
            text,
            version,
            lines,
        }
    }

    /// Sets a new text.
    pub fn set_text(&mut self, text: String) {
        self.lines = LineIndex::new(&text);
        self.text = text;
    }
}

/// The open documents, by absolute path.
pub type Documents = BTreeMap<PathBuf, Document>;

/// Open documents over a [`Workspace`].
pub struct Overlay<'a> {
    /// The open documents.
    pub documents: &'a Documents,
    /// Everything else.
    pub disk: &'a dyn Workspace,
}

impl FileLoader for Overlay<'_> {
    fn load(&self, path: &Path) -> Result<String, LoadError> {
        match self.documents.get(path) {
            Some(document) => Ok(document.text.clone()),
            None => self.disk.load(path),
        }
    }

    fn canonicalize(&self, path: &Path) -> Option<PathBuf> {
        self.disk.canonicalize(path)
    }
}

impl Overlay<'_> {
    /// The files with extension `extension` directly in `dir`: on disk or
    /// open (an unsaved new file counts), sorted.
    pub fn files_in(&self, dir: &Path, extension: &str) -> Vec<PathBuf> {
        let mut out: Vec<PathBuf> = self
            .disk
            .list(dir)
            .into_iter()
            .filter(|p| has_extension(p, extension) && !self.disk.is_dir(p))
            .collect();
        out.extend(
            self.documents
                .keys()
                .filter(|p| p.parent() == Some(dir) && has_extension(p, extension))
                .cloned(),
        );
        out.sort();
        out.dedup();
        out
    }

    /// The subdirectories of `dir`, sorted.
    pub fn dirs_in(&self, dir: &Path) -> Vec<PathBuf> {
        self.disk
            .list(dir)
            .into_iter()
            .filter(|p| self.disk.is_dir(p))
            .collect()
    }

    /// Every file with `extension` under `dir`, recursively (at most
    /// `limit` directories deep), sorted.
    pub fn files_under(&self, dir: &Path, extension: &str, limit: usize) -> Vec<PathBuf> {
        let mut out = self.files_in(dir, extension);
        if limit > 0 {
            for sub in self.dirs_in(dir) {
                out.extend(self.files_under(&sub, extension, limit - 1));
            }
        }
        out.sort();
        out
    }
}

/// Whether `path` ends in `.extension`.
pub fn has_extension(path: &Path, extension: &str) -> bool {
    path.extension().is_some_and(|e| e == extension)
}

/// A [`Workspace`] over a map of strings, for tests; directories are the
/// parents of its files.
#[derive(Clone, Debug, Default)]
pub struct MemoryWorkspace {
    /// Files by absolute path.
    pub files: BTreeMap<PathBuf, String>,
}

impl FileLoader for MemoryWorkspace {
    fn load(&self, path: &Path) -> Result<String, LoadError> {
        match self.files.get(path) {
            Some(text) => Ok(text.clone()),
            None if self.is_dir(path) => Err(LoadError::IsDirectory),
            None => Err(LoadError::NotFound),
        }
    }
}

impl Workspace for MemoryWorkspace {
    fn list(&self, dir: &Path) -> Vec<PathBuf> {
        let mut out: Vec<PathBuf> = self
            .files
            .keys()
            .filter_map(|p| {
                let rest = p.strip_prefix(dir).ok()?;
                let first = rest.components().next()?;
                Some(dir.join(first))
            })
            .collect();
        out.dedup();
        out
    }

    fn is_dir(&self, path: &Path) -> bool {
        self.files.keys().any(|p| p != path && p.starts_with(path))
    }
}

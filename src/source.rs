//! Source texts and spans shared by every front end.
//!
//! The library never reads files itself: the CLI (or a test) loads text into a
//! [`Sources`] table, and every stage refers to text through a [`SourceId`] and
//! byte [`Span`]s. Line and column numbers are computed only when a diagnostic
//! is rendered.

use serde::Serialize;

/// Index of one text in a [`Sources`] table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct SourceId(pub u32);

/// A byte range `start..end` in one source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Span {
    /// Which text the range belongs to.
    pub source: SourceId,
    /// First byte of the range.
    pub start: u32,
    /// One past the last byte of the range.
    pub end: u32,
}

impl Span {
    /// A span over `start..end` of `source`.
    pub fn new(source: SourceId, start: usize, end: usize) -> Span {
        Span {
            source,
            start: start as u32,
            end: end as u32,
        }
    }

    /// The smallest span covering both `self` and `other` (same source).
    pub fn to(self, other: Span) -> Span {
        Span {
            source: self.source,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// The byte range as a `Range<usize>`.
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// One loaded text: its display name (a path relative to where the user ran the
/// command, or a label such as `<stdin>`) and its contents.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The name diagnostics print.
    pub name: String,
    /// The full text.
    pub text: String,
    line_starts: Vec<u32>,
    /// Characters before each [`CHAR_BLOCK`]-byte block, so that a column on
    /// a multi-megabyte line costs at most one block's scan; empty when the
    /// text is ASCII (a column is then a byte difference).
    chars_before_block: Vec<u32>,
}

/// Bytes per block of [`SourceFile::chars_before_block`].
const CHAR_BLOCK: usize = 4096;

impl SourceFile {
    /// The 1-based line and column (in characters) of byte `offset`. Costs
    /// a binary search and at most one block's scan, whatever the line's
    /// length: a flood of diagnostics on one long line stays linear.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = self.floor_char_boundary(offset.min(self.text.len()));
        let line = self.line_index(offset);
        let start = self.line_starts[line] as usize;
        let column = self.chars_upto(offset) - self.chars_upto(start) + 1;
        (line + 1, column)
    }

    /// The 0-based index of the line holding byte `offset`.
    fn line_index(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&(offset as u32)) {
            Ok(i) => i,
            Err(i) => i - 1,
        }
    }

    /// The byte range of the line holding byte `offset`, without its
    /// line break.
    pub fn line_range(&self, offset: usize) -> std::ops::Range<usize> {
        let offset = offset.min(self.text.len());
        let line = self.line_index(offset);
        let start = self.line_starts[line] as usize;
        let end = self
            .line_starts
            .get(line + 1)
            .map_or(self.text.len(), |&next| next as usize - 1);
        start..end.max(start)
    }

    /// The largest char boundary at or before `offset`.
    pub fn floor_char_boundary(&self, mut offset: usize) -> usize {
        offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }

    /// The smallest char boundary at or after `offset`.
    pub fn ceil_char_boundary(&self, mut offset: usize) -> usize {
        offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset += 1;
        }
        offset
    }

    /// Number of characters before byte `offset` (a char boundary).
    fn chars_upto(&self, offset: usize) -> usize {
        if self.chars_before_block.is_empty() {
            return offset;
        }
        let block = offset / CHAR_BLOCK;
        let from = block * CHAR_BLOCK;
        self.chars_before_block[block] as usize + count_chars(&self.text.as_bytes()[from..offset])
    }
}

/// Characters in `bytes` (any slice of UTF-8: continuation bytes are not
/// counted).
fn count_chars(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| (b as i8) >= -0x40).count()
}

/// [`SourceFile::chars_before_block`] of `text`.
fn char_blocks(text: &str) -> Vec<u32> {
    if text.is_ascii() {
        return Vec::new();
    }
    let mut blocks = vec![0u32];
    for chunk in text.as_bytes().chunks(CHAR_BLOCK) {
        let before = *blocks.last().unwrap_or(&0);
        blocks.push(before + count_chars(chunk) as u32);
    }
    blocks
}

/// Every text a run has loaded, indexed by [`SourceId`].
#[derive(Clone, Debug, Default)]
pub struct Sources {
    files: Vec<SourceFile>,
}

impl Sources {
    /// An empty table.
    pub fn new() -> Sources {
        Sources::default()
    }

    /// Adds a text and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> SourceId {
        let text = text.into();
        let line_starts = line_starts(&text);
        let chars_before_block = char_blocks(&text);
        self.files.push(SourceFile {
            name: name.into(),
            text,
            line_starts,
            chars_before_block,
        });
        SourceId(self.files.len() as u32 - 1)
    }

    /// Replaces the text with id `id` (an editor's new version of a file),
    /// keeping the id, so that the syntax trees of the other texts stay valid.
    pub fn replace(&mut self, id: SourceId, text: impl Into<String>) {
        let file = &mut self.files[id.0 as usize];
        file.text = text.into();
        file.line_starts = line_starts(&file.text);
        file.chars_before_block = char_blocks(&file.text);
    }

    /// The text with id `id`.
    pub fn get(&self, id: SourceId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// The id of the text named `name`, if loaded.
    pub fn find(&self, name: &str) -> Option<SourceId> {
        self.files
            .iter()
            .position(|f| f.name == name)
            .map(|i| SourceId(i as u32))
    }

    /// All loaded texts with their ids, in load order.
    pub fn iter(&self) -> impl Iterator<Item = (SourceId, &SourceFile)> {
        self.files
            .iter()
            .enumerate()
            .map(|(i, f)| (SourceId(i as u32), f))
    }
}

/// The byte offset of each line's first character.
fn line_starts(text: &str) -> Vec<u32> {
    let mut starts = vec![0u32];
    starts.extend(
        text.bytes()
            .enumerate()
            .filter(|(_, b)| *b == b'\n')
            .map(|(i, _)| i as u32 + 1),
    );
    starts
}

/// How a front end asks for another file (a KB `include`, a scenario's map).
///
/// The CLI implements it over the real file system; tests implement it over a
/// map of strings. Keeping I/O behind this trait keeps the library pure.
pub trait FileLoader {
    /// Reads the file at `path` (already resolved by the caller) as text.
    fn load(&self, path: &std::path::Path) -> Result<String, LoadError>;

    /// Where `path` really is, with every symbolic link resolved, so that a
    /// caller can refuse a link that leads out of a directory. `None` when
    /// the loader has no links (the default, e.g. in memory) or the path
    /// does not exist.
    fn canonicalize(&self, path: &std::path::Path) -> Option<std::path::PathBuf> {
        let _ = path;
        None
    }
}

/// Why a file could not be loaded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LoadError {
    /// No such file.
    NotFound,
    /// The path names a directory.
    IsDirectory,
    /// The bytes are not UTF-8; `offset` is the first bad byte.
    NotUtf8 {
        /// Byte offset of the first invalid sequence.
        offset: usize,
    },
    /// Any other I/O failure, with the system's message.
    Io(String),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::NotFound => write!(f, "no such file"),
            LoadError::IsDirectory => write!(f, "it is a directory, not a file"),
            LoadError::NotUtf8 { offset } => {
                write!(
                    f,
                    "the file is not UTF-8 text (bad byte at offset {offset})"
                )
            }
            LoadError::Io(message) => write!(f, "{message}"),
        }
    }
}

/// A [`FileLoader`] over an in-memory map, for tests and fuzzing.
#[derive(Clone, Debug, Default)]
pub struct MemoryLoader {
    /// Files by path.
    pub files: std::collections::BTreeMap<std::path::PathBuf, String>,
}

impl FileLoader for MemoryLoader {
    fn load(&self, path: &std::path::Path) -> Result<String, LoadError> {
        self.files.get(path).cloned().ok_or(LoadError::NotFound)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters() {
        let mut sources = Sources::new();
        let id = sources.add("a", "ab\ncdé f\n");
        let file = sources.get(id);
        assert_eq!(file.line_col(0), (1, 1));
        assert_eq!(file.line_col(3), (2, 1));
        assert_eq!(file.line_col(7), (2, 4));
        assert_eq!(file.line_col(100), (3, 1));
        assert_eq!(file.line_range(4), 3..9);
    }

    #[test]
    fn columns_on_long_lines_count_characters_across_blocks() {
        let mut sources = Sources::new();
        let text = format!("{}x{}y", "é".repeat(5000), "a".repeat(9000));
        let id = sources.add("a", text.clone());
        let file = sources.get(id);
        let x = text.find('x').unwrap();
        let y = text.find('y').unwrap();
        assert_eq!(file.line_col(x), (1, 5001));
        assert_eq!(file.line_col(y), (1, 14002));
        // Inside a multi-byte character: the character's own column.
        assert_eq!(file.line_col(1), (1, 1));
        assert_eq!(file.line_col(3), (1, 2));
    }
}

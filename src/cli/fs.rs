//! The real file system behind [`crate::source::FileLoader`].

use crate::source::{FileLoader, LoadError};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Loads files from disk, reporting directories, links that loop, files
/// that are not regular (devices, pipes), files over the size limit and
/// non-UTF-8 bytes as [`LoadError`]s instead of failing or reading forever.
#[derive(Clone, Copy, Debug, Default)]
pub struct DiskLoader;

/// The default of `--max-file-mb`: no input this toolchain reads is near it,
/// and a file past it is refused before it exhausts memory.
pub const DEFAULT_MAX_FILE_MB: u64 = 256;

/// The largest file read, in bytes, set once from `--max-file-mb`.
static MAX_FILE_BYTES: std::sync::OnceLock<u64> = std::sync::OnceLock::new();

/// Sets the size limit of every file read (in MiB; 0: no limit).
pub fn set_max_file_mb(mb: u64) {
    let _ = MAX_FILE_BYTES.set(if mb == 0 { u64::MAX } else { mb << 20 });
}

fn max_file_bytes() -> u64 {
    MAX_FILE_BYTES
        .get()
        .copied()
        .unwrap_or(DEFAULT_MAX_FILE_MB << 20)
}

/// Why `path` cannot be read as a file, judged from its metadata before a
/// byte is read: `None` when it is a regular file under the size limit.
pub fn refusal(path: &Path) -> Option<LoadError> {
    let meta = match std::fs::metadata(path) {
        Ok(meta) => meta,
        Err(e) => return Some(io_error(path, &e)),
    };
    if meta.is_dir() {
        return Some(LoadError::IsDirectory);
    }
    if !meta.is_file() {
        return Some(LoadError::Io(format!(
            "it is not a regular file but {}; only files are read",
            file_kind(&meta)
        )));
    }
    let limit = max_file_bytes();
    if meta.len() > limit {
        return Some(too_large(limit));
    }
    None
}

fn too_large(limit: u64) -> LoadError {
    LoadError::Io(format!(
        "it is larger than the limit of {} MiB (raise it with `--max-file-mb`)",
        limit >> 20
    ))
}

/// What a non-regular file is, for messages.
fn file_kind(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    let _ = meta;
    "a special file"
}

/// The [`LoadError`] of a failed metadata or read call on `path`: a missing
/// file, a symbolic link that leads nowhere, a link loop, or the system's
/// message.
fn io_error(path: &Path, e: &std::io::Error) -> LoadError {
    if e.kind() == std::io::ErrorKind::NotFound {
        if std::fs::symlink_metadata(path).is_ok() {
            return LoadError::Io(
                "it is a symbolic link to a file that does not exist".to_string(),
            );
        }
        return LoadError::NotFound;
    }
    if is_link_loop(e) {
        return LoadError::Io("it is a loop of symbolic links".to_string());
    }
    LoadError::Io(e.to_string())
}

/// Whether `e` is ELOOP (too many levels of symbolic links).
fn is_link_loop(e: &std::io::Error) -> bool {
    e.raw_os_error() == Some(40) && cfg!(target_os = "linux")
        || e.to_string().contains("symbolic links")
}

impl FileLoader for DiskLoader {
    fn load(&self, path: &Path) -> Result<String, LoadError> {
        if let Some(refused) = refusal(path) {
            return Err(refused);
        }
        let limit = max_file_bytes();
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(limit.saturating_add(1)).read_to_end(&mut bytes))
            .map_err(|e| io_error(path, &e))?;
        if bytes.len() as u64 > limit {
            // The file grew between the check and the read.
            return Err(too_large(limit));
        }
        String::from_utf8(bytes).map_err(|e| LoadError::NotUtf8 {
            offset: e.utf8_error().valid_up_to(),
        })
    }

    /// Resolves links, so that the KB loader can refuse an include whose
    /// real path leaves the KB root (E0116) for every command, not only `check`.
    fn canonicalize(&self, path: &Path) -> Option<PathBuf> {
        std::fs::canonicalize(path).ok()
    }
}

/// A path given on the command line that names nothing readable, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unreadable {
    /// The path as given.
    pub path: PathBuf,
    /// What is wrong with it ("no such file or directory", "a loop of
    /// symbolic links" …).
    pub why: String,
}

impl std::fmt::Display for Unreadable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.why)
    }
}

/// Every file under `paths` (directories recurse) whose extension is one of
/// `extensions` (compared without regard to case), sorted, plus the paths
/// given that name nothing readable. A file named directly is kept whatever
/// its extension; the caller judges it.
pub fn collect_files(paths: &[PathBuf], extensions: &[&str]) -> (Vec<PathBuf>, Vec<Unreadable>) {
    let mut found = Vec::new();
    let mut missing = Vec::new();
    for path in paths {
        match std::fs::metadata(path) {
            Ok(meta) if meta.is_dir() => {
                let mut seen = Vec::new();
                walk(path, extensions, &mut found, &mut seen);
            }
            Ok(_) => found.push(path.clone()),
            Err(e) => missing.push(Unreadable {
                path: path.clone(),
                why: match io_error(path, &e) {
                    LoadError::NotFound => "no such file or directory".to_string(),
                    other => other.to_string(),
                },
            }),
        }
    }
    found.sort();
    found.dedup();
    (found, missing)
}

/// Whether `path`'s extension is one of `extensions`, ignoring case.
pub fn has_extension(path: &Path, extensions: &[&str]) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| extensions.iter().any(|x| x.eq_ignore_ascii_case(e)))
}

/// Collects the files of `dir`; `seen` holds the real paths of the
/// directories on the way down, so a link back up is not followed forever.
fn walk(dir: &Path, extensions: &[&str], out: &mut Vec<PathBuf>, seen: &mut Vec<PathBuf>) {
    let Ok(real) = std::fs::canonicalize(dir) else {
        return;
    };
    if seen.contains(&real) {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    seen.push(real);
    let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            walk(&path, extensions, out, seen);
        } else if has_extension(&path, extensions) {
            // Kept even when it is a device or a dangling link: reading it
            // is refused with a diagnostic naming it, not skipped silently.
            out.push(path);
        }
    }
    seen.pop();
}

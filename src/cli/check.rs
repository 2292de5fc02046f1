//! `cindy check PATH...` — lint knowledge bases and planning files.

use super::fs::collect_files;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::{Diagnostic, Tally};
use crate::source::Sources;
use std::path::PathBuf;

/// Arguments of `cindy check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Files or directories (directories are searched recursively for .kb and
    /// .pddl files).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
    /// Treat these diagnostic classes as errors (`warnings`).
    #[arg(long, value_name = "CLASS")]
    deny: Vec<DenyClass>,
    /// Deepest nesting of terms accepted in a knowledge base.
    #[arg(long, default_value_t = crate::syntax::kb::ParseOptions::DEFAULT_MAX_DEPTH)]
    max_depth: usize,
}

/// What `--deny` can promote to errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum DenyClass {
    /// Every warning.
    Warnings,
}

/// Runs the check and returns the exit status.
pub fn run(args: Args) -> u8 {
    let (files, missing) = collect_files(&args.paths, &["kb", "pddl"]);
    if !missing.is_empty() {
        for path in &missing {
            eprintln!("error: no such file or directory: {}", path.display());
        }
        return EXIT_USAGE;
    }
    let mut sources = Sources::new();
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
    let kb_files: Vec<_> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "kb"))
        .cloned()
        .collect();
    let pddl_files: Vec<_> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "pddl"))
        .cloned()
        .collect();
    diagnostics.extend(check_kb(
        &args.paths,
        &kb_files,
        args.max_depth,
        &mut sources,
    ));
    diagnostics.extend(check_pddl(&pddl_files, &mut sources));
    crate::diag::sort(&mut diagnostics);
    print_diagnostics(&diagnostics, &sources, args.format);
    let tally = Tally::of(&diagnostics);
    let deny_warnings = args.deny.contains(&DenyClass::Warnings);
    if args.format == Format::Human && (tally.errors > 0 || tally.warnings > 0) {
        eprintln!(
            "{} error(s), {} warning(s) in {} file(s)",
            tally.errors,
            tally.warnings,
            files.len()
        );
    }
    if tally.errors > 0 || (deny_warnings && tally.warnings > 0) {
        EXIT_ERRORS
    } else {
        EXIT_OK
    }
}

/// Loads and lints the knowledge bases among `files`.
///
/// Each file's KB root is the command-line directory it was found in (or,
/// for a file named directly, its own directory): includes may not leave
/// it. Files of one root are loaded together, so a file that another
/// includes is read once.
fn check_kb(
    args: &[PathBuf],
    files: &[PathBuf],
    max_depth: usize,
    sources: &mut Sources,
) -> Vec<Diagnostic> {
    let mut by_root: std::collections::BTreeMap<PathBuf, Vec<PathBuf>> = Default::default();
    for file in files {
        let root = args
            .iter()
            .filter(|a| a.is_dir() && file.starts_with(a))
            .max_by_key(|a| a.components().count())
            .cloned()
            .unwrap_or_else(|| file.parent().map(PathBuf::from).unwrap_or_default());
        by_root.entry(root).or_default().push(file.clone());
    }
    let mut diagnostics = Vec::new();
    for (root, entries) in by_root {
        let loader = kb_io::Utf8ReportingLoader::default();
        let mut options = crate::syntax::kb::LoadOptions::with_root(root);
        options.parse.max_depth = max_depth;
        let (kb, found) = crate::syntax::kb::load(&entries, &loader, sources, &options);
        diagnostics.extend(loader.fix_positions(found, sources));
        diagnostics.extend(crate::lint::check(&kb));
    }
    diagnostics
}

pub(super) mod kb_io {
    //! Reading KB files for `check` and `fmt`, with positions for bytes that
    //! are not UTF-8.

    use super::super::DiskLoader;
    use crate::diag::Diagnostic;
    use crate::source::{FileLoader, LoadError, Sources, Span};
    use crate::syntax::kb::codes;
    use std::cell::RefCell;
    use std::path::{Path, PathBuf};

    /// A [`DiskLoader`] that remembers, for every file that is not UTF-8, its
    /// lossy text and the offset of the first bad byte, so that the error can
    /// point at a line and column.
    #[derive(Default)]
    pub struct Utf8ReportingLoader {
        bad: RefCell<Vec<(PathBuf, usize, String)>>,
    }

    impl FileLoader for Utf8ReportingLoader {
        fn load(&self, path: &Path) -> Result<String, LoadError> {
            let result = DiskLoader.load(path);
            if let Err(LoadError::NotUtf8 { offset }) = &result
                && let Ok(bytes) = std::fs::read(path)
            {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                self.bad
                    .borrow_mut()
                    .push((path.to_path_buf(), *offset, text));
            }
            result
        }
    }

    impl Utf8ReportingLoader {
        /// Replaces each position-less "not UTF-8" diagnostic of an entry
        /// file by one that points at the first bad byte.
        pub fn fix_positions(
            &self,
            diagnostics: Vec<Diagnostic>,
            sources: &mut Sources,
        ) -> Vec<Diagnostic> {
            let bad = self.bad.borrow();
            diagnostics
                .into_iter()
                .map(|d| {
                    if d.code != codes::NOT_UTF8 || d.primary_span().is_some() {
                        return d;
                    }
                    let Some((path, offset, text)) = bad
                        .iter()
                        .find(|(p, _, _)| d.message.starts_with(&p.display().to_string()))
                    else {
                        return d;
                    };
                    not_utf8(path, *offset, text, sources)
                })
                .collect()
        }
    }

    impl Utf8ReportingLoader {
        /// A positioned diagnostic for every non-UTF-8 file read so far.
        pub fn not_utf8_diagnostics(&self, sources: &mut Sources) -> Vec<Diagnostic> {
            self.bad
                .borrow()
                .iter()
                .map(|(path, offset, text)| not_utf8(path, *offset, text, sources))
                .collect()
        }
    }

    /// The diagnostic for `path`, whose first bad byte is at `offset`.
    pub fn not_utf8(path: &Path, offset: usize, lossy: &str, sources: &mut Sources) -> Diagnostic {
        let id = sources.add(path.display().to_string(), lossy.to_string());
        let len = lossy[offset..].chars().next().map_or(0, char::len_utf8);
        Diagnostic::error(
            codes::NOT_UTF8,
            format!("{} is not UTF-8 text", path.display()),
        )
        .with_primary(
            Span::new(id, offset, offset + len),
            format!("byte {offset} is not valid UTF-8"),
        )
        .with_help("save the file as UTF-8")
    }
}

/// Placeholder until the PDDL checker lands: loads nothing.
fn check_pddl(_files: &[PathBuf], _sources: &mut Sources) -> Vec<Diagnostic> {
    Vec::new()
}

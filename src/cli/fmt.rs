//! `cindy fmt FILE... [--write | --check]` — print KB files in canonical form.
//!
//! A file with syntax errors is never rewritten: its diagnostics are printed
//! instead, since the tree would lack the items that did not parse.

use super::check::kb_io::Utf8ReportingLoader;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::Diagnostic;
use crate::source::{FileLoader, LoadError, Sources};
use crate::syntax::kb::{ParseOptions, format::format_file, parse};
use std::path::PathBuf;

/// Arguments of `cindy fmt`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The .kb files to format (directories are searched recursively for
    /// .kb files, as `cindy check` does).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Rewrite the files in place instead of printing them.
    #[arg(long, conflicts_with = "check")]
    write: bool,
    /// Print nothing; exit 1 if some file is not in canonical form.
    #[arg(long)]
    check: bool,
    /// Deepest nesting of terms accepted.
    #[arg(long, default_value_t = ParseOptions::DEFAULT_MAX_DEPTH)]
    max_depth: usize,
    /// Output format of diagnostics.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// Runs the formatter and returns the exit status.
pub fn run(args: Args) -> u8 {
    let mut sources = Sources::new();
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
    let mut status = EXIT_OK;
    let options = ParseOptions {
        max_depth: args.max_depth,
        ..ParseOptions::default()
    };
    let (files, missing) = super::fs::collect_files(&args.files, &["kb"]);
    if !missing.is_empty() {
        for unreadable in &missing {
            eprintln!("error: cannot format {unreadable}");
        }
        return EXIT_USAGE;
    }
    for path in &files {
        let loader = Utf8ReportingLoader::default();
        let text = match loader.load(path) {
            Ok(text) => text,
            Err(LoadError::NotUtf8 { .. }) => {
                diagnostics.extend(loader.not_utf8_diagnostics(&mut sources));
                status = EXIT_ERRORS;
                continue;
            }
            Err(error) => {
                eprintln!("error: cannot read {}: {error}", path.display());
                return EXIT_USAGE;
            }
        };
        let id = sources.add(path.display().to_string(), text);
        let (file, found) = parse(&sources.get(id).text, id, &options);
        let has_errors = found.iter().any(Diagnostic::is_error);
        diagnostics.extend(found);
        if has_errors {
            status = EXIT_ERRORS;
            continue;
        }
        let original = &sources.get(id).text;
        let formatted = format_file(original, &file);
        if args.check {
            if formatted != *original {
                eprintln!("{} is not formatted", path.display());
                status = EXIT_ERRORS;
            }
        } else if args.write {
            if formatted != *original
                && let Err(e) = std::fs::write(path, &formatted)
            {
                eprintln!("error: cannot write {}: {e}", path.display());
                status = EXIT_ERRORS;
            }
        } else {
            print!("{formatted}");
        }
    }
    crate::diag::sort(&mut diagnostics);
    if !diagnostics.is_empty() {
        print_diagnostics(&diagnostics, &sources, args.format);
    }
    status
}

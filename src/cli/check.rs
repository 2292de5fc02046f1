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
    diagnostics.extend(check_kb(&kb_files, &mut sources));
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

/// Placeholder until the KB checker lands: loads nothing.
fn check_kb(_files: &[PathBuf], _sources: &mut Sources) -> Vec<Diagnostic> {
    Vec::new()
}

/// Placeholder until the PDDL checker lands: loads nothing.
fn check_pddl(_files: &[PathBuf], _sources: &mut Sources) -> Vec<Diagnostic> {
    Vec::new()
}

//! `cindy test [DIR] [--bless]` — golden tests for KB authors: runs every
//! `*.scenario` in DIR (default `domains/usar/scenarios`), compares the
//! transcript and outcome with the stored `*.expected` next to it, prints a
//! readable diff for each mismatch and exits non-zero on any. `--bless`
//! writes the new output as the expectation.

use super::output::Format;
use super::run::run_scenario;
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::agent::RunConfig;
use similar::{ChangeTag, TextDiff};
use std::path::{Path, PathBuf};

/// Arguments of `cindy test`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The directory of scenarios, or one .scenario file.
    #[arg(default_value = "domains/usar/scenarios")]
    dir: PathBuf,
    /// Accept the new output as the expectation.
    #[arg(long)]
    bless: bool,
}

/// The scenario files of `dir`, sorted; a scenario file named directly is
/// the only one.
fn scenarios(dir: &Path) -> Result<Vec<PathBuf>, String> {
    if dir.is_file() {
        if !super::fs::has_extension(dir, &["scenario"]) {
            return Err(format!("{} is not a .scenario file", dir.display()));
        }
        return Ok(vec![dir.to_path_buf()]);
    }
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| super::fs::has_extension(p, &["scenario"]))
        .collect();
    files.sort();
    Ok(files)
}

/// A unified diff, `-` expected, `+` actual, with a little context.
pub fn diff(expected: &str, actual: &str) -> String {
    let d = TextDiff::from_lines(expected, actual);
    let mut out = String::new();
    for group in d.grouped_ops(2) {
        out.push_str("@@\n");
        for op in group {
            for change in d.iter_changes(&op) {
                let sign = match change.tag() {
                    ChangeTag::Delete => '-',
                    ChangeTag::Insert => '+',
                    ChangeTag::Equal => ' ',
                };
                out.push(sign);
                out.push_str(change.value());
                if change.missing_newline() {
                    out.push('\n');
                }
            }
        }
    }
    out
}

/// Runs `cindy test`.
pub fn run(args: Args) -> u8 {
    let files = match scenarios(&args.dir) {
        Ok(f) if f.is_empty() => {
            eprintln!("error: no .scenario files in {}", args.dir.display());
            return EXIT_USAGE;
        }
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_USAGE;
        }
    };
    let (mut passed, mut failed, mut blessed) = (0, 0, 0);
    for path in &files {
        let name = path.display();
        let Ok((transcript, _)) = run_scenario(path, &RunConfig::default(), None, Format::Human)
        else {
            println!("FAIL {name}: the scenario does not load");
            failed += 1;
            continue;
        };
        let actual = transcript.to_string();
        let expected_path = path.with_extension("expected");
        let expected = std::fs::read_to_string(&expected_path).ok();
        let broken = !transcript.outcome.failed_expectations.is_empty();
        if args.bless {
            if let Err(e) = std::fs::write(&expected_path, &actual) {
                eprintln!("error: cannot write {}: {e}", expected_path.display());
                return EXIT_ERRORS;
            }
            if expected.as_deref() != Some(actual.as_str()) {
                blessed += 1;
                println!("blessed {}", expected_path.display());
            }
        }
        match expected {
            _ if broken => {
                failed += 1;
                println!(
                    "FAIL {name}: {}",
                    transcript.outcome.failed_expectations.join("; ")
                );
            }
            _ if args.bless => passed += 1,
            Some(e) if e == actual => {
                passed += 1;
                println!("ok   {name}");
            }
            Some(e) => {
                failed += 1;
                println!(
                    "FAIL {name}: the transcript differs from {}\n{}",
                    expected_path.display(),
                    diff(&e, &actual)
                );
            }
            None => {
                failed += 1;
                println!(
                    "FAIL {name}: no {} (run `cindy test {} --bless` to accept the output)",
                    expected_path.display(),
                    args.dir.display()
                );
            }
        }
    }
    println!(
        "{passed} passed, {failed} failed{}",
        if args.bless {
            format!(", {blessed} blessed")
        } else {
            String::new()
        }
    );
    if failed == 0 { EXIT_OK } else { EXIT_ERRORS }
}

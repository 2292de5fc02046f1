//! Output formats shared by every subcommand.

use crate::diag::{self, Diagnostic};
use crate::source::Sources;
use std::io::IsTerminal;

/// How a subcommand prints its results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum Format {
    /// Text for people (coloured on a terminal).
    #[default]
    Human,
    /// JSON for editors and scripts.
    Json,
}

/// Whether stderr wants colour: a terminal, and `NO_COLOR` unset.
pub fn stderr_color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Prints diagnostics to stderr (human) or stdout (JSON, one array).
pub fn print_diagnostics(diagnostics: &[Diagnostic], sources: &Sources, format: Format) {
    match format {
        Format::Human => {
            eprint!("{}", diag::render(diagnostics, sources, stderr_color()));
        }
        Format::Json => {
            let json = diag::to_json(diagnostics, sources);
            println!(
                "{}",
                serde_json::to_string_pretty(&json).unwrap_or_else(|_| "[]".into())
            );
        }
    }
}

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

/// The caps on diagnostics of this run (`--max-diagnostics`,
/// `--max-file-diagnostics`), set once by [`super::main`].
static CAPS: std::sync::OnceLock<diag::Caps> = std::sync::OnceLock::new();

/// Sets the caps every printed batch of diagnostics is held to.
pub fn set_caps(caps: diag::Caps) {
    let _ = CAPS.set(caps);
}

/// `diagnostics` under this run's caps: the first of each file and code,
/// then one "… and N more" note for the rest.
pub fn capped(diagnostics: &[Diagnostic], sources: &Sources) -> Vec<Diagnostic> {
    diag::cap(
        diagnostics,
        sources,
        CAPS.get().copied().unwrap_or_default(),
    )
}

/// Prints diagnostics to stderr (human) or stdout (JSON, one array), held
/// to this run's caps.
pub fn print_diagnostics(diagnostics: &[Diagnostic], sources: &Sources, format: Format) {
    let diagnostics = &capped(diagnostics, sources);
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

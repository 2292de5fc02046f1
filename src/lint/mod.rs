//! Lints over knowledge bases: one file per lint, one registry table of codes.

use crate::diag::Diagnostic;
use crate::syntax::kb::LoadedKb;

/// Runs every lint over a loaded knowledge base.
pub fn check(_kb: &LoadedKb) -> Vec<Diagnostic> {
    Vec::new()
}

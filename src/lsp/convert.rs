//! The project's [`Diagnostic`]s as LSP diagnostics: the same code, message,
//! labels, help and notes that `cindy check` prints.

use crate::diag::{Diagnostic, Severity};
use crate::source::Span;
use lsp_types::{
    DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Range, Uri,
};

/// Where a span is in the editor's terms.
pub type Locate<'a> = dyn Fn(Span) -> Option<(Uri, Range)> + 'a;

/// The LSP form of `diagnostic`, with the URI of the file it belongs to;
/// `None` for a diagnostic that points nowhere (an entry file that does not
/// exist).
pub fn diagnostic(
    diagnostic: &Diagnostic,
    locate: &Locate,
) -> Option<(Uri, lsp_types::Diagnostic)> {
    let primary = diagnostic.labels.iter().find(|l| l.primary)?;
    let (uri, range) = locate(primary.span)?;
    let mut message = diagnostic.message.clone();
    if !primary.message.is_empty() {
        message.push_str(&format!(": {}", primary.message));
    }
    if let Some(help) = &diagnostic.help {
        message.push_str(&format!("\nhelp: {help}"));
    }
    for note in &diagnostic.notes {
        message.push_str(&format!("\nnote: {note}"));
    }
    let related: Vec<DiagnosticRelatedInformation> = diagnostic
        .labels
        .iter()
        .filter(|l| !std::ptr::eq(*l, primary))
        .filter_map(|l| {
            let (uri, range) = locate(l.span)?;
            Some(DiagnosticRelatedInformation {
                location: Location { uri, range },
                message: if l.message.is_empty() {
                    "here".into()
                } else {
                    l.message.clone()
                },
            })
        })
        .collect();
    let severity = match diagnostic.severity {
        Severity::Error => DiagnosticSeverity::ERROR,
        Severity::Warning => DiagnosticSeverity::WARNING,
        Severity::Note => DiagnosticSeverity::INFORMATION,
    };
    let lsp = lsp_types::Diagnostic {
        range,
        severity: Some(severity),
        code: Some(NumberOrString::String(diagnostic.code.to_string())),
        source: Some("cindy".into()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..Default::default()
    };
    Some((uri, lsp))
}

//! Caps on floods of diagnostics.
//!
//! A file of 300,000 repeated facts or a million stray brackets is one
//! mistake repeated, not a million things to read: past a limit per code
//! and file, and past a limit per file, diagnostics are counted instead of
//! kept, and each (file, code) that lost some gets one note
//! "… and N more W0208 in FILE". Every front end's findings pass through
//! [`cap`] on their way to be printed, and the hot producers (lints, the
//! PDDL lowerer) use a [`Capper`] as they go so a flood is never held in
//! memory in full.

use super::{Diagnostic, Severity};
use crate::source::{SourceId, Sources};
use rustc_hash::FxHashMap;

/// How many diagnostics are kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Caps {
    /// Most diagnostics of one code in one file (0: no limit).
    pub per_code: usize,
    /// Most diagnostics in one file, whatever their codes (0: no limit).
    pub per_file: usize,
}

impl Caps {
    /// The default per-code limit (`--max-diagnostics`).
    pub const DEFAULT_PER_CODE: usize = 50;
    /// The default per-file limit (`--max-file-diagnostics`).
    pub const DEFAULT_PER_FILE: usize = 200;

    /// No limit at all.
    pub const NONE: Caps = Caps {
        per_code: 0,
        per_file: 0,
    };
}

impl Default for Caps {
    fn default() -> Caps {
        Caps {
            per_code: Caps::DEFAULT_PER_CODE,
            per_file: Caps::DEFAULT_PER_FILE,
        }
    }
}

/// Where a diagnostic counts: its primary label's source (`None`: no span).
type FileKey = Option<SourceId>;

/// Keeps diagnostics under [`Caps`] as they arrive and counts the rest.
#[derive(Debug, Default)]
pub struct Capper {
    caps: Option<Caps>,
    kept: Vec<Diagnostic>,
    per_code: FxHashMap<(FileKey, &'static str), usize>,
    per_file: FxHashMap<FileKey, usize>,
    dropped: FxHashMap<(FileKey, &'static str), (Severity, usize)>,
}

impl Capper {
    /// A capper under `caps`.
    pub fn new(caps: Caps) -> Capper {
        Capper {
            caps: Some(caps),
            ..Capper::default()
        }
    }

    /// Keeps `d` if its file and code are under the caps, else counts it.
    pub fn push(&mut self, d: Diagnostic) {
        if self.admit(&d) {
            self.kept.push(d);
        }
    }

    /// Whether `d` is under the caps (counted as kept), or else counts it
    /// as dropped.
    fn admit(&mut self, d: &Diagnostic) -> bool {
        let caps = self.caps.unwrap_or_default();
        let file = d.primary_span().map(|s| s.source);
        let code = self.per_code.entry((file, d.code)).or_default();
        let in_file = self.per_file.entry(file).or_default();
        let over = |count: usize, limit: usize| limit > 0 && count >= limit;
        if over(*code, caps.per_code) || over(*in_file, caps.per_file) {
            let entry = self
                .dropped
                .entry((file, d.code))
                .or_insert((d.severity, 0));
            entry.1 += 1;
            return false;
        }
        *code += 1;
        *in_file += 1;
        true
    }

    /// How many diagnostics were counted and not kept.
    pub fn dropped(&self) -> usize {
        self.dropped.values().map(|(_, n)| n).sum()
    }

    /// The kept diagnostics, then one note per (file, code) that lost
    /// some, in file and code order.
    pub fn finish(self, sources: &Sources) -> Vec<Diagnostic> {
        let mut out = self.kept;
        let mut dropped: Vec<_> = self.dropped.into_iter().collect();
        dropped.sort_by_key(|((file, code), _)| (*file, *code));
        for ((file, code), (_, count)) in dropped {
            let place = file.map_or_else(String::new, |id| format!(" in {}", sources.get(id).name));
            out.push(
                Diagnostic::new(
                    Severity::Note,
                    code,
                    format!("… and {count} more {code}{place}"),
                )
                .with_help("fix the ones shown first; `--max-diagnostics 0` shows every one"),
            );
        }
        out
    }
}

/// Keeps, in position order, the first diagnostics of each file and code
/// under `caps`, adding one "… and N more" note per (file, code) that lost
/// some. Only the kept ones are copied.
pub fn cap(diagnostics: &[Diagnostic], sources: &Sources, caps: Caps) -> Vec<Diagnostic> {
    let mut order: Vec<&Diagnostic> = diagnostics.iter().collect();
    order.sort_by(|a, b| super::order(a, b));
    let mut capper = Capper::new(caps);
    for d in order {
        if capper.admit(d) {
            capper.kept.push(d.clone());
        }
    }
    capper.finish(sources)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::Span;

    fn flood(sources: &mut Sources, n: usize) -> Vec<Diagnostic> {
        let id = sources.add("a.kb", "x".repeat(n));
        (0..n)
            .map(|i| {
                let code = if i % 2 == 0 { "E0001" } else { "W0002" };
                Diagnostic::new(
                    if i % 2 == 0 {
                        Severity::Error
                    } else {
                        Severity::Warning
                    },
                    code,
                    "m",
                )
                .with_primary(Span::new(id, i, i + 1), "")
            })
            .collect()
    }

    #[test]
    fn keeps_the_first_of_each_code_and_counts_the_rest() {
        let mut sources = Sources::new();
        let all = flood(&mut sources, 1000);
        let caps = Caps {
            per_code: 10,
            per_file: 0,
        };
        let out = cap(&all, &sources, caps);
        assert_eq!(out.len(), 22);
        assert_eq!(out[20].message, "… and 490 more E0001 in a.kb");
        assert_eq!(out[21].message, "… and 490 more W0002 in a.kb");
        assert!(
            out[..20]
                .iter()
                .all(|d| d.primary_span().unwrap().start < 20)
        );
    }

    #[test]
    fn the_file_cap_holds_across_codes() {
        let mut sources = Sources::new();
        let all = flood(&mut sources, 1000);
        let caps = Caps {
            per_code: 100,
            per_file: 15,
        };
        let out = cap(&all, &sources, caps);
        assert_eq!(
            out.iter().filter(|d| d.severity != Severity::Note).count(),
            15
        );
        let counted: usize = out
            .iter()
            .filter(|d| d.severity == Severity::Note)
            .map(|d| {
                d.message
                    .split(' ')
                    .nth(2)
                    .unwrap()
                    .parse::<usize>()
                    .unwrap()
            })
            .sum();
        assert_eq!(counted, 985);
    }

    #[test]
    fn no_caps_keeps_everything() {
        let mut sources = Sources::new();
        let all = flood(&mut sources, 300);
        assert_eq!(cap(&all, &sources, Caps::NONE).len(), 300);
    }
}

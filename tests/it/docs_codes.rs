//! The registry of diagnostic codes (`cindy::codes`) is complete and
//! documented: every code literal in `src/` is in it, each entry is in
//! `docs/diagnostics.md` and names a document section that exists.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// A file's text before its unit tests (codes made up for tests are not
/// the program's).
fn without_tests(text: &str) -> &str {
    text.find("#[cfg(test)]").map_or(text, |at| &text[..at])
}

/// Every `"E0123"`/`"W0123"` literal in a text.
fn code_literals(text: &str) -> Vec<String> {
    let bytes = text.as_bytes();
    let mut found = Vec::new();
    for i in 0..bytes.len().saturating_sub(6) {
        let window = &bytes[i..i + 7];
        if window[0] == b'"'
            && (window[1] == b'E' || window[1] == b'W')
            && window[2..6].iter().all(u8::is_ascii_digit)
            && window[6] == b'"'
        {
            found.push(text[i + 1..i + 6].to_string());
        }
    }
    found
}

fn source_codes() -> BTreeSet<(String, PathBuf)> {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    let mut codes = BTreeSet::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for code in code_literals(without_tests(&text)) {
            codes.insert((code, file.clone()));
        }
    }
    codes
}

#[test]
fn every_code_in_the_sources_is_registered() {
    let registered: BTreeSet<&str> = cindy::codes::all().iter().map(|c| c.code).collect();
    let missing: Vec<String> = source_codes()
        .into_iter()
        .filter(|(code, _)| !registered.contains(code.as_str()))
        .map(|(code, file)| format!("{code} ({})", file.display()))
        .collect();
    assert!(
        missing.is_empty(),
        "codes emitted but not in src/codes.rs: {missing:?}"
    );
}

#[test]
fn every_registered_code_is_in_the_sources() {
    let used: BTreeSet<String> = source_codes()
        .into_iter()
        .filter(|(_, file)| !file.ends_with("src/codes.rs"))
        .map(|(code, _)| code)
        .collect();
    for c in cindy::codes::all() {
        assert!(
            used.contains(c.code),
            "{} is registered but defined nowhere",
            c.code
        );
    }
}

#[test]
fn codes_are_unique_and_their_letter_is_their_severity() {
    let mut seen = BTreeSet::new();
    for c in cindy::codes::all() {
        assert!(seen.insert(c.code), "{} registered twice", c.code);
        let letter = match c.severity {
            cindy::diag::Severity::Error => 'E',
            cindy::diag::Severity::Warning => 'W',
            cindy::diag::Severity::Note => 'N',
        };
        assert!(c.code.starts_with(letter), "{}: {}", c.code, c.severity);
        assert!(!c.summary.is_empty(), "{} has no summary", c.code);
    }
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces
/// to hyphens.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

#[test]
fn every_code_names_a_section_that_exists() {
    for c in cindy::codes::all() {
        let (file, section) = c.doc.split_once('#').unwrap_or((c.doc, ""));
        let text = std::fs::read_to_string(root().join(file))
            .unwrap_or_else(|e| panic!("{}: {file}: {e}", c.code));
        if section.is_empty() {
            continue;
        }
        let headings: Vec<String> = text
            .lines()
            .filter(|l| l.starts_with('#'))
            .map(|l| anchor(l.trim_start_matches('#')))
            .collect();
        assert!(
            headings.iter().any(|h| h == section),
            "{}: no section #{section} in {file} (headings: {headings:?})",
            c.code
        );
    }
}

#[test]
fn diagnostics_doc_is_the_registry() {
    let path = root().join("docs/diagnostics.md");
    let expected = cindy::codes::markdown();
    if std::env::var_os("CINDY_BLESS_DOCS").is_some() {
        std::fs::write(&path, &expected).unwrap();
    }
    let actual = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        actual == expected,
        "docs/diagnostics.md differs from src/codes.rs; after reading the change, \
         regenerate it with CINDY_BLESS_DOCS=1 cargo test --test it docs_codes"
    );
}

#[test]
fn explain_prints_a_code_and_refuses_an_unknown_one() {
    let (status, out, _) = crate::common::cindy(&["explain", "e0404"]);
    assert_eq!(status, 0);
    assert!(out.starts_with("E0404 error: "), "{out}");
    assert!(out.contains("docs/kb-language.md#diagnostics"), "{out}");
    let (status, _, err) = crate::common::cindy(&["explain", "E9999"]);
    assert_eq!(status, 1);
    assert!(err.contains("no diagnostic code `E9999`"), "{err}");
    let (status, out, _) = crate::common::cindy(&["explain", "--list"]);
    assert_eq!(status, 0);
    assert_eq!(out.lines().count(), cindy::codes::all().len());
}

//! Several things found by one step are said once, with their number and
//! the noun's plural, in both shipped KBs.

use crate::nl_support::build;
use cindy::dialogue::Dialogue;
use cindy::nl::discourse::NoMap;
use cindy::nl::sem::Sem;
use cindy::source::SourceId;
use cindy::syntax::kb::ast::KbFile;
use cindy::syntax::kb::{ParseOptions, parse};

fn found(kind: &str, n: i64) -> Sem {
    let term = Sem::app("found", vec![Sem::sym(kind)]);
    let said = if n == 1 {
        term
    } else {
        Sem::app("several", vec![term, Sem::Int(n)])
    };
    Sem::app("report", vec![said])
}

fn phrases(files: &[KbFile], kind: &str, counts: &[i64]) -> Vec<String> {
    let (kb, beliefs) = build(files);
    let dialogue = Dialogue::new(&kb, &NoMap, beliefs);
    counts
        .iter()
        .map(|n| dialogue.phrase(&found(kind, *n)).unwrap_or_default())
        .collect()
}

#[test]
fn several_finds_are_said_once_with_their_number() {
    let usar = crate::nl_support::shipped_files();
    assert_eq!(
        phrases(&usar, "medkit", &[1, 2, 12, 13]),
        [
            "I found a medkit.",
            "I found two medkits.",
            "I found twelve medkits.",
            "I found 13 medkits."
        ]
    );
}

#[test]
fn a_declared_plural_is_used() {
    let mut files = crate::nl_support::shipped_files();
    let extra = "section generation {\n    noun(box, \"box\", \"boxes\").\n}\n";
    let (file, d) = parse(extra, SourceId(0), &ParseOptions::default());
    assert!(d.is_empty(), "{d:?}");
    files.push(file);
    assert_eq!(phrases(&files, "box", &[3]), ["I found three boxes."]);
}

#[test]
fn a_kb_without_a_count_template_says_the_single_report_once() {
    let counted = found("medkit", 3);
    assert_eq!(
        cindy::goals::without_count(&counted),
        Some(found("medkit", 1))
    );
    assert_eq!(cindy::goals::without_count(&found("medkit", 1)), None);
}

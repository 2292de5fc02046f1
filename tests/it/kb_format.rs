//! The canonical printer: parse → format → parse gives the same tree
//! (spans aside), formatting is idempotent, comments survive, and the shipped
//! KB and the good fixtures are already in canonical form.

use crate::common::cases::{Cases, files_deep};
use cindy::source::Sources;
use cindy::syntax::kb::ast::KbFile;
use cindy::syntax::kb::format::format_file;
use cindy::syntax::kb::{ParseOptions, parse};
use std::path::Path;

fn parse_clean(name: &str, text: &str) -> KbFile {
    let mut sources = Sources::new();
    let id = sources.add(name, text.to_string());
    let (file, diags) = parse(text, id, &ParseOptions::default());
    let errors: Vec<_> = diags.iter().filter(|d| d.is_error()).collect();
    assert!(errors.is_empty(), "{name}: {errors:?}\n{text}");
    file
}

/// The tree without spans: spans are `#[serde(skip)]`.
fn shape(file: &KbFile) -> serde_json::Value {
    serde_json::to_value(file).expect("serialise")
}

/// Whether `text` parses without errors; the bad fixtures whose mistakes
/// are not syntax errors are part of the corpus too.
fn parses(text: &str) -> bool {
    let mut sources = Sources::new();
    let id = sources.add("x", text.to_string());
    let (_, diags) = parse(text, id, &ParseOptions::default());
    diags.iter().all(|d| !d.is_error())
}

/// Parse → format → parse gives the same tree, and formatting again
/// changes nothing; `false` when `path` does not parse.
fn round_trips(path: &Path) -> bool {
    let name = path.display().to_string();
    let Ok(text) = std::fs::read_to_string(path) else {
        return false; // the fixtures of text that is not UTF-8
    };
    if !parses(&text) {
        return false;
    }
    let first = parse_clean(&name, &text);
    let printed = format_file(&text, &first);
    let second = parse_clean(&name, &printed);
    assert_eq!(shape(&first), shape(&second), "{name}:\n{printed}");
    let again = format_file(&printed, &second);
    assert_eq!(printed, again, "{name}: formatting is not idempotent");
    true
}

/// The file at `path` is in canonical form.
fn is_canonical(path: &Path) {
    let text = std::fs::read_to_string(path).expect("read");
    let file = parse_clean(&path.display().to_string(), &text);
    assert_eq!(
        format_file(&text, &file),
        text,
        "{} is not canonical",
        path.display()
    );
}

/// Every .kb text that parses without errors: the shipped KB, the good
/// fixtures and those bad fixtures whose mistakes are not syntax errors.
#[test]
fn parse_format_parse_gives_the_same_tree() {
    let mut cases = Cases::new();
    let mut parsed = 0;
    let mut case = |path: &Path| {
        cases.run(path, || {
            if round_trips(path) {
                parsed += 1;
            }
        })
    };
    for dir in ["kb", "tests/fixtures/kb"] {
        files_deep(dir, "kb").iter().for_each(|p| case(p));
    }
    cases.finish(25);
    assert!(parsed >= 25, "corpus too small: {parsed}");
}

#[test]
fn the_shipped_kb_and_good_fixtures_are_canonical() {
    let mut cases = Cases::new();
    let mut case = |path: &Path| cases.run(path, || is_canonical(path));
    for dir in ["kb", "tests/fixtures/kb/ok"] {
        files_deep(dir, "kb").iter().for_each(|p| case(p));
    }
    cases.finish(10);
}

#[test]
fn formatting_normalises_layout_and_keeps_comments() {
    let text = "% people\ncommander( cmdrX ).   % the boss\n\n\n\n/* rank */ rank:commander(A),crewman(B)=>outranks(A,B).\nx :p( X ) , not q(X)=> r( X ) . % end\n% last\n";
    let file = parse_clean("t.kb", text);
    insta::assert_snapshot!(format_file(text, &file), @r"
    % people
    commander(cmdrX). % the boss

    /* rank */
    rank: commander(A), crewman(B) => outranks(A, B).
    x: p(X), not q(X) => r(X). % end
    % last
    ");
}

#[test]
fn numbers_strings_and_operators_keep_their_meaning() {
    let text =
        "p(1.0, -2, - 3, -(4), 2 - (3 - 4), (2 - 3) - 4, 2 * (3 + 4), -(X + 1), \"a\\nb\", 1e0).\n";
    // `1e0` is not a number: the text is a syntax error after `1`.
    let mut sources = Sources::new();
    let id = sources.add("t.kb", text);
    let (_, diags) = parse(text, id, &ParseOptions::default());
    assert_eq!(diags.len(), 1);
    let text =
        "p(1.0, -2, - 3, -(4), 2 - (3 - 4), (2 - 3) - 4, 2 * (3 + 4), -(X + 1), \"a\\nb\").\n";
    let file = parse_clean("t.kb", text);
    insta::assert_snapshot!(format_file(text, &file), @r#"p(1.0, -2, -3, -(4), 2 - (3 - 4), 2 - 3 - 4, 2 * (3 + 4), -(X + 1), "a\nb")."#);
}

#[test]
fn comments_inside_rules_and_sections_stay_in_place() {
    let text = "% top\nr1 [0.9]: % why\n  p(X), % first\n  % about q\n  q(X, Y),\n  not s(Y) => t(X), % first head\n  /* second */ u(Y).\nsection lexicon { % words\n  w(a). % an a\n  % b next\n  w(b).\n  % the end\n}\nack(_, B, yes, {}) when itk(B, G), % pending\n    G != none := G, % adopt\n    retract itk(B, G).\np(X), q(X, % inside q\n Y) => r(X, Y).\nfact(a, /* inside */ b).\n";
    let first = parse_clean("t.kb", text);
    let printed = format_file(text, &first);
    let second = parse_clean("t.kb", &printed);
    assert_eq!(shape(&first), shape(&second), "{printed}");
    assert_eq!(format_file(&printed, &second), printed, "not idempotent");
    insta::assert_snapshot!(printed, @r"
    % top
    r1 [0.9]: % why
        p(X), % first
        % about q
        q(X, Y),
        not s(Y)
        => t(X), % first head
           /* second */
           u(Y).
    section lexicon { % words
        w(a). % an a
        % b next
        w(b).
        % the end
    }
    ack(_, B, yes, {}) when
        itk(B, G), % pending
        G != none
        := G, % adopt
           retract itk(B, G).
    p(X), % inside q
        q(X, Y)
        => r(X, Y).
    /* inside */
    fact(a, b).
    ");
}

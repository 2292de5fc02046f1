//! Bad lexicon and generation entries get a diagnostic each (file, line,
//! column, what was expected, a hint) and the good entries still load.
//! Every file in tests/fixtures/nl/err/ is a snapshot of its rendered
//! diagnostics.
use cindy::dialogue::DialogueKb;
use cindy::source::Sources;
use cindy::syntax::kb::{ParseOptions, parse};

#[test]
fn bad_entries_are_reported() {
    let dir = crate::nl_support::root().join("tests/fixtures/nl/err");
    let fixtures = crate::nl_support::fixtures(&dir, "kb");
    assert!(!fixtures.is_empty());
    for path in fixtures {
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("x")
            .to_string();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let mut sources = Sources::new();
        let id = sources.add(format!("{name}.kb"), text.clone());
        let (file, syntax) = parse(&text, id, &ParseOptions::default());
        assert!(
            syntax.is_empty(),
            "{name}: the fixture must parse: {syntax:?}"
        );
        let (kb, mut diags) = DialogueKb::from_files(&[&file]);
        cindy::diag::sort(&mut diags);
        assert!(!diags.is_empty());
        // The good entries survive.
        assert!(!kb.lexicon.lookup("medkit").is_empty() || name != "bad_entries");
        let rendered = cindy::diag::render(&diags, &sources, false);
        insta::with_settings!({ snapshot_path => "snapshots/nl", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(name, rendered);
        });
    }
}

//! Hostile inputs get diagnostics, never a crash, a hang or a stack overflow.

use cindy::diag::{Diagnostic, render};
use cindy::source::Sources;
use cindy::syntax::kb::{ParseOptions, parse};

fn parse_text(text: &str) -> (usize, Vec<Diagnostic>, Sources) {
    let mut sources = Sources::new();
    let id = sources.add("hostile.kb", text.to_string());
    let (file, diags) = parse(text, id, &ParseOptions::default());
    (file.items.len(), diags, sources)
}

/// Runs `f` on a thread with the 2 MiB stack test threads get by default,
/// so the guarantee does not depend on the main thread's larger stack.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .expect("spawn")
        .join()
        .expect("no panic")
}

#[test]
fn nesting_at_the_limit_parses_on_a_small_stack() {
    let depth = ParseOptions::DEFAULT_MAX_DEPTH - 1;
    let (items, diags) = on_small_stack(move || {
        let text = format!("p({}x{}).", "f(".repeat(depth), ")".repeat(depth));
        let (items, diags, _) = parse_text(&text);
        (items, diags)
    });
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(items, 1);
}

#[test]
fn nesting_100_000_deep_is_a_diagnostic() {
    let text = format!("p({}x{}).\nq.", "f(".repeat(100_000), ")".repeat(100_000));
    let (items, diags, sources) = on_small_stack(move || parse_text(&text));
    let shown = render(&diags, &sources, false);
    assert_eq!(diags.len(), 1, "{shown}");
    assert_eq!(diags[0].code, "E0102");
    assert!(shown.contains("hostile.kb:1:"), "{shown}");
    assert_eq!(items, 1, "the next item still parses");
}

#[test]
fn long_operator_chains_hit_the_same_limit() {
    let text = format!("x: p(X), N = X{} => q(N).\n", " + 1".repeat(200_000));
    let (_, diags, _) = on_small_stack(move || parse_text(&text));
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].code, "E0102");
    let text = format!("p({}1).\n", "- ".repeat(200_000));
    let (_, diags, _) = on_small_stack(move || parse_text(&text));
    assert_eq!(diags[0].code, "E0102");
}

#[test]
fn a_ten_megabyte_line_parses_or_gets_one_diagnostic() {
    let name = "a".repeat(10 << 20);
    let text = format!("p({name}). q(b).");
    let (items, diags, _) = parse_text(&text);
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(items, 2);

    let text = format!("p(a) {}.\nq(b).\n", "@".repeat(10 << 20));
    let (items, diags, _) = parse_text(&text);
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].code, "E0101");
    assert_eq!(items, 1, "the next line still parses");
}

#[test]
fn a_long_string_and_a_long_number_are_handled() {
    // One megabyte each: the ten-megabyte line above covers the size itself.
    let text = format!("p(\"{}\").\n", "x".repeat(1 << 20));
    let (items, diags, _) = parse_text(&text);
    assert!(diags.is_empty());
    assert_eq!(items, 1);
    let text = format!("p({}).\nq({}.5).\n", "9".repeat(1 << 20), "9".repeat(400));
    let (_, diags, _) = parse_text(&text);
    let codes: Vec<_> = diags.iter().map(|d| d.code).collect();
    assert_eq!(codes, ["E0106", "E0106"]);
}

#[test]
fn empty_and_comment_only_files_get_a_warning() {
    for text in ["", "   \n\n", "% only a comment\n", "/* block */"] {
        let (items, diags, _) = parse_text(text);
        assert_eq!(items, 0);
        assert_eq!(diags.len(), 1, "{text:?}");
        assert_eq!(diags[0].code, "W0107");
    }
}

#[test]
fn control_characters_nul_bytes_and_a_bom_are_handled() {
    let (items, diags, _) = parse_text("\u{feff}p(a).\n");
    assert_eq!((items, diags.len()), (1, 0));
    let (_, diags, _) = parse_text("p(a)\0.\nq(\u{7}).\n");
    assert_eq!(diags.len(), 2);
    assert!(diags.iter().all(|d| d.code == "E0101"));
}

#[test]
fn a_file_that_is_not_utf8_is_an_error_at_its_include() {
    use cindy::source::{FileLoader, LoadError};
    use cindy::syntax::kb::{LoadOptions, load};
    use std::path::{Path, PathBuf};
    struct Latin1;
    impl FileLoader for Latin1 {
        fn load(&self, path: &Path) -> Result<String, LoadError> {
            if path.ends_with("main.kb") {
                Ok("include \"latin1.kb\".\n".into())
            } else {
                Err(LoadError::NotUtf8 { offset: 7 })
            }
        }
    }
    let mut sources = Sources::new();
    let (kb, diags) = load(
        &[PathBuf::from("kb/main.kb")],
        &Latin1,
        &mut sources,
        &LoadOptions::with_root("kb"),
    );
    assert_eq!(kb.files.len(), 1);
    let shown = render(&diags, &sources, false);
    assert_eq!(diags.len(), 1, "{shown}");
    assert_eq!(diags[0].code, "E0103");
    assert!(
        shown.contains("kb/main.kb:1:9") && shown.contains("offset 7"),
        "{shown}"
    );
}

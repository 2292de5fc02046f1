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

//! Lowering KB files into the engine: what is accepted, and the
//! diagnostics for what the engine cannot run.

use cindy::logic::{Config, Engine, lower};
use cindy::source::Sources;
use cindy::syntax::kb::{ParseOptions, parse};

fn lower_text(text: &str) -> String {
    let mut sources = Sources::new();
    let id = sources.add("test.kb", text);
    let (file, parse_diags) = parse(text, id, &ParseOptions::default());
    assert!(parse_diags.is_empty(), "{parse_diags:?}");
    let mut store = cindy::logic::TermStore::new();
    let (lowered, mut diags) = lower(&mut store, &[&file]);
    if diags.is_empty() {
        match Engine::new(store, &lowered.program, Config::default()) {
            Ok(mut e) => {
                if let Err(err) = e.load(lowered.facts) {
                    diags.push(err.to_diagnostic());
                } else {
                    return e
                        .facts()
                        .iter()
                        .map(|(f, c)| format!("{} {c}\n", e.store().show(*f)))
                        .collect();
                }
            }
            Err(found) => diags = found,
        }
    }
    cindy::diag::render(&diags, &sources, false)
}

#[test]
fn facts_rules_and_builtins_lower_and_run() {
    insta::assert_snapshot!(lower_text(
        "n(1). n(-2). p(\"s\") [0.5, 0.9].\n\
         succ: n(X), Y = X + 1, Y > 0 => m(Y).\n\
         kind: p(X), string(X) => q(X).\n"
    ), @r#"
    m(2) [1]
    n(-2) [1]
    n(1) [1]
    p("s") [0.5, 0.9]
    q("s") [0.5, 0.9]
    "#);
}

#[test]
fn what_the_engine_cannot_run_is_diagnosed() {
    insta::assert_snapshot!(lower_text("p(X).\nq(a) [1.5].\nr: s(X) => t(X + 1).\n"));
}

#[test]
fn unsafe_negation_points_at_the_rule() {
    insta::assert_snapshot!(lower_text("bad: not p(X) => q(a).\n"));
}

/// Unsafe variables and cycles through negation keep one code whoever
/// finds them: the lints of `cindy check` in the text (tests/fixtures/kb/bad
/// expected.txt) and the rule compiler when the KB is loaded unchecked.
#[test]
fn the_compiler_reports_the_lints_codes_for_the_same_fault() {
    for (fixture, code) in [
        ("negation_cycle.kb", "E0206"),
        ("negation_of_itself.kb", "E0206"),
        ("unsafe_comparison.kb", "E0202"),
        ("unsafe_negation.kb", "E0202"),
        ("unsafe_head_variable.kb", "E0201"),
        ("wildcard_in_head.kb", "E0201"),
    ] {
        let path = format!(
            "{}/tests/fixtures/kb/bad/{fixture}",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("the fixture");
        let out = lower_text(&text);
        assert!(out.contains(&format!("[{code}]")), "{fixture}: {out}");
        let (_, _, checked) =
            crate::common::cindy(&["check", &format!("tests/fixtures/kb/bad/{fixture}")]);
        assert!(
            checked.contains(&format!("[{code}]")),
            "{fixture}: {checked}"
        );
    }
}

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

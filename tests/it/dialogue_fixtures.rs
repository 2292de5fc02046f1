//! Every transcript in tests/fixtures/dialogue/ runs through the whole
//! language pipeline (tokens, parse, semantics, references, pragmatic
//! rules, the belief engine with the shipped KB, generation); the full
//! trace of each is a snapshot. Files named `paraphrase_*` and `s*_*` must
//! be understood completely; `not_understood*` files must get an honest
//! "I did not understand" for every turn.
use cindy::nl::discourse::NoMap;

#[test]
fn dialogue_fixtures() {
    let files = crate::nl_support::shipped_files();
    let dir = crate::nl_support::root().join("tests/fixtures/dialogue");
    let fixtures = crate::nl_support::fixtures(&dir, "dlg");
    assert!(
        fixtures.len() >= 15,
        "fixtures missing in {}",
        dir.display()
    );
    // Each fixture is its own case: failures are collected, the walk goes on.
    let mut failures = Vec::new();
    crate::common::cases::each_fixture(
        crate::common::cases::files("tests/fixtures/dialogue", "dlg"),
        |path| {
            let name = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("fixture")
                .to_string();
            let text = std::fs::read_to_string(path).expect("a readable fixture");
            let (kb, beliefs) = crate::nl_support::build(&files);
            let trace = crate::nl_support::run_transcript(&kb, beliefs, &NoMap, &text);
            if name.starts_with("not_understood") {
                let turns = trace.matches("\nH: ").count() + 1;
                let honest = trace.matches("I did not understand").count();
                if honest != turns {
                    failures.push(format!(
                        "{name}: {honest} of {turns} turns not understood:\n{trace}"
                    ));
                }
            } else if trace.contains("not understood") {
                failures.push(format!(
                    "{name} has a sentence the parser did not cover:\n{trace}"
                ));
            }
            // The snapshot keeps its name: no `@file` suffix from the glob.
            insta::with_settings!({ snapshot_path => "snapshots/dialogue", prepend_module_to_snapshot => false, snapshot_suffix => "" }, {
                insta::assert_snapshot!(name, trace);
            });
        },
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

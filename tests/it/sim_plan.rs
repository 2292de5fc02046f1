//! The IPC plan parser: diagnostics snapshots and property tests.

use cindy::diag;
use cindy::source::Sources;
use cindy::syntax::plan::parse_plan;
use proptest::prelude::*;

fn diagnostics_of(name: &str, text: &str) -> String {
    let mut sources = Sources::new();
    let id = sources.add(name, text);
    let (plan, diagnostics) = parse_plan(text, id);
    format!(
        "{}--- steps ---\n{}",
        diag::render(&diagnostics, &sources, false),
        plan
    )
}

#[test]
fn bad_plan_lines_are_reported_with_positions() {
    let text = "; S1 plan\n0.000: (move cindy r1 h1) [4.000]\n4.000 (move cindy h1 r2)\n8.000: (pickup cindy mk1 r2 [1.0]\n9.000: (handover cindy mk1 cmdrZ r2) [x]\n";
    insta::assert_snapshot!(diagnostics_of("bad.plan", text));
}

fn name() -> impl Strategy<Value = String> {
    "[a-z][a-z0-9!_-]{0,6}"
}

proptest! {
    #[test]
    fn printed_plans_parse_back(steps in prop::collection::vec(
        (0u32..100_000, name(), prop::collection::vec(name(), 0..4), prop::option::of(0u32..100_000)), 0..6)) {
        let mut text = String::new();
        for (start, n, args, dur) in &steps {
            text.push_str(&format!("{}.{:03}: ({}", start / 1000, start % 1000, n));
            for a in args { text.push(' '); text.push_str(a); }
            text.push(')');
            if let Some(d) = dur { text.push_str(&format!(" [{}.{:03}]", d / 1000, d % 1000)); }
            text.push('\n');
        }
        let (plan, diags) = parse_plan(&text, cindy::source::SourceId(0));
        prop_assert!(diags.is_empty());
        prop_assert_eq!(plan.to_string(), text);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,80}") {
        let (plan, diags) = parse_plan(&text, cindy::source::SourceId(0));
        for d in &diags {
            let span = d.primary_span().unwrap();
            prop_assert!(span.end as usize <= text.len());
        }
        let _ = plan.to_string();
    }
}

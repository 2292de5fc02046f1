//! `cindy query` and `cindy why` end to end: whole outputs snapshotted.
use crate::common::cindy_report as cindy;

const KB: &str = "tests/fixtures/logic/beliefs.kb";
const FACTS: &str = "tests/fixtures/logic/facts.kb";

#[test]
fn query_lists_matches_with_confidences() {
    insta::assert_snapshot!(cindy(&[
        "query",
        "--kb",
        KB,
        "--facts",
        FACTS,
        "goal(A, P, U)"
    ]));
}

#[test]
fn query_below_threshold_shows_questions() {
    insta::assert_snapshot!(cindy(&[
        "query",
        "--kb",
        KB,
        "--facts",
        FACTS,
        "--threshold",
        "0.75",
        "--format",
        "json",
        "itk(self, G)"
    ]));
}

#[test]
fn why_prints_derivation_trees() {
    insta::assert_snapshot!(cindy(&[
        "why",
        "--kb",
        KB,
        "--facts",
        FACTS,
        "--threshold",
        "0.75",
        "itk(self, G)"
    ]));
}

#[test]
fn why_json() {
    insta::assert_snapshot!(cindy(&[
        "why",
        "--kb",
        KB,
        "--facts",
        FACTS,
        "--format",
        "json",
        "outranks(A, B)"
    ]));
}

#[test]
fn bad_pattern_is_a_diagnostic() {
    insta::assert_snapshot!(cindy(&["query", "--kb", KB, "bel(self, "]));
}

#[test]
fn a_rule_growing_without_bound_is_named() {
    insta::assert_snapshot!(cindy(&[
        "query",
        "--kb",
        "tests/fixtures/logic/grow.kb",
        "--max-depth",
        "8",
        "n(X)"
    ]));
}

#[test]
fn nothing_to_explain() {
    insta::assert_snapshot!(cindy(&["why", "--kb", KB, "bel(nobody, X)"]));
}

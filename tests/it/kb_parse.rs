//! The rule language parses the paper's knowledge as written in DESIGN.md,
//! and the tree it builds is the one the engine and the dialogue stage read.

use cindy::source::Sources;
use cindy::syntax::kb::ast::*;
use cindy::syntax::kb::{ParseOptions, parse};

/// The examples block of DESIGN.md, verbatim.
const DESIGN_EXAMPLES: &str = r"% facts
commander(cmdrX).  commander(cmdrZ).  crewman(self).

% belief rules: body => head, optional name and confidence
adopt:     want(A, bel(self, X)) => bel(self, X).
rank:      commander(A), crewman(B) => outranks(A, B).
deference: outranks(A, B), bel(B, goal(A, P, U)) => itk(B, goal(B, P, U)).
helping [0.8]: goal(R, have(H, X), U), transportable(X), robot(R), human(H)
               => goal(R, deliver(R, H, X), U).
owqg:      goal(A, have(B, X), P), should(at(X, L)) => owqg(A, have(B, X), P),
                                                       owqg_openvar(owqg(A, have(B, X), P), L).

% pragmatic rules: [[UtteranceType(speaker, listener, semantics, modifiers)]]_C := beliefs
stmt(A, B, needs(G, X), {})       := want(A, bel(B, goal(G, have(G, X), normal))).
stmt(A, B, needs(G, X), {really}) := want(A, bel(B, goal(G, have(G, X), high))).
";

fn parse_ok(text: &str) -> KbFile {
    let mut sources = Sources::new();
    let id = sources.add("design.kb", text.to_string());
    let (file, diags) = parse(text, id, &ParseOptions::default());
    assert!(
        diags.is_empty(),
        "{}",
        cindy::diag::render(&diags, &sources, false)
    );
    file
}

#[test]
fn the_design_examples_parse_as_written() {
    let file = parse_ok(DESIGN_EXAMPLES);
    assert_eq!(file.items.len(), 10);
    insta::assert_snapshot!(file.to_string());
}

#[test]
fn a_pragmatic_rule_has_utterance_context_and_effects() {
    let file = parse_ok("confirm: ack(_, B, yes, {}) when itk(B, G) := G, retract itk(B, G).\n");
    let Item::Pragmatic(rule) = &file.items[0] else {
        panic!("not a pragmatic rule: {:?}", file.items[0]);
    };
    assert_eq!(rule.name.as_ref().map(|n| n.name.as_str()), Some("confirm"));
    assert_eq!(rule.utterance.kind.name, "ack");
    assert_eq!(rule.context.len(), 1);
    assert!(
        matches!(&rule.effects[0], Effect::Assert { term } if term.kind == TermKind::Variable("G".into()))
    );
    assert!(matches!(&rule.effects[1], Effect::Retract { .. }));
    insta::assert_json_snapshot!(rule.as_ref());
}

#[test]
fn confidences_points_and_intervals() {
    let file =
        parse_ok("helping [0.8]: p(X) => q(X).\ntrusts(self, cmdrX) [0.6, 0.9].\n[1]: a => b.\n");
    let confidences: Vec<(f64, f64)> = file
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Rule(r) => r.confidence,
            Item::Fact(f) => f.confidence,
            _ => None,
        })
        .map(|c| (c.lo, c.hi))
        .collect();
    assert_eq!(confidences, [(0.8, 0.8), (0.6, 0.9), (1.0, 1.0)]);
}

#[test]
fn spans_point_at_the_authors_text() {
    let text = "% c\nrank: commander(A) => outranks(A, A).\n";
    let file = parse_ok(text);
    let Item::Rule(rule) = &file.items[0] else {
        panic!()
    };
    let name = rule.name.as_ref().expect("named");
    assert_eq!(&text[name.span.range()], "rank");
    assert_eq!(&text[rule.head[0].span.range()], "outranks(A, A)");
    assert_eq!(
        &text[rule.span.range()],
        "rank: commander(A) => outranks(A, A)."
    );
}

#[test]
fn declarations_sections_and_includes() {
    let file = parse_ok(
        "external want(agent, term) from dialogue.\nexternal seen/2.\ninclude \"a b.kb\".\nsection lexicon { noun(\"kit\", kit). }\n",
    );
    let Item::Declaration(d) = &file.items[0] else {
        panic!()
    };
    assert_eq!((d.predicate.name.as_str(), d.arity), ("want", 2));
    assert_eq!(d.origin.as_ref().map(|o| o.name.as_str()), Some("dialogue"));
    let Item::Declaration(d) = &file.items[1] else {
        panic!()
    };
    assert_eq!((d.arity, d.sorts.is_none()), (2, true));
    let Item::Include(i) = &file.items[2] else {
        panic!()
    };
    assert_eq!(i.path, "a b.kb");
    let Item::Section(s) = &file.items[3] else {
        panic!()
    };
    assert_eq!((s.name.name.as_str(), s.entries.len()), ("lexicon", 1));
}

#[test]
fn several_mistakes_in_one_file_are_all_reported() {
    let text = "p(a.\nq(b)) .\nok(c).\nr(X) => .\nfine(d).\n";
    let mut sources = Sources::new();
    let id = sources.add("t.kb", text);
    let (file, diags) = parse(text, id, &ParseOptions::default());
    assert_eq!(diags.len(), 3, "{diags:?}");
    assert_eq!(file.items.len(), 2);
}

//! Behaviour of the belief engine: the paper's rules, recursion, negation,
//! confidences and intentions-to-know, truth maintenance, limits, dumps.

use cindy::logic::test_support::{RuleText, ground};
use cindy::logic::{
    Change, Conf, Config, Engine, LimitKind, Limits, Origin, Program, RuleBuilder, TermId,
    TermStore,
};
use cindy::syntax::kb::ast::CompareOp;

fn engine(store: TermStore, rules: Vec<cindy::logic::Rule>, config: Config) -> Engine {
    match Engine::new(store, &Program { rules }, config) {
        Ok(e) => e,
        Err(d) => panic!("compile failed: {d:?}"),
    }
}

fn facts_text(e: &Engine) -> String {
    e.facts()
        .iter()
        .map(|(f, c)| format!("{} {c}\n", e.store().show(*f)))
        .collect()
}

fn src() -> Origin {
    Origin::Update {
        seq: 0,
        label: String::new(),
    }
}

fn load(e: &mut Engine, facts: &[&str]) {
    let fs: Vec<(TermId, Conf, Origin)> = facts
        .iter()
        .map(|t| (ground(e.store_mut(), t), Conf::ONE, src()))
        .collect();
    if let Err(err) = e.load(fs) {
        panic!("{err}");
    }
}

fn paper_rules(store: &mut TermStore) -> Vec<cindy::logic::Rule> {
    vec![
        RuleBuilder::new(store, "adopt")
            .when("want(A, bel(self, X))")
            .then("bel(self, X)")
            .build(),
        RuleBuilder::new(store, "rank")
            .when("commander(A)")
            .when("crewman(B)")
            .then("outranks(A, B)")
            .build(),
        RuleBuilder::new(store, "deference")
            .when("outranks(A, B)")
            .when("bel(B, goal(A, P, U))")
            .then("itk(B, goal(B, P, U))")
            .build(),
        RuleBuilder::new(store, "helping")
            .conf(Conf::point(0.8))
            .when("goal(R, have(H, X), U)")
            .when("transportable(X)")
            .when("robot(R)")
            .when("human(H)")
            .then("goal(R, deliver(R, H, X), U)")
            .build(),
        RuleBuilder::new(store, "goal")
            .when("bel(self, goal(A, P, U))")
            .then("goal(A, P, U)")
            .build(),
    ]
}

#[test]
fn the_papers_rules_derive_deference_and_helping() {
    let mut store = TermStore::new();
    let rules = paper_rules(&mut store);
    let mut e = engine(
        store,
        rules,
        Config {
            threshold: 0.9,
            ..Config::default()
        },
    );
    load(
        &mut e,
        &[
            "commander(cmdrX)",
            "commander(cmdrZ)",
            "crewman(self)",
            "robot(self)",
            "human(cmdrZ)",
            "transportable(medkit)",
        ],
    );
    let want = ground(
        e.store_mut(),
        "want(cmdrX, bel(self, goal(cmdrZ, have(cmdrZ, medkit), high)))",
    );
    let delta = e
        .assert(want, Conf::ONE, "utterance 1")
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(delta.show(e.store()), @r"
    + bel(self, goal(cmdrZ, have(cmdrZ, medkit), high)) [1]
    + goal(cmdrZ, have(cmdrZ, medkit), high) [1]
    + itk(self, goal(self, have(cmdrZ, medkit), high)) [1]
    + want(cmdrX, bel(self, goal(cmdrZ, have(cmdrZ, medkit), high))) [1]
    ");
    // The robot believes it should get the medkit itself: helping fires,
    // but at 0.8 < 0.9 the conclusion becomes an intention to know.
    let own = ground(
        e.store_mut(),
        "want(cmdrZ, bel(self, goal(self, have(cmdrZ, medkit), high)))",
    );
    let delta = e
        .assert(own, Conf::ONE, "utterance 2")
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(delta.show(e.store()), @r"
    + bel(self, goal(self, have(cmdrZ, medkit), high)) [1]
    + goal(self, have(cmdrZ, medkit), high) [1]
    + itk(self, goal(self, deliver(self, cmdrZ, medkit), high)) [0.8]
    + want(cmdrZ, bel(self, goal(self, have(cmdrZ, medkit), high))) [1]
    ");
    let delta = e
        .retract(own)
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(delta.show(e.store()), @r"
    - bel(self, goal(self, have(cmdrZ, medkit), high)) [1]
    - goal(self, have(cmdrZ, medkit), high) [1]
    - itk(self, goal(self, deliver(self, cmdrZ, medkit), high)) [0.8]
    - want(cmdrZ, bel(self, goal(self, have(cmdrZ, medkit), high))) [1]
    ");
}

#[test]
fn transitive_closure_grows_and_shrinks_exactly() {
    let mut store = TermStore::new();
    let rules = cindy::logic::test_support::transitive_closure(&mut store);
    let mut e = engine(store, rules, Config::default());
    load(
        &mut e,
        &["edge(a, b)", "edge(b, c)", "edge(c, d)", "edge(a, c)"],
    );
    let pa = |e: &Engine| {
        e.facts()
            .iter()
            .filter(|(f, _)| e.store().show(*f).to_string().starts_with("path"))
            .count()
    };
    assert_eq!(pa(&e), 6);
    let bc = ground(e.store_mut(), "edge(b, c)");
    let d = e
        .retract(bc)
        .expect("the update stays within the engine's limits");
    // a->c survives through edge(a, c); b loses c and d.
    insta::assert_snapshot!(d.show(e.store()), @r"
    - edge(b, c) [1]
    - path(b, c) [1]
    - path(b, d) [1]
    ");
    let da = ground(e.store_mut(), "edge(d, a)");
    let d = e
        .assert(da, Conf::ONE, "")
        .expect("the update stays within the engine's limits");
    assert_eq!(d.added.len(), 1 + 8, "{}", d.show(e.store()));
    insta::assert_snapshot!("transitive_closure_dump", e.dump());
}

#[test]
fn negation_is_stratified_and_maintained() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "reach")
            .when("edge(X, Y)")
            .then("reach(X, Y)")
            .build(),
        RuleBuilder::new(&mut store, "unreached")
            .when("node(X)")
            .when("node(Y)")
            .unless("reach(X, Y)")
            .cmp("X", CompareOp::Ne, "Y")
            .then("apart(X, Y)")
            .build(),
    ];
    let mut e = engine(store, rules, Config::default());
    load(&mut e, &["node(a)", "node(b)", "edge(a, b)"]);
    assert!(facts_text(&e).contains("apart(b, a)"));
    assert!(!facts_text(&e).contains("apart(a, b)"));
    let ab = ground(e.store_mut(), "edge(a, b)");
    let d = e
        .retract(ab)
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(d.show(e.store()), @r"
    + apart(a, b) [1]
    - edge(a, b) [1]
    - reach(a, b) [1]
    ");
    let ba = ground(e.store_mut(), "edge(b, a)");
    let d = e
        .assert(ba, Conf::ONE, "")
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(d.show(e.store()), @r"
    + edge(b, a) [1]
    + reach(b, a) [1]
    - apart(b, a) [1]
    ");
}

#[test]
fn a_negative_cycle_is_reported_with_the_rule() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "odd")
            .when("n(X)")
            .unless("even(X)")
            .then("odd(X)")
            .build(),
        RuleBuilder::new(&mut store, "even")
            .when("n(X)")
            .unless("odd(X)")
            .then("even(X)")
            .build(),
    ];
    let err = Engine::new(store, &Program { rules }, Config::default()).err();
    let messages: Vec<String> = err
        .expect("the program is refused")
        .into_iter()
        .map(|d| d.message)
        .collect();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("depends on its own negation")),
        "{messages:?}"
    );
}

#[test]
fn unsafe_rules_are_rejected_with_the_variable() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "bad")
            .when("p(X)")
            .then("q(X, Y)")
            .build(),
    ];
    let err = Engine::new(store, &Program { rules }, Config::default()).err();
    let d = err.expect("the program is refused");
    assert_eq!(d.len(), 1);
    assert!(d[0].message.contains("variable `Y`"), "{}", d[0].message);
}

#[test]
fn confidences_multiply_along_and_max_across_derivations() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "r1")
            .conf(Conf::point(0.9))
            .when("a(X)")
            .then("c(X)")
            .build(),
        RuleBuilder::new(&mut store, "r2")
            .conf(Conf::point(0.5))
            .when("b(X)")
            .then("c(X)")
            .build(),
        RuleBuilder::new(&mut store, "loop")
            .conf(Conf::point(0.99))
            .when("c(X)")
            .then("c2(X)")
            .build(),
        RuleBuilder::new(&mut store, "back")
            .when("c2(X)")
            .then("c(X)")
            .build(),
    ];
    let mut e = engine(store, rules, Config::default());
    let a = ground(e.store_mut(), "a(k)");
    let b = ground(e.store_mut(), "b(k)");
    let c = ground(e.store_mut(), "c(k)");
    e.assert(b, Conf::interval(0.8, 1.0).unwrap_or(Conf::ONE), "")
        .expect("the update stays within the engine's limits");
    assert_eq!(e.conf(c).map(|c| c.to_string()), Some("[0.4, 0.5]".into()));
    e.assert(a, Conf::point(0.8), "")
        .expect("the update stays within the engine's limits");
    assert_eq!(e.conf(c).map(|c| c.to_string()), Some("[0.72]".into()));
    let d = e
        .retract(a)
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(d.show(e.store()), @r"
    - a(k) [0.8]
    ~ c(k) [0.72] -> [0.4, 0.5]
    ~ c2(k) [0.7128] -> [0.396, 0.495]
    ");
}

#[test]
fn a_rule_that_grows_terms_hits_the_depth_limit_and_rolls_back() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "grow")
            .when("p(X)")
            .then("p(f(X))")
            .build(),
    ];
    let limits = Limits {
        max_depth: 10,
        ..Limits::default()
    };
    let mut e = engine(
        store,
        rules,
        Config {
            limits,
            ..Config::default()
        },
    );
    let p = ground(e.store_mut(), "p(a)");
    let err = e.assert(p, Conf::ONE, "").err();
    let err = err.map(|e| (e.kind, e.to_diagnostic().message));
    assert_eq!(
        err,
        Some((
            LimitKind::TermDepth,
            "rule `grow: p(X) => p(f(X)).` grew without bound: term depth limit of 10 exceeded"
                .into()
        ))
    );
    assert!(e.is_empty(), "the failed update is rolled back");
}

#[test]
fn counting_up_hits_the_fact_limit_naming_the_rule() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "count")
            .when("n(X)")
            .cmp("Y", CompareOp::Eq, "X + 1")
            .then("n(Y)")
            .build(),
    ];
    let limits = Limits {
        max_facts: 1000,
        ..Limits::default()
    };
    let mut e = engine(
        store,
        rules,
        Config {
            limits,
            ..Config::default()
        },
    );
    let n = ground(e.store_mut(), "n(0)");
    let err = e.assert(n, Conf::ONE, "").err();
    assert_eq!(err.as_ref().map(|e| e.kind), Some(LimitKind::Facts));
    assert_eq!(
        err.and_then(|e| e.rule),
        Some("count: n(X), Y = X + 1 => n(Y).".to_string())
    );
    assert!(e.is_empty());
}

#[test]
fn variable_literals_and_term_inspection() {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "confirmed")
            .when("itk(self, G)")
            .when("G")
            .then("known(G)")
            .build(),
        RuleBuilder::new(&mut store, "inspect")
            .when("known(G)")
            .when("functor(G, F, N)")
            .when("arg(1, G, A)")
            .then("shape(F, N, A)")
            .build(),
    ];
    let mut e = engine(store, rules, Config::default());
    load(
        &mut e,
        &["itk(self, at(medkit, room1))", "itk(self, at(box, room2))"],
    );
    assert!(!facts_text(&e).contains("known"));
    let at = ground(e.store_mut(), "at(medkit, room1)");
    let d = e
        .assert(at, Conf::ONE, "yes")
        .expect("the update stays within the engine's limits");
    insta::assert_snapshot!(d.show(e.store()), @r"
    + at(medkit, room1) [1]
    + known(at(medkit, room1)) [1]
    + shape(at, 2, medkit) [1]
    ");
    let d = e
        .update(vec![Change::Retract(at)])
        .expect("the update stays within the engine's limits");
    assert_eq!(d.removed.len(), 3);
}

//! Incremental updates agree with evaluation from scratch: random
//! stratified programs (recursion, negation, nested terms, variable
//! literals, confidences below the adoption threshold) and random sequences
//! of asserts and retracts, applied one by one or in small batches. After every update the engine's facts and
//! confidences must equal those of a fresh engine loaded with the current
//! base facts, and the reported delta must be exactly the difference.

use cindy::logic::test_support::{RuleText, ground};
use cindy::logic::{
    Change, Conf, Config, Engine, Origin, Program, Rule, RuleBuilder, TermId, TermStore,
};
use cindy::syntax::kb::ast::CompareOp;
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError};
use std::collections::BTreeMap;

const CONSTS: [&str; 3] = ["a", "b", "c"];
/// Predicates in stratification order: e0, e1, w are base-only; p0..p3 are
/// derived (and may also be asserted).
const PREDS: [&str; 6] = ["e0", "e1", "p0", "p1", "p2", "p3"];

#[derive(Clone, Debug)]
enum Shape {
    Copy,
    Swap,
    Join,
    Neg,
    Nested,
    Distinct,
    Holds,
}

#[derive(Clone, Debug)]
struct RuleSpec {
    head: usize,
    b1: usize,
    b2: usize,
    shape: Shape,
    conf: f64,
}

fn rule_spec() -> impl Strategy<Value = RuleSpec> {
    (
        2usize..6,
        0usize..6,
        0usize..6,
        prop_oneof![
            Just(Shape::Copy),
            Just(Shape::Swap),
            Just(Shape::Join),
            Just(Shape::Neg),
            Just(Shape::Nested),
            Just(Shape::Distinct),
            Just(Shape::Holds),
        ],
        prop_oneof![Just(1.0), Just(0.9), Just(0.5)],
    )
        .prop_map(|(head, b1, b2, shape, conf)| {
            // Positive body predicates at or below the head; negated ones
            // strictly below: always stratifiable.
            let b1 = b1.min(head);
            let b2 = match shape {
                Shape::Neg => b2.min(head - 1),
                _ => b2.min(head),
            };
            spec(head, b1, b2, shape, conf)
        })
}

fn build(store: &mut TermStore, i: usize, s: &RuleSpec) -> Rule {
    let h = PREDS[s.head];
    let (p, q) = (PREDS[s.b1], PREDS[s.b2]);
    let b = RuleBuilder::new(store, &format!("r{i}")).conf(Conf::point(s.conf));
    match s.shape {
        Shape::Copy => b.when(&format!("{p}(X, Y)")).then(&format!("{h}(X, Y)")),
        Shape::Swap => b.when(&format!("{p}(X, Y)")).then(&format!("{h}(Y, X)")),
        Shape::Join => b
            .when(&format!("{p}(X, Z)"))
            .when(&format!("{q}(Z, Y)"))
            .then(&format!("{h}(X, Y)")),
        Shape::Neg => b
            .when(&format!("{p}(X, Y)"))
            .unless(&format!("{q}(Y, _)"))
            .then(&format!("{h}(X, Y)")),
        Shape::Nested => b
            .when("w(X, g(Y, Z))")
            .when(&format!("{p}(Y, Z)"))
            .then(&format!("{h}(X, Z)")),
        Shape::Distinct => b
            .when(&format!("{p}(X, Y)"))
            .cmp("X", CompareOp::Ne, "Y")
            .then(&format!("{h}(X, Y)"))
            .then(&format!("{h}(Y, Y)")),
        Shape::Holds => b
            .when(&format!("{p}(X, Y)"))
            .cmp("G", CompareOp::Eq, &format!("{q}(Y, X)"))
            .when("G")
            .then(&format!("{h}(X, X)")),
    }
    .build()
}

#[derive(Clone, Debug)]
enum Op {
    Assert(usize, usize, usize, bool),
    /// Retract the n-th asserted fact (modulo their number), or a random
    /// fact when none is asserted.
    Retract(usize, usize, usize, usize),
    Nested(usize, usize, usize),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => (0usize..6, 0usize..3, 0usize..3, any::<bool>()).prop_map(|(p, x, y, low)| Op::Assert(p, x, y, low)),
        3 => (0usize..6, 0usize..3, 0usize..3, any::<usize>()).prop_map(|(p, x, y, n)| Op::Retract(p, x, y, n)),
        1 => (0usize..3, 0usize..3, 0usize..3).prop_map(|(x, y, z)| Op::Nested(x, y, z)),
    ]
}

fn config() -> Config {
    Config {
        threshold: 0.6,
        ..Config::default()
    }
}

fn snapshot(e: &Engine) -> BTreeMap<String, (i64, i64)> {
    e.facts()
        .into_iter()
        .map(|(f, c)| {
            (
                e.store().show(f).to_string(),
                ((c.lo * 1e9).round() as i64, (c.hi * 1e9).round() as i64),
            )
        })
        .collect()
}

fn from_scratch(
    rules: &[Rule],
    store: &TermStore,
    base: &BTreeMap<TermId, Conf>,
) -> BTreeMap<String, (i64, i64)> {
    let mut fresh = match Engine::new(
        store.clone(),
        &Program {
            rules: rules.to_vec(),
        },
        config(),
    ) {
        Ok(e) => e,
        Err(d) => panic!("{d:?}"),
    };
    let facts = base
        .iter()
        .map(|(f, c)| {
            (
                *f,
                *c,
                Origin::Update {
                    seq: 0,
                    label: String::new(),
                },
            )
        })
        .collect();
    if let Err(e) = fresh.load(facts) {
        panic!("{e}");
    }
    snapshot(&fresh)
}

/// Runs `ops` on an engine with the rules of `specs`, checking after
/// every update (batches end where `join_next` is false) that the facts
/// equal a load from scratch and that the delta is exactly the difference.
fn check_updates(specs: &[RuleSpec], ops: Vec<(Op, bool)>) -> Result<(), TestCaseError> {
    let mut store = TermStore::new();
    let rules: Vec<Rule> = specs
        .iter()
        .enumerate()
        .map(|(i, s)| build(&mut store, i, s))
        .collect();
    let mut engine = match Engine::new(
        store.clone(),
        &Program {
            rules: rules.clone(),
        },
        config(),
    ) {
        Ok(e) => e,
        Err(d) => panic!("{d:?}"),
    };
    let mut base: BTreeMap<TermId, Conf> = BTreeMap::new();
    let mut pending = Vec::new();
    let last = ops.len() - 1;
    for (i, (op, join_next)) in ops.into_iter().enumerate() {
        let (fact, change) = match op {
            Op::Assert(p, x, y, low) => {
                let f = ground(
                    engine.store_mut(),
                    &format!("{}({}, {})", PREDS[p], CONSTS[x], CONSTS[y]),
                );
                let c = if low {
                    Conf::interval(0.7, 0.95).unwrap_or(Conf::ONE)
                } else {
                    Conf::ONE
                };
                base.insert(f, c);
                (
                    f,
                    Change::Assert(
                        f,
                        c,
                        Origin::Update {
                            seq: 0,
                            label: String::new(),
                        },
                    ),
                )
            }
            Op::Retract(p, x, y, n) => {
                let f = match base.keys().nth(n % base.len().max(1)) {
                    Some(f) if n % 4 != 0 => *f,
                    _ => ground(
                        engine.store_mut(),
                        &format!("{}({}, {})", PREDS[p], CONSTS[x], CONSTS[y]),
                    ),
                };
                base.remove(&f);
                (f, Change::Retract(f))
            }
            Op::Nested(x, y, z) => {
                let f = ground(
                    engine.store_mut(),
                    &format!("w({}, g({}, {}))", CONSTS[x], CONSTS[y], CONSTS[z]),
                );
                base.insert(f, Conf::ONE);
                (
                    f,
                    Change::Assert(
                        f,
                        Conf::ONE,
                        Origin::Update {
                            seq: 0,
                            label: String::new(),
                        },
                    ),
                )
            }
        };
        let _ = fact;
        pending.push(change);
        if join_next && i < last {
            continue;
        }
        let before = snapshot(&engine);
        let delta = match engine.update(std::mem::take(&mut pending)) {
            Ok(d) => d,
            Err(e) => panic!("{e}"),
        };
        let after = snapshot(&engine);
        let expected = from_scratch(&rules, engine.store(), &base);
        prop_assert_eq!(&after, &expected);
        // The delta is exactly the difference.
        let added: Vec<String> = after
            .keys()
            .filter(|k| !before.contains_key(*k))
            .cloned()
            .collect();
        let removed: Vec<String> = before
            .keys()
            .filter(|k| !after.contains_key(*k))
            .cloned()
            .collect();
        let mut d_added: Vec<String> = delta
            .added
            .iter()
            .map(|(f, _)| engine.store().show(*f).to_string())
            .collect();
        let mut d_removed: Vec<String> = delta
            .removed
            .iter()
            .map(|(f, _)| engine.store().show(*f).to_string())
            .collect();
        d_added.sort();
        d_removed.sort();
        prop_assert_eq!(d_added, added);
        prop_assert_eq!(d_removed, removed);
        let changed = after
            .iter()
            .filter(|(k, v)| before.get(*k).is_some_and(|b| b != *v))
            .count();
        prop_assert_eq!(
            delta.changed.len(),
            changed,
            "{}",
            delta.show(engine.store())
        );
    }
    Ok(())
}

/// The property test's settings: 2,048 cases from a fixed seed, so CI is
/// deterministic; `PROPTEST_CASES=N` runs N cases and
/// `LOGIC_PROPS_RANDOM=1` draws a random seed (how the regressions below
/// were found).
fn props_config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(2048);
    let rng_seed = match std::env::var_os("LOGIC_PROPS_RANDOM") {
        Some(_) => RngSeed::Random,
        None => RngSeed::Fixed(0),
    };
    ProptestConfig {
        cases,
        rng_seed,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(props_config())]
    #[test]
    fn incremental_equals_from_scratch(
        specs in prop::collection::vec(rule_spec(), 1..6),
        ops in prop::collection::vec((op(), prop::bool::weighted(0.3)), 1..24),
    ) {
        check_updates(&specs, ops)?;
    }
}

fn spec(head: usize, b1: usize, b2: usize, shape: Shape, conf: f64) -> RuleSpec {
    RuleSpec {
        head,
        b1,
        b2,
        shape,
        conf,
    }
}

/// A fact whose confidence the update leaves as it was, reached again by
/// another order of the same products (`0.9 · (0.9 · 0.7)` against
/// `(0.9 · 0.9) · 0.7`): not a change.
#[test]
fn rederived_confidence_is_no_change() -> Result<(), TestCaseError> {
    let specs = [
        spec(2, 2, 0, Shape::Swap, 0.9),
        spec(2, 2, 0, Shape::Nested, 1.0),
        spec(2, 2, 2, Shape::Join, 0.9),
    ];
    let ops = vec![
        Op::Assert(0, 0, 0, false),
        Op::Retract(0, 0, 0, 0),
        Op::Assert(0, 0, 0, false),
        Op::Assert(0, 0, 1, false),
        Op::Assert(0, 0, 2, false),
        Op::Assert(0, 1, 0, false),
        Op::Assert(0, 0, 0, false),
        Op::Nested(2, 0, 0),
        Op::Assert(0, 1, 1, false),
        Op::Assert(2, 0, 2, true),
        Op::Assert(2, 0, 0, true),
        Op::Nested(1, 0, 0),
        Op::Retract(0, 0, 0, 31),
    ];
    check_updates(&specs, ops.into_iter().map(|o| (o, false)).collect())
}

/// Cases random runs found before (shrunk): variable literals over a
/// swapped head, negation over a variable literal's predicate, a derived
/// fact also asserted and then retracted, negation of a base predicate.
#[test]
fn earlier_regressions() -> Result<(), TestCaseError> {
    let single = |ops: Vec<Op>| ops.into_iter().map(|o| (o, false)).collect::<Vec<_>>();
    check_updates(
        &[
            spec(3, 3, 0, Shape::Swap, 1.0),
            spec(3, 3, 3, Shape::Holds, 1.0),
        ],
        single(vec![Op::Assert(3, 2, 0, false), Op::Assert(3, 2, 2, true)]),
    )?;
    check_updates(
        &[
            spec(4, 0, 3, Shape::Neg, 1.0),
            spec(3, 0, 0, Shape::Holds, 1.0),
        ],
        single(vec![Op::Assert(0, 0, 0, false)]),
    )?;
    check_updates(
        &[spec(5, 2, 0, Shape::Copy, 1.0)],
        single(vec![
            Op::Assert(5, 0, 2, false),
            Op::Assert(2, 0, 2, false),
            Op::Retract(5, 0, 2, 0),
        ]),
    )?;
    check_updates(
        &[spec(2, 0, 1, Shape::Neg, 1.0)],
        single(vec![Op::Assert(0, 0, 2, false), Op::Assert(1, 2, 0, false)]),
    )
}

//! Incremental grounding (`ground::extend`) against grounding from scratch
//! on random additions to the USAR problems of S1–S4: new rooms (connected
//! to a known location), medkits, humans and goals. When the new task only
//! adds, both give the same ground task up to the order of actions and fact
//! ids; when objects leave and the robot moves (a replan), the extension
//! keeps every action the cold grounding keeps.

use cindy::ground::{self, Fallback, GroundOptions, GroundTask, extend, ground_keeping};
use cindy::pddl::{GoalItem, GroundAtom, GroundFluent, Origin, Task};
use cindy::source::Sources;
use proptest::prelude::*;
use std::collections::BTreeSet;
use std::path::PathBuf;

/// The USAR domain files: the base one, and the ADL variant (`or`,
/// `forall`, `exists`, `when`) the open-world tests also run.
const DOMAINS: [&str; 2] = [
    "domains/usar/domain.pddl",
    "tests/fixtures/owq/usar-adl.domain.pddl",
];

fn usar(problem: &str) -> Task {
    usar_in(DOMAINS[0], problem)
}

fn usar_in(domain: &str, problem: &str) -> Task {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dt = std::fs::read_to_string(manifest.join(domain)).expect("domain file");
    usar_text(dt, problem)
}

fn usar_text(dt: String, problem: &str) -> Task {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains/usar");
    let pt = std::fs::read_to_string(root.join("problems").join(problem)).expect("problem file");
    let mut sources = Sources::new();
    let did = sources.add("domain.pddl", dt.clone());
    let pid = sources.add(problem, pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    task.unwrap_or_else(|| panic!("{problem} does not load: {diagnostics:?}"))
}

/// One random addition, by indices into what exists when it is applied.
#[derive(Clone, Debug)]
enum Addition {
    /// A room connected both ways to location `k` at distance `d`.
    Room { to: usize, distance: u8 },
    /// A medkit in room `k`.
    Medkit { room: usize },
    /// A human in location `k`.
    Human { at: usize },
    /// A soft goal: human `h` has item `i`.
    Deliver { human: usize, item: usize },
    /// A soft goal: the robot is in location `k`.
    Visit { at: usize },
}

fn addition() -> impl Strategy<Value = Addition> {
    prop_oneof![
        (any::<usize>(), 1u8..20).prop_map(|(to, distance)| Addition::Room { to, distance }),
        any::<usize>().prop_map(|room| Addition::Medkit { room }),
        any::<usize>().prop_map(|at| Addition::Human { at }),
        (any::<usize>(), any::<usize>())
            .prop_map(|(human, item)| Addition::Deliver { human, item }),
        any::<usize>().prop_map(|at| Addition::Visit { at }),
    ]
}

fn names_of(t: &Task, ty: &str) -> Vec<String> {
    let Some(ty) = t.type_id(ty) else {
        return Vec::new();
    };
    t.objects_of(&[ty])
        .into_iter()
        .map(|o| t.object(o).name.clone())
        .collect()
}

fn fact(t: &mut Task, predicate: &str, args: &[&str]) {
    let atom = t.ground_atom(predicate, args).expect("a USAR atom");
    t.init.facts.insert(atom);
}

fn goal(t: &mut Task, predicate: &str, args: &[&str]) {
    let GroundAtom { predicate, args } = t.ground_atom(predicate, args).expect("a USAR atom");
    t.goals.items.push(GoalItem {
        condition: cindy::pddl::Condition::Atom(cindy::pddl::Atom {
            predicate,
            args: args.into_iter().map(cindy::pddl::Term::Object).collect(),
        }),
        reward: Some(50.0),
        deadline: None,
        loc: Default::default(),
    });
}

fn apply(t: &mut Task, a: &Addition, fresh: &mut usize) {
    let pick = |v: &[String], k: usize| v.get(k % v.len().max(1)).cloned();
    *fresh += 1;
    match a {
        Addition::Room { to, distance } => {
            let Some(to) = pick(&names_of(t, "location"), *to) else {
                return;
            };
            let name = format!("newroom{fresh}");
            let room = t.type_id("room").expect("room type");
            t.add_object(&name, room, Origin::Problem)
                .expect("a new object");
            let distance_fn = t.function_id("distance").expect("distance");
            for (x, y) in [(&name, &to), (&to, &name)] {
                fact(t, "connected", &[x, y]);
                let args = vec![
                    t.object_id(x).expect("object"),
                    t.object_id(y).expect("object"),
                ];
                t.init.values.insert(
                    GroundFluent {
                        function: distance_fn,
                        args,
                    },
                    f64::from(*distance),
                );
            }
        }
        Addition::Medkit { room } => {
            let Some(room) = pick(&names_of(t, "room"), *room) else {
                return;
            };
            let name = format!("mk{fresh}");
            let medkit = t.type_id("medkit").expect("medkit type");
            t.add_object(&name, medkit, Origin::Problem)
                .expect("a new object");
            fact(t, "at", &[&name, &room]);
        }
        Addition::Human { at } => {
            let Some(at) = pick(&names_of(t, "location"), *at) else {
                return;
            };
            let name = format!("h{fresh}");
            let human = t.type_id("human").expect("human type");
            t.add_object(&name, human, Origin::Problem)
                .expect("a new object");
            fact(t, "at", &[&name, &at]);
        }
        Addition::Deliver { human, item } => {
            let (Some(h), Some(i)) = (
                pick(&names_of(t, "human"), *human),
                pick(&names_of(t, "item"), *item),
            ) else {
                return;
            };
            goal(t, "has", &[&h, &i]);
        }
        Addition::Visit { at } => {
            let Some(at) = pick(&names_of(t, "location"), *at) else {
                return;
            };
            goal(t, "at", &["cindy", &at]);
        }
    }
}

/// The ground task with every id replaced by a name and every list
/// sorted: equal for two groundings that differ only in the order of
/// actions and the numbering of facts.
fn canonical(g: &GroundTask) -> String {
    let n = |ids: &[ground::FactId]| -> Vec<&str> {
        let mut v: Vec<&str> = ids.iter().map(|f| g.fact_name(*f)).collect();
        v.sort();
        v
    };
    let cond = |c: &ground::Condition| format!("+{:?} -{:?} #{:?}", n(&c.pos), n(&c.neg), c.num);
    let snap = |s: &ground::Snap| {
        let mut when: Vec<String> = s
            .cond_eff
            .iter()
            .map(|c| {
                format!(
                    "when {} add {:?} del {:?} num {:?}",
                    cond(&c.when),
                    n(&c.effect.add),
                    n(&c.effect.del),
                    c.effect.num
                )
            })
            .collect();
        when.sort();
        format!(
            "pre {} add {:?} del {:?} num {:?} {when:?}",
            cond(&s.pre),
            n(&s.eff.add),
            n(&s.eff.del),
            s.eff.num
        )
    };
    let mut actions: Vec<String> = g
        .actions
        .iter()
        .map(|a| {
            format!(
                "{} [{:?}] cost {} art {}\n  start {}\n  over all {}\n  end {}",
                a.name,
                a.duration,
                a.cost,
                a.artificial,
                snap(&a.start),
                cond(&a.over_all),
                snap(&a.end)
            )
        })
        .collect();
    actions.sort();
    let soft: Vec<String> = g
        .soft_goals
        .iter()
        .map(|s| format!("{} {} {}", s.name, cond(&s.condition), s.reward))
        .collect();
    format!(
        "init {:?}\ngoal {}\nsoft {soft:?}\n{}\n",
        n(&g.init),
        cond(&g.goal),
        actions.join("\n")
    )
}

fn action_names(g: &GroundTask) -> BTreeSet<String> {
    g.actions
        .iter()
        .filter(|a| !a.artificial)
        .map(|a| a.name.clone())
        .collect()
}

const PROBLEMS: [&str; 5] = [
    "s1.pddl",
    "s2.pddl",
    "s3.pddl",
    "s3-deadline.pddl",
    "s4.pddl",
];

fn with_goals(mut t: Task) -> Task {
    // The scenario problems' goals are open-world ones; give the ground
    // task something to be relevant to.
    goal(&mut t, "has", &["cmdrz", "mk0"]);
    t
}

fn base(problem: usize) -> Task {
    base_in(DOMAINS[0], problem)
}

fn base_in(domain: &str, problem: usize) -> Task {
    let mut t = usar_in(domain, PROBLEMS[problem % PROBLEMS.len()]);
    let medkit = t.type_id("medkit").expect("medkit type");
    t.add_object("mk0", medkit, Origin::Problem).expect("mk0");
    fact(&mut t, "at", &["mk0", "room2"]);
    with_goals(t)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn extending_equals_grounding_from_scratch(
        problem in 0usize..5,
        before in proptest::collection::vec(addition(), 0..4),
        after in proptest::collection::vec(addition(), 1..6),
    ) {
        extends_like_cold(DOMAINS[0], problem, &before, &after)?;
    }

    /// The ADL variant: pickup's `forall` over items and handover's
    /// `exists` over locations range over the new medkits and rooms, and
    /// the extension continues the fixpoint (no fallback) all the same.
    #[test]
    fn extending_the_adl_variant_equals_grounding_from_scratch(
        problem in 0usize..5,
        before in proptest::collection::vec(addition(), 0..4),
        after in proptest::collection::vec(addition(), 1..6),
    ) {
        extends_like_cold(DOMAINS[1], problem, &before, &after)?;
    }

    #[test]
    fn a_replan_extension_keeps_every_action_of_the_cold_grounding(
        problem in 0usize..5,
        after in proptest::collection::vec(addition(), 1..5),
        to in any::<usize>(),
    ) {
        let mut fresh = 0;
        let old = base(problem);
        let (_, _, _, kept) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
        // The medkit of the previous round left, the robot moved.
        let mut new = usar(PROBLEMS[problem % PROBLEMS.len()]);
        let rooms = names_of(&new, "location");
        let at = new.ground_atom("at", &["cindy", "room1"]).expect("atom");
        new.init.facts.remove(&at);
        let room = rooms[to % rooms.len()].clone();
        fact(&mut new, "at", &["cindy", &room]);
        for a in &after {
            apply(&mut new, a, &mut fresh);
        }
        let options = GroundOptions::default();
        let (extended, stats, _, _) = extend(kept, &new, &options).expect("extends");
        prop_assert!(stats.incremental, "fell back: {:?}", stats.fallback);
        prop_assert!(stats.over_approximate);
        let (cold, _, _) = ground::ground(&new, &options).expect("grounds");
        let (e, c) = (action_names(&extended), action_names(&cold));
        prop_assert!(c.is_subset(&e), "missing: {:?}", c.difference(&e).collect::<Vec<_>>());
    }
}

/// Grounds `domain`'s `problem` with the `before` additions, extends that
/// grounding with the `after` ones, and compares with grounding the
/// result from scratch.
fn extends_like_cold(
    domain: &str,
    problem: usize,
    before: &[Addition],
    after: &[Addition],
) -> Result<(), TestCaseError> {
    let mut fresh = 0;

    let mut old = base_in(domain, problem);
    for a in before {
        apply(&mut old, a, &mut fresh);
    }
    let mut new = old.clone();
    for a in after {
        apply(&mut new, a, &mut fresh);
    }
    let options = GroundOptions::default();
    let (_, _, _, kept) = ground_keeping(&old, &options).expect("grounds");
    let (extended, stats, _, _) = extend(kept, &new, &options).expect("extends");
    prop_assert!(stats.incremental, "fell back: {:?}", stats.fallback);
    prop_assert!(!stats.over_approximate);
    let (cold, _, _) = ground::ground(&new, &options).expect("grounds");
    prop_assert_eq!(canonical(&extended), canonical(&cold));
    Ok(())
}

#[test]
fn a_changed_domain_grounds_from_scratch_and_says_why() {
    let old = base(0);
    let (_, _, _, kept) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let mut new = old.clone();
    new.actions.pop();
    let (_, stats, _, _) = extend(kept, &new, &GroundOptions::default()).expect("grounds");
    assert!(!stats.incremental);
    assert_eq!(stats.fallback, Some(Fallback::DomainChanged));
}

#[test]
fn a_removed_static_fact_grounds_from_scratch() {
    let old = base(0);
    let (_, _, _, kept) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let mut new = old.clone();
    let door = new
        .ground_atom("connected", &["room1", "hall"])
        .expect("atom");
    new.init.facts.remove(&door);
    let (g, stats, _, _) = extend(kept, &new, &GroundOptions::default()).expect("grounds");
    assert_eq!(stats.fallback, Some(Fallback::StaticFactRemoved));
    let (cold, _, _) = ground::ground(&new, &GroundOptions::default()).expect("grounds");
    assert_eq!(canonical(&g), canonical(&cold));
}

#[test]
fn only_new_bindings_are_instantiated() {
    let old = base(0);
    let (_, _, _, kept) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let carried = kept.bindings();
    let mut new = old.clone();
    let mut fresh = 0;
    apply(&mut new, &Addition::Room { to: 0, distance: 3 }, &mut fresh);
    let (_, stats, _, kept) = extend(kept, &new, &GroundOptions::default()).expect("extends");
    assert!(stats.incremental);
    assert_eq!(stats.bindings_reused, carried);
    assert!(kept.bindings() > carried, "the new room adds moves");
    assert!(
        stats.reinstantiated < carried / 2,
        "{} of {carried} carried bindings instantiated again",
        stats.reinstantiated
    );
}

#[test]
fn a_forall_a_new_object_could_falsify_grounds_from_scratch() {
    // pickup needs the robot to hold every item: a new medkit adds a
    // conjunct that nothing has reached, so the old bindings may not hold.
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dt = std::fs::read_to_string(manifest.join(DOMAINS[1])).expect("domain file");
    let quantifier = "(forall (?j - item) (not (holding ?r ?j)))";
    assert!(dt.contains(quantifier));
    let dt = dt.replace(quantifier, "(forall (?j - item) (holding ?r ?j))");
    let mut old = usar_text(dt, PROBLEMS[0]);
    let medkit = old.type_id("medkit").expect("medkit type");
    old.add_object("mk0", medkit, Origin::Problem).expect("mk0");
    fact(&mut old, "at", &["mk0", "room2"]);
    let old = with_goals(old);
    let (_, _, _, kept) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let mut new = old.clone();
    let mut fresh = 0;
    apply(&mut new, &Addition::Medkit { room: 0 }, &mut fresh);
    let (g, stats, _, _) = extend(kept, &new, &GroundOptions::default()).expect("grounds");
    assert_eq!(stats.fallback, Some(Fallback::QuantifierOverNewObject));
    let (cold, _, _) = ground::ground(&new, &GroundOptions::default()).expect("grounds");
    assert_eq!(canonical(&g), canonical(&cold));
}

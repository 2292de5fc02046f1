//! The problem-update API and OWQG compilation, at the level of the
//! problem dump: runtime objects for known and later-discovered objects,
//! closure, existential drop, and the goal changes the executive relies on.

use crate::common::usar_domain;
use cindy::owq::*;
use cindy::world::{Atom, Observation};

fn usar() -> OpenProblem {
    let mut p = OpenProblem::new("t");
    for (t, parent) in usar_domain().expect("the bundled USAR domain loads").types {
        p.add_type(&t, &parent);
    }
    p.add_object("cindy", "robot", Origin::Known);
    p.add_object("h", "hallway", Origin::Known);
    for r in ["r1", "r2"] {
        p.add_object(r, "room", Origin::Known);
        for (a, b) in [("h", r), (r, "h")] {
            p.add_fact(Atom::new("connected", &[a, b]));
            p.set_value(Atom::new("distance", &[a, b]), 3.0);
        }
    }
    p.add_fact(Atom::new("at", &["cindy", "h"]));
    p.add_fact(Atom::new("handempty", &["cindy"]));
    p
}

fn owqg(q: Quantifier) -> Owqg {
    Owqg {
        quantifier: q,
        over: vec![("r".into(), "room".into())],
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", "?r"]),
        within: Vec::new(),
        facts: vec![Template::parse("hascolor", &["?mk", "white"])],
        goals: vec![GoalTemplate {
            template: Template::parse("found", &["?mk", "?r"]),
            reward: Some(100.0),
            deadline: None,
        }],
    }
}

fn found(mk: &str, room: &str, runtime: &str) -> Vec<Observation> {
    vec![
        Observation::NewObject {
            name: mk.into(),
            type_name: "medkit".into(),
        },
        Observation::Holds {
            atom: Atom::new("at", &[mk, room]),
        },
        Observation::Holds {
            atom: Atom::new("hascolor", &[mk, "white"]),
        },
        Observation::Holds {
            atom: Atom::new("lookedfor", &[runtime, room]),
        },
    ]
}

#[test]
fn forall_owqg_makes_runtime_objects_and_new_rooms_get_theirs() {
    let mut p = usar();
    let made = p.add_owqg(owqg(Quantifier::Forall));
    assert_eq!(made.len(), 2);
    let later = p.add_object("r3", "endroom", Origin::Sensed);
    assert_eq!(
        later.len(),
        1,
        "a room discovered later gets a runtime object"
    );
    insta::assert_snapshot!(p.to_string());
}

#[test]
fn closure_replaces_the_runtime_object_by_what_was_sensed() {
    let mut p = usar();
    p.add_owqg(owqg(Quantifier::Forall));
    let report = apply_observations(&mut p, &found("mk1", "r1", "medkit!1"));
    assert_eq!(report.closed.len(), 1);
    assert!(!p.objects.contains_key("medkit!1"));
    assert!(
        p.goals
            .values()
            .any(|g| g.formula.as_atom() == Some(Atom::new("found", &["mk1", "r1"])))
    );
    assert!(
        p.objects.contains_key("medkit!2"),
        "the other room stays open"
    );
    insta::assert_snapshot!(format!("{report}\n{p}"));
}

#[test]
fn a_sensed_object_that_does_not_match_the_description_is_not_the_medkit() {
    let mut p = usar();
    p.add_owqg(owqg(Quantifier::Forall));
    let obs = vec![
        Observation::NewObject {
            name: "x".into(),
            type_name: "medkit".into(),
        },
        Observation::Holds {
            atom: Atom::new("at", &["x", "r1"]),
        },
        Observation::Holds {
            atom: Atom::new("hascolor", &["x", "red"]),
        },
        Observation::Holds {
            atom: Atom::new("lookedfor", &["medkit!1", "r1"]),
        },
    ];
    let report = apply_observations(&mut p, &obs);
    assert_eq!(report.closed[0].2, Vec::<String>::new());
}

#[test]
fn existential_owqg_drops_the_other_instances_once_found() {
    let mut p = usar();
    p.add_owqg(owqg(Quantifier::Exists));
    let report = apply_observations(&mut p, &found("mk1", "r2", "medkit!2"));
    assert_eq!(report.dropped.len(), 1);
    assert!(!p.objects.contains_key("medkit!1"));
    assert!(
        p.add_object("r9", "room", Origin::Sensed).is_empty(),
        "satisfied: no new instances"
    );
}

#[test]
fn goal_updates_change_the_ground_task() {
    let mut p = usar();
    let g = p.add_goal(Goal {
        formula: GoalFormula::atom(&Atom::new("at", &["cindy", "r1"])),
        reward: Some(10.0),
        deadline: None,
        source: GoalSource::Given,
    });
    let mut grounder = Grounder::new(usar_domain().expect("the bundled USAR domain loads"));
    assert_eq!(grounder.ground(&p).task.soft_goals.len(), 1);
    p.set_reward(g, None);
    let t = grounder.ground(&p);
    assert_eq!((t.task.soft_goals.len(), t.hard.len()), (0, 1));
    p.set_deadline(g, Some(5.0));
    p.advance_to(6.0);
    assert_eq!(
        grounder.ground(&p).excluded.get(&g),
        Some(&Excluded::DeadlinePassed)
    );
    p.remove_goal(g);
    assert!(grounder.ground(&p).hard.is_empty());
}

fn action_names(g: &Grounded) -> Vec<String> {
    let mut names: Vec<String> = g.task.actions.iter().map(|a| a.name.clone()).collect();
    names.sort();
    names
}

#[test]
fn replanning_reuses_the_ground_actions_while_they_stay_valid() {
    let mut p = usar();
    p.add_owqg(owqg(Quantifier::Forall));
    let mut grounder = Grounder::new(usar_domain().expect("the bundled USAR domain loads"));
    let first = grounder.ground(&p);
    assert!(first.stats.regrounded);
    // The robot moved: a fact the grounding reached; nothing is regrounded.
    p.remove_fact(&Atom::new("at", &["cindy", "h"]));
    p.add_fact(Atom::new("at", &["cindy", "r1"]));
    let moved = grounder.ground(&p);
    assert!(!moved.stats.regrounded);
    assert_eq!(moved.stats.actions_reused, first.stats.actions);
    assert_eq!(moved.task.init.len(), 2, "{}", moved.task.dump());
    // r1 sensed, nothing there: medkit!1 and its actions are retired, and
    // what is left is exactly what a cold grounding gives.
    apply_observations(
        &mut p,
        &[Observation::Holds {
            atom: Atom::new("lookedfor", &["medkit!1", "r1"]),
        }],
    );
    let closed = grounder.ground(&p);
    assert!(!closed.stats.regrounded);
    assert!(closed.stats.actions_retired > 0);
    let cold = Grounder::new(usar_domain().expect("the bundled USAR domain loads")).ground(&p);
    assert_eq!(action_names(&closed), action_names(&cold));
    assert!(
        action_names(&closed)
            .iter()
            .all(|n| !n.contains("medkit!1"))
    );
    // A real medkit is found in r2: a new object, so the task is regrounded
    // with the goal on it — incrementally, continuing the first grounding
    // (medkit!1 and medkit!2 left, mk1 came): the same actions as cold.
    apply_observations(&mut p, &found("mk1", "r2", "medkit!2"));
    let after = grounder.ground(&p);
    assert!(after.stats.regrounded);
    assert!(after.stats.incremental);
    let cold = Grounder::new(usar_domain().expect("the bundled USAR domain loads")).ground(&p);
    assert_eq!(action_names(&after), action_names(&cold));
    assert_eq!(after.soft.len(), 1, "{}", after.task.dump());
    p.remove_object("r2");
    assert!(!p.objects.contains_key("medkit!2"), "{p}");
}

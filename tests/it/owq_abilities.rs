//! A goal over a type no action of the domain can sense or carry is
//! refused in words and planned for not at all; the decision is read from
//! the action schemas' parameter types, so the same words in a domain
//! whose actions accept the type are planned for.

use cindy::cli::DiskLoader;
use cindy::goals::{Abilities, Context, Decision, GoalManager};
use cindy::nl::sem::Sem;
use cindy::owq::{Domain, problem_from_map};
use cindy::play::{self, Prepared};
use cindy::sim::export::{Knowledge, export, known_map};
use cindy::source::{SourceId, Sources};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn prepared() -> Prepared {
    let path = root().join("domains/usar/scenarios/s1.scenario");
    let mut sources = Sources::new();
    let (p, d) = play::prepare(&path, &DiskLoader, &mut sources);
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    p.expect("s1 loads")
}

/// The USAR domain with edits to its text.
fn usar_domain(edits: &[(&str, &str)]) -> Domain {
    let mut text =
        std::fs::read_to_string(root().join("domains/usar/domain.pddl")).expect("domain");
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    let (task, d) = cindy::pddl::load_domain(&text, SourceId(0));
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    Domain::from_task(&task.expect("the domain loads"))
}

/// What the manager decides on `goal`, with a descriptor of `thing`
/// believed, when it plans in `domain`.
fn decide(p: &Prepared, domain: &Domain, goal: &str, thing: &str) -> Vec<String> {
    let knowledge = Knowledge::of_map(&p.model);
    let problem = problem_from_map("t", domain, &export(&p.model, &knowledge));
    let map = known_map(&p.model, &knowledge);
    let mut manager = GoalManager::new(p.mappings.clone()).with_abilities(Abilities::of(domain));
    let beliefs = [
        Sem::app(
            "goal",
            vec![Sem::sym("self"), goal_term(goal, thing), Sem::sym("normal")],
        ),
        Sem::app("transportable", vec![Sem::sym(thing)]),
        Sem::app(
            "appearance",
            vec![
                Sem::sym(thing),
                Sem::app("hascolor", vec![Sem::sym("black")]),
            ],
        ),
    ];
    manager.observe(&beliefs, &[]);
    let decisions = manager.decide(&Context {
        map: &map,
        robot: &p.model.robot,
        problem: &problem,
        now: 0.0,
    });
    decisions.iter().map(Decision::to_string).collect()
}

fn goal_term(goal: &str, thing: &str) -> Sem {
    match goal {
        "have" => Sem::app("have", vec![Sem::sym("cmdrZ"), Sem::sym(thing)]),
        other => Sem::app(other, vec![Sem::sym(thing)]),
    }
}

fn refused(d: &[String], why: &str) -> bool {
    d.iter()
        .any(|t| t.starts_with("say refused(") && t.ends_with(&format!("{why})")))
}

fn submitted(d: &[String]) -> bool {
    d.iter().any(|t| t.starts_with("submit"))
}

#[test]
fn a_type_no_sensing_action_accepts_is_refused_as_not_looked_for() {
    let p = prepared();
    let domain = p.domain.clone();
    // `human` is a type of the domain, but `lookfor` senses items only.
    for goal in ["found", "found_all"] {
        let d = decide(&p, &domain, goal, "human");
        assert!(refused(&d, "cannot_sense(human)"), "{goal}: {d:?}");
        assert!(!submitted(&d), "{goal}: {d:?}");
    }
    // An item type is looked for.
    let d = decide(&p, &domain, "found", "medkit");
    assert!(
        submitted(&d) && !refused(&d, "cannot_sense(medkit)"),
        "{d:?}"
    );
}

#[test]
fn the_same_type_is_looked_for_when_the_sensing_action_accepts_it() {
    let p = prepared();
    // `lookfor` made to sense any locatable thing.
    let domain = usar_domain(&[
        (
            "(?r - robot ?i - item ?l - room)\n    :duration (= ?duration 5)",
            "(?r - robot ?i - locatable ?l - room)\n    :duration (= ?duration 5)",
        ),
        ("(lookedfor ?i - item", "(lookedfor ?i - locatable"),
        ("(found ?i - item", "(found ?i - locatable"),
    ]);
    let d = decide(&p, &domain, "found_all", "human");
    assert!(!refused(&d, "cannot_sense(human)"), "{d:?}");
    assert!(submitted(&d), "{d:?}");
}

#[test]
fn a_type_no_carrying_action_accepts_is_refused_as_not_carried() {
    let p = prepared();
    // Only medkits can be handed over: a radio (a new item type) can be
    // looked for and picked up, never given to anyone.
    let domain = usar_domain(&[(
        "(?r - robot ?i - item ?h - human ?l - location)",
        "(?r - robot ?i - medkit ?h - human ?l - location)",
    )]);
    let d = decide(&p, &domain, "have", "radio");
    assert!(refused(&d, "cannot_carry(radio)"), "{d:?}");
    assert!(!submitted(&d), "{d:?}");
    assert!(!d.iter().any(|t| t.starts_with("type radio")), "{d:?}");
    // With the shipped domain the radio is fetched.
    let d = decide(&p, &p.domain, "have", "radio");
    assert!(
        submitted(&d) && !refused(&d, "cannot_carry(radio)"),
        "{d:?}"
    );
}

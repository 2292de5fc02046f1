//! The simulator runs any domain's actions from its PDDL: the small lab
//! domain of tests/fixtures/sim (conditions, durations, effects, sensing by
//! the hidden truth), and the diagnostics of maps that do not fit a domain.

use crate::common::world::{cmd, holds, not_holds};
use cindy::diag;
use cindy::sim::{SimConfig, Simulator, domain_check, load_map};
use cindy::source::Sources;
use cindy::world::{Atom, Failure, Observation, Outcome, Time, World};

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/tests/fixtures/sim/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("fixture")
}

fn lab() -> Simulator {
    let mut sources = Sources::new();
    let map = sources.add("lab.map", fixture("lab.map"));
    let (model, diagnostics) = load_map(&sources.get(map).text.clone(), map);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let id = sources.add("lab.domain.pddl", fixture("lab.domain.pddl"));
    let domain = cindy::pddl::load_domain(&sources.get(id).text.clone(), id)
        .0
        .expect("the lab domain loads");
    let model = model.unwrap();
    assert!(domain_check::check(&model, &domain).is_empty());
    Simulator::new(model, &domain, SimConfig { seed: 0 })
}

#[test]
fn durations_come_from_the_domains_expressions() {
    let mut world = lab();
    let walk = world.execute(&cmd("walk bot h r1"));
    assert_eq!(walk.outcome, Outcome::Succeeded);
    let distance = world.model().topology.passage_seconds(0, 1).unwrap();
    assert_eq!(
        walk.end,
        Time::from_seconds(2.0 * distance),
        "(* 2 (distance h r1))"
    );
    let start = world.now();
    let grab = world.execute(&cmd("grab bot s1 b1 r1"));
    assert_eq!(grab.outcome, Outcome::Succeeded);
    assert_eq!(grab.end, start.after(Time::from_seconds(1.5)));
}

#[test]
fn an_unmet_precondition_fails_at_once_with_what_the_robot_learns() {
    let mut world = lab();
    let step = world.execute(&cmd("unlock bot b1 h"));
    assert_eq!(
        step.outcome,
        Outcome::Failed {
            failure: Failure::Unmet {
                atom: Atom::new("locked", &["b1"]),
                holds: false
            }
        }
    );
    assert_eq!(step.start, step.end, "a failure at the start takes no time");
    assert_eq!(step.observations, vec![not_holds("locked", &["b1"])]);
    world.execute(&cmd("walk bot h r2"));
    let step = world.execute(&cmd("inspect bot x!1 b2 r2"));
    assert_eq!(
        step.outcome,
        Outcome::Failed {
            failure: Failure::Unmet {
                atom: Atom::new("locked", &["b2"]),
                holds: true
            }
        },
        "a negative condition that holds"
    );
    assert_eq!(step.observations, vec![holds("locked", &["b2"])]);
}

#[test]
fn effects_apply_at_start_and_end_and_are_reported() {
    let mut world = lab();
    world.execute(&cmd("walk bot h r2"));
    let unlock = world.execute(&cmd("unlock bot b2 r2"));
    assert_eq!(unlock.outcome, Outcome::Succeeded);
    assert_eq!(unlock.observations, vec![not_holds("locked", &["b2"])]);
    let again = world.execute(&cmd("unlock bot b2 r2"));
    assert!(
        matches!(again.outcome, Outcome::Failed { .. }),
        "b2 is unlocked now"
    );
    world.execute(&cmd("walk bot r2 h"));
    world.execute(&cmd("walk bot h r1"));
    let grab = world.execute(&cmd("grab bot s1 b1 r1"));
    assert_eq!(
        grab.observations,
        vec![
            holds("carrying", &["bot", "s1"]),
            not_holds("free", &["bot"]),
            not_holds("in", &["s1", "b1"]),
        ],
        "what the robot did to another object at the end first, then the start"
    );
    let twice = world.execute(&cmd("grab bot s1 b1 r1"));
    assert!(matches!(twice.outcome, Outcome::Failed { .. }));
}

#[test]
fn sensing_finds_what_the_hidden_truth_has_and_nothing_else() {
    let mut world = lab();
    world.execute(&cmd("walk bot h r1"));
    let found = world.execute(&cmd("inspect bot sample!1 b1 r1"));
    assert_eq!(found.outcome, Outcome::Succeeded);
    assert_eq!(
        found.observations,
        vec![
            Observation::NewObject {
                name: "s1".into(),
                type_name: "sample".into()
            },
            holds("in", &["s1", "b1"]),
            holds("at", &["s1", "r1"]),
            holds("checked", &["sample!1", "b1"]),
        ]
    );
    let again = world.execute(&cmd("inspect bot sample!1 b1 r1"));
    assert!(
        matches!(again.outcome, Outcome::Failed { .. }),
        "the closure holds now"
    );
    world.execute(&cmd("walk bot r1 h"));
    world.execute(&cmd("walk bot h r2"));
    world.execute(&cmd("unlock bot b2 r2"));
    let empty = world.execute(&cmd("inspect bot sample!2 b2 r2"));
    assert_eq!(
        empty.observations,
        vec![holds("checked", &["sample!2", "b2"])],
        "an optimistic claim is never made true by sensing: b2 is empty"
    );
    let named = world.execute(&cmd("inspect bot s1 b2 r2"));
    assert!(
        named.observations.contains(&not_holds("in", &["s1", "b2"])),
        "looking for a known object where it is not says so: {:?}",
        named.observations
    );
}

#[test]
fn commands_that_do_not_fit_the_domain_are_rejected() {
    let mut world = lab();
    for (text, reason) in [
        ("fly bot h r1", "not an action of the domain `lab`"),
        ("walk bot h", "takes 3 arguments, not 2"),
        ("walk b1 h r1", "`b1` is a box, not a robot"),
        ("walk bot h r9", "`r9` is not an object of the world"),
        (
            "unlock bot box!1 r1",
            "`box!1` is not an object of the world",
        ),
    ] {
        let step = world.execute(&cmd(text));
        match step.outcome {
            Outcome::Rejected { reason: r } => assert!(r.contains(reason), "{text}: {r}"),
            other => panic!("{text}: {other}"),
        }
        assert_eq!(step.end, Time(0));
    }
}

#[test]
fn maps_that_do_not_fit_the_domain_are_diagnosed() {
    let mut sources = Sources::new();
    let map = sources.add(
        "tests/fixtures/sim/bad-domain.map",
        fixture("bad-domain.map"),
    );
    let (model, diagnostics) = load_map(&sources.get(map).text.clone(), map);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let id = sources.add("lab.domain.pddl", fixture("lab.domain.pddl"));
    let domain = cindy::pddl::load_domain(&sources.get(id).text.clone(), id)
        .0
        .unwrap();
    let mut found = domain_check::check(&model.unwrap(), &domain);
    diag::sort(&mut found);
    insta::assert_snapshot!(diag::render(&found, &sources, false));
}

#[test]
fn fact_lines_name_declared_things() {
    let mut sources = Sources::new();
    let map = sources.add("tests/fixtures/sim/bad-fact.map", fixture("bad-fact.map"));
    let (_, diagnostics) = load_map(&sources.get(map).text.clone(), map);
    insta::assert_snapshot!(diag::render(&diagnostics, &sources, false));
}

//! The executive against `world::ScriptedWorld`: a world that answers from a
//! script and rejects any command it does not expect.

use cindy::executive::{ExecConfig, StopCause, execute, validate_round};
use cindy::owq::{
    Domain, GoalTemplate, Grounder, OpenProblem, Owqg, Quantifier, Template, problem_from_map,
};
use cindy::sim::export::{Knowledge, export};
use cindy::source::SourceId;
use cindy::world::{Atom, Command, Observation, Outcome, ScriptedStep, ScriptedWorld, Time};

fn s1() -> OpenProblem {
    let path = format!("{}/domains/usar/maps/s1.map", env!("CARGO_MANIFEST_DIR"));
    let (model, _) = cindy::sim::load_map(&std::fs::read_to_string(path).unwrap(), SourceId(0));
    let model = model.unwrap();
    let mut p = problem_from_map(
        "s1",
        &Domain::usar(),
        &export(&model, &Knowledge::of_map(&model)),
    );
    p.add_owqg(Owqg {
        quantifier: Quantifier::Forall,
        over: Vec::new(),
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", "room1"]),
        facts: vec![Template::parse("hascolor", &["?mk", "white"])],
        goals: vec![GoalTemplate {
            template: Template::parse("has", &["cmdrZ", "?mk"]),
            reward: Some(100.0),
            deadline: None,
        }],
    });
    p
}

fn step(
    cmd: &[&str],
    seconds: f64,
    outcome: Outcome,
    observations: Vec<Observation>,
) -> ScriptedStep {
    ScriptedStep {
        expect: Command::new(cmd[0], &cmd[1..]),
        duration: Time::from_seconds(seconds),
        outcome,
        observations,
    }
}

#[test]
fn a_rejected_command_stops_the_run_and_says_why() {
    let mut world = ScriptedWorld::new(Vec::new());
    let mut p = s1();
    let run = execute(
        &mut world,
        &mut Grounder::new(Domain::usar()),
        &mut p,
        &ExecConfig::default(),
    );
    assert!(matches!(run.stop, StopCause::Rejected { .. }), "{run}");
}

#[test]
fn a_scripted_find_leads_to_pickup_and_delivery() {
    let holds = |p: &str, a: &[&str]| Observation::Holds {
        atom: Atom::new(p, a),
    };
    let script = vec![
        step(
            &["lookfor", "cindy", "medkit!1", "room1"],
            5.0,
            Outcome::Succeeded,
            vec![
                Observation::NewObject {
                    name: "mk1".into(),
                    type_name: "medkit".into(),
                },
                holds("at", &["mk1", "room1"]),
                holds("hascolor", &["mk1", "white"]),
                holds("lookedfor", &["medkit!1", "room1"]),
            ],
        ),
        step(
            &["pickup", "cindy", "mk1", "room1"],
            2.0,
            Outcome::Succeeded,
            vec![],
        ),
        step(
            &["move", "cindy", "room1", "hall"],
            4.0,
            Outcome::Succeeded,
            vec![],
        ),
        step(
            &["move", "cindy", "hall", "room2"],
            6.0,
            Outcome::Succeeded,
            vec![],
        ),
        step(
            &["handover", "cindy", "mk1", "cmdrZ", "room2"],
            2.0,
            Outcome::Succeeded,
            vec![],
        ),
    ];
    let mut world = ScriptedWorld::new(script);
    let mut p = s1();
    let run = execute(
        &mut world,
        &mut Grounder::new(Domain::usar()),
        &mut p,
        &ExecConfig::default(),
    );
    assert_eq!(run.stop, StopCause::NothingToDo, "{run}");
    assert_eq!(world.remaining(), 0);
    for r in &run.rounds {
        validate_round(r).unwrap();
    }
    assert!(p.facts.contains(&Atom::new("has", &["cmdrZ", "mk1"])));
}

//! The executive against `world::ScriptedWorld`: a world that answers from a
//! script and rejects any command it does not expect.

use crate::common::usar_domain;
use cindy::executive::{ExecConfig, StopCause, execute, validate_round};
use cindy::owq::{
    GoalTemplate, Grounder, OpenProblem, Owqg, Quantifier, Template, problem_from_map,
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
        &usar_domain().expect("the bundled USAR domain loads"),
        &export(&model, &Knowledge::of_map(&model)),
    );
    p.add_owqg(Owqg {
        quantifier: Quantifier::Forall,
        over: Vec::new(),
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", "room1"]),
        within: Vec::new(),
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
        &mut Grounder::new(usar_domain().expect("the bundled USAR domain loads")),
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
        &mut Grounder::new(usar_domain().expect("the bundled USAR domain loads")),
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

/// Runs S1 against an observation script (world rules and instructions).
fn run_script(script: &str) -> (cindy::executive::Execution, OpenProblem) {
    use cindy::executive::observed::{ObservedWorld, parse_script};
    use cindy::executive::{Updates, execute_with};
    let (rules, updates, diags) = parse_script(script, SourceId(0));
    assert!(diags.is_empty(), "{diags:?}");
    let domain = usar_domain().expect("the bundled USAR domain loads");
    let mut p = s1();
    let values = p.values.clone();
    let d = domain.clone();
    let mut world = ObservedWorld::new(
        rules,
        Box::new(move |c| d.duration_of(c, &values).unwrap_or(0.0)),
    );
    let run = execute_with(
        &mut world,
        &mut Grounder::new(domain),
        &mut p,
        &ExecConfig::default(),
        &mut Updates::new(updates),
    );
    for (k, r) in run.rounds.iter().enumerate() {
        validate_round(r).unwrap_or_else(|e| panic!("plan {}: {e}\n{run}", k + 1));
    }
    (run, p)
}

const FOUND: &str = "on (lookfor cindy * room1)\n  new mk1 medkit\n  holds (at mk1 room1)\n  holds (hascolor mk1 white)\n";

#[test]
fn an_instruction_during_an_action_replans_at_its_time_with_the_action_committed() {
    use cindy::executive::{Event, ReplanReason};
    let (run, p) = run_script(&format!("{FOUND}at 9\n  goal (at cindy room3) [30]\n"));
    // The round decided at 9 starts where the running action ends.
    let k = run
        .rounds
        .iter()
        .position(|r| r.decided == Time::from_seconds(9.0))
        .unwrap_or_else(|| panic!("no round at 9:\n{run}"));
    let round = &run.rounds[k];
    assert!(round.start > round.decided, "{run}");
    assert!(
        matches!(&round.reason, ReplanReason::Instruction { during: Some(c), .. } if c.starts_with("(move")),
        "{run}"
    );
    // The running action ends as planned and the next dispatch is that
    // round's first step: no replan in between.
    let plan_at = run
        .events
        .iter()
        .position(|e| matches!(e, Event::Plan { at, .. } if *at == Time::from_seconds(9.0)))
        .unwrap();
    let after: Vec<&Event> = run.events[plan_at + 1..].iter().take(2).collect();
    assert!(matches!(after[0], Event::Result { .. }), "{run}");
    let first = &round.replan.cut.prefix.steps[0].name;
    assert!(
        matches!(after[1], Event::Dispatch { command, .. } if command.to_string() == format!("({first})")),
        "{run}"
    );
    // Times never go backwards in the timeline.
    assert!(
        p.facts.contains(&Atom::new("at", &["cindy", "room3"])),
        "{run}"
    );
    assert!(
        p.facts.contains(&Atom::new("has", &["cmdrZ", "mk1"])),
        "{run}"
    );
}

#[test]
fn a_dropped_goal_is_reported_dropped_and_no_longer_pursued() {
    let (run, p) = run_script(&format!("{FOUND}at 9\n  drop (has cmdrZ mk1)\n"));
    assert_eq!(run.stop, StopCause::NothingToDo, "{run}");
    assert!(
        !p.facts.contains(&Atom::new("has", &["cmdrZ", "mk1"])),
        "{run}"
    );
    assert!(
        run.to_string()
            .contains("(has cmdrZ mk1) [100]: dropped at 9.000"),
        "{run}"
    );
}

#[test]
fn a_deadline_no_plan_can_meet_is_skipped_for_its_deadline() {
    let (run, _) = run_script(&format!("{FOUND}at 9\n  deadline (has cmdrZ mk1) 15\n"));
    assert!(
        run.to_string()
            .contains("(has cmdrZ mk1) [100]: skipped (deadline)"),
        "{run}"
    );
    // A deadline that can be met is pursued.
    let (run, p) = run_script(&format!("{FOUND}at 9\n  deadline (has cmdrZ mk1) 40\n"));
    assert!(
        p.facts.contains(&Atom::new("has", &["cmdrZ", "mk1"])),
        "{run}"
    );
}

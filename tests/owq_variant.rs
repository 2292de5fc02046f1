//! S1–S4 through the open-world planner with the ADL variant of the USAR
//! domain (tests/fixtures/owq/usar-adl.domain.pddl: disjunctive and
//! quantified preconditions, conditional effects). The executive drives
//! the simulator; every round's plan prefix is validated against the task
//! it was made for, and each timeline must be the one the base domain
//! gives (same names, same behaviour on these maps), which is snapshotted.

use cindy::executive::{ExecConfig, Execution, execute, validate_round};
use cindy::owq::{
    Domain, GoalTemplate, Grounder, Owqg, Quantifier, Template, problem_from_map, usar_domain,
};
use cindy::sim::export::{Knowledge, export};
use cindy::sim::{SimConfig, Simulator, load_map};
use cindy::source::{SourceId, Sources};

const VARIANT: &str = include_str!("fixtures/owq/usar-adl.domain.pddl");

fn variant() -> Domain {
    let mut sources = Sources::new();
    let id = sources.add("tests/fixtures/owq/usar-adl.domain.pddl", VARIANT);
    let (task, diagnostics) = cindy::pddl::load_domain(VARIANT, id);
    let task = task.unwrap_or_else(|| panic!("the variant does not load: {diagnostics:?}"));
    assert!(diagnostics.iter().all(|d| !d.is_error()), "{diagnostics:?}");
    Domain::from_task(&task)
}

fn owqg(quantifier: Quantifier, over: &[(&str, &str)], room: &str, goal: (&str, &[&str])) -> Owqg {
    Owqg {
        quantifier,
        over: over
            .iter()
            .map(|(v, t)| (v.to_string(), t.to_string()))
            .collect(),
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", room]),
        facts: vec![
            Template::parse("hascolor", &["?mk", "white"]),
            Template::parse("hassymbol", &["?mk", "redcross"]),
        ],
        goals: vec![GoalTemplate {
            template: Template::parse(goal.0, goal.1),
            reward: Some(100.0),
            deadline: None,
        }],
    }
}

/// The executive's run on `map_name` with `domain`, every round validated.
fn run(map_name: &str, domain: Domain, owqgs: &[Owqg]) -> Execution {
    let path = format!(
        "{}/domains/usar/maps/{map_name}.map",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("map file");
    let (model, diags) = load_map(&text, SourceId(0));
    assert!(diags.is_empty(), "{diags:?}");
    let model = model.expect("the map loads");
    let mut problem = problem_from_map(
        map_name,
        &domain,
        &export(&model, &Knowledge::of_map(&model)),
    );
    for o in owqgs {
        problem.add_owqg(o.clone());
    }
    let mut grounder = Grounder::new(domain);
    let mut world = Simulator::new(model, SimConfig { seed: 0 });
    let run = execute(
        &mut world,
        &mut grounder,
        &mut problem,
        &ExecConfig::default(),
    );
    for (k, round) in run.rounds.iter().enumerate() {
        if let Err(e) = validate_round(round) {
            panic!("{map_name}: round {} prefix is invalid: {e}\n{run}", k + 1);
        }
    }
    run
}

/// The variant's timeline, checked against the base domain's.
fn same_as_base(map_name: &str, owqgs: &[Owqg]) -> String {
    let rich = run(map_name, variant(), owqgs).to_string();
    let base = run(
        map_name,
        usar_domain().expect("the USAR domain loads"),
        owqgs,
    )
    .to_string();
    assert_eq!(
        rich, base,
        "the ADL variant plans differently on {map_name}"
    );
    rich
}

#[test]
fn s1_variant_finds_and_delivers() {
    let o = owqg(Quantifier::Forall, &[], "room1", ("has", &["cmdrZ", "?mk"]));
    insta::assert_snapshot!(same_as_base("s1", &[o]));
}

#[test]
fn s1_faulted_variant_reports_and_stops() {
    let o = owqg(Quantifier::Forall, &[], "room1", ("has", &["cmdrZ", "?mk"]));
    insta::assert_snapshot!(same_as_base("s1-faulted", &[o]));
}

#[test]
fn s3_variant_searches_every_room() {
    let o = owqg(
        Quantifier::Forall,
        &[("r", "room")],
        "?r",
        ("found", &["?mk", "?r"]),
    );
    insta::assert_snapshot!(same_as_base("s3", &[o]));
}

#[test]
fn s4_variant_drops_the_other_rooms() {
    let o = owqg(
        Quantifier::Exists,
        &[("r", "room")],
        "?r",
        ("has", &["cmdrZ", "?mk"]),
    );
    insta::assert_snapshot!(same_as_base("s4", &[o]));
}

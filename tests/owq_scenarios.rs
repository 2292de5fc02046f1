//! S1–S4 without dialogue: the executive drives the grid-world simulator
//! on the paper's maps; each timeline is snapshotted, and every plan prefix
//! produced along the way is validated against the task it was made for.

use cindy::executive::{ExecConfig, Execution, GoalStatus, execute, validate_round};
use cindy::owq::{
    Domain, GoalTemplate, Grounder, OpenProblem, Owqg, Quantifier, Template, problem_from_map,
};
use cindy::sim::export::{Knowledge, export};
use cindy::sim::{SimConfig, Simulator, load_map};
use cindy::source::SourceId;

fn map(name: &str) -> cindy::sim::MapModel {
    let path = format!("{}/domains/usar/maps/{name}.map", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let (model, diags) = load_map(&text, SourceId(0));
    assert!(diags.is_empty(), "{diags:?}");
    model.unwrap()
}

fn medkit_owqg(quantifier: Quantifier, over: &[(&str, &str)], closure_room: &str, goals: Vec<GoalTemplate>) -> Owqg {
    Owqg {
        quantifier,
        over: over.iter().map(|(v, t)| (v.to_string(), t.to_string())).collect(),
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", closure_room]),
        facts: vec![
            Template::parse("hascolor", &["?mk", "white"]),
            Template::parse("hassymbol", &["?mk", "redcross"]),
        ],
        goals,
    }
}

fn soft(predicate: &str, args: &[&str], reward: f64) -> GoalTemplate {
    GoalTemplate {
        template: Template::parse(predicate, args),
        reward: Some(reward),
        deadline: None,
    }
}

/// Runs the executive on `map_name` with `owqgs`; checks every round's
/// prefix with the validator.
fn run(map_name: &str, owqgs: Vec<Owqg>) -> (Execution, OpenProblem) {
    let model = map(map_name);
    let domain = Domain::usar();
    let mut problem = problem_from_map(map_name, &domain, &export(&model, &Knowledge::of_map(&model)));
    for o in owqgs {
        problem.add_owqg(o);
    }
    let mut grounder = Grounder::new(domain);
    let mut world = Simulator::new(model, SimConfig { seed: 0 });
    let run = execute(&mut world, &mut grounder, &mut problem, &ExecConfig::default());
    for (k, round) in run.rounds.iter().enumerate() {
        if let Err(e) = validate_round(round) {
            panic!("round {} prefix is invalid: {e}\n{run}", k + 1);
        }
    }
    (run, problem)
}

#[test]
fn s1_medkit_in_the_current_room_is_found_and_delivered() {
    let owqg = medkit_owqg(Quantifier::Forall, &[], "r1", vec![soft("has", &["cmdrZ", "?mk"], 100.0)]);
    let (run, _) = run("s1", vec![owqg]);
    let text = run.to_string();
    insta::assert_snapshot!(text);
}

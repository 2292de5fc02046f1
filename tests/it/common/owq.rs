//! Helpers for the tests that run the open-world planner and the executive
//! on the USAR maps (`owq_scenarios`, `owq_variant`).

use cindy::executive::{ExecConfig, Execution, execute, validate_round};
use cindy::owq::problem_from_map;
use cindy::owq::{Domain, GoalTemplate, Grounder, OpenProblem, Owqg, Quantifier, Template};
use cindy::sim::export::{Knowledge, export};
use cindy::sim::{MapModel, SimConfig, Simulator, load_map};
use cindy::source::SourceId;

/// The map `domains/usar/maps/{name}.map`, which must load cleanly.
pub fn map(name: &str) -> MapModel {
    let path = format!(
        "{}/domains/usar/maps/{name}.map",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("map file");
    let (model, diags) = load_map(&text, SourceId(0));
    assert!(diags.is_empty(), "{diags:?}");
    model.expect("the map loads")
}

/// "There should be a medkit (white, with a red cross) …": an OWQG over
/// `over`, sensing `?mk - medkit`, closed by `(lookedfor ?mk closure_room)`.
pub fn medkit_owqg(
    quantifier: Quantifier,
    over: &[(&str, &str)],
    closure_room: &str,
    goals: Vec<GoalTemplate>,
) -> Owqg {
    Owqg {
        quantifier,
        over: over
            .iter()
            .map(|(v, t)| (v.to_string(), t.to_string()))
            .collect(),
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", closure_room]),
        within: Vec::new(),
        facts: vec![
            Template::parse("hascolor", &["?mk", "white"]),
            Template::parse("hassymbol", &["?mk", "redcross"]),
        ],
        goals,
    }
}

/// A soft goal template with `reward` and no deadline.
pub fn soft(predicate: &str, args: &[&str], reward: f64) -> GoalTemplate {
    GoalTemplate {
        template: Template::parse(predicate, args),
        reward: Some(reward),
        deadline: None,
    }
}

/// Runs the executive with `domain` on `map_name` (the simulator with seed
/// 0, the map's facts as known) with `owqgs`, and checks every round's plan
/// prefix with the validator against the task it was made for.
pub fn run_validated(map_name: &str, domain: Domain, owqgs: Vec<Owqg>) -> (Execution, OpenProblem) {
    let model = map(map_name);
    let mut problem = problem_from_map(
        map_name,
        &domain,
        &export(&model, &Knowledge::of_map(&model)),
    );
    for o in owqgs {
        problem.add_owqg(o);
    }
    let task = domain.task().clone();
    let domain_task = &task;
    let mut grounder = Grounder::new(domain);
    let mut world = Simulator::new(model, domain_task, SimConfig { seed: 0 });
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
    (run, problem)
}

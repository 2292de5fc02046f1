//! PDDL written as some IPC domains outside the shared benchmarks write it,
//! on small hand-written fixtures (`tests/fixtures/planner/unseen/NAME.pddl`
//! with `NAME.domain.pddl`): each must load, ground and be solved, and its
//! plan must pass the validator with the value the planner reported. The
//! snapshot holds the plan and its value, no timings.

use cindy::ground::expr::fmt_num;
use cindy::ground::{GroundOptions, GroundTask, ground};
use cindy::planner::{self, Limits, PlanConfig};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/planner/unseen");
    (
        dir.join(format!("{name}.domain.pddl")),
        dir.join(format!("{name}.pddl")),
    )
}

fn load(name: &str) -> GroundTask {
    let (domain, problem) = fixture(name);
    let dt = std::fs::read_to_string(&domain).expect("domain file");
    let pt = std::fs::read_to_string(&problem).expect("problem file");
    let mut sources = cindy::source::Sources::new();
    let did = sources.add(domain.display().to_string(), dt.clone());
    let pid = sources.add(problem.display().to_string(), pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    let errors: Vec<_> = diagnostics.iter().filter(|d| d.is_error()).collect();
    assert!(errors.is_empty(), "{name} has errors: {errors:?}");
    let task = task.unwrap_or_else(|| panic!("{name} does not load"));
    ground(&task, &GroundOptions::default()).expect("grounds").0
}

/// Plans clock-free (a node limit bounds the run), validates, and renders
/// the plan with the validator's value.
fn solved(name: &str) -> String {
    let task = load(name);
    let config = PlanConfig {
        limits: Limits {
            time: None,
            memory_bytes: Some(1 << 30),
            memory_probe: None,
            nodes: Some(20_000),
        },
        ..PlanConfig::default()
    };
    let out = planner::plan(&task, &config);
    let best = out
        .best
        .unwrap_or_else(|| panic!("{name}: no plan ({})", out.stop));
    let v = planner::validate(&task, &best.plan.steps).expect("every plan validates");
    assert_eq!(v, best.value, "the planner reports the validator's value");
    format!(
        "{}; makespan {:.3}, cost {}\n",
        best.plan,
        v.makespan,
        fmt_num(v.cost)
    )
}

/// `?c -crate`: the `-` touching its type separates it, in parameters,
/// predicate and function declarations and objects alike.
#[test]
fn glued_type_separator() {
    let plan = solved("glued-type");
    assert!(plan.contains("(haul c1 mid south)"), "{plan}");
    insta::assert_snapshot!("unseen_glued_type", plan);
}

/// Durative actions of duration 0 start and end at one time point; one may
/// run many times in a row (each ε after the last).
#[test]
fn zero_duration_actions() {
    let plan = solved("zero-duration");
    assert!(plan.contains("(arm left) [0.000]"), "{plan}");
    assert_eq!(plan.matches("(pulse left) [0.000]").count(), 3, "{plan}");
    insta::assert_snapshot!("unseen_zero_duration", plan);
}

/// Two actions that start at one instant and both increase a fluent add
/// both increases (5 + 7), in the planner's state and in the validator.
#[test]
fn simultaneous_increases_add_up() {
    let plan = solved("simultaneous-costs");
    assert!(plan.contains("cost 12\n"), "{plan}");
    insta::assert_snapshot!("unseen_simultaneous_costs", plan);
}

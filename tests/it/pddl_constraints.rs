//! PDDL3 state-trajectory constraints end to end: parsed and typed (task
//! dump), ground (ground dump), and checked over plans by the validator:
//! a plan keeping every hard constraint is valid and lists the violated
//! preferences; a plan breaking one is invalid and names it.

use cindy::ground::{GroundOptions, GroundTask, ground, unenforced_constraints};
use cindy::planner::{PlanStep, validate};
use cindy::source::Sources;
use std::path::PathBuf;

fn fixture(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/pddl/ok")
        .join(name);
    std::fs::read_to_string(path).expect("fixture")
}

fn task() -> (cindy::pddl::Task, GroundTask) {
    let mut sources = Sources::new();
    let (dt, pt) = (
        fixture("constraints.domain.pddl"),
        fixture("constraints.pddl"),
    );
    let did = sources.add("constraints.domain.pddl", dt.clone());
    let pid = sources.add("constraints.pddl", pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    let task = task.unwrap_or_else(|| panic!("does not load: {diagnostics:?}"));
    let (g, _, _) = ground(&task, &GroundOptions::default()).expect("grounds");
    (task, g)
}

fn plan(steps: &[&str]) -> Vec<PlanStep> {
    steps
        .iter()
        .enumerate()
        .map(|(i, name)| PlanStep {
            time: (i + 1) as f64,
            name: name.to_string(),
            duration: None,
            action: None,
        })
        .collect()
}

#[test]
fn constraints_are_typed_and_ground() {
    let (task, g) = task();
    let typed = task.to_string();
    let typed = &typed[typed.find("constraints:").expect("a constraints section")..];
    let ground: Vec<String> = g.constraints.iter().map(|c| c.describe(&g)).collect();
    insta::assert_snapshot!(format!("{typed}--- ground\n{}\n", ground.join("\n")));
}

#[test]
fn a_plan_keeping_the_hard_constraints_is_valid_and_reports_preferences() {
    let (_, g) = task();
    let v = validate(
        &g,
        &plan(&["pick parcel depot", "drive depot shop", "drop parcel shop"]),
    )
    .expect("valid");
    // The tour misses the park, and the truck does not end at the depot.
    assert_eq!(v.violated, ["tour", "home"]);
}

#[test]
fn a_plan_breaking_a_hard_constraint_is_invalid() {
    let (_, g) = task();
    let through_park = plan(&[
        "pick parcel depot",
        "drive depot park",
        "drive park depot",
        "drive depot shop",
        "drop parcel shop",
    ]);
    let why = validate(&g, &through_park).expect_err("visits the park");
    assert_eq!(why.happening, "the trajectory constraints");
    assert_eq!(why.reason, "the plan breaks (always (not (visited park)))");
    // The domain's at-most-once: carrying the parcel twice.
    let twice = plan(&[
        "pick parcel depot",
        "drop parcel depot",
        "pick parcel depot",
        "drive depot shop",
        "drop parcel shop",
    ]);
    let why = validate(&g, &twice).expect_err("carries twice");
    assert_eq!(
        why.reason,
        "the plan breaks (at-most-once (carrying parcel))"
    );
    // Late: the parcel is first carried after time 10.
    let mut late = plan(&["pick parcel depot", "drive depot shop", "drop parcel shop"]);
    for s in &mut late {
        s.time += 10.0;
    }
    let why = validate(&g, &late).expect_err("too late");
    assert_eq!(why.reason, "the plan breaks (within 10 (carrying parcel))");
}

#[test]
fn the_planner_is_told_that_hard_constraints_are_not_enforced() {
    let (_, g) = task();
    let w = unenforced_constraints(&g).expect("hard constraints");
    assert_eq!(w.code, "W0901");
    assert!(
        w.message.contains("7 hard trajectory constraints"),
        "{}",
        w.message
    );
}

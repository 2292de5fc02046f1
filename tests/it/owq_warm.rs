//! Warm-started replanning (`planner::plan_warm`, `owq::replan_warm`): the
//! previous plan's uncommitted suffix, repaired for the new task, is kept
//! when the short search finds nothing better; steps the new task does not
//! have are dropped; whatever is returned validates.

use crate::common::usar_domain;
use cindy::owq::*;
use cindy::planner::{self, PlanConfig, PlanStep, WarmStart, plan_warm};
use cindy::world::{Atom, Observation};

fn hall(rooms: &[&str]) -> OpenProblem {
    let mut p = OpenProblem::new("warm");
    for (t, parent) in usar_domain().expect("the bundled USAR domain loads").types {
        p.add_type(&t, &parent);
    }
    p.add_object("cindy", "robot", Origin::Known);
    p.add_object("h", "hallway", Origin::Known);
    for (k, r) in rooms.iter().enumerate() {
        p.add_object(r, "room", Origin::Known);
        for (a, b) in [("h", *r), (*r, "h")] {
            p.add_fact(Atom::new("connected", &[a, b]));
            p.set_value(Atom::new("distance", &[a, b]), 3.0 + k as f64);
        }
        p.add_owqg(Owqg {
            quantifier: Quantifier::Forall,
            over: Vec::new(),
            sense: ("mk".into(), "medkit".into()),
            closure: Template::parse("lookedfor", &["?mk", r]),
            within: Vec::new(),
            facts: Vec::new(),
            goals: vec![GoalTemplate {
                template: Template::parse("found", &["?mk", r]),
                reward: Some(100.0),
                deadline: None,
            }],
        });
    }
    p.add_fact(Atom::new("at", &["cindy", "h"]));
    p.add_fact(Atom::new("handempty", &["cindy"]));
    p
}

/// The first round on a hall with `rooms`, then its sensing of the first
/// room found nothing: the updated problem, the grounder that planned the
/// round and the round's steps after its executed prefix.
fn first_room_sensed_empty(rooms: &[&str]) -> (OpenProblem, Grounder, Vec<PlanStep>) {
    let mut p = hall(rooms);
    let mut grounder = Grounder::new(usar_domain().expect("domain"));
    let first = replan(&mut grounder, &p, &config());
    let plan = first.outcome.best.expect("a first plan").plan;
    let sensing = first.cut.sensing.clone().expect("the first plan senses");
    let args: Vec<&str> = sensing.name.split_whitespace().collect();
    p.remove_fact(&Atom::new("at", &["cindy", "h"]));
    p.add_fact(Atom::new("at", &["cindy", args[3]]));
    apply_observations(
        &mut p,
        &[Observation::Holds {
            atom: Atom::new("lookedfor", &[args[2], args[3]]),
        }],
    );
    let rest = plan
        .steps
        .into_iter()
        .filter(|s| !first.cut.prefix.steps.contains(s))
        .collect();
    (p, grounder, rest)
}

fn config() -> PlanConfig {
    PlanConfig::default()
}

#[test]
fn the_previous_plan_is_an_incumbent_on_the_same_task() {
    let p = hall(&["r1", "r2", "r3"]);
    let mut grounder = Grounder::new(usar_domain().expect("domain"));
    let grounded = grounder.ground(&p);
    let cold = planner::plan(&grounded.task, &config());
    let best = cold.best.expect("a plan");
    let warm = WarmStart {
        steps: best.plan.steps.clone(),
    };
    let (outcome, report) = plan_warm(&grounded.task, &config(), &warm, &mut |_| {});
    let got = outcome.best.expect("a plan");
    assert!(planner::validate(&grounded.task, &got.plan.steps).is_ok());
    assert_eq!(report.mapped, best.plan.steps.len());
    assert!(report.repaired.is_some(), "{report:?}");
    assert!(
        got.value.net_benefit >= best.value.net_benefit - 1e-6,
        "warm {} < cold {}",
        got.value.net_benefit,
        best.value.net_benefit
    );
}

#[test]
fn steps_the_new_task_lacks_are_dropped_and_the_rest_validates() {
    let (p, mut grounder, mut steps) = first_room_sensed_empty(&["r1", "r2"]);
    steps.insert(
        0,
        PlanStep {
            time: 0.0,
            name: "lookfor cindy medkit!99 r1".into(),
            duration: Some(5.0),
            action: None,
        },
    );
    let warm = WarmStart { steps };
    let round = replan_warm(&mut grounder, &p, &config(), &warm, &AtomActions::default());
    let best = round.outcome.best.expect("a plan");
    assert!(planner::validate(&round.grounded.task, &best.plan.steps).is_ok());
    assert!(
        best.plan
            .steps
            .iter()
            .all(|s| !s.name.contains("medkit!99")),
        "{}",
        best.plan
    );
    let (_, report) = plan_warm(&round.grounded.task, &config(), &warm, &mut |_| {});
    assert!(
        report.dropped.iter().any(|d| d.contains("medkit!99")),
        "{report:?}"
    );
}

#[test]
fn without_a_usable_suffix_it_plans_as_usual() {
    let p = hall(&["r1"]);
    let mut grounder = Grounder::new(usar_domain().expect("domain"));
    let grounded = grounder.ground(&p);
    let warm = WarmStart {
        steps: vec![PlanStep {
            time: 0.0,
            name: "fly cindy h r1".into(),
            duration: None,
            action: None,
        }],
    };
    let (outcome, report) = plan_warm(&grounded.task, &config(), &warm, &mut |_| {});
    assert!(!report.used);
    assert_eq!(report.mapped, 0);
    let cold = planner::plan(&grounded.task, &config());
    assert_eq!(
        outcome.best.map(|b| b.plan),
        cold.best.map(|b| b.plan),
        "the same search as without a warm start"
    );
}

#[test]
fn a_repaired_plan_that_reaches_every_goal_is_kept_without_a_search() {
    // The rest of the plan still serves every goal left.
    let (p, mut grounder, steps) = first_room_sensed_empty(&["r1", "r2", "r3"]);
    let warm = WarmStart { steps };
    let grounded = grounder.ground(&p);
    let (outcome, report) = plan_warm(&grounded.task, &config(), &warm, &mut |_| {});
    assert!(report.used && !report.searched, "{report:?}");
    let got = outcome.best.expect("a plan");
    assert!(planner::validate(&grounded.task, &got.plan.steps).is_ok());
    assert!(got.value.violated.is_empty(), "{:?}", got.value.violated);
    let cold = planner::plan(&grounded.task, &config())
        .best
        .expect("a cold plan");
    assert!(cold.value.violated.is_empty());
    assert_eq!(outcome.stats.expanded, 0, "no search ran");
}

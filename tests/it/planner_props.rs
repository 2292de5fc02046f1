//! Property: every plan the planner prints is valid in `cindy validate`'s
//! reading (VAL's reading of close happenings, on the full task, not the
//! one pruned for planning), on random small temporal tasks written as
//! PDDL text: a few objects, durative actions with at-start, over-all and
//! at-end conditions and effects, disjunctive over-all conditions, timed
//! initial literals and applicable actions no goal needs.
//!
//! `CINDY_PLAN_CASES` sets the number of cases (default 200). With VAL
//! installed (`/tmp/peers-venv/bin/Validate`), the ignored test
//! `planner_plans_agree_with_val` also asks VAL about each plan
//! (`CINDY_VAL_CASES`, default 60) and prints how many verdicts agreed.

use cindy::ground::{GroundOptions, GroundTask, ground};
use cindy::planner::validate::{ValidateOptions, validate_with};
use cindy::planner::{Limits, PlanConfig, PlanStep, plan};
use cindy::source::SourceId;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::fmt::Write;

const PREDICATES: usize = 4;

/// One durative action over one object `?x`: conditions and effects name
/// predicates by index; an over-all of two indices is their disjunction.
#[derive(Clone, Debug)]
struct Act {
    duration: u32,
    start: Option<(usize, bool)>,
    over_all: Vec<usize>,
    end: Option<usize>,
    start_del: Option<usize>,
    end_add: usize,
}

#[derive(Clone, Debug)]
struct Task {
    objects: usize,
    actions: Vec<Act>,
    init: Vec<(usize, usize)>,
    /// (time in tenths, predicate, object, value)
    timed: Vec<(u32, usize, usize, bool)>,
    goal: Vec<(usize, usize)>,
}

fn act() -> impl Strategy<Value = Act> {
    (
        1u32..6,
        proptest::option::of((0..PREDICATES, any::<bool>())),
        proptest::collection::vec(0..PREDICATES, 0..3),
        proptest::option::of(0..PREDICATES),
        proptest::option::of(0..PREDICATES),
        0..PREDICATES,
    )
        .prop_map(|(duration, start, over_all, end, start_del, end_add)| Act {
            duration,
            start,
            over_all,
            end,
            start_del,
            end_add,
        })
}

fn task() -> impl Strategy<Value = Task> {
    (2usize..4).prop_flat_map(|objects| {
        (
            Just(objects),
            proptest::collection::vec(act(), 1..4),
            proptest::collection::vec((0..PREDICATES, 0..objects), 2..8),
            proptest::collection::vec((1u32..80, 0..PREDICATES, 0..objects, any::<bool>()), 0..3),
            proptest::collection::vec((0..PREDICATES, 0..objects), 1..3),
        )
            .prop_map(|(objects, actions, init, timed, goal)| {
                // Goals some action achieves, so that most tasks have plans.
                let goal = goal
                    .into_iter()
                    .map(|(q, o)| (actions[q % actions.len()].end_add, o))
                    .collect();
                Task {
                    objects,
                    actions,
                    init,
                    timed,
                    goal,
                }
            })
    })
}

fn domain_text(t: &Task) -> String {
    let mut d = String::from(
        "(define (domain random)\n  (:requirements :typing :durative-actions \
         :timed-initial-literals :disjunctive-preconditions :negative-preconditions)\n  \
         (:types obj)\n  (:predicates",
    );
    for p in 0..PREDICATES {
        let _ = write!(d, " (p{p} ?x - obj)");
    }
    d.push_str(" (noise))\n");
    for (k, a) in t.actions.iter().enumerate() {
        let mut cond = Vec::new();
        if let Some((p, positive)) = a.start {
            cond.push(if positive {
                format!("(at start (p{p} ?x))")
            } else {
                format!("(at start (not (p{p} ?x)))")
            });
        }
        match a.over_all.as_slice() {
            [] => {}
            [p] => cond.push(format!("(over all (p{p} ?x))")),
            ps => cond.push(format!(
                "(over all (or {}))",
                ps.iter()
                    .map(|p| format!("(p{p} ?x)"))
                    .collect::<Vec<_>>()
                    .join(" ")
            )),
        }
        if let Some(p) = a.end {
            cond.push(format!("(at end (p{p} ?x))"));
        }
        let mut eff = vec![format!("(at end (p{} ?x))", a.end_add)];
        if let Some(p) = a.start_del.filter(|&p| p != a.end_add) {
            eff.push(format!("(at start (not (p{p} ?x)))"));
        }
        let _ = write!(
            d,
            "  (:durative-action a{k} :parameters (?x - obj) :duration (= ?duration {})\n    \
             :condition (and {})\n    :effect (and {}))\n",
            a.duration,
            cond.join(" "),
            eff.join(" ")
        );
    }
    // Applicable and needed by no goal.
    d.push_str(
        "  (:durative-action idle :parameters (?x - obj) :duration (= ?duration 1)\n    \
         :condition (and) :effect (and (at end (noise)))))\n",
    );
    d
}

fn problem_text(t: &Task) -> String {
    let mut p = String::from("(define (problem random-1) (:domain random)\n  (:objects");
    for o in 0..t.objects {
        let _ = write!(p, " o{o}");
    }
    p.push_str(" - obj)\n  (:init");
    for (q, o) in &t.init {
        let _ = write!(p, " (p{q} o{o})");
    }
    for (time, q, o, value) in &t.timed {
        let (a, b) = if *value { ("", "") } else { ("(not ", ")") };
        let _ = write!(p, " (at {}.{} {a}(p{q} o{o}){b})", time / 10, time % 10);
    }
    p.push_str(")\n  (:goal (and");
    for (q, o) in &t.goal {
        let _ = write!(p, " (p{q} o{o})");
    }
    p.push_str(")))\n");
    p
}

fn grounded(domain: &str, problem: &str, keep_all_actions: bool) -> Option<GroundTask> {
    let (task, diagnostics) = cindy::pddl::load(domain, SourceId(0), problem, SourceId(1));
    assert!(
        !diagnostics.iter().any(|d| d.is_error()),
        "the generator wrote bad PDDL: {diagnostics:?}\n{domain}\n{problem}"
    );
    let options = GroundOptions {
        keep_all_actions,
        ..GroundOptions::default()
    };
    ground(&task?, &options).ok().map(|g| g.0)
}

/// The plan the planner prints for the task, as `cindy plan` would: steps
/// by name only.
fn planned(domain: &str, problem: &str) -> Option<Vec<PlanStep>> {
    let task = grounded(domain, problem, false)?;
    let config = PlanConfig {
        limits: Limits {
            time: None,
            nodes: Some(3_000),
            ..Limits::default()
        },
        ..PlanConfig::default()
    };
    let best = plan(&task, &config).best?;
    Some(
        best.plan
            .steps
            .into_iter()
            .map(|s| PlanStep { action: None, ..s })
            .collect(),
    )
}

fn cases(var: &str, default: u32) -> u32 {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases("CINDY_PLAN_CASES", 200),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_printed_plan_validates_on_the_full_task(t in task()) {
        let (domain, problem) = (domain_text(&t), problem_text(&t));
        if let Some(steps) = planned(&domain, &problem) {
            let full = grounded(&domain, &problem, true).expect("the full task grounds");
            let verdict = validate_with(&full, &steps, &ValidateOptions::default());
            prop_assert!(
                verdict.is_ok(),
                "{:?}\n{domain}\n{problem}\n{}",
                verdict.err(),
                steps.iter().map(|s| format!("{:.3}: ({}) [{:?}]\n", s.time, s.name, s.duration)).collect::<String>()
            );
        }
    }
}

/// Asks VAL about the planner's plans on random tasks; prints how many
/// verdicts agreed. Needs `/tmp/peers-venv/bin/Validate`.
#[test]
#[ignore = "needs VAL at /tmp/peers-venv/bin/Validate"]
fn planner_plans_agree_with_val() {
    let val = std::path::Path::new("/tmp/peers-venv/bin/Validate");
    assert!(val.exists(), "VAL is not installed");
    let dir = std::env::temp_dir().join(format!("cindy-val-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut plans, mut agreed) = (0, 0);
    let mut disagreements = Vec::new();
    for _ in 0..cases("CINDY_VAL_CASES", 60) {
        let t = task().new_tree(&mut runner).expect("a case").current();
        let (domain, problem) = (domain_text(&t), problem_text(&t));
        let Some(steps) = planned(&domain, &problem) else {
            continue;
        };
        plans += 1;
        let full = grounded(&domain, &problem, true).expect("grounds");
        let ours = validate_with(&full, &steps, &ValidateOptions::default()).is_ok();
        let text: String = steps
            .iter()
            .map(|s| {
                format!(
                    "{:.3}: ({}) [{:.3}]\n",
                    s.time,
                    s.name,
                    s.duration.unwrap_or(0.0)
                )
            })
            .collect();
        std::fs::write(dir.join("d.pddl"), &domain).expect("write");
        std::fs::write(dir.join("p.pddl"), &problem).expect("write");
        std::fs::write(dir.join("plan"), &text).expect("write");
        let out = std::process::Command::new(val)
            .args(["-t", "0.001"])
            .arg(dir.join("d.pddl"))
            .arg(dir.join("p.pddl"))
            .arg(dir.join("plan"))
            .output()
            .expect("VAL runs");
        let theirs = String::from_utf8_lossy(&out.stdout).contains("Plan valid");
        if ours == theirs {
            agreed += 1;
        } else {
            disagreements.push(format!(
                "ours {ours}, VAL {theirs}\n{domain}\n{problem}\n{text}"
            ));
        }
    }
    eprintln!("VAL agreed on {agreed} of {plans} plans");
    assert!(
        disagreements.is_empty(),
        "{}",
        disagreements.join("\n---\n")
    );
}

/// The property is not vacuous: most random tasks have a plan.
#[test]
fn most_random_tasks_have_a_plan() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let total = 60;
    let mut planned_count = 0;
    for _ in 0..total {
        let t = task().new_tree(&mut runner).expect("a case").current();
        if planned(&domain_text(&t), &problem_text(&t)).is_some() {
            planned_count += 1;
        }
    }
    eprintln!("{planned_count} of {total} random tasks have a plan");
    assert!(planned_count * 2 >= total, "{planned_count} of {total}");
}

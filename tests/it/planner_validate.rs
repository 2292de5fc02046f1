//! The validator's reading of close happenings, at the boundaries VAL
//! draws (`Validate -t T`: happenings within T/10 of a step's first one are
//! simultaneous; steps at different times need no separation), and the
//! strict ε reading. Every expected verdict here was checked against VAL's
//! binary (`/work/shared/tools/peers/validate.sh`) on the same plans.
use cindy::ground::{GroundOptions, GroundTask, ground};
use cindy::planner::PlanStep;
use cindy::planner::validate::{Separation, ValidateOptions, validate_with};
use cindy::source::Sources;
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/planner/validate")
}

fn timing_task() -> GroundTask {
    timing_task_of("problem.pddl")
}

/// The timing domain with a problem of the fixture folder.
fn timing_task_of(problem: &str) -> GroundTask {
    let dir = fixtures();
    let mut sources = Sources::new();
    let dt = std::fs::read_to_string(dir.join("domain.pddl")).expect("domain file");
    let pt = std::fs::read_to_string(dir.join(problem)).expect("problem file");
    let did = sources.add("domain.pddl", dt.clone());
    let pid = sources.add(problem, pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    let task = task.unwrap_or_else(|| panic!("the timing fixture does not load: {diagnostics:?}"));
    ground(&task, &GroundOptions::default()).expect("grounds").0
}

fn step(time: f64, name: &str, duration: f64) -> PlanStep {
    PlanStep {
        time,
        name: name.to_string(),
        duration: Some(duration),
        action: None,
    }
}

/// (close) ends at 1.0 and deletes (open); (a) needs (open) at start and
/// starts `gap` before that end.
fn a_before_close(gap: f64) -> Vec<PlanStep> {
    vec![step(0.0, "close", 1.0), step(1.0 - gap, "a", 1.0)]
}

fn val(tolerance: f64) -> ValidateOptions {
    ValidateOptions {
        tolerance,
        separation: Separation::Val,
    }
}

#[test]
fn val_reading_joins_happenings_within_a_tenth_of_the_tolerance() {
    let task = timing_task();
    let opts = ValidateOptions::default();
    assert_eq!(opts, val(0.001));
    // VAL: 0.00005, 0.00009 and exactly 0.0001 (0.9999 + 0.0001 is not
    // below 1.0 in floating point) join one step, where the two interfere.
    for gap in [0.00005, 0.00009, 0.0001] {
        let err = validate_with(&task, &a_before_close(gap), &opts)
            .expect_err("one happening with interfering parts");
        assert!(
            err.reason.contains("simultaneous") && err.reason.contains("mutex"),
            "gap {gap}: {err}"
        );
    }
    // Just past the window, and any larger gap, are steps in order.
    for gap in [0.0001001, 0.00011, 0.0002, 0.0003, 0.0005, 0.001] {
        let r = validate_with(&task, &a_before_close(gap), &opts);
        assert!(r.is_ok(), "gap {gap}: {r:?}");
    }
}

#[test]
fn a_step_is_measured_from_its_first_happening_not_chained() {
    // The goal needs (did-c) too, so that (c) is a relevant ground action.
    let task = timing_task_of("problem-c.pddl");
    // (a) at 0.99984 and (c) at 0.99992 share a step; the end of (close) at
    // 1.0 is 0.00016 after the step's first happening, so it is the next
    // step (chained windows would join it and make it mutex with (a)).
    let plan = vec![
        step(0.0, "close", 1.0),
        step(0.99984, "a", 1.0),
        step(0.99992, "c", 1.0),
    ];
    let r = validate_with(&task, &plan, &ValidateOptions::default());
    assert!(r.is_ok(), "{r:?}");
}

#[test]
fn the_tolerance_sets_the_window_and_the_duration_slack() {
    let task = timing_task();
    // VAL's own default, -t 0.01: a window of 0.001, so the planner's ε
    // separation is one step (VAL -t 0.01 rejects it too).
    let err = validate_with(&task, &a_before_close(0.001), &val(0.01)).expect_err("one step");
    assert!(err.reason.contains("mutex"), "{err}");
    // Durations may miss `(= ?duration 1)` by the tolerance.
    let stretched = |d: f64| vec![step(0.0, "close", d), step(0.5, "a", 1.0)];
    for (d, tolerance, ok) in [
        (1.0004, 0.001, true),
        (1.0004, 0.0001, false),
        (1.00005, 0.0001, true),
        (1.002, 0.01, true),
        (1.002, 0.001, false),
    ] {
        let r = validate_with(&task, &stretched(d), &val(tolerance));
        assert_eq!(r.is_ok(), ok, "duration {d}, tolerance {tolerance}: {r:?}");
    }
}

#[test]
fn strict_reading_needs_epsilon_between_interfering_happenings() {
    let task = timing_task();
    let strict = ValidateOptions::strict(0.001);
    let err = validate_with(&task, &a_before_close(0.0003), &strict).expect_err("too close");
    assert_eq!(
        err.to_string(),
        "at time 1.000: end of (close): it interferes with start of (a) at 0.9997, only 0.0003 \
         earlier; mutex happenings must be at least ε = 0.001 apart"
    );
    assert!(validate_with(&task, &a_before_close(0.001), &strict).is_ok());
    // The library's `validate` is this reading with the planner's ε.
    assert!(cindy::planner::validate(&task, &a_before_close(0.0003)).is_err());
    assert!(cindy::planner::validate(&task, &a_before_close(0.001)).is_ok());
}

#[test]
fn validate_cli_reads_close_happenings_as_val_does() {
    let dir = fixtures();
    let d = dir.join("domain.pddl");
    let mut report = String::new();
    for (plan, extra) in [
        ("apart-0.0003.plan", &[][..]),
        ("apart-0.0003.plan", &["--strict"][..]),
        ("within-window.plan", &[][..]),
        ("apart-epsilon.plan", &["--tolerance", "0.01"][..]),
        ("anchored.plan", &[][..]),
        ("apart-epsilon.plan", &["--tolerance=0"][..]),
    ] {
        let problem = if plan == "anchored.plan" {
            "problem-c.pddl"
        } else {
            "problem.pddl"
        };
        let p = dir.join(problem);
        let f = dir.join(plan);
        let mut args = vec![
            "validate",
            d.to_str().unwrap_or_default(),
            p.to_str().unwrap_or_default(),
            f.to_str().unwrap_or_default(),
        ];
        args.extend(extra);
        let (code, stdout, stderr) = crate::common::cindy(&args);
        let root = dir.display().to_string();
        report.push_str(&format!(
            "$ cindy validate domain.pddl {problem} {plan} {}\nstatus: {code}\n{}{}\n",
            extra.join(" "),
            stdout.replace(&root, "FIXTURES"),
            stderr.replace(&root, "FIXTURES")
        ));
    }
    insta::assert_snapshot!("validate_close_happenings", report);
}

/// `cindy validate` checks the full task, not the one pruned for planning,
/// and reads a disjunctive over-all or at-end condition as the
/// disjunction it is. VAL's verdicts on the same files: irrelevant.plan
/// valid, irrelevant-twice.plan invalid (the second kill-p has `(p)`
/// false), either-way.plan valid ((connected b a) holds throughout),
/// either-way.plan with either-way-closed invalid (both directions close
/// during the move); runtime-object.plan is no plan VAL can read.
#[test]
fn validate_cli_checks_the_full_task_and_disjunctions_and_names_runtime_objects() {
    let dir = fixtures();
    let usar = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/usar/domain.pddl");
    let open =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/owq/goals/forall-found.pddl");
    let mut report = String::new();
    for (domain, problem, plan, status) in [
        (
            "irrelevant.domain.pddl",
            "irrelevant.problem.pddl",
            "irrelevant.plan",
            0,
        ),
        (
            "irrelevant.domain.pddl",
            "irrelevant.problem.pddl",
            "irrelevant-twice.plan",
            1,
        ),
        (
            "either-way.domain.pddl",
            "either-way.problem.pddl",
            "either-way.plan",
            0,
        ),
        (
            "either-way.domain.pddl",
            "either-way-closed.problem.pddl",
            "either-way.plan",
            1,
        ),
        ("USAR", "OPEN", "runtime-object.plan", 1),
    ] {
        let d = if domain == "USAR" {
            usar.clone()
        } else {
            dir.join(domain)
        };
        let p = if problem == "OPEN" {
            open.clone()
        } else {
            dir.join(problem)
        };
        let f = dir.join(plan);
        let (code, stdout, stderr) = crate::common::cindy(&[
            "validate",
            d.to_str().unwrap_or_default(),
            p.to_str().unwrap_or_default(),
            f.to_str().unwrap_or_default(),
        ]);
        assert_eq!(code, status, "{plan}: {stdout}{stderr}");
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).display().to_string();
        report.push_str(&format!(
            "$ cindy validate {domain} {problem} {plan}\nstatus: {code}\n{}{}\n",
            stdout.replace(&root, "ROOT"),
            stderr.replace(&root, "ROOT")
        ));
    }
    insta::assert_snapshot!("validate_full_task_and_disjunctions", report);
}

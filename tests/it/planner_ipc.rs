//! Plans for small IPC problems and the USAR fixtures, snapshotted. Every
//! plan is checked by the validator (the outcome's value must equal the
//! validator's), and the snapshot holds the plan, its value and the skipped
//! soft goals, but no timings.

use cindy::ground::expr::fmt_num;
use cindy::ground::{GroundOptions, GroundTask, ground};
use cindy::planner::{self, Limits, PlanConfig};
use cindy::source::Sources;
use std::path::{Path, PathBuf};

fn load(domain: &Path, problem: &Path) -> GroundTask {
    let mut sources = Sources::new();
    let dt = std::fs::read_to_string(domain).expect("domain file");
    let pt = std::fs::read_to_string(problem).expect("problem file");
    let did = sources.add(domain.display().to_string(), dt.clone());
    let pid = sources.add(problem.display().to_string(), pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    let task =
        task.unwrap_or_else(|| panic!("{} does not load: {diagnostics:?}", problem.display()));
    ground(&task, &GroundOptions::default()).expect("grounds").0
}

/// Limits without a clock: a busy machine must not change a snapshot or
/// a comparison. The node limit (and compression's work budget) bound the
/// run.
fn clock_free() -> Limits {
    Limits {
        time: None,
        memory_bytes: Some(1 << 30),
        memory_probe: None,
        nodes: Some(20_000),
    }
}

/// Plans, validates, and renders the outcome without timings.
fn outcome(task: &GroundTask, anytime: bool) -> String {
    let config = PlanConfig {
        limits: clock_free(),
        anytime,
        ..PlanConfig::default()
    };
    let out = planner::plan(task, &config);
    let mut text = String::new();
    if let Some(best) = &out.best {
        let v = planner::validate(task, &best.plan.steps).expect("every plan validates");
        assert_eq!(v, best.value, "the planner reports the validator's value");
        text.push_str(&best.plan.to_string());
        text.push_str(&format!(
            "; makespan {:.3}, cost {}, net benefit {}, violated [{}]\n",
            v.makespan,
            fmt_num(v.cost),
            fmt_num(v.net_benefit),
            v.violated.join(" ")
        ));
    } else {
        text.push_str("; no plan\n");
    }
    for s in &out.skipped {
        text.push_str(&format!(
            "; skipped {} [{}]: {}\n",
            s.name, s.reward, s.reason
        ));
    }
    for r in &out.unsolvable_reasons {
        text.push_str(&format!("; unsolvable: {r}\n"));
    }
    text.push_str(&format!("; stop: {}\n", out.stop));
    text
}

/// An IPC problem's ground task, with its own domain file where the
/// benchmark has one (`domain-p01.pddl`).
fn ipc_task(root: &Path, track: &str, domain: &str, problem: &str) -> GroundTask {
    let dir = root.join(track).join(domain);
    let own = dir.join(format!("domain-{problem}.pddl"));
    let d = if own.exists() {
        own
    } else {
        dir.join("domain.pddl")
    };
    load(&d, &dir.join(format!("{problem}.pddl")))
}

fn usar(problem: &str, anytime: bool) -> String {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let task = load(
        &root.join("domains/usar/domain.pddl"),
        &root.join(format!("tests/fixtures/planner/usar/{problem}.pddl")),
    );
    outcome(&task, anytime)
}

macro_rules! snap {
    ($name:ident, $value:expr) => {
        #[test]
        fn $name() {
            insta::assert_snapshot!(stringify!($name), $value);
        }
    };
}

/// A snapshot of an IPC problem's plan; skipped without the benchmarks.
macro_rules! snap_ipc {
    ($name:ident, $track:expr, $domain:expr, $problem:expr) => {
        #[test]
        fn $name() {
            let Some(root) = crate::common::ipc_benchmarks(stringify!($name)) else {
                return;
            };
            let task = ipc_task(&root, $track, $domain, $problem);
            insta::assert_snapshot!(stringify!($name), outcome(&task, false));
        }
    };
}

snap_ipc!(
    matchcellar_p01_required_concurrency,
    "temporal",
    "matchcellar-2011",
    "p01"
);
snap_ipc!(
    turnandopen_p01_required_concurrency,
    "temporal",
    "turnandopen-2011",
    "p01"
);
snap_ipc!(
    driverlog_simpletime_p01,
    "temporal",
    "driverlog-simpletime-2002",
    "p01"
);
snap_ipc!(
    zenotravel_time_p01_numeric,
    "temporal",
    "zenotravel-time-2002",
    "p01"
);
snap_ipc!(crewplanning_p01, "temporal", "crewplanning-2008", "p01");
snap_ipc!(
    elevators_p01_static_durations,
    "temporal",
    "elevators-2008",
    "p01"
);
snap_ipc!(
    elevators_netbenefit_p01,
    "softgoals",
    "elevators-netbenefit-2008",
    "p01"
);
snap_ipc!(
    transport_netbenefit_p01_numeric,
    "softgoals",
    "transport-netbenefit-2008",
    "p01"
);
snap_ipc!(
    rovers_simplepref_p01,
    "softgoals",
    "rovers-simplepref-2006",
    "p01"
);
snap_ipc!(gripper_p01_classical, "classical", "gripper-1998", "p01");
snap!(usar_deliver, usar("deliver", true));
snap!(usar_deadline, usar("deadline", true));
snap!(usar_unprofitable, usar("unprofitable", true));
snap!(usar_unreachable, usar("unreachable", false));
snap_ipc!(
    // A plateau with eight players: found once the stalled search draws
    // from its type-based queue (it was not found in 500,000 expansions
    // by the ordered lists alone).
    sokoban_p05_plateau,
    "temporal",
    "sokoban-2008",
    "p05"
);

/// Plans `task` clock-free with or without the polish; the plan must
/// validate to the value the planner reported. Returns its makespan and
/// the expansions spent.
fn plan_polished(task: &GroundTask, polish: bool) -> (f64, u64) {
    let config = PlanConfig {
        limits: clock_free(),
        polish,
        ..PlanConfig::default()
    };
    let out = planner::plan(task, &config);
    let best = out.best.expect("solved");
    let v = planner::validate(task, &best.plan.steps).expect("every plan validates");
    assert_eq!(v, best.value);
    (v.makespan, out.stats.expanded)
}

/// `polish` (the short improvement after the first plan) never returns a
/// worse plan, and on parcprinter p01 it finds a much shorter one
/// (84,040 → 69,010 on the 2026-12-21 build): the first plan is the
/// unpolished search's, so the polished plan must validate and be at least
/// as short.
#[test]
fn polish_keeps_the_first_plan_or_a_shorter_valid_one() {
    let Some(root) =
        crate::common::ipc_benchmarks("polish_keeps_the_first_plan_or_a_shorter_valid_one")
    else {
        return;
    };
    let dir = root.join("temporal/parcprinter-2008");
    let task = load(&dir.join("domain.pddl"), &dir.join("p01.pddl"));
    let (first, first_nodes) = plan_polished(&task, false);
    let (polished, polished_nodes) = plan_polished(&task, true);
    assert!(
        polished < first - 1.0,
        "{polished} not shorter than {first}"
    );
    assert!(
        polished_nodes
            <= first_nodes + planner::polish_budget(first_nodes, std::time::Duration::ZERO).nodes,
        "{polished_nodes} expansions for a first plan of {first_nodes}"
    );
}

/// The plan with its steps one after the other in start order, each ε
/// after the previous one ended: what compression has most to do on.
fn sequential(plan: &planner::Plan) -> planner::Plan {
    let mut at = 0.0;
    let steps = plan
        .steps
        .iter()
        .map(|s| {
            let step = planner::PlanStep {
                time: at,
                ..s.clone()
            };
            at += s.duration.unwrap_or(0.0) + planner::state::EPSILON;
            step
        })
        .collect();
    planner::Plan { steps }
}

/// Compression rules out candidate start times by a lookup of the facts
/// the plan passes through; that must give exactly the plan that
/// validating every candidate gives, on the planner's plans and on their
/// sequential versions (checked to be valid first; at least some are).
#[test]
fn compression_lookup_gives_the_plans_of_validating_every_candidate() {
    let Some(root) = crate::common::ipc_benchmarks(
        "compression_lookup_gives_the_plans_of_validating_every_candidate",
    ) else {
        return;
    };
    use cindy::planner::schedule::{compress, compress_validating_all};
    let problems = [
        ("temporal", "driverlog-simpletime-2002", "p01"),
        ("temporal", "zenotravel-time-2002", "p01"),
        ("temporal", "crewplanning-2008", "p01"),
        ("temporal", "elevators-2008", "p01"),
        ("temporal", "matchcellar-2011", "p01"),
        ("temporal", "rovers-simpletime-2002", "p01"),
        ("temporal", "satellite-simpletime-2002", "p01"),
        ("temporal", "depots-simpletime-2002", "p01"),
    ];
    let (mut sequential_plans, mut compressed_plans) = (0, 0);
    for (track, domain, problem) in problems {
        let task = ipc_task(&root, track, domain, problem);
        let config = PlanConfig {
            limits: clock_free(),
            ..PlanConfig::default()
        };
        let best = planner::plan(&task, &config)
            .best
            .unwrap_or_else(|| panic!("{domain} {problem}: a plan"));
        let mut plans = vec![best.plan.clone()];
        let seq = sequential(&best.plan);
        if planner::validate(&task, &seq.steps).is_ok() {
            sequential_plans += 1;
            plans.push(seq);
        }
        for plan in plans {
            let fast = compress(&task, &plan, None);
            let all = compress_validating_all(&task, &plan, None);
            assert_eq!(fast, all, "{domain} {problem}");
            if let Some((compressed, value)) = fast {
                compressed_plans += 1;
                let before = planner::validate(&task, &plan.steps).expect("valid before");
                assert!(
                    value.makespan <= before.makespan + 1e-9,
                    "{domain} {problem}"
                );
                assert_eq!(planner::validate(&task, &compressed.steps), Ok(value));
            }
        }
    }
    assert!(sequential_plans >= 3, "{sequential_plans} sequential plans");
    assert!(compressed_plans >= 6, "{compressed_plans} compressed plans");
}

/// The temporal relaxed lower bound the polish is skipped by
/// (`Relaxed::makespan_lower_bound`) is at most the makespan of every plan
/// found, polished or not, on problems where it is tight (crewplanning,
/// pegsol p01) and where it is loose; and where it is tight the polish is
/// skipped: no expansions beyond the first search's.
#[test]
fn the_makespan_lower_bound_never_exceeds_a_valid_plan() {
    let Some(root) =
        crate::common::ipc_benchmarks("the_makespan_lower_bound_never_exceeds_a_valid_plan")
    else {
        return;
    };
    use cindy::planner::{heuristic::Relaxed, state::Dynamics};
    let problems = [
        ("crewplanning-2008", "p01", true),
        ("pegsol-2008", "p01", true),
        ("driverlog-time-2002", "p03", false),
        ("elevators-2008", "p01", false),
        ("parcprinter-2008", "p01", false),
        ("rovers-simpletime-2002", "p02", false),
    ];
    for (domain, problem, tight) in problems {
        let task = ipc_task(&root, "temporal", domain, problem);
        let mut goal = task.goal.pos.clone();
        goal.sort();
        goal.dedup();
        let init = Dynamics::new(&task).initial();
        let bound = Relaxed::new(&task)
            .makespan_lower_bound(&task, &init, &goal)
            .unwrap_or_else(|| panic!("{domain} {problem}: durations are fixed"));
        let (first, first_nodes) = plan_polished(&task, false);
        let (polished, polished_nodes) = plan_polished(&task, true);
        assert!(polished <= first + 1e-9, "{domain} {problem}");
        assert!(
            bound <= polished + 1e-6,
            "{domain} {problem}: bound {bound} above a valid plan's {polished}"
        );
        assert_eq!(
            tight,
            polished_nodes == first_nodes,
            "{domain} {problem}: bound {bound}, first plan {first}"
        );
    }
}

/// The relaxed plan's schedule, the first search's makespan estimate,
/// never falls below the earliest-achiever estimate the bounded searches
/// prune by (so pruning by the latter loses nothing the former keeps), on
/// the states of a walk that starts the first startable action and
/// advances time every third step, in domains with required concurrency,
/// conditional effects, numeric durations and timed literals.
#[test]
fn the_relaxed_plan_schedule_is_never_below_the_earliest_time_estimate() {
    let Some(root) = crate::common::ipc_benchmarks(
        "the_relaxed_plan_schedule_is_never_below_the_earliest_time_estimate",
    ) else {
        return;
    };
    use cindy::planner::heuristic::{CostModel, Relaxed};
    use cindy::planner::state::Dynamics;
    for (domain, problem) in [
        ("turnandopen-2011", "p02"),
        ("driverlog-time-2002", "p03"),
        ("elevators-2008", "p02"),
        ("parcprinter-2008", "p02"),
        ("matchcellar-2011", "p02"),
        ("satellite-simpletime-2002", "p03"),
    ] {
        let task = ipc_task(&root, "temporal", domain, problem);
        let mut goal = task.goal.pos.clone();
        goal.sort();
        goal.dedup();
        let dynamics = Dynamics::new(&task);
        let relaxed = Relaxed::new(&task);
        let mut state = dynamics.initial();
        let mut starts = Vec::new();
        let mut compared = 0;
        for step in 0..40 {
            let Some(est) = relaxed.evaluate(&task, &state, &goal, CostModel::Unit) else {
                break;
            };
            let earliest = relaxed
                .makespan_left(&task, &state, &goal)
                .expect("reachable in the compressed relaxation, so in the split one");
            assert!(
                est.time_left >= earliest - 1e-9,
                "{domain} {problem} step {step}: schedule {} below earliest {earliest}",
                est.time_left
            );
            compared += 1;
            dynamics.startable(&state, &mut starts);
            let next = if step % 3 == 2 {
                dynamics.advance(&state)
            } else {
                starts
                    .iter()
                    .find_map(|&a| dynamics.start(&state, a, true))
                    .or_else(|| dynamics.advance(&state))
            };
            let Some((s, _)) = next else { break };
            state = s;
        }
        assert!(compared > 1, "{domain} {problem}: the walk moved");
    }
}

/// The sequential search with landmarks (the phase after the plain
/// sequential search, see `PLAIN_SEQUENTIAL_NODES`) on its own: on small
/// IPC problems it finds plans within a node budget, and every plan
/// validates. The landmarks include every hard goal and stay within the
/// generation budget.
#[test]
fn the_landmark_search_finds_valid_sequential_plans() {
    let Some(root) =
        crate::common::ipc_benchmarks("the_landmark_search_finds_valid_sequential_plans")
    else {
        return;
    };
    use cindy::planner::heuristic::Relaxed;
    use cindy::planner::landmarks::{LandmarkLimits, generate};
    use cindy::planner::search::{Evaluation, Guidance, Query, SearchStats, search};
    use cindy::planner::state::{Dynamics, Step};
    for (domain, problem) in [
        ("sokoban-2008", "p01"),
        ("depots-simpletime-2002", "p01"),
        ("zenotravel-time-2002", "p01"),
        ("crewplanning-2008", "p01"),
    ] {
        let task = ipc_task(&root, "temporal", domain, problem);
        let graph = generate(&task, &LandmarkLimits::default());
        assert!(!graph.report.truncated, "{domain} {problem}");
        for g in &task.goal.pos {
            assert!(
                graph.landmarks.iter().any(|l| l.goal && l.facts == [*g]),
                "{domain} {problem}: goal {} is a landmark",
                task.fact_name(*g)
            );
        }
        let dynamics = Dynamics::new(&task);
        let relaxed = Relaxed::new(&task);
        let query = Query {
            evaluation: Evaluation::Lazy,
            concurrent: false,
            goal: &task.goal,
            makespan_bound: None,
            deadline: None,
            memory_bytes: Some(1 << 30),
            memory_probe: None,
            nodes: Some(20_000),
            guidance: Guidance::Makespan,
            landmarks: Some(&graph),
            cache: None,
        };
        let mut stats = SearchStats::default();
        let (found, stop) = search(&dynamics, &relaxed, &query, &mut stats);
        let found = found.unwrap_or_else(|| panic!("{domain} {problem}: {stop}"));
        let steps: Vec<planner::PlanStep> = found
            .steps
            .iter()
            .filter_map(|s| match s {
                Step::Start {
                    action,
                    time,
                    duration,
                } => {
                    let a = task.action(*action);
                    (!a.artificial).then(|| planner::PlanStep {
                        time: *time,
                        name: a.name.clone(),
                        duration: a.duration.as_ref().map(|_| *duration),
                        action: Some(*action),
                    })
                }
                Step::Advance => None,
            })
            .collect();
        planner::validate(&task, &steps)
            .unwrap_or_else(|e| panic!("{domain} {problem}: invalid plan: {e:?}"));
    }
}

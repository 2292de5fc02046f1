//! Open-world replanning cost (issue 6).
//!
//! A hallway with `n` rooms off it (distances 2–11 s), the robot in the
//! hallway, and 10 OWQGs, each "there should be a medkit in room k" for ten
//! rooms spread over the map, each worth 100 when found. Measured:
//! - `ground/cold/n`: grounding the problem with an empty cache;
//! - `replan/after-one-observation/n`: after the robot sensed one room and
//!   found nothing (the closure closes, the runtime object and its goal
//!   leave), grounding (reusing the previous round's ground actions) plus
//!   planning plus cutting;
//! - `replan/cold-ground/n`: the same round with the grounding redone
//!   from scratch (what reuse saves);
//! - `replan/length-guidance/n`: the same round planned with
//!   `Guidance::Length` (no temporal makespan estimate per state), to
//!   measure what that estimate costs on these replans;
//! - `replan/warm/n`: the same round warm-started from the first plan's
//!   uncommitted suffix (`owq::replan_warm`);
//! - `ground/new-object/incremental/n` and `ground/new-object/cold/n`:
//!   grounding after the first sensing action found a real medkit (the
//!   runtime object leaves, `mk-real` enters), continuing the first
//!   round's fixpoint (`ground::extend`) or from scratch.
//!
//! Before the criterion cases, each size prints the after-one-observation
//! replan split into grounding, heuristic set-up, search, schedule and
//! validation (medians of 10; see `split`), and the same for the warm
//! start.
//! - `executive/cold/n` and `executive/warm/n`: the whole executive run
//!   on that problem against a scripted world where every room is empty
//!   (one round per sensed room, until the planner has nothing left to
//!   do), replanning cold or warm-started from the previous round's
//!   undispatched suffix (`ExecConfig::warm_start`); the bench prints each
//!   run's rounds and whether both runs' timelines agree.
//!
//! Run: `cargo bench --bench owq_replan` (`OWQ_ROOMS=10,50` for some
//! sizes). Figures go in benches/README.md.

use cindy::executive::observed::ObservedWorld;
use cindy::executive::{ExecConfig, Execution, execute};
use cindy::owq::{
    AtomActions, GoalTemplate, Grounder, OpenProblem, Origin, Owqg, Quantifier, Template,
    apply_observations, replan, replan_warm,
};
use cindy::planner::search::Guidance;
use cindy::planner::{self, PlanConfig, WarmStart, heuristic::Relaxed, psp, schedule, state};
use cindy::world::{Atom, Observation};
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/it/common/usar.rs"]
mod usar;
use std::time::{Duration, Instant};
use usar::usar_domain;

fn problem(rooms: usize) -> OpenProblem {
    let mut p = OpenProblem::new(&format!("hall-{rooms}"));
    for (t, parent) in usar_domain().expect("the bundled USAR domain loads").types {
        p.add_type(&t, &parent);
    }
    p.add_object("cindy", "robot", Origin::Known);
    p.add_object("hall", "hallway", Origin::Known);
    for k in 0..rooms {
        let r = format!("room{k}");
        p.add_object(&r, "room", Origin::Known);
        for (a, b) in [("hall", r.as_str()), (r.as_str(), "hall")] {
            p.add_fact(Atom::new("connected", &[a, b]));
            p.set_value(Atom::new("distance", &[a, b]), 2.0 + (k % 10) as f64);
        }
    }
    p.add_fact(Atom::new("at", &["cindy", "hall"]));
    p.add_fact(Atom::new("handempty", &["cindy"]));
    for j in 0..10 {
        let room = format!("room{}", j * rooms / 10);
        p.add_owqg(Owqg {
            quantifier: Quantifier::Forall,
            over: Vec::new(),
            sense: ("mk".into(), "medkit".into()),
            closure: Template::parse("lookedfor", &["?mk", &room]),
            within: Vec::new(),
            facts: vec![Template::parse("hascolor", &["?mk", "white"])],
            goals: vec![GoalTemplate {
                template: Template::parse("found", &["?mk", &room]),
                reward: Some(100.0),
                deadline: None,
            }],
        });
    }
    p
}

/// The problem after the first round's sensing action found nothing (or,
/// with `found`, a real medkit), and the first plan's uncommitted suffix.
/// Also the first round's ground actions, which the suffix's ids index.
fn after_one_observation(
    rooms: usize,
    found: bool,
) -> (Grounder, OpenProblem, WarmStart, AtomActions) {
    let mut p = problem(rooms);
    let mut grounder = Grounder::new(usar_domain().expect("the bundled USAR domain loads"));
    let first = replan(&mut grounder, &p, &PlanConfig::default());
    let sensing = first.cut.sensing.clone().expect("the first plan senses");
    let previous = first.grounded.actions.clone();
    let plan = first.outcome.best.expect("a first plan").plan;
    let warm = WarmStart {
        steps: plan
            .steps
            .into_iter()
            .filter(|s| !first.cut.prefix.steps.contains(s))
            .collect(),
    };
    let args: Vec<&str> = sensing.name.split_whitespace().collect();
    p.remove_fact(&Atom::new("at", &["cindy", "hall"]));
    p.add_fact(Atom::new("at", &["cindy", args[3]]));
    let mut observed = vec![Observation::Holds {
        atom: Atom::new("lookedfor", &[args[2], args[3]]),
    }];
    if found {
        observed.splice(
            0..0,
            [
                Observation::NewObject {
                    name: "mk-real".into(),
                    type_name: "medkit".into(),
                },
                Observation::Holds {
                    atom: Atom::new("at", &["mk-real", args[3]]),
                },
                Observation::Holds {
                    atom: Atom::new("hascolor", &["mk-real", "white"]),
                },
            ],
        );
    }
    apply_observations(&mut p, &observed);
    (grounder, p, warm, previous)
}

/// Median of `runs` timings of `f`, in milliseconds.
fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Prints where an after-one-observation replan's time goes: grounding
/// (reusing the previous round's), the planner's set-up of its heuristic,
/// dynamics and soft-goal choice, the search, plan compression and
/// rescheduling, and one validation of the plan; "search" is the planning
/// call's time minus the others, each measured apart on the same task and
/// plan (the planner validates each candidate schedule too, which counts
/// under "schedule"). Then the warm start's total.
fn split(rooms: usize, grounder: &Grounder, p: &OpenProblem, warm: &WarmStart) {
    const RUNS: usize = 10;
    let config = PlanConfig::default();
    // The grounder is cloned outside the timing (as in the criterion
    // cases).
    let mut clones: Vec<Grounder> = (0..RUNS).map(|_| grounder.clone()).collect();
    let ground = median_ms(RUNS, || {
        if let Some(mut g) = clones.pop() {
            std::hint::black_box(g.ground(p));
        }
    });
    let task = grounder.clone().ground(p).task;
    let setup = median_ms(RUNS, || {
        let relaxed = Relaxed::new(&task);
        let dynamics = state::Dynamics::new(&task);
        let init = dynamics.initial();
        std::hint::black_box(psp::select(&task, &relaxed, &init));
    });
    let mut best = None;
    let plan = median_ms(RUNS, || best = planner::plan(&task, &config).best);
    let Some(best) = best else {
        println!("split/{rooms}: no plan");
        return;
    };
    let sched = median_ms(RUNS, || {
        std::hint::black_box(schedule::reschedule(&task, &best.plan));
        std::hint::black_box(schedule::compress(&task, &best.plan, None));
    });
    // Compression alone, and as it was before candidates whose start
    // condition fails were looked up instead of validated (same plan).
    let compress = median_ms(RUNS, || {
        std::hint::black_box(schedule::compress(&task, &best.plan, None));
    });
    let compress_all = median_ms(RUNS, || {
        std::hint::black_box(schedule::compress_validating_all(&task, &best.plan, None));
    });
    assert_eq!(
        schedule::compress(&task, &best.plan, None),
        schedule::compress_validating_all(&task, &best.plan, None),
        "the lookup changed the compressed plan"
    );
    let validate = median_ms(RUNS, || {
        std::hint::black_box(planner::validate(&task, &best.plan.steps).ok());
    });
    let search = (plan - setup - sched - validate).max(0.0);
    let warm_plan = median_ms(RUNS, || {
        std::hint::black_box(planner::plan_warm(&task, &config, warm, &mut |_| {}));
    });
    let (warm_outcome, report) = planner::plan_warm(&task, &config, warm, &mut |_| {});
    println!(
        "split/{rooms}: ground {ground:.3} ms | plan {plan:.3} ms = heuristic set-up {setup:.3} \
         + search {search:.3} + schedule {sched:.3} + validate {validate:.3} | makespan {:.3} \
         net benefit {:.3}",
        best.value.makespan, best.value.net_benefit
    );
    println!(
        "split/{rooms}: compress {compress:.3} ms (validating every candidate: \
         {compress_all:.3} ms)"
    );
    println!(
        "split/{rooms}: warm plan {warm_plan:.3} ms (searched: {}, repaired plan used: {}) | \
         makespan {:.3} net benefit {:.3}",
        report.searched,
        report.used,
        warm_outcome
            .best
            .as_ref()
            .map_or(f64::NAN, |b| b.value.makespan),
        warm_outcome
            .best
            .as_ref()
            .map_or(f64::NAN, |b| b.value.net_benefit)
    );
}

/// The executive's whole run on `p` in a world where every command
/// succeeds at its planned duration and no room holds a medkit.
fn executive_run(p: &OpenProblem, warm_start: bool) -> Execution {
    let domain = usar_domain().expect("the bundled USAR domain loads");
    let mut problem = p.clone();
    let values = problem.values.clone();
    let timing = domain.clone();
    let mut world = ObservedWorld::new(
        Vec::new(),
        Box::new(move |c| timing.duration_of(c, &values).unwrap_or(1.0)),
    );
    let config = ExecConfig {
        warm_start,
        ..ExecConfig::default()
    };
    execute(
        &mut world,
        &mut Grounder::new(domain),
        &mut problem,
        &config,
    )
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("owq");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    let domain = usar_domain().expect("the bundled USAR domain loads");
    // OWQ_ROOMS=10,50 limits the sizes (default: 10, 50, 100, 1,000).
    let sizes: Vec<usize> = std::env::var("OWQ_ROOMS")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10, 50, 100, 1000]);
    for rooms in sizes {
        let p = problem(rooms);
        g.bench_function(format!("ground/cold/{rooms}"), |b| {
            b.iter(|| Grounder::new(domain.clone()).ground(&p))
        });
        let (grounder, p, warm, previous) = after_one_observation(rooms, false);
        split(rooms, &grounder, &p, &warm);
        g.bench_function(format!("replan/after-one-observation/{rooms}"), |b| {
            b.iter_batched(
                || grounder.clone(),
                |mut gr| replan(&mut gr, &p, &PlanConfig::default()),
                criterion::BatchSize::SmallInput,
            )
        });
        g.bench_function(format!("replan/cold-ground/{rooms}"), |b| {
            b.iter_batched(
                || {
                    let mut gr = grounder.clone();
                    gr.clear_cache();
                    gr
                },
                |mut gr| replan(&mut gr, &p, &PlanConfig::default()),
                criterion::BatchSize::SmallInput,
            )
        });
        let length = PlanConfig {
            guidance: Guidance::Length,
            ..PlanConfig::default()
        };
        g.bench_function(format!("replan/length-guidance/{rooms}"), |b| {
            b.iter_batched(
                || grounder.clone(),
                |mut gr| replan(&mut gr, &p, &length),
                criterion::BatchSize::SmallInput,
            )
        });
        g.bench_function(format!("replan/warm/{rooms}"), |b| {
            b.iter_batched(
                || grounder.clone(),
                |mut gr| replan_warm(&mut gr, &p, &PlanConfig::default(), &warm, &previous),
                criterion::BatchSize::SmallInput,
            )
        });
        let start = problem(rooms);
        let (cold, warm) = (executive_run(&start, false), executive_run(&start, true));
        eprintln!(
            "executive at {rooms} rooms: {} rounds cold, {} warm; timelines {}",
            cold.rounds.len(),
            warm.rounds.len(),
            if cold.to_string() == warm.to_string() {
                "identical"
            } else {
                "differ"
            }
        );
        for warm_start in [false, true] {
            let name = if warm_start { "warm" } else { "cold" };
            g.bench_function(format!("executive/{name}/{rooms}"), |b| {
                b.iter(|| executive_run(&start, warm_start))
            });
        }
        let (grounder, p, _, _) = after_one_observation(rooms, true);
        let mut probe = grounder.clone();
        let check = probe.ground(&p).stats;
        assert!(check.regrounded && check.incremental, "{check:?}");
        for (name, mut gr) in [("incremental", probe), ("cold", grounder.clone())] {
            if name == "cold" {
                gr.clear_cache();
                gr.ground(&p);
            }
            if let Some(stats) = gr.last_ground_stats() {
                let phases: Vec<String> = stats
                    .phases
                    .iter()
                    .map(|(n, t)| format!("{n} {:.3}", t * 1e3))
                    .collect();
                println!("new-object/{name}/{rooms}: ms {}", phases.join(", "));
            }
        }
        g.bench_function(format!("ground/new-object/incremental/{rooms}"), |b| {
            b.iter_batched(
                || grounder.clone(),
                |mut gr| gr.ground(&p),
                criterion::BatchSize::SmallInput,
            )
        });
        // Forgetting the previous state is timed too, as the incremental
        // case pays for dropping what it does not carry over.
        g.bench_function(format!("ground/new-object/cold/{rooms}"), |b| {
            b.iter_batched(
                || grounder.clone(),
                |mut gr| {
                    gr.clear_cache();
                    gr.ground(&p)
                },
                criterion::BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

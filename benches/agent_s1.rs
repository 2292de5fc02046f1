//! A whole S1 run (loading excluded: KB, map), all stages, simulated time;
//! the goal is under 100 ms of real time. Prints the median of repeated
//! runs per stage (the machine is shared: medians, not single runs).

#[path = "../tests/it/common/scenario.rs"]
#[allow(dead_code)]
mod scenario;

use cindy::agent::RunConfig;
use std::time::{Duration, Instant};

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn main() {
    let path = scenario::scenario_path("usar", "s1");
    let runs = 21;
    let (mut load, mut total, mut dialogue, mut goals, mut exec) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..runs {
        let started = Instant::now();
        let prepared = scenario::prepare(&path);
        load.push(started.elapsed());
        let started = Instant::now();
        let (t, times) = cindy::play::run(prepared, &RunConfig::default());
        total.push(started.elapsed());
        assert!(t.outcome.holdings.iter().any(|h| h == "cmdrZ has mk1"));
        dialogue.push(times.dialogue);
        goals.push(times.goals);
        exec.push(times.executive);
    }
    println!("S1, median of {runs} runs (real time, ms):");
    println!(
        "  load (KB parse + lower + compile, map)  {:8.3}",
        median(load)
    );
    println!(
        "  run total                              {:8.3}",
        median(total.clone())
    );
    println!(
        "    dialogue (nl + pragmatics + beliefs)  {:8.3}",
        median(dialogue)
    );
    println!(
        "    goal manager                          {:8.3}",
        median(goals)
    );
    println!(
        "    executive (plan + act + replan)       {:8.3}",
        median(exec)
    );
    let ok = median(total) < 100.0;
    println!(
        "  goal: whole run under 100 ms: {}",
        if ok { "met" } else { "NOT met" }
    );
}

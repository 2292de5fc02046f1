//! Benchmark: parse and check a generated KB of 100,000 rules (target: under
//! 1 s on the project machine). Prints the median of several runs of each
//! stage; run with `cargo bench --bench kb_parse_check`.
//!
//! The generated KB looks like a real one: named rules with confidences,
//! three-literal bodies with a comparison and a stratified negation,
//! compound arguments, and the facts that make every condition produced, so
//! every lint does its full work and reports nothing.

use cindy::source::{MemoryLoader, Sources};
use cindy::syntax::kb::{LoadOptions, ParseOptions, load, parse};
use std::path::PathBuf;
use std::time::{Duration, Instant};

const PREDICATES: usize = 500;

/// A count from the environment (`KB_BENCH_RULES`, `KB_BENCH_RUNS`), so that a
/// profiler can run a smaller KB once; the defaults are the benchmark's.
fn setting(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn generate(rules: usize) -> String {
    let mut text = String::with_capacity(rules * 110);
    text.push_str("% generated benchmark KB\nexternal sensed(agent, term) from perception.\n");
    for k in 0..PREDICATES {
        text.push_str(&format!("q{k}(a{k}, {k}).\n"));
    }
    for k in 0..50 {
        text.push_str(&format!("s{k}(b{k}).\n"));
    }
    for i in 0..rules {
        let (a, b, c, s) = (
            i % PREDICATES,
            (i + 1) % PREDICATES,
            (i + 7) % PREDICATES,
            i % 50,
        );
        text.push_str(&format!(
            "r{i} [0.9]: p{a}(X, have(Y, kit)), q{b}(Y, Z), not s{s}(X), Z > {i} => p{c}(X, have(Z, kit)).\n"
        ));
    }
    for k in 0..PREDICATES {
        text.push_str(&format!(
            "seed{k}: sensed(A, T) => p{k}(A, have(T, kit)).\n"
        ));
    }
    text
}

fn median(mut times: Vec<Duration>) -> Duration {
    times.sort();
    times[times.len() / 2]
}

fn main() {
    let rules = setting("KB_BENCH_RULES", 100_000);
    let runs = setting("KB_BENCH_RUNS", 3);
    let text = generate(rules);
    println!(
        "KB: {rules} rules + {} other items, {:.1} MB; median of {runs} runs",
        2 * PREDICATES + 50 + 1,
        text.len() as f64 / 1e6
    );

    let mut parse_times = Vec::new();
    let mut parse_cpu = Vec::new();
    for _ in 0..runs {
        let mut sources = Sources::new();
        let id = sources.add("bench.kb", text.clone());
        let (start, cpu_start) = (Instant::now(), process_cpu());
        let (file, diags) = parse(&text, id, &ParseOptions::default());
        parse_times.push(start.elapsed());
        parse_cpu.push(process_cpu() - cpu_start);
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(file.items.len(), rules + 2 * PREDICATES + 50 + 1);
    }

    let mut loader = MemoryLoader::default();
    loader
        .files
        .insert(PathBuf::from("kb/bench.kb"), text.clone());
    let check = |threads: usize| {
        let mut check_times = Vec::new();
        let mut total_times = Vec::new();
        let mut total_cpu = Vec::new();
        for _ in 0..runs {
            let mut sources = Sources::new();
            let mut options = LoadOptions::with_root("kb");
            options.parse.threads = threads;
            let (start, cpu_start) = (Instant::now(), process_cpu());
            let (kb, diags) = load(
                &[PathBuf::from("kb/bench.kb")],
                &loader,
                &mut sources,
                &options,
            );
            let loaded = start.elapsed();
            let lints = cindy::lint::check_on(&kb, threads);
            let total = start.elapsed();
            assert!(
                diags.is_empty() && lints.is_empty(),
                "{diags:?} {:?}",
                lints.first()
            );
            check_times.push(total - loaded);
            total_times.push(total);
            total_cpu.push(process_cpu() - cpu_start);
        }
        (median(check_times), median(total_times), median(total_cpu))
    };
    let (c1, t1, tc1) = check(1);
    let (c, t, tc) = check(0);
    // Each lint on its own, on the last loaded KB.
    let mut sources = Sources::new();
    let (kb, _) = load(
        &[PathBuf::from("kb/bench.kb")],
        &loader,
        &mut sources,
        &LoadOptions::with_root("kb"),
    );
    let start = cpu();
    let program = cindy::lint::Program::new(&kb);
    println!("  index:          {:>8.1} ms cpu", ms(cpu() - start));
    for lint in cindy::lint::REGISTRY {
        let start = cpu();
        let found = (lint.run)(&program);
        println!(
            "  {:<14}  {:>8.1} ms cpu  ({} found)",
            lint.code,
            ms(cpu() - start),
            found.len()
        );
    }
    let (p, pc) = (median(parse_times), median(parse_cpu));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "parse ({cores} cores): {:>8.1} ms wall {:>8.1} ms cpu  ({:.0} rules per cpu second)",
        ms(p),
        ms(pc),
        rules as f64 / pc.as_secs_f64()
    );
    for (label, c, t, tc) in [("one thread", c1, t1, tc1), ("all cores", c, t, tc)] {
        println!("{label}:");
        println!(
            "  lint (all {:>2}):    {:>8.1} ms wall",
            cindy::lint::REGISTRY.len(),
            ms(c)
        );
        println!(
            "  load+parse+lint:  {:>8.1} ms wall {:>8.1} ms cpu  (target < 1000 ms)",
            ms(t),
            ms(tc)
        );
    }
    println!("peak memory:      {} (whole process)", peak_rss());
}

/// The process's peak resident set (`VmHWM` of `/proc/self/status`): the
/// text, its copies and the largest loaded KB with its lint index.
fn peak_rss() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
            let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(format!("{:.0} MB", kb / 1024.0))
        })
        .unwrap_or_else(|| "unknown".to_string())
}

/// CPU time of this (single) thread so far, from `/proc/thread-self/schedstat`:
/// unlike wall time it does not grow when other processes share the cores.
fn cpu() -> Duration {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .map_or(Duration::ZERO, Duration::from_nanos)
}

/// CPU time of the whole process so far (user + system of every thread,
/// finished ones included), from `/proc/self/stat` in clock ticks of 10 ms.
fn process_cpu() -> Duration {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // Fields after the command name, which is in parentheses.
            let rest = &s[s.rfind(')')? + 2..];
            let fields: Vec<&str> = rest.split_whitespace().collect();
            let ticks =
                fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
            Some(Duration::from_millis(ticks * 10))
        })
        .unwrap_or(Duration::ZERO)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

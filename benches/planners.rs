//! Benchmark: cindy's planner against peer planners on the IPC benchmarks,
//! and cindy's grounder against Fast Downward's translator.
//!
//! ```sh
//! bash /work/shared/tools/peers/setup.sh      # once: peers, VAL (venv in /tmp/peers-venv)
//! cargo bench --bench planners -- --track temporal --problems p01,p02,p03,p04,p05 \
//!     --engines cindy,kairos --timeout 60 --memory 4096
//! cargo bench --bench planners -- --grounding            # classical track, vs FD translator
//! cargo bench --bench planners -- --revalidate /tmp/cindy-bench,/tmp/other-run
//! ```
//!
//! `--revalidate DIR[,DIR…]` runs no planner: it checks every stored plan
//! of earlier runs (the rows of each `DIR/results-*.tsv` with a plan) again
//! with VAL, with `cindy validate` (VAL's reading) and with `cindy validate
//! --strict`, and writes `OUT/revalidate.tsv` and the agreement counts.
//!
//! Every plan of every engine is checked by VAL (`validate.sh`, `Validate -t
//! 0.001`) and by `cindy validate`; a plan counts as solved only when VAL
//! accepts it, and the two validators' verdicts are compared. Runs go one
//! at a time (the machine is shared) under `timeout`, with `ulimit -v` for
//! the native binaries. Results: `OUT/results.tsv` (one row per run) and
//! `OUT/summary.md` (the tables, also printed).

use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

const PEERS: &str = "/work/shared/tools/peers";
const BENCH: &str = "/work/shared/benchmarks/ipc";

struct Opts {
    track: String,
    problems: Vec<String>,
    domains: Option<Vec<String>>,
    engines: Vec<String>,
    timeout: f64,
    memory_mb: u64,
    out: PathBuf,
    grounding: bool,
    venv: PathBuf,
    /// Print the summary of an earlier (possibly interrupted) run's TSV.
    summarize: Option<PathBuf>,
    /// Check the stored plans of these earlier runs' output folders again.
    revalidate: Vec<PathBuf>,
}

fn parse_opts() -> Opts {
    let mut o = Opts {
        track: "temporal".into(),
        problems: ["p01", "p02", "p03", "p04", "p05"]
            .map(String::from)
            .to_vec(),
        domains: None,
        engines: vec!["cindy".into(), "kairos".into()],
        timeout: 60.0,
        memory_mb: 4096,
        out: PathBuf::from("/tmp/cindy-bench"),
        grounding: false,
        summarize: None,
        revalidate: Vec::new(),
        venv: PathBuf::from(std::env::var("PEERS_VENV").unwrap_or("/tmp/peers-venv".into())),
    };
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let list = |s: &str| s.split(',').map(String::from).collect::<Vec<_>>();
    let mut i = 0;
    while i < args.len() {
        let v = args.get(i + 1).cloned().unwrap_or_default();
        match args[i].as_str() {
            "--track" => o.track = v,
            "--problems" => o.problems = list(&v),
            "--domains" => o.domains = Some(list(&v)),
            "--engines" => o.engines = list(&v),
            "--timeout" => o.timeout = v.parse().unwrap_or(60.0),
            "--memory" => o.memory_mb = v.parse().unwrap_or(4096),
            "--out" => o.out = PathBuf::from(v),
            "--summarize" => o.summarize = Some(PathBuf::from(v)),
            "--revalidate" => o.revalidate = list(&v).into_iter().map(PathBuf::from).collect(),
            "--grounding" => {
                o.grounding = true;
                i += 1;
                continue;
            }
            other => {
                eprintln!("unknown option {other}");
                std::process::exit(2);
            }
        }
        i += 2;
    }
    o
}

#[derive(Clone, Debug)]
struct Run {
    engine: String,
    domain: String,
    problem: String,
    /// A plan came out.
    plan: bool,
    /// VAL's verdict.
    val: Option<bool>,
    /// cindy validate's verdict.
    cindy_val: Option<bool>,
    seconds: f64,
    /// VAL's metric value.
    value: Option<f64>,
    makespan: Option<f64>,
    note: String,
}

impl Run {
    fn solved(&self) -> bool {
        self.val == Some(true)
    }
}

/// The cindy binary: `CINDY_BIN` when set (a copy, so that a long peer run
/// is not disturbed by rebuilding), else the one cargo built for the bench.
fn cindy_bin() -> PathBuf {
    std::env::var_os("CINDY_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_cindy")))
}

/// A second cindy binary for a same-run A/B comparison (engine
/// `cindy-base`): `CINDY_BASE_BIN`, e.g. a copy of main's release binary.
fn cindy_base_bin() -> PathBuf {
    std::env::var_os("CINDY_BASE_BIN").map_or_else(cindy_bin, PathBuf::from)
}

/// Whether an engine is one of cindy's own configurations (never a peer in
/// the best-peer comparison).
fn is_cindy(engine: &str) -> bool {
    engine.starts_with("cindy")
}

/// The domain folders of a track as (name, path), sorted, filtered by `--domains`.
fn track_domains(o: &Opts, dir: &Path) -> Vec<(String, PathBuf)> {
    let mut domains: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default();
    domains.sort();
    domains
        .into_iter()
        .map(|d| {
            let name = d
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            (name, d)
        })
        .filter(|(name, _)| o.domains.as_ref().is_none_or(|ds| ds.contains(name)))
        .collect()
}

/// Problem files of a track: (domain name, problem name, domain file, problem file).
fn problems(o: &Opts, track: &str) -> Vec<(String, String, PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let dir = Path::new(BENCH).join(track);
    for (name, d) in track_domains(o, &dir) {
        for p in &o.problems {
            let pf = d.join(format!("{p}.pddl"));
            if !pf.exists() {
                continue;
            }
            out.push((name.clone(), p.clone(), domain_file(&d, p), pf));
        }
    }
    out
}

/// Runs a shell command with a wall-clock limit; returns (exit code, stdout, seconds).
fn sh(cmd: &str, limit: f64) -> (i32, String, f64) {
    let started = Instant::now();
    let full = format!(
        "timeout -k 5 {} bash -c {}",
        limit.ceil() as u64,
        shell_quote(cmd)
    );
    let out = Command::new("bash")
        .arg("-c")
        .arg(full)
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output();
    let secs = started.elapsed().as_secs_f64();
    match out {
        Ok(o) => (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stdout).to_string(),
            secs,
        ),
        Err(_) => (-1, String::new(), secs),
    }
}

fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

fn plan_makespan(text: &str) -> Option<f64> {
    let mut m: Option<f64> = None;
    for line in text.lines() {
        let line = line.trim();
        let Some((t, rest)) = line.split_once(':') else {
            continue;
        };
        let Ok(t) = t.trim().parse::<f64>() else {
            continue;
        };
        let d = rest
            .split_once('[')
            .and_then(|(_, r)| r.split_once(']'))
            .and_then(|(d, _)| d.trim().parse::<f64>().ok())
            .unwrap_or(0.0);
        m = Some(m.map_or(t + d, |x: f64| x.max(t + d)));
    }
    m
}

fn run_engine(
    o: &Opts,
    engine: &str,
    df: &Path,
    pf: &Path,
    work: &Path,
) -> (bool, f64, String, String) {
    let plan_file = work.join("plan");
    let _ = std::fs::remove_file(&plan_file);
    let t = o.timeout;
    let (d, p) = (df.display(), pf.display());
    let ulimit = format!("ulimit -v {};", o.memory_mb * 1024);
    let rc;
    let mut note = String::new();
    let mut secs;
    match engine {
        "cindy" | "cindy-anytime" | "cindy-base" | "cindy-no-polish" => {
            let any = match engine {
                "cindy-anytime" => "--anytime",
                "cindy-no-polish" => "--no-polish",
                _ => "",
            };
            let bin = if engine == "cindy-base" {
                cindy_base_bin()
            } else {
                cindy_bin()
            };
            let cmd = format!(
                "{ulimit} exec {} plan {d} {p} --timeout {t} --memory {} {any} --output {} > {}/stdout",
                bin.display(),
                o.memory_mb,
                plan_file.display(),
                work.display()
            );
            let (code, _, s) = sh(&cmd, t + 10.0);
            (rc, secs) = (code, s);
        }
        "kairos" | "kairos-anytime" => {
            let any = if engine == "kairos" {
                "--no-anytime"
            } else {
                "--anytime"
            };
            let base = work.join("kout");
            let cmd = format!(
                "rm -f {b} {b}.*; {ulimit} exec {}/bin/kairos solve {d} {p} --timeout {t} --threads 1 {any} --memory {} --output {b} > /dev/null",
                o.venv.display(),
                o.memory_mb,
                b = base.display()
            );
            let (code, _, s) = sh(&cmd, t + 10.0);
            (rc, secs) = (code, s);
            // Anytime writes base.1, base.2, …: the last is the best.
            let mut files: Vec<PathBuf> = std::fs::read_dir(work)
                .map(|r| r.filter_map(Result::ok).map(|e| e.path()).collect())
                .unwrap_or_default();
            files.retain(|f| {
                f.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("kout"))
            });
            files.sort_by_key(|f| {
                f.extension()
                    .and_then(|e| e.to_str())
                    .and_then(|e| e.parse::<u32>().ok())
                    .unwrap_or(0)
            });
            if let Some(last) = files.last() {
                let _ = std::fs::copy(last, &plan_file);
            }
        }
        peer => {
            let cmd = format!(
                "{}/bin/python {PEERS}/solve.py {peer} {d} {p} --timeout {t}",
                o.venv.display()
            );
            let (code, stdout, s) = sh(&cmd, t + 20.0);
            (rc, secs) = (code, s);
            let mut plan = String::new();
            for line in stdout.lines() {
                if let Some(status) = line.strip_prefix("status=") {
                    note = format!("status={status}");
                    if let Some(solve) = line
                        .split_whitespace()
                        .find_map(|w| w.strip_prefix("solve_s="))
                        .and_then(|v| v.parse::<f64>().ok())
                    {
                        secs = solve;
                    }
                } else if line.contains(": (") {
                    plan.push_str(line);
                    plan.push('\n');
                }
            }
            if !plan.is_empty() {
                let _ = std::fs::write(&plan_file, plan);
            }
        }
    }
    // A plan file from a successful run is a plan, even an empty one (the
    // goals may hold initially); classical plans may be bare `(a x)` lines.
    let text = std::fs::read_to_string(&plan_file).ok();
    let has_plan = text.as_ref().is_some_and(|t| {
        rc == 0
            || t.lines()
                .any(|l| l.trim_start().starts_with('(') || l.contains(": ("))
    });
    let text = text.unwrap_or_default();
    (has_plan, secs, text, note)
}

/// A problem's domain file: `domain-pNN.pddl` when the problem has its own,
/// else the domain folder's `domain.pddl`.
fn domain_file(dir: &Path, problem: &str) -> PathBuf {
    let own = dir.join(format!("domain-{problem}.pddl"));
    if own.exists() {
        own
    } else {
        dir.join("domain.pddl")
    }
}

fn validate(
    o: &Opts,
    df: &Path,
    pf: &Path,
    plan: &Path,
) -> (Option<bool>, Option<f64>, Option<bool>) {
    let cmd = format!(
        "{PEERS}/validate.sh {} {} {}",
        df.display(),
        pf.display(),
        plan.display()
    );
    let (rc, out, _) = sh(&cmd, 120.0);
    let value = out
        .split_whitespace()
        .find_map(|w| w.strip_prefix("value="))
        .and_then(|v| v.parse::<f64>().ok());
    let cmd = format!(
        "{} validate {} {} {} > /dev/null",
        cindy_bin().display(),
        df.display(),
        pf.display(),
        plan.display()
    );
    let (crc, _, _) = sh(&cmd, 120.0);
    let _ = o;
    (Some(rc == 0), value, Some(crc == 0))
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

fn summary(o: &Opts, runs: &[Run]) -> String {
    let mut s = String::new();
    let engines = &o.engines;
    let _ = writeln!(
        s,
        "## {} track, problems {}, {} s / {} MB per run\n",
        o.track,
        o.problems.join(" "),
        o.timeout,
        o.memory_mb
    );
    let mut by_domain: BTreeMap<&str, Vec<&Run>> = BTreeMap::new();
    for r in runs {
        by_domain.entry(&r.domain).or_default().push(r);
    }
    let _ = writeln!(s, "| domain | {} |", engines.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(engines.len()));
    for (d, rs) in &by_domain {
        let cells: Vec<String> = engines
            .iter()
            .map(|e| {
                let mine: Vec<_> = rs.iter().filter(|r| &r.engine == e).collect();
                let solved = mine.iter().filter(|r| r.solved()).count();
                let invalid = mine
                    .iter()
                    .filter(|r| r.plan && r.val == Some(false))
                    .count();
                if invalid > 0 {
                    format!("{solved}/{} ({invalid} invalid)", mine.len())
                } else {
                    format!("{solved}/{}", mine.len())
                }
            })
            .collect();
        let _ = writeln!(s, "| {d} | {} |", cells.join(" | "));
    }
    let totals: Vec<String> = engines
        .iter()
        .map(|e| {
            let mine: Vec<_> = runs.iter().filter(|r| &r.engine == e).collect();
            format!(
                "**{}/{}**",
                mine.iter().filter(|r| r.solved()).count(),
                mine.len()
            )
        })
        .collect();
    let _ = writeln!(s, "| **total** | {} |\n", totals.join(" | "));
    let _ = writeln!(
        s,
        "| engine | median time to a valid plan (s) | median makespan/value |"
    );
    let _ = writeln!(s, "|---|---|---|");
    for e in engines {
        let solved: Vec<&Run> = runs
            .iter()
            .filter(|r| &r.engine == e && r.solved())
            .collect();
        let _ = writeln!(
            s,
            "| {e} | {} | {} |",
            fmt_opt(median(solved.iter().map(|r| r.seconds).collect()), 3),
            fmt_opt(median(solved.iter().filter_map(|r| r.value).collect()), 3)
        );
    }
    let Some(me) = engines.first() else { return s };
    let _ = writeln!(
        s,
        "\nAgainst each peer, on the problems both solved (ratios {me}/peer; value = VAL's metric, lower is better for minimised metrics):\n"
    );
    let _ = writeln!(
        s,
        "| peer | both solved | median time ratio | median value ratio | {me} value within 10% of peer | {me} makespan within 10% of peer |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let key = |r: &Run| (r.domain.clone(), r.problem.clone());
    let mine: BTreeMap<_, &Run> = runs
        .iter()
        .filter(|r| &r.engine == me && r.solved())
        .map(|r| (key(r), r))
        .collect();
    for peer in engines.iter().skip(1) {
        let mut times = Vec::new();
        let mut values = Vec::new();
        let mut within = 0;
        let mut both = 0;
        let (mut spans, mut span_within) = (0, 0);
        for r in runs.iter().filter(|r| &r.engine == peer && r.solved()) {
            if let Some(m) = mine.get(&key(r)) {
                both += 1;
                if let (Some(a), Some(b)) = (m.makespan, r.makespan) {
                    spans += 1;
                    if a <= b * 1.1 + 1e-9 {
                        span_within += 1;
                    }
                }
                times.push(m.seconds.max(1e-3) / r.seconds.max(1e-3));
                if let (Some(a), Some(b)) = (m.value, r.value)
                    && b.abs() > 1e-9
                {
                    values.push(a / b);
                    if a <= b * 1.1 + 1e-9 {
                        within += 1;
                    }
                }
            }
        }
        let n = values.len();
        let _ = writeln!(
            s,
            "| {peer} | {both} | {} | {} | {within}/{n} | {span_within}/{spans} |",
            fmt_opt(median(times), 3),
            fmt_opt(median(values), 3),
        );
    }
    for mine in engines.iter().filter(|e| is_cindy(e)) {
        best_peer(&mut s, mine, engines, runs);
    }
    let checked: Vec<&Run> = runs.iter().filter(|r| r.plan).collect();
    let agree = checked
        .iter()
        .filter(|r| r.val.is_some() && r.val == r.cindy_val)
        .count();
    let _ = writeln!(
        s,
        "\n`cindy validate` agrees with VAL on {agree}/{} plans (all engines).",
        checked.len()
    );
    for r in checked.iter().filter(|r| r.val != r.cindy_val) {
        let _ = writeln!(
            s,
            "- disagreement: {} {} {} (VAL {:?}, cindy {:?})",
            r.engine, r.domain, r.problem, r.val, r.cindy_val
        );
    }
    s
}

/// Against the best peer per problem: the shortest makespan any peer's
/// valid plan has, on the problems the first engine and some peer solved.
fn best_peer(s: &mut String, me: &str, engines: &[String], runs: &[Run]) {
    let key = |r: &Run| (r.domain.clone(), r.problem.clone());
    let mut best: BTreeMap<(String, String), f64> = BTreeMap::new();
    for r in runs
        .iter()
        .filter(|r| !is_cindy(&r.engine) && engines.contains(&r.engine) && r.solved())
    {
        if let Some(m) = r.makespan {
            let slot = best.entry(key(r)).or_insert(f64::INFINITY);
            *slot = slot.min(m);
        }
    }
    let (mut n, mut within) = (0, 0);
    let mut ratios = Vec::new();
    let mut outside = Vec::new();
    for r in runs.iter().filter(|r| r.engine == me && r.solved()) {
        if let (Some(a), Some(b)) = (r.makespan, best.get(&key(r))) {
            n += 1;
            ratios.push(a / b.max(1e-9));
            if a <= b * 1.1 + 1e-9 {
                within += 1;
            } else {
                outside.push(format!("{} {} ({a:.1} vs {b:.1})", r.domain, r.problem));
            }
        }
    }
    let _ = writeln!(
        s,
        "\nAgainst the best peer per problem (shortest valid makespan of any engine that is not cindy): {me} within 10% on {within}/{n}, median makespan ratio {}.",
        fmt_opt(median(ratios), 3)
    );
    if !outside.is_empty() {
        let _ = writeln!(s, "Outside 10%: {}.", outside.join(", "));
    }
}

fn planners(o: &Opts) {
    let probs = problems(o, &o.track);
    let total = probs.len() * o.engines.len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut runs = Vec::new();
    let mut tsv = String::from(
        "engine\tdomain\tproblem\tplan\tval\tcindy_val\tseconds\tvalue\tmakespan\tnote\n",
    );
    for (dn, pn, df, pf) in &probs {
        for e in &o.engines {
            bar.set_message(format!("{e} {dn} {pn}"));
            let work = o
                .out
                .join("runs")
                .join(&o.track)
                .join(dn)
                .join(format!("{pn}.{e}"));
            let _ = std::fs::create_dir_all(&work);
            let (has_plan, secs, text, note) = run_engine(o, e, df, pf, &work);
            let (val, value, cindy_val) = if has_plan {
                validate(o, df, pf, &work.join("plan"))
            } else {
                (None, None, None)
            };
            let r = Run {
                engine: e.clone(),
                domain: dn.clone(),
                problem: pn.clone(),
                plan: has_plan,
                val,
                cindy_val,
                seconds: secs,
                value,
                makespan: plan_makespan(&text),
                note,
            };
            let _ = writeln!(
                tsv,
                "{}\t{}\t{}\t{}\t{:?}\t{:?}\t{:.3}\t{}\t{}\t{}",
                r.engine,
                r.domain,
                r.problem,
                r.plan,
                r.val,
                r.cindy_val,
                r.seconds,
                fmt_opt(r.value, 3),
                fmt_opt(r.makespan, 3),
                r.note
            );
            runs.push(r);
            bar.inc(1);
            let _ = std::fs::write(o.out.join(format!("results-{}.tsv", o.track)), &tsv);
        }
    }
    bar.finish_with_message("done");
    let s = summary(o, &runs);
    println!("{s}");
    let _ = std::fs::write(o.out.join(format!("summary-{}.md", o.track)), s);
}

// ----- grounding: cindy's grounder against Fast Downward's translator -----

/// Repetitions of each grounding (the median is reported).
const GROUNDING_REPEATS: usize = 3;

/// Every problem file (`pNN.pddl`) of a track, with its domain file, in
/// domain and problem order (`--domains` filters).
fn all_problems(o: &Opts, track: &str) -> Vec<(String, String, PathBuf, PathBuf)> {
    let dir = Path::new(BENCH).join(track);
    let mut out = Vec::new();
    for (name, d) in track_domains(o, &dir) {
        let mut stems: Vec<String> = std::fs::read_dir(&d)
            .map(|r| {
                r.filter_map(Result::ok)
                    .filter_map(|e| e.file_name().to_str().map(String::from))
                    .filter(|f| f.starts_with('p') && f.ends_with(".pddl"))
                    .map(|f| f.trim_end_matches(".pddl").to_string())
                    .collect()
            })
            .unwrap_or_default();
        stems.sort();
        for p in stems {
            let own = d.join(format!("domain-{p}.pddl"));
            let df = if own.exists() {
                own
            } else {
                d.join("domain.pddl")
            };
            out.push((name.clone(), p.clone(), df, d.join(format!("{p}.pddl"))));
        }
    }
    out
}

/// `cindy ground --stats`: (ground actions, mutex-pruned actions, median of
/// its own `total` phase time).
fn cindy_ground(df: &Path, pf: &Path) -> (Option<u64>, Option<u64>, Option<f64>) {
    let cmd = format!(
        "{} ground {} {} --stats | grep '^;'",
        cindy_bin().display(),
        df.display(),
        pf.display()
    );
    let (mut actions, mut pruned, mut times) = (None, None, Vec::new());
    for _ in 0..GROUNDING_REPEATS {
        let (_, out, _) = sh(&cmd, 120.0);
        let after = |key: &str| {
            out.split(key)
                .nth(1)
                .and_then(|r| r.split_whitespace().next())
                .map(|n| n.trim_end_matches(',').to_string())
        };
        actions = after("ground actions ").and_then(|n| n.parse::<u64>().ok());
        pruned = out
            .lines()
            .find(|l| l.starts_with("; mutexes:"))
            .and_then(|l| l.split(", ").nth(2))
            .and_then(|r| r.split_whitespace().next())
            .and_then(|n| n.parse::<u64>().ok());
        times.extend(after("total ").and_then(|n| n.parse::<f64>().ok()));
    }
    (actions, pruned, median(times))
}

/// FD's translator: (operators written, instantiated operators, median of
/// its own `Done!` wall clock, the first error line when it fails).
fn fd_translate(
    o: &Opts,
    df: &Path,
    pf: &Path,
    repeats: usize,
) -> (Option<u64>, String, Option<f64>, String) {
    let cmd = format!(
        "cd /tmp && {}/bin/python -m fast_downward.translate {} {} --sas-file /tmp/cindy-bench-fd.sas 2>&1",
        o.venv.display(),
        df.display(),
        pf.display()
    );
    let (mut ops, mut inst, mut times, mut error) =
        (None, "-".to_string(), Vec::new(), String::new());
    for _ in 0..repeats {
        let (code, out, _) = sh(&cmd, 300.0);
        ops = out
            .lines()
            .find_map(|l| l.strip_prefix("Translator operators: "))
            .and_then(|n| n.trim().parse::<u64>().ok());
        inst = out
            .lines()
            .find(|l| l.contains("operators necessary"))
            .and_then(|l| l.split(" of ").nth(1))
            .and_then(|r| r.split_whitespace().next())
            .map(String::from)
            .unwrap_or("-".into());
        // FD's own wall time for the translation (without Python start-up).
        times.extend(
            out.lines()
                .find(|l| l.starts_with("Done!"))
                .and_then(|l| l.split(", ").nth(1))
                .and_then(|r| r.strip_suffix("s wall-clock]"))
                .and_then(|n| n.parse::<f64>().ok()),
        );
        if ops.is_none() {
            error = out
                .lines()
                .rev()
                .find(|l| l.contains("Error") || l.contains("error") || l.contains("not supported"))
                .or_else(|| out.lines().last())
                .unwrap_or("")
                .trim()
                .to_string();
            if error.is_empty() {
                error = format!("exit code {code}");
            }
            break;
        }
    }
    (ops, inst, median(times), error)
}

/// Per soft-goal/temporal domain: problems, grounded, cindy times, action
/// sum, mutex-pruned sum, the first problem's domain and problem files.
type DomainGrounding = (usize, usize, Vec<f64>, u64, u64, PathBuf, PathBuf);

fn ratio(a: Option<f64>, b: Option<f64>, digits: usize) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:.digits$}", a / b),
        _ => "-".into(),
    }
}

/// Every classical problem against FD (counts and times, ratios), then
/// every soft-goal and temporal problem through cindy with one FD attempt
/// per domain (FD's translator takes neither durative actions nor
/// preferences: the table records its message).
fn grounding(o: &Opts) {
    let probs = all_problems(o, "classical");
    let others: Vec<_> = ["softgoals", "temporal"]
        .iter()
        .flat_map(|t| {
            all_problems(o, t)
                .into_iter()
                .map(move |p| (t.to_string(), p))
        })
        .collect();
    let bar = ProgressBar::new((probs.len() + others.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
            .unwrap_or(ProgressStyle::default_bar()),
    );
    let mut s = format!(
        "Median of {GROUNDING_REPEATS} runs each; cindy: `cindy ground --stats` total phase; FD: its own `Done!` wall clock.\n\n\
         | problem | cindy actions (mutex-pruned) | FD operators (translated / instantiated) | actions cindy/FD | cindy ground s | FD translate s | time cindy/FD |\n|---|---|---|---|---|---|---|\n",
    );
    let (mut ct, mut ft, mut ratios, mut fewer, mut faster) =
        (Vec::new(), Vec::new(), Vec::new(), 0, 0);
    for (dn, pn, df, pf) in &probs {
        bar.set_message(format!("{dn} {pn}"));
        let (actions, pruned, csecs) = cindy_ground(df, pf);
        let (ops, inst, fsecs, error) = fd_translate(o, df, pf, GROUNDING_REPEATS);
        if let (Some(a), Some(b)) = (actions, ops)
            && a <= b
        {
            fewer += 1;
        }
        if let (Some(a), Some(b)) = (csecs, fsecs) {
            ct.push(a);
            ft.push(b);
            ratios.push(a / b);
            if a < b {
                faster += 1;
            }
        }
        let _ = writeln!(
            s,
            "| {dn} {pn} | {} ({}) | {} / {inst}{} | {} | {} | {} | {} |",
            actions.map_or("-".into(), |a| a.to_string()),
            pruned.map_or("-".into(), |a| a.to_string()),
            ops.map_or("-".into(), |a| a.to_string()),
            if error.is_empty() {
                String::new()
            } else {
                format!(" ({error})")
            },
            ratio(actions.map(|a| a as f64), ops.map(|b| b as f64), 2),
            fmt_opt(csecs, 6),
            fmt_opt(fsecs, 3),
            ratio(csecs, fsecs, 4),
        );
        bar.inc(1);
    }
    let _ = writeln!(
        s,
        "\n{fewer}/{} classical problems with no more ground actions than FD; cindy faster on {faster}/{}; median {} s (cindy) vs {} s (FD translator); median time ratio cindy/FD {}.",
        probs.len(),
        ct.len(),
        fmt_opt(median(ct), 6),
        fmt_opt(median(ft), 3),
        fmt_opt(median(ratios), 4)
    );
    // Soft-goal and temporal tracks: cindy on every problem, FD once per domain.
    let mut by_domain: BTreeMap<(String, String), DomainGrounding> = BTreeMap::new();
    for (track, (dn, pn, df, pf)) in &others {
        bar.set_message(format!("{dn} {pn}"));
        let (actions, pruned, csecs) = cindy_ground(df, pf);
        let e = by_domain.entry((track.clone(), dn.clone())).or_insert((
            0,
            0,
            Vec::new(),
            0,
            0,
            df.clone(),
            pf.clone(),
        ));
        e.0 += 1;
        if let Some(a) = actions {
            e.1 += 1;
            e.3 += a;
        }
        e.4 += pruned.unwrap_or(0);
        e.2.extend(csecs);
        bar.inc(1);
    }
    bar.finish_with_message("done");
    let _ = writeln!(
        s,
        "\n| track | domain | problems | cindy grounds | cindy actions (sum; mutex-pruned) | cindy median s | FD translator on the first problem |\n|---|---|---|---|---|---|---|"
    );
    for ((track, dn), (n, ok, times, acts, pruned, df, pf)) in by_domain {
        let (ops, _, fsecs, error) = fd_translate(o, &df, &pf, 1);
        let fd = match ops {
            Some(k) => format!("{k} operators, {} s", fmt_opt(fsecs, 3)),
            None => format!("fails: {}", error.replace('|', "/")),
        };
        let _ = writeln!(
            s,
            "| {track} | {dn} | {n} | {ok} | {acts}; {pruned} | {} | {fd} |",
            fmt_opt(median(times), 6)
        );
    }
    println!("{s}");
    let _ = std::fs::create_dir_all(&o.out);
    let _ = std::fs::write(o.out.join("summary-grounding.md"), s);
}

/// Reads the rows `planners` writes.
fn read_tsv(path: &Path) -> Vec<Run> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let opt_bool = |s: &str| match s {
        "Some(true)" => Some(true),
        "Some(false)" => Some(false),
        _ => None,
    };
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f.len() >= 9).then(|| Run {
                engine: f[0].into(),
                domain: f[1].into(),
                problem: f[2].into(),
                plan: f[3] == "true",
                val: opt_bool(f[4]),
                cindy_val: opt_bool(f[5]),
                seconds: f[6].parse().unwrap_or(0.0),
                value: f[7].parse().ok(),
                makespan: f[8].parse().ok(),
                note: f.get(9).map(|s| s.to_string()).unwrap_or_default(),
            })
        })
        .collect()
}

/// One stored plan checked again by the three validators.
struct Recheck {
    run: Run,
    folder: String,
    val: bool,
    cindy: bool,
    cindy_strict: bool,
}

/// The stored plans of the runs in `dirs`: every row with a plan of each
/// `DIR/results-TRACK.tsv`, with its plan file and its track.
fn stored_plans(dirs: &[PathBuf]) -> Vec<(String, String, Run, PathBuf)> {
    let mut out = Vec::new();
    for dir in dirs {
        let mut tsvs: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|r| r.filter_map(Result::ok).map(|e| e.path()).collect())
            .unwrap_or_default();
        tsvs.retain(|p| {
            p.file_name()
                .map(|n| n.to_string_lossy().to_string())
                .is_some_and(|n| n.starts_with("results-") && n.ends_with(".tsv"))
        });
        tsvs.sort();
        for tsv in tsvs {
            let name = tsv
                .file_stem()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            let track = name.trim_start_matches("results-").to_string();
            for r in read_tsv(&tsv).into_iter().filter(|r| r.plan) {
                let plan = dir
                    .join("runs")
                    .join(&track)
                    .join(&r.domain)
                    .join(format!("{}.{}", r.problem, r.engine))
                    .join("plan");
                out.push((dir.display().to_string(), track.clone(), r, plan));
            }
        }
    }
    out
}

/// `--revalidate`: every stored plan of earlier runs, checked again by VAL
/// and by `cindy validate` in both readings.
fn revalidate(o: &Opts) {
    let plans = stored_plans(&o.revalidate);
    let bar = ProgressBar::new(plans.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut checks = Vec::new();
    let mut missing = 0;
    for (folder, track, run, plan) in plans {
        bar.set_message(format!("{} {} {}", run.engine, run.domain, run.problem));
        bar.inc(1);
        if !plan.exists() {
            missing += 1;
            continue;
        }
        let dir = Path::new(BENCH).join(&track).join(&run.domain);
        let pf = dir.join(format!("{}.pddl", run.problem));
        let df = domain_file(&dir, &run.problem);
        let (d, p, f) = (df.display(), pf.display(), plan.display());
        let (val, _, _) = sh(
            &format!("{PEERS}/validate.sh {d} {p} {f} > /dev/null"),
            120.0,
        );
        let cindy = |extra: &str| {
            let cmd = format!(
                "{} validate {d} {p} {f} {extra} > /dev/null 2>&1",
                cindy_bin().display()
            );
            sh(&cmd, 120.0).0 == 0
        };
        checks.push(Recheck {
            val: val == 0,
            cindy: cindy(""),
            cindy_strict: cindy("--strict"),
            run,
            folder,
        });
    }
    bar.finish_with_message("done");
    let mut tsv = String::from("folder\tengine\tdomain\tproblem\tval\tcindy\tcindy_strict\n");
    for c in &checks {
        let _ = writeln!(
            tsv,
            "{}\t{}\t{}\t{}\t{}\t{}\t{}",
            c.folder, c.run.engine, c.run.domain, c.run.problem, c.val, c.cindy, c.cindy_strict
        );
    }
    let _ = std::fs::write(o.out.join("revalidate.tsv"), tsv);
    println!("{}", revalidate_summary(&checks, missing));
}

/// Agreement counts of a revalidation, overall and per engine, and the
/// disagreements of cindy's default (VAL) reading.
fn revalidate_summary(checks: &[Recheck], missing: usize) -> String {
    let n = checks.len();
    let agree = |f: &dyn Fn(&Recheck) -> bool| checks.iter().filter(|c| f(c) == c.val).count();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{n} stored plans ({missing} listed but missing); VAL accepts {}.\n",
        checks.iter().filter(|c| c.val).count()
    );
    let _ = writeln!(
        s,
        "| engine | plans | VAL valid | agree: cindy validate | agree: cindy validate --strict |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    let mut engines: Vec<&str> = checks.iter().map(|c| c.run.engine.as_str()).collect();
    engines.sort();
    engines.dedup();
    for e in engines {
        let mine: Vec<&Recheck> = checks.iter().filter(|c| c.run.engine == e).collect();
        let _ = writeln!(
            s,
            "| {e} | {} | {} | {} | {} |",
            mine.len(),
            mine.iter().filter(|c| c.val).count(),
            mine.iter().filter(|c| c.cindy == c.val).count(),
            mine.iter().filter(|c| c.cindy_strict == c.val).count()
        );
    }
    let _ = writeln!(
        s,
        "| **all** | **{n}** | **{}** | **{}/{n}** | **{}/{n}** |",
        checks.iter().filter(|c| c.val).count(),
        agree(&|c| c.cindy),
        agree(&|c| c.cindy_strict)
    );
    for c in checks.iter().filter(|c| c.cindy != c.val) {
        let _ = writeln!(
            s,
            "\ndisagreement: {} {} {} {} (VAL {}, cindy {})",
            c.folder, c.run.engine, c.run.domain, c.run.problem, c.val, c.cindy
        );
    }
    s
}

fn main() {
    let mut o = parse_opts();
    let _ = std::fs::create_dir_all(&o.out);
    if !o.revalidate.is_empty() {
        revalidate(&o);
        return;
    }
    if let Some(path) = o.summarize.clone() {
        let runs = read_tsv(&path);
        let mut engines: Vec<String> = Vec::new();
        for r in &runs {
            if !engines.contains(&r.engine) {
                engines.push(r.engine.clone());
            }
        }
        o.engines = engines;
        println!("{}", summary(&o, &runs));
        return;
    }
    if o.grounding {
        grounding(&o);
    } else {
        planners(&o);
    }
}

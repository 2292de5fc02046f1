//! Belief-engine benchmarks against peers, in one run.
//!
//! Run with `benches/logic_peers.sh` (installs the peers, then runs
//! `cargo bench --bench logic_bench`). Workloads:
//!
//! * (a) transitive closure of a 2,000-node chain and of a random graph
//!   (1,000 nodes, 10,000 edges);
//! * (b) same generation on a complete binary tree (see benches/README.md
//!   for the size and why);
//! * (c) 100,000 `want(A, bel(self, goal(G, have(G, X), U)))` updates
//!   pushed one by one through the shipped KB's rules, then 10,000
//!   retractions; and the median latency of one assert / retract in a KB
//!   of 1,000,000 facts.
//!
//! Every figure is the median of `LOGIC_BENCH_REPEAT` runs (default 3).
//! Peers: crepe (compiled Rust Datalog, in process), clingo, SWI-Prolog
//! with tabling and CLIPS (external processes, skipped with a note when
//! not installed). External timings include process start and parsing
//! their input files; ours include building the facts in memory. Each
//! peer's answer count is checked against ours.
//!
//! Each run is timed twice: wall clock, and CPU time (user + system). The
//! machine is shared, so CPU time is the figure to compare: cindy and crepe
//! run in this thread (`/proc/thread-self/schedstat`, nanoseconds on CPU),
//! peers as children (`cutime + cstime` of `/proc/self/stat`, which count
//! every waited-for descendant). A peer's timeout is scaled from cindy's
//! own wall time on the workload, so a peer is never stopped before it had
//! as long as cindy took.

use cindy::logic::test_support::RuleText;
use cindy::logic::{Conf, Config, Engine, Limits, Origin, Program, RuleBuilder, TermId, TermStore};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

mod peers {
    use crepe::crepe;

    crepe! {
        @input
        pub struct Edge(pub u32, pub u32);
        @output
        pub struct Path(pub u32, pub u32);
        Path(x, y) <- Edge(x, y);
        Path(x, z) <- Path(x, y), Edge(y, z);
    }

    pub mod sg {
        use crepe::crepe;
        crepe! {
            @input
            pub struct Par(pub u32, pub u32);
            @input
            pub struct Node(pub u32);
            @output
            pub struct Sg(pub u32, pub u32);
            Sg(x, x) <- Node(x);
            Sg(x, y) <- Par(x, xp), Sg(xp, yp), Par(y, yp);
        }
    }
}

fn repeat() -> usize {
    std::env::var("LOGIC_BENCH_REPEAT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
}

fn median(mut xs: Vec<Duration>) -> Duration {
    xs.sort();
    xs[xs.len() / 2]
}

/// Wall-clock and CPU time of one run.
#[derive(Clone, Copy, Debug)]
struct Times {
    wall: Duration,
    cpu: Duration,
}

/// Medians of wall and CPU times, each taken on its own.
fn median_times(xs: &[Times]) -> Times {
    Times {
        wall: median(xs.iter().map(|t| t.wall).collect()),
        cpu: median(xs.iter().map(|t| t.cpu).collect()),
    }
}

/// CPU time this thread has used (the scheduler's own count, in ns).
fn thread_cpu() -> Duration {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    let ns = text
        .split_whitespace()
        .next()
        .and_then(|w| w.parse().ok())
        .unwrap_or(0);
    Duration::from_nanos(ns)
}

/// User + system CPU time of every child (and their descendants) this
/// process has waited for, from `/proc/self/stat` in clock ticks
/// (`USER_HZ`, 100 on Linux).
fn children_cpu() -> Duration {
    let text = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which may hold spaces, inside
    // parentheses): state is field 3, cutime and cstime fields 16 and 17.
    let rest = text.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<u64> = rest
        .split_whitespace()
        .skip(1)
        .map(|w| w.parse().unwrap_or(0))
        .collect();
    let ticks = fields.get(12).copied().unwrap_or(0) + fields.get(13).copied().unwrap_or(0);
    Duration::from_millis(ticks * 10)
}

/// Times `f` in this thread: wall clock and thread CPU.
fn timed<T>(f: impl FnOnce() -> T) -> (Times, T) {
    let (wall, cpu) = (Instant::now(), thread_cpu());
    let value = f();
    let times = Times {
        wall: wall.elapsed(),
        cpu: thread_cpu().saturating_sub(cpu),
    };
    (times, value)
}

/// The machine's one-minute load average.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

/// Deterministic pseudo-random numbers (no dependency, same graph every run).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, n: u32) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) % n as u64) as u32
    }
}

fn chain(n: u32) -> Vec<(u32, u32)> {
    (0..n - 1).map(|i| (i, i + 1)).collect()
}

fn random_graph(nodes: u32, edges: usize) -> Vec<(u32, u32)> {
    let mut rng = Lcg(42);
    let mut set = std::collections::BTreeSet::new();
    while set.len() < edges {
        set.insert((rng.next(nodes), rng.next(nodes)));
    }
    set.into_iter().collect()
}

/// Balanced binary tree of `n` nodes numbered as a heap (node `c`'s parent
/// is `(c - 1) / 2`: every level full except the last, filled from the
/// left): `(child, parent)` pairs.
fn tree(n: u32) -> Vec<(u32, u32)> {
    (1..n).map(|c| (c, (c - 1) / 2)).collect()
}

fn ours_tc(edges: &[(u32, u32)]) -> (Times, usize) {
    let mut store = TermStore::new();
    let rules = cindy::logic::test_support::transitive_closure(&mut store);
    timed(|| {
        let mut e = new_engine(store, rules);
        let facts = edges
            .iter()
            .map(|&(a, b)| {
                let s = e.store_mut();
                let (x, y) = (s.int(a as i64), s.int(b as i64));
                (s.app("edge", &[x, y]), Conf::ONE, origin())
            })
            .collect();
        load(&mut e, facts);
        e.count("path", 2)
    })
}

fn ours_sg(par: &[(u32, u32)], nodes: u32) -> (Times, usize) {
    let mut store = TermStore::new();
    let rules = vec![
        RuleBuilder::new(&mut store, "self")
            .when("node(X)")
            .then("sg(X, X)")
            .build(),
        RuleBuilder::new(&mut store, "up_down")
            .when("par(X, Xp)")
            .when("sg(Xp, Yp)")
            .when("par(Y, Yp)")
            .then("sg(X, Y)")
            .build(),
    ];
    timed(|| {
        let mut e = new_engine(store, rules);
        let mut facts = Vec::new();
        for &(c, p) in par {
            let s = e.store_mut();
            let (x, y) = (s.int(c as i64), s.int(p as i64));
            facts.push((s.app("par", &[x, y]), Conf::ONE, origin()));
        }
        for i in 0..nodes {
            let s = e.store_mut();
            let x = s.int(i as i64);
            facts.push((s.app("node", &[x]), Conf::ONE, origin()));
        }
        load(&mut e, facts);
        e.count("sg", 2)
    })
}

fn origin() -> Origin {
    Origin::Update {
        seq: 0,
        label: String::new(),
    }
}

fn new_engine(store: TermStore, rules: Vec<cindy::logic::Rule>) -> Engine {
    let config = Config {
        limits: Limits {
            max_facts: 50_000_000,
            ..Limits::default()
        },
        ..Config::default()
    };
    match Engine::new(store, &Program { rules }, config) {
        Ok(e) => e,
        Err(d) => panic!("{d:?}"),
    }
}

fn load(e: &mut Engine, facts: Vec<(TermId, Conf, Origin)>) {
    if let Err(err) = e.load(facts) {
        panic!("{err}");
    }
}

fn crepe_tc(edges: &[(u32, u32)]) -> (Times, usize) {
    timed(|| {
        let mut rt = peers::Crepe::new();
        rt.extend(edges.iter().map(|&(a, b)| peers::Edge(a, b)));
        let (paths,) = rt.run();
        paths.len()
    })
}

fn crepe_sg(par: &[(u32, u32)], nodes: u32) -> (Times, usize) {
    timed(|| {
        let mut rt = peers::sg::Crepe::new();
        rt.extend(par.iter().map(|&(a, b)| peers::sg::Par(a, b)));
        rt.extend((0..nodes).map(peers::sg::Node));
        let (sg,) = rt.run();
        sg.len()
    })
}

fn have(tool: &str) -> bool {
    Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {tool}"))
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Seconds a peer may run on a workload where cindy took `ours` (wall):
/// `LOGIC_BENCH_PEER_SCALE` (default 5) times that, at least
/// `LOGIC_BENCH_PEER_TIMEOUT` (default 120) — never less than cindy's own
/// time, so a stopped peer is conclusively slower.
fn peer_timeout(ours: Duration) -> u64 {
    let scaled = (ours.as_secs_f64() * env_num("LOGIC_BENCH_PEER_SCALE", 5) as f64).ceil() as u64;
    scaled.max(env_num("LOGIC_BENCH_PEER_TIMEOUT", 120))
}

fn env_num(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// How one run ended.
enum Outcome {
    /// Finished: times and answer count.
    Done(Times, usize),
    /// Killed after the timeout (wall); the CPU time it had used by then.
    Timeout(Times),
    /// Crashed, ran out of memory, or printed no count.
    Failed,
}

/// Where peers write their input files and how long they may run.
struct PeerRun<'a> {
    dir: &'a Path,
    timeout: u64,
}

/// Runs an external tool under `timeout` and a memory limit
/// (`LOGIC_BENCH_PEER_MEM_GB`, default 10: the machine is shared), returning
/// its wall and CPU time and stdout.
fn run(
    ctx: &PeerRun<'_>,
    tool: &str,
    args: &[&std::ffi::OsStr],
) -> Result<(Times, String), Outcome> {
    let mem_kb = env_num("LOGIC_BENCH_PEER_MEM_GB", 10) * 1024 * 1024;
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!(
            "ulimit -v {mem_kb}; exec timeout {} \"$0\" \"$@\"",
            ctx.timeout
        ))
        .arg(tool)
        .args(args);
    let (start, cpu) = (Instant::now(), children_cpu());
    let out = cmd.output().map_err(|_| Outcome::Failed)?;
    let t = Times {
        wall: start.elapsed(),
        cpu: children_cpu().saturating_sub(cpu),
    };
    // clingo exits with 10/20/30 (satisfiable/unsatisfiable/optimum).
    match out.status.code() {
        Some(0 | 10 | 20 | 30) => Ok((t, String::from_utf8_lossy(&out.stdout).into_owned())),
        Some(124) => Err(Outcome::Timeout(t)),
        code => {
            let err = String::from_utf8_lossy(&out.stderr);
            let tail: String = err
                .chars()
                .rev()
                .take(400)
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect();
            eprintln!("peer failed: {tool} {args:?} (exit {code:?}): {tail}");
            Err(Outcome::Failed)
        }
    }
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Err(e) = std::fs::write(&path, text) {
        panic!("cannot write {}: {e}", path.display());
    }
    path
}

fn facts_text(rel: &str, pairs: &[(u32, u32)]) -> String {
    let mut s = String::new();
    for (a, b) in pairs {
        let _ = writeln!(s, "{rel}({a},{b}).");
    }
    s
}

fn done(t: Times, n: Option<usize>) -> Outcome {
    match n {
        Some(n) => Outcome::Done(t, n),
        None => Outcome::Failed,
    }
}

/// clingo: the answer count from `#count`.
fn clingo(ctx: &PeerRun<'_>, name: &str, program: &str, data: &str) -> Outcome {
    let file = write(ctx.dir, &format!("{name}.lp"), &format!("{data}{program}"));
    match run(
        ctx,
        "clingo",
        &[file.as_os_str(), "--outf=0".as_ref(), "-V0".as_ref()],
    ) {
        Ok((t, out)) => done(
            t,
            out.split_whitespace().find_map(|w| {
                w.strip_prefix("n(")
                    .and_then(|r| r.strip_suffix(')'))
                    .and_then(|r| r.parse().ok())
            }),
        ),
        Err(o) => o,
    }
}

/// SWI-Prolog with tabling: prints the answer count.
fn swipl(ctx: &PeerRun<'_>, name: &str, program: &str, data: &str, goal: &str) -> Outcome {
    let file = write(ctx.dir, &format!("{name}.pl"), &format!("{program}{data}"));
    let args = [
        "-q".as_ref(),
        "-g".as_ref(),
        goal.as_ref(),
        "-t".as_ref(),
        "halt".as_ref(),
        file.as_os_str(),
    ];
    match run(ctx, "swipl", &args) {
        Ok((t, out)) => done(t, out.trim().parse().ok()),
        Err(o) => o,
    }
}

/// CLIPS (forward chaining, RETE): ordered facts in a `deffacts`, rules as
/// `defrule`s (CLIPS drops duplicate facts, so recursion stops), the answer
/// count from a fact-set query.
fn clips(ctx: &PeerRun<'_>, name: &str, rules: &str, facts: &str, rel: &str) -> Outcome {
    let text = format!(
        "{rules}(deffacts data\n{facts})\n(defglobal ?*n* = 0)\n(reset)\n(run)\n\
         (do-for-all-facts ((?p {rel})) TRUE (bind ?*n* (+ ?*n* 1)))\n\
         (printout t ?*n* crlf)\n(exit)\n"
    );
    let file = write(ctx.dir, &format!("{name}.clp"), &text);
    match run(ctx, "clips", &["-f2".as_ref(), file.as_os_str()]) {
        Ok((t, out)) => done(
            t,
            out.split_whitespace().last().and_then(|w| w.parse().ok()),
        ),
        Err(o) => o,
    }
}

/// CLIPS ordered facts `(rel a b)`, one per line.
fn clips_facts(rel: &str, pairs: &[(u32, u32)]) -> String {
    let mut s = String::new();
    for (a, b) in pairs {
        let _ = writeln!(s, "  ({rel} {a} {b})");
    }
    s
}

struct Row {
    workload: String,
    answers: usize,
    repeats: usize,
    ours: Times,
    /// Peer timeout on this workload (seconds).
    timeout: u64,
    /// Load average when the row started and ended.
    load: (String, String),
    peers: Vec<(String, Outcome)>,
}

/// The medians of `repeats` runs; a timeout or failure ends the series.
fn measure<F: FnMut() -> Outcome>(repeats: usize, mut f: F) -> Outcome {
    let mut times = Vec::new();
    let mut n = 0;
    for _ in 0..repeats {
        match f() {
            Outcome::Done(t, k) => {
                times.push(t);
                n = k;
            }
            other => return other,
        }
    }
    Outcome::Done(median_times(&times), n)
}

fn ours(r: (Times, usize)) -> Outcome {
    Outcome::Done(r.0, r.1)
}

fn graph_rows(dir: &Path, rows: &mut Vec<Row>) {
    let tc_lp = "path(X,Y) :- edge(X,Y).\npath(X,Z) :- path(X,Y), edge(Y,Z).\nn(N) :- N = #count { X,Y : path(X,Y) }.\n#show n/1.\n";
    // SWI's default table space (1 GB) is too small for millions of
    // answers; a user would raise it.
    let tc_pl = ":- set_prolog_flag(table_space, 8000000000).\n:- table path/2.\npath(X,Y) :- edge(X,Y).\npath(X,Z) :- path(X,Y), edge(Y,Z).\n";
    let tc_clp = "(defrule base (edge ?x ?y) => (assert (path ?x ?y)))\n(defrule step (path ?x ?y) (edge ?y ?z) => (assert (path ?x ?z)))\n";
    let only = std::env::var("LOGIC_BENCH_WORKLOAD").unwrap_or_default();
    for (name, edges) in [
        ("tc chain 2000", chain(2000)),
        ("tc random 1000/10000", random_graph(1000, 10_000)),
    ] {
        if !only.is_empty() && !name.contains(&only) {
            continue;
        }
        let load_start = load_average();
        let file = name.replace([' ', '/'], "_");
        let data = facts_text("edge", &edges);
        let n = repeat();
        let Outcome::Done(ours_t, answers) = measure(n, || ours(ours_tc(&edges))) else {
            continue;
        };
        let ctx = PeerRun {
            dir,
            timeout: peer_timeout(ours_t.wall),
        };
        let mut peers = vec![("crepe".to_string(), measure(n, || ours(crepe_tc(&edges))))];
        if have("clingo") {
            peers.push((
                "clingo".into(),
                measure(n, || clingo(&ctx, &file, tc_lp, &data)),
            ));
        }
        if have("swipl") {
            let goal = "aggregate_all(count, path(_,_), N), write(N), nl";
            peers.push((
                "swipl".into(),
                measure(n, || swipl(&ctx, &file, tc_pl, &data, goal)),
            ));
        }
        if have("clips") {
            let facts = clips_facts("edge", &edges);
            peers.push((
                "clips".into(),
                measure(n, || clips(&ctx, &file, tc_clp, &facts, "path")),
            ));
        }
        rows.push(Row {
            workload: name.into(),
            answers,
            repeats: n,
            ours: ours_t,
            timeout: ctx.timeout,
            load: (load_start, load_average()),
            peers,
        });
        progress(rows);
    }
    if !only.is_empty() && !"sg".contains(&only) {
        return;
    }
    let load_start = load_average();
    let nodes = env_num("LOGIC_BENCH_TREE_NODES", 10_000) as u32;
    let par = tree(nodes);
    let mut data = facts_text("par", &par);
    let mut cfacts = clips_facts("par", &par);
    for i in 0..nodes {
        let _ = writeln!(data, "node({i}).");
        let _ = writeln!(cfacts, "  (node {i})");
    }
    let sg_lp = "sg(X,X) :- node(X).\nsg(X,Y) :- par(X,Xp), sg(Xp,Yp), par(Y,Yp).\nn(N) :- N = #count { X,Y : sg(X,Y) }.\n#show n/1.\n";
    let sg_pl = ":- set_prolog_flag(table_space, 8000000000).\n:- table sg/2.\nsg(X,X) :- node(X).\nsg(X,Y) :- par(X,Xp), sg(Xp,Yp), par(Y,Yp).\n";
    let sg_clp = "(defrule self (node ?x) => (assert (sg ?x ?x)))\n(defrule up-down (par ?x ?xp) (sg ?xp ?yp) (par ?y ?yp) => (assert (sg ?x ?y)))\n";
    let name = format!("sg balanced binary tree, {nodes} nodes");
    // Tens of millions of answers: one run each unless asked for more.
    let n = env_num("LOGIC_BENCH_SG_REPEAT", 1) as usize;
    if let Outcome::Done(ours_t, answers) = measure(n, || ours(ours_sg(&par, nodes))) {
        let ctx = PeerRun {
            dir,
            timeout: peer_timeout(ours_t.wall),
        };
        let mut peers = vec![(
            "crepe".to_string(),
            measure(n, || ours(crepe_sg(&par, nodes))),
        )];
        if have("clingo") {
            peers.push((
                "clingo".into(),
                measure(n, || clingo(&ctx, "sg", sg_lp, &data)),
            ));
        }
        if have("swipl") {
            let goal = "aggregate_all(count, sg(_,_), N), write(N), nl";
            peers.push((
                "swipl".into(),
                measure(n, || swipl(&ctx, "sg", sg_pl, &data, goal)),
            ));
        }
        if have("clips") {
            peers.push((
                "clips".into(),
                measure(n, || clips(&ctx, "sg", sg_clp, &cfacts, "sg")),
            ));
        }
        rows.push(Row {
            workload: name,
            answers,
            repeats: n,
            ours: ours_t,
            timeout: ctx.timeout,
            load: (load_start, load_average()),
            peers,
        });
        progress(rows);
    }
}

/// The shipped KB's belief rules and facts (pragmatic rules are the
/// dialogue stage's and are skipped).
fn robot_engine() -> (Engine, usize) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("kb");
    let mut sources = cindy::source::Sources::new();
    let options = cindy::syntax::kb::LoadOptions::with_root(&root);
    let loader = cindy::cli::DiskLoader;
    let (kb, diags) =
        cindy::syntax::kb::load(&[root.join("robot.kb")], &loader, &mut sources, &options);
    if diags.iter().any(|d| d.is_error()) {
        panic!("kb/robot.kb does not load: {diags:?}");
    }
    let mut store = TermStore::new();
    let files: Vec<&cindy::syntax::kb::ast::KbFile> = kb.files.iter().map(|f| &f.ast).collect();
    let (lowered, diags) = cindy::logic::lower(&mut store, &files);
    if diags.iter().any(|d| d.is_error()) {
        panic!("kb/robot.kb does not lower: {diags:?}");
    }
    let nrules = lowered.program.rules.len();
    let config = Config {
        threshold: 0.9,
        limits: Limits {
            max_facts: 50_000_000,
            ..Limits::default()
        },
    };
    let mut e = match Engine::new(store, &lowered.program, config) {
        Ok(e) => e,
        Err(d) => panic!("{d:?}"),
    };
    load(&mut e, lowered.facts);
    (e, nrules)
}

/// Utterance-derived updates, alternating `want(A, bel(self, goal(G,
/// have(G, X), U)))` (a commander states a need) and `goal(self, have(G,
/// X), U)` (the robot's "Yes" to the question deference raised), `count`
/// distinct ones; plus the facts that make the rules fire (commanders,
/// objects that should be in rooms).
fn belief_updates(e: &mut Engine, count: usize) -> Vec<TermId> {
    let s = e.store_mut();
    let mut setup = Vec::new();
    let people = 100u32;
    let objects = (count as u32 / (people * 2 * 3)).max(1) + 1;
    for h in 0..people {
        let hp = s.constant(&format!("h{h}"));
        setup.push(s.app("commander", &[hp]));
    }
    for o in 0..objects {
        let ob = s.constant(&format!("o{o}"));
        let room = s.constant(&format!("room{}", o % 50));
        let at = s.app("at", &[ob, room]);
        setup.push(s.app("should", &[at]));
        setup.push(s.app("room", &[room]));
    }
    let speakers: Vec<TermId> = ["cmdrX", "cmdrZ", "h1"]
        .iter()
        .map(|n| s.constant(n))
        .collect();
    let urgency = [s.constant("normal"), s.constant("high")];
    let me = s.constant("self");
    let mut wants = Vec::with_capacity(count);
    let mut i = 0u32;
    while wants.len() < count {
        let g = s.constant(&format!("h{}", i % people));
        let x = s.constant(&format!("o{}", (i / people) % objects));
        let u = urgency[((i / (people * objects)) % 2) as usize];
        let a = speakers[((i / (people * objects * 2)) % 3) as usize];
        let have = s.app("have", &[g, x]);
        if i.is_multiple_of(2) {
            let goal = s.app("goal", &[g, have, u]);
            let bel = s.app("bel", &[me, goal]);
            wants.push(s.app("want", &[a, bel]));
        } else {
            // "Yes": the robot adopts the goal it asked about.
            wants.push(s.app("goal", &[me, have, u]));
        }
        i += 1;
    }
    let facts = setup
        .into_iter()
        .map(|f| (f, Conf::ONE, origin()))
        .collect();
    if let Err(err) = e.load(facts) {
        panic!("{err}");
    }
    wants
}

fn belief_workload(out: &mut String) {
    let mut pushes = Vec::new();
    let mut retracts = Vec::new();
    let mut final_facts = 0;
    let mut nrules = 0;
    for _ in 0..repeat() {
        let (mut e, n) = robot_engine();
        nrules = n;
        let wants = belief_updates(&mut e, 100_000);
        let start = Instant::now();
        for (i, w) in wants.iter().enumerate() {
            if let Err(err) = e.assert(*w, Conf::ONE, &format!("utterance {i}")) {
                panic!("{err}");
            }
        }
        pushes.push(start.elapsed());
        let start = Instant::now();
        for w in wants.iter().step_by(10) {
            if let Err(err) = e.retract(*w) {
                panic!("{err}");
            }
        }
        retracts.push(start.elapsed());
        final_facts = e.len();
    }
    let (p, r) = (median(pushes), median(retracts));
    let _ = writeln!(
        out,
        "| (c) 100,000 asserts one by one ({nrules} rules of kb/robot.kb) | {:.3} s | {:.1} µs per update |",
        p.as_secs_f64(),
        p.as_secs_f64() * 1e6 / 100_000.0
    );
    let _ = writeln!(
        out,
        "| (c) then 10,000 retracts one by one | {:.3} s | {:.1} µs per update ({final_facts} facts left) |",
        r.as_secs_f64(),
        r.as_secs_f64() * 1e6 / 10_000.0
    );
}

/// Median latency of single asserts and retracts in a KB of 1,000,000+
/// facts.
fn latency(out: &mut String) {
    let (mut e, _) = robot_engine();
    // A want derives bel and itk; a goal derives deliver and three owqg
    // facts: about four facts per update.
    let wants = belief_updates(&mut e, 1_200_000);
    let (train, probe) = wants.split_at(wants.len() - 2_000);
    for chunk in train.chunks(50_000) {
        if e.len() >= 1_000_000 {
            break;
        }
        let facts = chunk.iter().map(|w| (*w, Conf::ONE, origin())).collect();
        if let Err(err) = e.load(facts) {
            panic!("{err}");
        }
    }
    let size = e.len();
    let mut asserts = Vec::new();
    let mut retracts = Vec::new();
    for w in probe {
        let start = Instant::now();
        let _ = e.assert(*w, Conf::ONE, "probe");
        asserts.push(start.elapsed());
        let start = Instant::now();
        let _ = e.retract(*w);
        retracts.push(start.elapsed());
    }
    let _ = writeln!(
        out,
        "| latency in a KB of {size} facts | assert median {:.1} µs | retract median {:.1} µs |",
        median(asserts).as_secs_f64() * 1e6,
        median(retracts).as_secs_f64() * 1e6
    );
}

/// A peer's cell pair for the report: its wall and CPU time as text, and
/// the two ratios peer / cindy (a lower bound when it was stopped).
fn peer_cells(row: &Row, result: &Outcome) -> [String; 4] {
    let (ow, oc) = (row.ours.wall.as_secs_f64(), row.ours.cpu.as_secs_f64());
    match result {
        Outcome::Done(t, n) => {
            let check = if *n == row.answers {
                String::new()
            } else {
                format!(" (answer count {n} differs!)")
            };
            [
                format!("{:.3} s{check}", t.wall.as_secs_f64()),
                format!("{:.3} s", t.cpu.as_secs_f64()),
                format!("{:.2}", t.wall.as_secs_f64() / ow),
                format!("{:.2}", t.cpu.as_secs_f64() / oc),
            ]
        }
        Outcome::Timeout(t) => [
            format!("stopped at {} s", row.timeout),
            format!("{:.3} s by then", t.cpu.as_secs_f64()),
            format!("> {:.2}", t.wall.as_secs_f64() / ow),
            format!("> {:.2}", t.cpu.as_secs_f64() / oc),
        ],
        Outcome::Failed => ["failed".into(), "-".into(), "-".into(), "-".into()],
    }
}

/// Prints the row just measured to stderr, so a run stopped early (the
/// same-generation row can take most of an hour on a loaded machine)
/// keeps the rows it finished.
fn progress(rows: &[Row]) {
    let mut text = String::new();
    graph_report(&mut text, &rows[rows.len().saturating_sub(1)..]);
    eprint!("{text}");
}

fn graph_report(report: &mut String, rows: &[Row]) {
    let _ = writeln!(
        report,
        "| workload | answers | runs | load | timeout | cindy wall | cindy CPU | peer | peer wall | peer CPU | wall ratio | CPU ratio |"
    );
    let _ = writeln!(report, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for row in rows {
        for (peer, result) in &row.peers {
            let [wall, cpu, wr, cr] = peer_cells(row, result);
            let _ = writeln!(
                report,
                "| {} | {} | {} | {}–{} | {} s | {:.3} s | {:.3} s | {peer} | {wall} | {cpu} | {wr} | {cr} |",
                row.workload,
                row.answers,
                row.repeats,
                row.load.0,
                row.load.1,
                row.timeout,
                row.ours.wall.as_secs_f64(),
                row.ours.cpu.as_secs_f64(),
            );
        }
    }
    report.push('\n');
}

fn main() {
    // `cargo bench` passes `--bench`; ignore arguments.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/logic-bench");
    if let Err(e) = std::fs::create_dir_all(&dir) {
        panic!("cannot create {}: {e}", dir.display());
    }
    let only = std::env::var("LOGIC_BENCH_ONLY").unwrap_or_default();
    if only == "profile" {
        let (t, n) = ours_tc(&chain(2000));
        println!(
            "tc chain: {n} answers in {:.3} s wall, {:.3} s CPU",
            t.wall.as_secs_f64(),
            t.cpu.as_secs_f64()
        );
        return;
    }
    let mut report = String::new();
    let _ = writeln!(report, "repeats per figure: {} (median)\n", repeat());
    if only.is_empty() || only == "graphs" {
        let mut rows = Vec::new();
        graph_rows(&dir, &mut rows);
        graph_report(&mut report, &rows);
        // Print as soon as the graphs are done: the belief rows take a while.
        print!("{report}");
        report.clear();
    }
    if only.is_empty() || only == "beliefs" {
        let _ = writeln!(
            report,
            "| belief workload (load {}) | total | per update |",
            load_average()
        );
        let _ = writeln!(report, "|---|---|---|");
        belief_workload(&mut report);
        latency(&mut report);
    }
    print!("{report}");
}

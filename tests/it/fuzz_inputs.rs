//! Structure-aware fuzzing of every reader on the stable toolchain.
//!
//! Each target takes the shipped inputs of its kind (kb/, domains/,
//! tests/fixtures/) as seeds and mutates them the way broken files look:
//! tokens deleted, duplicated, swapped or spliced in from other seeds,
//! brackets piled up, multi-byte characters, huge numbers and long names
//! inserted, texts cut short or joined. Every case runs under
//! `catch_unwind` and a per-case time bound watched from another thread,
//! so a panic or a hang is a failure naming the case (written to
//! `target/fuzz-failures/`).
//!
//! `CINDY_FUZZ_CASES` sets the number of cases per target (default 1,000,
//! a few seconds each in the dev profile); `CINDY_FUZZ_SEED` the seed;
//! `CINDY_FUZZ_CASE_MS` the per-case bound (default 10,000). A long run:
//! `CINDY_FUZZ_CASES=1000000 cargo test --release --test fuzz_inputs -- --nocapture`
//! (see docs/fuzzing.md).
use cindy::source::{MemoryLoader, Sources};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// SplitMix64: small, seedable, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The text of every file under `dirs` (relative to the crate root)
/// ending in `ext`, in path order; a missing folder fails the test, and the
/// fixtures that are not UTF-8 (on purpose) are no seed.
fn files(dirs: &[&str], ext: &str) -> Vec<String> {
    let mut paths: Vec<PathBuf> = dirs
        .iter()
        .flat_map(|dir| crate::common::cases::files_deep(dir, ext))
        .collect();
    paths.sort();
    paths
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .collect()
}

/// Splits a text into tokens that join back to it: runs of letters and
/// digits, runs of spaces, and single other characters.
fn tokens(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let class = |c: char| {
        if c.is_alphanumeric() || c == '_' || c == '-' || c == '?' {
            0
        } else if c.is_whitespace() {
            1
        } else {
            2
        }
    };
    let mut previous: Option<u8> = None;
    for (i, c) in text.char_indices() {
        let k = class(c);
        if previous.is_some_and(|p| p != k || k == 2) {
            out.push(&text[start..i]);
            start = i;
        }
        previous = Some(k);
    }
    if start < text.len() {
        out.push(&text[start..]);
    }
    out
}

/// Pieces worth inserting: what breaks readers.
const NASTY: &[&str] = &[
    "(",
    ")",
    "((((((((((",
    "))))))))",
    "{",
    "}",
    "[",
    "]",
    ".",
    ",",
    ":",
    ":=",
    "=>",
    "%",
    ";",
    "\"",
    "\\",
    "\n",
    "\r\n",
    "\t",
    " ",
    "é",
    "→",
    "🦀",
    "\u{0}",
    "\u{feff}",
    "0",
    "-1",
    "1e308",
    "-0.0",
    "NaN",
    "inf",
    "18446744073709551616",
    "0.0000001",
    "?x",
    "_",
    "X",
    "at",
    "end",
    "not",
    "define",
    "(:init",
    "(:goal",
    ":duration",
    "H:",
    "R:",
    "after \"",
    "grid",
    "fault",
    "medkit!1",
];

/// One mutated input from the seeds.
fn mutate(rng: &mut Rng, seeds: &[String]) -> String {
    let seed = rng.pick(seeds);
    let mut toks: Vec<String> = tokens(seed).into_iter().map(str::to_string).collect();
    let rounds = 1 + rng.below(4);
    for _ in 0..rounds {
        let n = toks.len().max(1);
        match rng.below(9) {
            0 if !toks.is_empty() => {
                let at = rng.below(n);
                let len = 1 + rng.below(8).min(n - at - 1);
                toks.drain(at..(at + len).min(toks.len()));
            }
            1 if !toks.is_empty() => {
                let at = rng.below(n);
                let len = 1 + rng.below(6);
                let piece: Vec<String> = toks[at..(at + len).min(toks.len())].to_vec();
                let times = 1 + rng.below(3);
                for _ in 0..times {
                    let to = rng.below(toks.len() + 1);
                    toks.splice(to..to, piece.iter().cloned());
                }
            }
            2 => {
                let other_text: &String = rng.pick(seeds);
                let other = tokens(other_text);
                if !other.is_empty() {
                    let from = rng.below(other.len());
                    let len = 1 + rng.below(12);
                    let to = rng.below(toks.len() + 1);
                    let piece: Vec<String> = other[from..(from + len).min(other.len())]
                        .iter()
                        .map(|s| s.to_string())
                        .collect();
                    toks.splice(to..to, piece);
                }
            }
            3 => {
                let to = rng.below(toks.len() + 1);
                toks.insert(to, rng.pick(NASTY).to_string());
            }
            4 if toks.len() > 1 => {
                let (a, b) = (rng.below(n), rng.below(n));
                toks.swap(a, b);
            }
            5 => {
                // Splice: this text's head, another's tail.
                let other_text: &String = rng.pick(seeds);
                let other = tokens(other_text);
                let cut = rng.below(toks.len() + 1);
                let from = rng.below(other.len() + 1);
                toks.truncate(cut);
                toks.extend(other[from..].iter().map(|s| s.to_string()));
            }
            6 => {
                let cut = rng.below(toks.len() + 1);
                toks.truncate(cut);
            }
            7 => {
                // A long name or deep nesting.
                let to = rng.below(toks.len() + 1);
                let piece = match rng.below(3) {
                    0 => "a".repeat(1 + rng.below(5_000)),
                    1 => "(".repeat(1 + rng.below(2_000)),
                    _ => "f(".repeat(1 + rng.below(500)),
                };
                toks.insert(to, piece);
            }
            _ if !toks.is_empty() => {
                // Replace a token by a nasty one.
                let at = rng.below(n);
                toks[at] = rng.pick(NASTY).to_string();
            }
            _ => {}
        }
    }
    let mut text = toks.concat();
    const MAX_BYTES: usize = 200_000;
    if text.len() > MAX_BYTES {
        let mut cut = MAX_BYTES;
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        text.truncate(cut);
    }
    text
}

/// What a run found.
#[derive(Debug, Default)]
struct Findings {
    cases: u64,
    panics: Vec<String>,
    slowest: Duration,
}

/// Runs `cases` mutated inputs through `target` on a worker thread, with a
/// watchdog: a case over the time bound fails the test (its input saved).
fn fuzz(kind: &str, seeds: Vec<String>, target: fn(&str, &mut State)) {
    assert!(!seeds.is_empty(), "{kind}: no seeds");
    let cases = env_number("CINDY_FUZZ_CASES", 1_000);
    let seed = env_number("CINDY_FUZZ_SEED", 0x5eed);
    let bound = Duration::from_millis(env_number("CINDY_FUZZ_CASE_MS", 10_000));
    let started_ms = Arc::new(AtomicU64::new(u64::MAX));
    let done = Arc::new(AtomicBool::new(false));
    let current = Arc::new(Mutex::new(String::new()));
    let findings = Arc::new(Mutex::new(Findings::default()));
    let epoch = Instant::now();
    let worker = {
        let (started_ms, done, current, findings) = (
            started_ms.clone(),
            done.clone(),
            current.clone(),
            findings.clone(),
        );
        let kind = kind.to_string();
        std::thread::Builder::new()
            .stack_size(64 << 20)
            .spawn(move || {
                let mut rng = Rng(seed ^ fxhash(&kind));
                let mut state = State::default();
                for case in 0..cases {
                    let input = mutate(&mut rng, &seeds);
                    *current.lock().unwrap() = input.clone();
                    started_ms.store(epoch.elapsed().as_millis() as u64, Ordering::SeqCst);
                    let t = Instant::now();
                    let result = catch_unwind(AssertUnwindSafe(|| target(&input, &mut state)));
                    let took = t.elapsed();
                    started_ms.store(u64::MAX, Ordering::SeqCst);
                    let mut f = findings.lock().unwrap();
                    f.cases = case + 1;
                    if f.cases % 25_000 == 0 {
                        println!(
                            "fuzz {kind}: {} cases so far, {} panics, slowest case {:?}",
                            f.cases,
                            f.panics.len(),
                            f.slowest
                        );
                    }
                    f.slowest = f.slowest.max(took);
                    if result.is_err() {
                        save(&kind, "panic", f.panics.len(), &input);
                        f.panics.push(input);
                        state = State::default();
                    }
                }
                done.store(true, Ordering::SeqCst);
            })
            .expect("worker thread")
    };
    while !done.load(Ordering::SeqCst) {
        std::thread::sleep(Duration::from_millis(20));
        let at = started_ms.load(Ordering::SeqCst);
        if at != u64::MAX && epoch.elapsed().as_millis() as u64 > at + bound.as_millis() as u64 {
            let input = current.lock().unwrap().clone();
            let path = save(kind, "hang", 0, &input);
            panic!(
                "{kind}: a case ran past {bound:?} (input saved to {}):\n{}",
                path.display(),
                input.chars().take(2_000).collect::<String>()
            );
        }
    }
    worker.join().expect("the worker ends");
    let f = findings.lock().unwrap();
    println!(
        "fuzz {kind}: {} cases, {} panics, 0 hangs, slowest case {:?}",
        f.cases,
        f.panics.len(),
        f.slowest
    );
    assert!(
        f.panics.is_empty(),
        "{kind}: {} panics; first input:\n{}",
        f.panics.len(),
        f.panics[0]
    );
}

fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// Writes a failing input under target/fuzz-failures/.
fn save(kind: &str, what: &str, n: usize, input: &str) -> PathBuf {
    let dir = root().join("target").join("fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("{kind}-{what}-{n}.txt"));
    let _ = std::fs::write(&path, input);
    path
}

/// State a target keeps across cases: the shipped KB's dialogue rules and
/// loaded beliefs, built once and cloned for each case.
#[derive(Default)]
struct State {
    dialogue: Option<(
        cindy::dialogue::DialogueKb,
        cindy::dialogue::beliefs::EngineBeliefs,
    )>,
}

/// Every diagnostic must render, for people and as JSON.
fn render(diagnostics: &[cindy::diag::Diagnostic], sources: &Sources) {
    let text = cindy::diag::render(diagnostics, sources, false);
    let json = cindy::diag::to_json(diagnostics, sources);
    assert!(diagnostics.is_empty() || !text.is_empty());
    assert_eq!(json.len(), diagnostics.len());
}

fn kb_target(input: &str, _: &mut State) {
    let mut loader = MemoryLoader::default();
    loader
        .files
        .insert(PathBuf::from("/kb/fuzz.kb"), input.to_string());
    let mut sources = Sources::new();
    let (kb, mut diagnostics) = cindy::syntax::kb::load(
        &[PathBuf::from("/kb/fuzz.kb")],
        &loader,
        &mut sources,
        &cindy::syntax::kb::LoadOptions::with_root("/kb"),
    );
    diagnostics.extend(cindy::lint::check(&kb));
    render(&diagnostics, &sources);
    let files: Vec<_> = kb.files.iter().map(|f| &f.ast).collect();
    let mut store = cindy::logic::TermStore::new();
    let (_lowered, more) = cindy::logic::lower(&mut store, &files);
    render(&more, &sources);
}

fn pddl_target(input: &str, _: &mut State) {
    let domain = std::fs::read_to_string(root().join("domains/usar/domain.pddl")).unwrap();
    let mut sources = Sources::new();
    // The mutated text as the problem of the USAR domain, and as a domain.
    let d = sources.add("domain.pddl", domain);
    let p = sources.add("fuzz.pddl", input.to_string());
    let (_, diagnostics) = cindy::pddl::load(&sources.get(d).text, d, input, p);
    render(&diagnostics, &sources);
    let (_, diagnostics) = cindy::pddl::load(input, p, input, p);
    render(&diagnostics, &sources);
}

fn plan_target(input: &str, _: &mut State) {
    let mut sources = Sources::new();
    let id = sources.add("fuzz.plan", input.to_string());
    let (_, diagnostics) = cindy::syntax::plan::parse_plan(input, id);
    render(&diagnostics, &sources);
}

fn map_target(input: &str, _: &mut State) {
    let mut sources = Sources::new();
    let id = sources.add("fuzz.map", input.to_string());
    let (_, diagnostics) = cindy::sim::model::load_map(input, id);
    render(&diagnostics, &sources);
}

fn scenario_target(input: &str, _: &mut State) {
    let mut sources = Sources::new();
    let id = sources.add("fuzz.scenario", input.to_string());
    let (_, diagnostics) = cindy::agent::parse_scenario(input, id);
    render(&diagnostics, &sources);
}

fn faults_target(input: &str, _: &mut State) {
    let mut sources = Sources::new();
    let id = sources.add("fuzz.faults", input.to_string());
    let (_, diagnostics) = cindy::sim::map::parse_faults(input, id);
    render(&diagnostics, &sources);
}

fn observations_target(input: &str, _: &mut State) {
    let mut sources = Sources::new();
    let id = sources.add("fuzz.obs", input.to_string());
    let (_, _, diagnostics) = cindy::executive::observed::parse_script(input, id);
    render(&diagnostics, &sources);
}

/// Tokenize → parse → dialogue on the shipped KB: up to four turns (the
/// lines of the input) heard by a fresh dialogue.
fn utterance_target(input: &str, state: &mut State) {
    use cindy::dialogue::Dialogue;
    use cindy::nl::discourse::NoMap;
    use cindy::nl::sem::Sem;
    if state.dialogue.is_none() {
        let files = crate::nl_support::shipped_files();
        state.dialogue = Some(crate::nl_support::build(&files));
    }
    let (kb, beliefs) = state.dialogue.as_ref().unwrap();
    let mut dialogue = Dialogue::new(kb, &NoMap, beliefs.clone());
    let mut sources = Sources::new();
    for turn in input.lines().take(4) {
        let id = sources.add("<turn>", turn.to_string());
        let report = dialogue.hear(&Sem::sym("cmdrX"), turn, id);
        let _ = report.to_string();
    }
}

fn utterance_seeds() -> Vec<String> {
    let mut out = Vec::new();
    for text in files(
        &["tests/fixtures/dialogue", "domains/usar/scenarios"],
        "dlg",
    )
    .into_iter()
    .chain(files(
        &["domains/usar/scenarios", "tests/fixtures"],
        "scenario",
    )) {
        for line in text.lines() {
            if let Some(at) = line.find("H:") {
                out.push(line[at + 2..].trim().to_string());
            }
        }
    }
    out
}

fn fault_seeds() -> Vec<String> {
    let mut out: Vec<String> = files(&["domains", "tests/fixtures"], "map")
        .iter()
        .chain(files(&["domains", "tests/fixtures"], "scenario").iter())
        .map(|text| {
            text.lines()
                .filter(|l| l.trim_start().starts_with("fault"))
                .map(|l| format!("{l}\n"))
                .collect::<String>()
        })
        .filter(|s| !s.is_empty())
        .collect();
    out.push("fault absent mk1\nfault block hall room4 from 5\nfault fail move with 0.05\n".into());
    out
}

#[test]
fn fuzz_kb_parser() {
    fuzz("kb", files(&["kb", "tests/fixtures/kb"], "kb"), kb_target);
}

#[test]
fn fuzz_pddl_parser() {
    fuzz(
        "pddl",
        files(&["domains", "tests/fixtures/pddl"], "pddl"),
        pddl_target,
    );
}

#[test]
fn fuzz_plan_reader() {
    fuzz(
        "plan",
        files(&["domains", "tests/fixtures"], "plan"),
        plan_target,
    );
}

#[test]
fn fuzz_map_reader() {
    fuzz(
        "map",
        files(&["domains", "tests/fixtures"], "map"),
        map_target,
    );
}

#[test]
fn fuzz_scenario_reader() {
    fuzz(
        "scenario",
        files(&["domains", "tests/fixtures"], "scenario"),
        scenario_target,
    );
}

#[test]
fn fuzz_fault_reader() {
    fuzz("faults", fault_seeds(), faults_target);
}

#[test]
fn fuzz_observation_reader() {
    fuzz(
        "observations",
        files(&["tests/fixtures"], "obs"),
        observations_target,
    );
}

#[test]
fn fuzz_utterance_pipeline() {
    fuzz("utterance", utterance_seeds(), utterance_target);
}

/// Found by the long run: `()` as a numeric expression (here an operand
/// of the metric) indexed past an empty list.
#[test]
fn an_empty_list_as_a_numeric_expression_is_a_diagnostic() {
    for problem in [
        "(define (problem p) (:domain usar) (:metric minimize (+ () (total-time))))",
        "(define (problem p) (:domain usar) (:metric minimize ()))",
    ] {
        pddl_target(problem, &mut State::default());
    }
}

#[test]
fn mutations_join_back_and_change_texts() {
    let text = "p(a, b). q(X) => r(X).\n";
    assert_eq!(tokens(text).concat(), text);
    let mut rng = Rng(1);
    let seeds = vec![text.to_string()];
    let changed = (0..50).filter(|_| mutate(&mut rng, &seeds) != text).count();
    assert!(changed > 40, "{changed}");
}

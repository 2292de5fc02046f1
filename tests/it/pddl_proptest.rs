//! Property tests: the PDDL front end never panics and never hangs, on
//! arbitrary bytes and on mutated real files (IPC benchmarks and the USAR
//! domain). Each case runs in a forked process with a 10 s timeout, so a
//! hang fails the test instead of stalling it.
//!
//! Cases: 300 arbitrary inputs, 300 token soups, 400 mutated files.

use cindy::source::Sources;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// (domain, problem) texts to mutate: the USAR domain and problems, plus a
/// few IPC files when the benchmarks are present.
fn corpus() -> Vec<(String, String)> {
    let read = |p: PathBuf| std::fs::read_to_string(p).ok();
    let usar = root().join("domains/usar");
    let mut out = Vec::new();
    for p in ["s1.pddl", "s3-deadline.pddl", "s4.pddl"] {
        if let (Some(d), Some(q)) = (
            read(usar.join("domain.pddl")),
            read(usar.join("problems").join(p)),
        ) {
            out.push((d, q));
        }
    }
    // Without the shared benchmarks the seeds are the USAR files alone.
    let ipc = crate::common::ipc_benchmarks("the IPC seeds of the PDDL property tests")
        .unwrap_or_default();
    for dir in [
        "temporal/tms-2011",
        "softgoals/tpp-simplepref-2006",
        "classical/miconic-2000",
        "softgoals/elevators-netbenefit-2008",
    ] {
        if let (Some(d), Some(q)) = (
            read(ipc.join(dir).join("domain.pddl")),
            read(ipc.join(dir).join("p01.pddl")),
        ) {
            out.push((d, q));
        }
    }
    out
}

fn run(domain: &str, problem: &str) {
    let mut sources = Sources::new();
    let d = sources.add("domain.pddl", domain);
    let p = sources.add("problem.pddl", problem);
    let (task, diagnostics) = cindy::pddl::load(domain, d, problem, p);
    // Rendering must not panic either (spans must stay inside the text).
    let _ = cindy::diag::render(&diagnostics, &sources, false);
    if let Some(task) = task {
        let _ = task.to_string();
    }
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "(",
    ")",
    "[",
    "]",
    "?x",
    "?duration",
    "-",
    "- soft",
    "[100]",
    ":effect",
    ":precondition",
    ":parameters",
    "(and",
    "(not",
    "(forall (?y - room)",
    "(exists ?r - room",
    "(sense ?mk - medkit",
    "(at start",
    "(over all",
    "(at end",
    "(within 30",
    "(either a b)",
    "(= ?x ?y)",
    "(increase (total-cost) 1)",
    "object",
    "room",
    "at",
    "1e400",
    "-5",
    "0.5",
    ";",
    "\n",
    "\r\n",
    "é",
    "(:goal",
    "(:open",
    "define",
];

fn mutate(text: &str, edits: &[(u8, usize, usize, usize)]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for &(kind, a, b, t) in edits {
        if bytes.is_empty() {
            break;
        }
        let i = a % bytes.len();
        let j = (i + b % 64).min(bytes.len());
        match kind % 4 {
            0 => {
                bytes.drain(i..j);
            }
            1 => {
                let token = TOKENS[t % TOKENS.len()].as_bytes();
                bytes.splice(i..i, token.iter().copied());
            }
            2 => {
                let copy: Vec<u8> = bytes[i..j].to_vec();
                bytes.splice(i..i, copy);
            }
            _ => bytes[i] = b"()?-:[] ax"[t % 10],
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, timeout: 10_000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes(domain in proptest::collection::vec(any::<u8>(), 0..2000), problem in proptest::collection::vec(any::<u8>(), 0..2000)) {
        run(&String::from_utf8_lossy(&domain), &String::from_utf8_lossy(&problem));
    }

    #[test]
    fn token_soup(tokens in proptest::collection::vec(0usize..TOKENS.len(), 0..400)) {
        let text: String = tokens.iter().map(|&t| TOKENS[t]).collect::<Vec<_>>().join(" ");
        let domain = format!("(define (domain d) {text})");
        let problem = format!("(define (problem p) (:domain d) {text})");
        run(&domain, &problem);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, timeout: 10_000, ..ProptestConfig::default() })]

    #[test]
    fn mutated_real_files(
        pick in any::<usize>(),
        which in any::<bool>(),
        edits in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<usize>()), 1..8),
    ) {
        let corpus = corpus();
        prop_assume!(!corpus.is_empty());
        let (domain, problem) = &corpus[pick % corpus.len()];
        if which {
            run(&mutate(domain, &edits), problem);
        } else {
            run(domain, &mutate(problem, &edits));
        }
    }
}

#[test]
fn deep_nesting_is_a_diagnostic_not_a_crash() {
    for depth in [50usize, 101, 10_000, 200_000] {
        let text = format!(
            "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition {}(p){} :effect (p)))",
            "(not ".repeat(depth),
            ")".repeat(depth)
        );
        let mut sources = Sources::new();
        let id = sources.add("deep.pddl", text.clone());
        let (_, diagnostics) = cindy::pddl::load_domain(&text, id);
        let too_deep = diagnostics.iter().any(|d| d.code == "E0303");
        assert_eq!(too_deep, depth > 95, "depth {depth}");
    }
}

#[test]
fn long_flat_lists_do_not_nest_deeply() {
    // A metric over 20 000 preferences is flat in the text; the model must
    // not turn it into a 20 000-deep tree (drop and printing recurse).
    let n = 20_000;
    let prefs: String = (0..n).map(|i| format!("(preference p{i} (p))")).collect();
    let terms: String = (0..n)
        .map(|i| format!("(* {i} (is-violated p{i}))"))
        .collect();
    let domain = "(define (domain d) (:requirements :preferences) (:predicates (p)) (:action a :parameters () :precondition (and) :effect (p)))";
    let problem = format!(
        "(define (problem q) (:domain d) (:init) (:goal (and {prefs})) (:metric minimize (+ {terms})))"
    );
    let mut sources = Sources::new();
    let d = sources.add("d.pddl", domain);
    let p = sources.add("p.pddl", problem.clone());
    let (task, diagnostics) = cindy::pddl::load(domain, d, &problem, p);
    assert!(
        diagnostics.iter().all(|d| !d.is_error()),
        "{}",
        cindy::diag::render(&diagnostics, &sources, false)
    );
    let task = task.unwrap();
    assert_eq!(task.preference_costs.len(), n);
    assert_eq!(task.preference_costs["p19999"], 19_999.0);
    assert!(task.to_string().len() > n);
}

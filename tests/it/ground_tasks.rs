//! The grounder on a fixture that exercises its features, and its counts on
//! small IPC problems (snapshots of the dump and of the statistics without
//! phase times).

use crate::common::cases::{Cases, files, stem};
use cindy::ground::{GroundOptions, GroundStats, GroundTask, ground};
use cindy::source::Sources;
use std::path::{Path, PathBuf};

fn load(domain: &Path, problem: &Path) -> (GroundTask, GroundStats) {
    let mut sources = Sources::new();
    let dt = std::fs::read_to_string(domain).expect("domain file");
    let pt = std::fs::read_to_string(problem).expect("problem file");
    let did = sources.add(domain.display().to_string(), dt.clone());
    let pid = sources.add(problem.display().to_string(), pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    let task = task.unwrap_or_else(|| panic!("does not load: {diagnostics:?}"));
    let (g, stats, _) = ground(&task, &GroundOptions::default()).expect("grounds");
    (g, stats)
}

fn counts(s: &GroundStats) -> String {
    format!(
        "schemas {}, instantiated {}, kept {}, facts {}, fluents {}, reachable atoms {}, rounds {}\nmutexes: {} pairs, {} unreachable facts, {} actions pruned\nstatic predicates: {}\nstatic functions: {}\nphases: {}\n",
        s.schemas,
        s.instantiated,
        s.actions,
        s.facts,
        s.fluents,
        s.reachable_atoms,
        s.rounds,
        s.mutex_pairs,
        s.unreachable_facts,
        s.mutex_pruned,
        s.static_predicates.join(" "),
        s.static_functions.join(" "),
        s.phases
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/ground")
        .join(name)
}

#[test]
fn grounding_compiles_statics_splits_and_prunes() {
    let (task, stats) = load(&fixture("features.domain.pddl"), &fixture("features.pddl"));
    insta::assert_snapshot!("features", format!("{task}{}", counts(&stats)));
}

#[test]
fn the_json_dump_names_every_part() {
    let (task, _) = load(&fixture("features.domain.pddl"), &fixture("features.pddl"));
    let json = task.to_json();
    let names: Vec<&str> = json["actions"]
        .as_array()
        .expect("actions")
        .iter()
        .filter_map(|a| a["name"].as_str())
        .collect();
    assert_eq!(
        names,
        [
            "drive t1 home shop",
            "load b1 t1 home",
            "load b2 t1 home",
            "unload-all t1 home",
            "unload-all t1 shop",
            "drive t1 shop home",
            "load b2 t1 shop"
        ]
    );
    assert_eq!(json["soft_goals"][0]["reward"], 10.0);
    assert_eq!(json["actions"][0]["duration"]["min"], "5");
}

fn ipc(root: &Path, track: &str, domain: &str, problem: &str) -> GroundStats {
    let dir = root.join(track).join(domain);
    load(
        &dir.join("domain.pddl"),
        &dir.join(format!("{problem}.pddl")),
    )
    .1
}

#[test]
fn ground_counts_on_small_ipc_problems() {
    let Some(root) = crate::common::ipc_benchmarks("ground_counts_on_small_ipc_problems") else {
        return;
    };
    let mut text = String::new();
    for (track, domain, problem) in [
        ("classical", "blocksworld-2000", "p01"),
        ("classical", "logistics-2000", "p01"),
        ("classical", "gripper-1998", "p01"),
        ("temporal", "matchcellar-2011", "p01"),
        ("temporal", "elevators-2008", "p01"),
        ("temporal", "zenotravel-time-2002", "p01"),
        ("softgoals", "openstacks-netbenefit-2008", "p01"),
    ] {
        text.push_str(&format!(
            "== {domain} {problem}\n{}",
            counts(&ipc(&root, track, domain, problem))
        ));
    }
    insta::assert_snapshot!("ipc_counts", text);
}

/// Every IPC problem grounds without an error (the front end's own test in
/// `pddl_benchmarks` loads and checks them; this one grounds them, mutex
/// analysis included). The largest, tms-2011 p10, has 39,621 facts and
/// skips the mutex analysis (beyond `mutex_max_facts`).
#[test]
fn every_ipc_problem_grounds() {
    let Some(root) = crate::common::ipc_benchmarks("every_ipc_problem_grounds") else {
        return;
    };
    let mut problems = Vec::new();
    for track in ["classical", "softgoals", "temporal"] {
        let domains = std::fs::read_dir(root.join(track)).expect("track");
        for domain in domains.flatten().filter(|d| d.path().is_dir()) {
            problems.extend(
                files(domain.path(), "pddl")
                    .into_iter()
                    .filter(|p| stem(p).starts_with('p')),
            );
        }
    }
    problems.sort();
    let mut cases = Cases::new();
    cases.each(&problems, grounds);
    cases.finish(300);
}

/// The problem `pf` (with `domain-pNN.pddl` beside it, else
/// `domain.pddl`) loads and grounds without an error.
fn grounds(pf: &Path) {
    let stem = pf.file_stem().unwrap_or_default().to_string_lossy();
    let own = pf.with_file_name(format!("domain-{stem}.pddl"));
    let df = if own.exists() {
        own
    } else {
        pf.with_file_name("domain.pddl")
    };
    let mut sources = Sources::new();
    let dt = std::fs::read_to_string(&df).expect("domain file");
    let pt = std::fs::read_to_string(pf).expect("problem file");
    let did = sources.add(df.display().to_string(), dt.clone());
    let pid = sources.add(pf.display().to_string(), pt.clone());
    let (task, _) = cindy::pddl::load(&dt, did, &pt, pid);
    let task = task.unwrap_or_else(|| panic!("{}: does not load", pf.display()));
    if let Err(e) = ground(&task, &GroundOptions::default()) {
        panic!("{}: {}", pf.display(), e.message);
    }
}

/// A goal whose disjunctive normal form is over the limit is refused with
/// the limit's error, not grounded as a goal with no way to reach it (nor
/// a preference dropped).
#[test]
fn a_goal_over_the_alternatives_limit_is_an_error() {
    let domain = "(define (domain d) (:requirements :strips :disjunctive-preconditions)
        (:predicates (p ?x) (q ?x)) (:constants a b c)
        (:action go :parameters (?x) :precondition (q ?x) :effect (p ?x)))";
    for goal in [
        "(or (p a) (p b) (p c))",
        "(preference pr (or (p a) (p b) (p c)))",
    ] {
        let problem = format!("(define (problem x) (:domain d) (:init (q a)) (:goal {goal}))");
        let mut sources = Sources::new();
        let did = sources.add("d.pddl", domain.to_string());
        let pid = sources.add("p.pddl", problem.clone());
        let (task, diagnostics) = cindy::pddl::load(domain, did, &problem, pid);
        let task = task.unwrap_or_else(|| panic!("{goal}: does not load: {diagnostics:?}"));
        let options = GroundOptions {
            max_alternatives: 2,
            ..GroundOptions::default()
        };
        match ground(&task, &options) {
            Ok(_) => panic!("{goal}: grounded past the limit"),
            Err(e) => assert_eq!(e.code, "E0901", "{goal}: {}", e.message),
        }
        assert!(ground(&task, &GroundOptions::default()).is_ok(), "{goal}");
    }
}

//! Unit tests of the incremental grounding's decisions: each reason
//! [`extend`] does not keep the previous ground task ([`NotKept`]), and
//! reasons it grounds from scratch ([`Fallback`]), on a small task.

use super::*;
use crate::source::Sources;

/// `look` is gated by the static `open`, as the open-world wrapper gates
/// sensing; `wait` (in [`NEGATED`] only) reads `open` negated.
fn domain(negated: bool) -> String {
    let wait = if negated {
        "(:action wait :parameters (?p - place) :precondition (not (open ?p)) :effect (seen ?p))"
    } else {
        ""
    };
    format!(
        "(define (domain k)
  (:requirements :typing :negative-preconditions :durative-actions :timed-initial-literals)
  (:types place thing)
  (:predicates (at ?t - thing ?p - place) (link ?a ?b - place) (seen ?p - place) (open ?p - place))
  (:functions (dist ?a ?b - place))
  (:action carry :parameters (?t - thing ?a ?b - place)
    :precondition (and (at ?t ?a) (link ?a ?b))
    :effect (and (not (at ?t ?a)) (at ?t ?b)))
  (:action look :parameters (?p - place)
    :precondition (and (open ?p) (not (seen ?p)))
    :effect (seen ?p))
  {wait})"
    )
}

const NEGATED: bool = true;

/// A problem over places `a b c` (and `extra` objects), the box in `a`.
fn problem(objects: &str, init: &str, goal: &str, metric: &str) -> String {
    format!(
        "(define (problem p) (:domain k)
  (:objects a b c {objects} - place box - thing)
  (:init (at box a) (link a b) (link b c) (open b) (open c) (= (dist a b) 1) {init})
  (:goal (and (at box c) (seen b) (seen c) {goal})) {metric})"
    )
}

fn task(domain: &str, problem: &str) -> Task {
    let mut sources = Sources::new();
    let did = sources.add("domain.pddl", domain.to_string());
    let pid = sources.add("problem.pddl", problem.to_string());
    let (task, diagnostics) = crate::pddl::load(domain, did, problem, pid);
    task.unwrap_or_else(|| panic!("does not load: {diagnostics:?}"))
}

/// Grounds the base problem, then [`extend`]s that grounding to the
/// problem with more `objects`, `init`, `goal` and a `metric`.
fn extended(negated: bool, objects: &str, init: &str, goal: &str, metric: &str) -> GroundStats {
    let d = domain(negated);
    let old = task(&d, &problem("", "", "", ""));
    let (_, _, _, previous) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let new = task(&d, &problem(objects, init, goal, metric));
    let (_, stats, _, _) = extend(previous, &new, &GroundOptions::default()).expect("grounds");
    stats
}

fn without(t: &mut Task, predicate: &str, args: &[&str]) {
    let atom = t.ground_atom(predicate, args).expect("an atom");
    assert!(t.init.facts.remove(&atom), "{predicate} {args:?} held");
}

fn action_names(g: &GroundTask) -> Vec<&str> {
    let mut v: Vec<&str> = g.actions.iter().map(|a| a.name.as_str()).collect();
    v.sort_unstable();
    v
}

#[test]
fn the_same_task_keeps_the_ground_task() {
    let d = domain(false);
    let t = task(&d, &problem("", "", "", ""));
    let (first, _, _, previous) = ground_keeping(&t, &GroundOptions::default()).expect("grounds");
    let (again, stats, _, _) = extend(previous, &t, &GroundOptions::default()).expect("grounds");
    assert!(stats.kept && stats.incremental, "{:?}", stats.not_kept);
    assert_eq!(stats.actions_retired, 0);
    assert_eq!(again, first);
}

#[test]
fn a_removed_gate_fact_retires_the_actions_it_allowed() {
    let d = domain(false);
    let old = task(&d, &problem("", "", "", ""));
    let (first, _, _, previous) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let mut new = old.clone();
    without(&mut new, "open", &["c"]);
    // The box moved on to b: a fact the previous task has.
    without(&mut new, "at", &["box", "a"]);
    new.init
        .facts
        .insert(new.ground_atom("at", &["box", "b"]).expect("atom"));
    let (kept, stats, _, _) = extend(previous, &new, &GroundOptions::default()).expect("grounds");
    assert!(stats.kept, "{:?}", stats.not_kept);
    assert!(action_names(&first).contains(&"look c"));
    assert!(!action_names(&kept).contains(&"look c"));
    assert_eq!(stats.actions_retired, 1);
    assert_eq!(kept.actions.len(), first.actions.len() - 1);
    let at_b = kept
        .facts
        .iter()
        .position(|f| f.name == "(at box b)")
        .expect("a fact");
    assert_eq!(kept.init, vec![FactId(at_b as u32)]);
    // Every plan of the cold task is a plan of the kept one.
    let (cold, _, _) = ground(&new, &GroundOptions::default()).expect("grounds");
    let kept_names = action_names(&kept);
    assert!(action_names(&cold).iter().all(|a| kept_names.contains(a)));
}

#[test]
fn a_task_without_a_kept_ground_task_is_not_kept() {
    let d = domain(false);
    let t = task(&d, &problem("", "", "", ""));
    let g = Grounder::new(&t, GroundOptions::default());
    let (_, _, _, previous) = run(g, GroundStats::default(), |g, stats| {
        g.instantiate(0, stats)
    })
    .expect("grounds");
    let (_, stats, _, _) = extend(previous, &t, &GroundOptions::default()).expect("grounds");
    assert_eq!(stats.not_kept, Some(NotKept::NoPreviousTask));
    assert!(stats.incremental, "the fixpoint is continued instead");
}

#[test]
fn each_change_that_is_not_a_removal_says_why_the_task_was_not_kept() {
    let cases = [
        ("d", "", "", "", NotKept::NewObject),
        ("", "(open a)", "", "", NotKept::StaticFactAdded),
        ("", "(= (dist b c) 2)", "", "", NotKept::ValueChanged),
        ("", "(seen a)", "", "", NotKept::InitOutsideTask),
        ("", "", "(seen a)", "", NotKept::NewGoal),
        (
            "",
            "",
            "",
            "(:metric minimize (total-time))",
            NotKept::ObjectiveChanged,
        ),
    ];
    for (objects, init, goal, metric, why) in cases {
        let stats = extended(false, objects, init, goal, metric);
        assert!(!stats.kept, "{why:?}");
        assert_eq!(
            stats.not_kept,
            Some(why),
            "{objects} {init} {goal} {metric}"
        );
    }
}

#[test]
fn a_removed_static_fact_read_negated_is_not_kept_and_grounds_from_scratch() {
    let d = domain(NEGATED);
    let old = task(&d, &problem("", "", "", ""));
    let (_, _, _, previous) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let mut new = old.clone();
    without(&mut new, "open", &["c"]);
    let (out, stats, _, _) = extend(previous, &new, &GroundOptions::default()).expect("grounds");
    assert_eq!(stats.not_kept, Some(NotKept::StaticFactRemoved));
    assert_eq!(stats.fallback, Some(Fallback::StaticFactRemoved));
    assert!(
        action_names(&out).contains(&"wait c"),
        "(not (open c)) holds now"
    );
}

#[test]
fn each_change_an_extension_cannot_take_grounds_from_scratch_and_says_why() {
    let cases = [
        (false, "", "(at 5 (at box b))", Fallback::TimedLiterals),
        (false, "", "(= (dist b c) 2)", Fallback::StaticValueAdded),
        (
            NEGATED,
            "",
            "(open a)",
            Fallback::StaticFactFalsifiesNegation,
        ),
    ];
    for (negated, objects, init, why) in cases {
        let stats = extended(negated, objects, init, "", "");
        assert!(!stats.incremental, "{why:?}");
        assert_eq!(stats.fallback, Some(why), "{init}");
    }
    let d = domain(false);
    let old = task(&d, &problem("", "", "", ""));
    let (_, _, _, previous) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let changed = task(
        &d,
        &problem("", "", "", "").replace("(= (dist a b) 1)", "(= (dist a b) 2)"),
    );
    let (_, stats, _, _) = extend(previous, &changed, &GroundOptions::default()).expect("grounds");
    assert_eq!(stats.not_kept, Some(NotKept::ValueChanged));
    assert_eq!(stats.fallback, Some(Fallback::StaticValueChanged));
    let (_, _, _, previous) = ground_keeping(&old, &GroundOptions::default()).expect("grounds");
    let mut other = old.clone();
    other.actions.pop();
    let (_, stats, _, _) = extend(previous, &other, &GroundOptions::default()).expect("grounds");
    assert_eq!(stats.fallback, Some(Fallback::DomainChanged));
}

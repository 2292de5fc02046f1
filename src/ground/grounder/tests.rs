//! Unit tests of the grounder's pieces on small tasks written for them.

use super::schema::{conjunctive_schema, has_free_parameter, join_atoms};
use super::*;
use crate::ground::task::MetricExpr;
use crate::source::Sources;

const DOMAIN: &str = "(define (domain t)
  (:requirements :typing :durative-actions :negative-preconditions :disjunctive-preconditions)
  (:types place thing)
  (:predicates (at ?t - thing ?p - place) (link ?a ?b - place) (lit ?p - place) (held ?t - thing))
  (:functions (dist ?a ?b - place))
  (:action carry :parameters (?t - thing ?a ?b - place)
    :precondition (and (at ?t ?a) (link ?a ?b) (or (lit ?a) (lit ?b)))
    :effect (and (not (at ?t ?a)) (at ?t ?b)))
  (:action light :parameters (?p - place)
    :precondition (not (lit ?p))
    :effect (lit ?p))
  (:durative-action grab :parameters (?t - thing ?p - place)
    :duration (= ?duration (dist ?p ?p))
    :condition (and (at start (at ?t ?p)) (over all (held ?t)))
    :effect (and (at start (held ?t)) (at end (not (at ?t ?p))))))";

const PROBLEM: &str = "(define (problem p) (:domain t)
  (:objects a b c - place box - thing)
  (:init (at box a) (link a b) (= (dist a a) 2))
  (:goal (or (at box b) (at box c))))";

fn task(domain: &str, problem: &str) -> Task {
    let mut sources = Sources::new();
    let did = sources.add("domain.pddl", domain.to_string());
    let pid = sources.add("problem.pddl", problem.to_string());
    let (task, diagnostics) = crate::pddl::load(domain, did, problem, pid);
    task.unwrap_or_else(|| panic!("does not load: {diagnostics:?}"))
}

fn schema<'t>(task: &'t Task, name: &str) -> &'t crate::pddl::Action {
    task.actions
        .iter()
        .find(|a| a.name == name)
        .expect("schema")
}

#[test]
fn join_atoms_leave_out_what_a_durative_start_adds() {
    let t = task(DOMAIN, PROBLEM);
    let grab: Vec<String> = join_atoms(schema(&t, "grab"))
        .iter()
        .map(|a| t.predicate(a.predicate).name.clone())
        .collect();
    assert_eq!(grab, ["at"], "(held ?t) is added at start, so not joined");
    let carry = join_atoms(schema(&t, "carry"));
    assert_eq!(carry.len(), 2, "the disjunction is not joined on");
}

#[test]
fn schema_shapes() {
    let t = task(DOMAIN, PROBLEM);
    assert!(!conjunctive_schema(schema(&t, "carry")), "has an `or`");
    assert!(conjunctive_schema(schema(&t, "light")));
    assert!(
        has_free_parameter(schema(&t, "light")),
        "?p is in no positive atom"
    );
    assert!(!has_free_parameter(schema(&t, "carry")));
}

#[test]
fn statics_are_what_no_effect_changes() {
    let t = task(DOMAIN, PROBLEM);
    let s = Statics::of(&t);
    let name = |p: usize| t.predicates[p].name.as_str();
    let statics: Vec<&str> = (0..t.predicates.len())
        .filter(|&p| s.pred[p])
        .map(name)
        .collect();
    assert_eq!(statics, ["link"]);
    assert!(s.func.iter().all(|f| *f), "dist is never updated");
    assert_eq!(s.values.len(), 1);
    let fix = Fixpoint::initial(&t, &s);
    assert_eq!(fix.reached.len(), 1, "only (at box a) is a changing fact");
}

#[test]
fn the_fixpoint_reaches_only_what_the_relaxation_allows() {
    let t = task(DOMAIN, PROBLEM);
    let mut g = Grounder::new(&t, GroundOptions::default());
    g.reach(&mut GroundStats::default()).expect("reaches");
    let mut reached: Vec<String> = g.fix.reached.iter().map(|a| show_atom(&t, a)).collect();
    reached.sort();
    // No link leads to c, so the box never gets there.
    assert_eq!(
        reached,
        [
            "(at box a)",
            "(at box b)",
            "(held box)",
            "(lit a)",
            "(lit b)",
            "(lit c)"
        ]
    );
}

#[test]
fn instantiation_splits_disjunctions_and_records_misses() {
    let t = task(DOMAIN, PROBLEM);
    let mut g = Grounder::new(&t, GroundOptions::default());
    g.reach(&mut GroundStats::default()).expect("reaches");
    let carry = t
        .actions
        .iter()
        .position(|a| a.name == "carry")
        .expect("carry");
    let args = |names: &[&str]| -> Vec<ObjectId> {
        names
            .iter()
            .map(|n| t.object_id(n).expect("object"))
            .collect()
    };
    let i = g
        .instantiate_one(carry, args(&["box", "a", "b"]))
        .expect("instantiates");
    assert_eq!(i.actions.len(), 2, "(or (lit a) (lit b)): one action each");
    assert!(i.actions.iter().all(|a| a.name == "carry box a b"));
    // `grab box b` is reachable, but its duration needs (dist b b).
    let grab = t
        .actions
        .iter()
        .position(|a| a.name == "grab")
        .expect("grab");
    let i = g
        .instantiate_one(grab, args(&["box", "b"]))
        .expect("instantiates");
    assert!(i.misses.iter().any(|m| matches!(m, Miss::Value(_))));
}

#[test]
fn a_disjunctive_goal_is_reached_through_an_artificial_fact() {
    let t = task(DOMAIN, PROBLEM);
    let (out, _, _) = ground(&t, &GroundOptions::default()).expect("grounds");
    assert_eq!(out.goal.pos.len(), 1);
    let fact = out.goal.pos[0];
    assert!(out.artificial_facts.contains(&fact));
    assert_eq!(out.fact_name(fact), "(goal-0-reached)");
    assert_eq!(out.goal_disjunctions.len(), 1);
    let reaching = out.actions.iter().filter(|a| a.artificial).count();
    assert!(reaching >= 1, "one reach action per alternative kept");
}

#[test]
fn metric_pieces() {
    let sum = goals::balanced_sum((0..5).map(MetricExpr::Violated).collect());
    let violated = [true, false, true, true, false];
    assert_eq!(sum.eval(&[], 0.0, &violated), 3.0);
    let f = FluentId(0);
    let e = MetricExpr::Add(
        Box::new(MetricExpr::Mul(
            Box::new(MetricExpr::Const(3.0)),
            Box::new(MetricExpr::Fluent(f)),
        )),
        Box::new(MetricExpr::TotalTime),
    );
    assert_eq!(goals::linear_coefficient(&e, f), 3.0);
    assert_eq!(goals::time_coefficient(&e), 1.0);
}

//! S1–S4 through the open-world planner with the ADL variant of the USAR
//! domain (tests/fixtures/owq/usar-adl.domain.pddl: disjunctive and
//! quantified preconditions, conditional effects). The executive drives
//! the simulator; every round's plan prefix is validated against the task
//! it was made for, and each timeline must be the one the base domain
//! gives (same names, same behaviour on these maps), which is snapshotted.
use crate::common::owq::{medkit_owqg, run_validated, soft};
use crate::common::usar_domain;
use cindy::owq::{Domain, Owqg, Quantifier};
use cindy::source::Sources;

const VARIANT: &str = include_str!("../fixtures/owq/usar-adl.domain.pddl");

/// The ADL variant, loaded through the PDDL front end without errors.
fn variant() -> Domain {
    let mut sources = Sources::new();
    let id = sources.add("tests/fixtures/owq/usar-adl.domain.pddl", VARIANT);
    let (task, diagnostics) = cindy::pddl::load_domain(VARIANT, id);
    let task = task.unwrap_or_else(|| panic!("the variant does not load: {diagnostics:?}"));
    assert!(diagnostics.iter().all(|d| !d.is_error()), "{diagnostics:?}");
    Domain::from_task(&task)
}

/// The S1–S4 medkit OWQG with one goal template worth 100.
fn owqg(quantifier: Quantifier, over: &[(&str, &str)], room: &str, goal: (&str, &[&str])) -> Owqg {
    medkit_owqg(quantifier, over, room, vec![soft(goal.0, goal.1, 100.0)])
}

/// The executive's run on `map_name` with `domain`, every round validated.
fn run(map_name: &str, domain: Domain, owqgs: &[Owqg]) -> String {
    run_validated(map_name, domain, owqgs.to_vec())
        .0
        .to_string()
}

/// The variant's timeline, checked against the base domain's.
fn same_as_base(map_name: &str, owqgs: &[Owqg]) -> String {
    let rich = run(map_name, variant(), owqgs);
    let base = run(
        map_name,
        usar_domain().expect("the USAR domain loads"),
        owqgs,
    );
    assert_eq!(
        rich, base,
        "the ADL variant plans differently on {map_name}"
    );
    rich
}

#[test]
fn s1_variant_finds_and_delivers() {
    let o = owqg(Quantifier::Forall, &[], "room1", ("has", &["cmdrZ", "?mk"]));
    insta::assert_snapshot!(same_as_base("s1", &[o]));
}

#[test]
fn s1_faulted_variant_reports_and_stops() {
    let o = owqg(Quantifier::Forall, &[], "room1", ("has", &["cmdrZ", "?mk"]));
    insta::assert_snapshot!(same_as_base("s1-faulted", &[o]));
}

#[test]
fn s3_variant_searches_every_room() {
    let o = owqg(
        Quantifier::Forall,
        &[("r", "room")],
        "?r",
        ("found", &["?mk", "?r"]),
    );
    insta::assert_snapshot!(same_as_base("s3", &[o]));
}

#[test]
fn s4_variant_drops_the_other_rooms() {
    let o = owqg(
        Quantifier::Exists,
        &[("r", "room")],
        "?r",
        ("has", &["cmdrZ", "?mk"]),
    );
    insta::assert_snapshot!(same_as_base("s4", &[o]));
}

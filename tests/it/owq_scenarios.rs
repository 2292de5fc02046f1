//! S1–S4 without dialogue: the executive drives the grid-world simulator
//! on the paper's maps; each timeline is snapshotted, and every plan prefix
//! produced along the way is validated against the task it was made for.
use crate::common::owq::{medkit_owqg, run_validated, soft};
use crate::common::usar_domain;
use cindy::executive::{Execution, GoalStatus};
use cindy::owq::{OpenProblem, Owqg, Quantifier};

/// Runs the executive on `map_name` with the bundled USAR domain and
/// `owqgs`; every round's prefix is validated.
fn run(map_name: &str, owqgs: Vec<Owqg>) -> (Execution, OpenProblem) {
    let domain = usar_domain().expect("the bundled USAR domain loads");
    run_validated(map_name, domain, owqgs)
}

#[test]
fn s1_medkit_in_the_current_room_is_found_and_delivered() {
    let owqg = medkit_owqg(
        Quantifier::Forall,
        &[],
        "room1",
        vec![soft("has", &["cmdrZ", "?mk"], 100.0)],
    );
    let (run, _) = run("s1", vec![owqg]);
    let first = run.rounds[0]
        .replan
        .cut
        .sensing
        .as_ref()
        .map(|s| s.name.clone());
    assert_eq!(first.as_deref(), Some("lookfor cindy medkit!1 room1"));
    assert!(
        run.goals
            .values()
            .any(|g| g.goal.to_string() == "(has cmdrZ mk1)"
                && matches!(g.status, GoalStatus::Achieved { .. })),
        "{run}"
    );
    let text = run.to_string();
    insta::assert_snapshot!(text);
}

fn statuses(run: &Execution) -> Vec<String> {
    run.goals.values().map(|g| g.to_string()).collect()
}

#[test]
fn s1_medkit_absent_is_reported_and_the_robot_stops() {
    let owqg = medkit_owqg(
        Quantifier::Forall,
        &[],
        "room1",
        vec![soft("has", &["cmdrZ", "?mk"], 100.0)],
    );
    let (run, problem) = run("s1-faulted", vec![owqg]);
    assert!(
        !problem.objects.contains_key("medkit!1"),
        "the runtime object left"
    );
    assert!(matches!(
        run.goals.values().next().map(|g| &g.status),
        Some(GoalStatus::Failed { .. })
    ));
    insta::assert_snapshot!(run.to_string());
}

#[test]
fn s3_every_room_is_searched_and_each_find_rewarded() {
    let owqg = medkit_owqg(
        Quantifier::Forall,
        &[("r", "room")],
        "?r",
        vec![soft("found", &["?mk", "?r"], 100.0)],
    );
    let (run, problem) = run("s3", vec![owqg]);
    for mk in ["mk1", "mk2"] {
        assert!(problem.objects.contains_key(mk), "{mk} was sensed");
    }
    let achieved = run
        .goals
        .values()
        .filter(|g| matches!(g.status, GoalStatus::Achieved { .. }))
        .count();
    assert_eq!(achieved, 2, "{}", statuses(&run).join("\n"));
    insta::assert_snapshot!(run.to_string());
}

#[test]
fn s3_with_a_small_reward_skips_rooms_that_do_not_pay() {
    let g = soft("found", &["?mk", "?r"], 12.0);
    let owqg = medkit_owqg(Quantifier::Forall, &[("r", "room")], "?r", vec![g]);
    let (run, _) = run("s3", vec![owqg]);
    let skipped = run
        .goals
        .values()
        .filter(|g| matches!(g.status, GoalStatus::Skipped { .. }))
        .count();
    assert!(skipped > 0, "{run}");
    insta::assert_snapshot!(run.to_string());
}

#[test]
fn s3_faulted_replans_after_failed_sensing_and_a_relocated_medkit() {
    let owqg = medkit_owqg(
        Quantifier::Forall,
        &[("r", "room")],
        "?r",
        vec![soft("found", &["?mk", "?r"], 100.0)],
    );
    let (run, problem) = run("s3-faulted", vec![owqg]);
    assert!(
        problem.objects.contains_key("mk2"),
        "mk2 was found in room3\n{run}"
    );
    insta::assert_snapshot!(run.to_string());
}

#[test]
fn s4_existential_drops_the_other_rooms_once_the_medkit_is_found() {
    let owqg = medkit_owqg(
        Quantifier::Exists,
        &[("r", "room")],
        "?r",
        vec![soft("has", &["cmdrZ", "?mk"], 100.0)],
    );
    let (run, problem) = run("s4", vec![owqg]);
    let open = problem
        .instances
        .values()
        .filter(|i| i.state == cindy::owq::InstanceState::Open)
        .count();
    assert_eq!(open, 0, "{problem}");
    assert!(
        run.goals
            .values()
            .any(|g| g.goal.to_string() == "(has cmdrZ mk1)"
                && matches!(g.status, GoalStatus::Achieved { .. })),
        "{run}"
    );
    insta::assert_snapshot!(run.to_string());
}

#[test]
fn s4_endroom_approximation_still_works() {
    let owqg = medkit_owqg(
        Quantifier::Forall,
        &[("r", "endroom")],
        "?r",
        vec![soft("has", &["cmdrZ", "?mk"], 100.0)],
    );
    let (run, _) = run("s4", vec![owqg]);
    let first = run.rounds[0]
        .replan
        .cut
        .sensing
        .as_ref()
        .map(|s| s.name.clone());
    assert_eq!(first.as_deref(), Some("lookfor cindy medkit!1 room4"));
    insta::assert_snapshot!(run.to_string());
}

#[test]
fn s4_faulted_finds_the_medkit_elsewhere_and_follows_the_commander() {
    let owqg = medkit_owqg(
        Quantifier::Exists,
        &[("r", "room")],
        "?r",
        vec![soft("has", &["cmdrZ", "?mk"], 100.0)],
    );
    let (run, _) = run("s4-faulted", vec![owqg]);
    assert!(
        run.goals.values().any(|g| matches!(
            &g.status,
            GoalStatus::Skipped {
                cause: cindy::executive::SkipCause::Superseded(_)
            }
        )),
        "{run}"
    );
    insta::assert_snapshot!(run.to_string());
}

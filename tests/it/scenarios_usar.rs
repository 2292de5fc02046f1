//! The project's scenarios end to end (S1–S5 of SCENARIOS.md, their faulted
//! variants and the mid-task instructions): every scenario of
//! domains/usar/scenarios is its own case (its `expect` lines must hold and
//! its transcript must be the stored `.expected`, as `cindy test` checks),
//! and the tests below assert what the paper says of each run, the final
//! world state (who has what) included.

use crate::common::scenario::{play_checked, play_with, prepare, scenario_path};
use cindy::agent::{self, RunConfig, Transcript};
use cindy::cli::DiskLoader;
use cindy::source::Sources;
use std::path::PathBuf;

/// The USAR scenario `name`, played; its `expect` lines must hold.
fn run(name: &str) -> Transcript {
    play_checked(&scenario_path("usar", name))
}

fn holds(t: &Transcript, what: &str) -> bool {
    t.outcome.holdings.iter().any(|h| h == what)
}

/// Whether the robot said each needle, in this order (within a line too).
fn said_in_order(t: &Transcript, needles: &[&str]) -> bool {
    let all: String = t.robot_lines().collect::<Vec<_>>().join("\n");
    let mut from = 0;
    for n in needles {
        match all[from..].find(n) {
            Some(k) => from += k + n.len(),
            None => return false,
        }
    }
    true
}

#[test]
fn every_scenario_meets_its_expectations_and_its_transcript() {
    crate::common::play_every_scenario("domains/usar/scenarios", 20);
}

/// A KB whose `hint_failed` policy is `widen`: when the hinted room holds
/// nothing the robot says so, says it looks elsewhere, and does, without
/// asking and without searching the hinted room again.
#[test]
fn a_wrong_hint_widens_the_search_by_the_kbs_policy() {
    let mut prepared = prepare(&scenario_path("usar", "h1-hint-wrong"));
    prepared.mappings.hint_failed = cindy::goals::mapping::HintPolicy::Widen;
    let t = cindy::play::run(prepared, &RunConfig::default()).0;
    assert!(
        said_in_order(
            &t,
            &[
                "There was no medkit in the room with the green door.",
                "I will look for one in the other rooms.",
                "I found a medkit.",
                "Where is he?"
            ]
        ),
        "{t}"
    );
    assert!(
        !t.robot_lines()
            .any(|l| l.contains("Should I look elsewhere?")),
        "{t}"
    );
    let store_searches = t
        .entries
        .iter()
        .filter(|e| matches!(&e.kind, agent::EntryKind::Action { command, .. } if command.starts_with("(lookfor") && command.ends_with(" store)")))
        .count();
    assert_eq!(store_searches, 1, "the store is searched once: {t}");
    // The scenario's next turn answers "Should I look elsewhere?", which this
    // policy never asks: the robot ends holding the medkit.
    assert!(holds(&t, "cindy holds mk1"), "{t}");
}

#[test]
fn s1_questions_come_in_the_papers_order_and_the_commander_gets_the_medkit() {
    let t = run("s1");
    assert!(
        said_in_order(
            &t,
            &[
                "Should I get one for him?",
                "I will get one for him",
                "What does it look like?",
                "I found a medkit.",
                "Here is the medkit, Commander Z."
            ]
        ),
        "{t}"
    );
    assert!(holds(&t, "cmdrZ has mk1"), "{t}");
    assert_eq!(t.outcome.robot_at, "room2");
}

#[test]
fn s1_absent_medkit_is_reported_and_nobody_gets_one() {
    let t = run("s1-medkit-absent");
    assert!(
        t.robot_lines()
            .any(|l| l == "There was no medkit in this room."),
        "{t}"
    );
    assert!(t.outcome.holdings.is_empty(), "{t}");
}

#[test]
fn s2_finds_the_room_at_the_end_of_the_hallway_searches_it_and_delivers() {
    let t = run("s2");
    // Paper, section 3: the need is acknowledged; only the hint makes the
    // medkit an object the robot may fetch, and then it asks.
    assert_eq!(
        t.robot_lines().next(),
        Some("Okay. Understood. The commander really needs a medkit."),
        "{t}"
    );
    assert!(
        said_in_order(
            &t,
            &[
                "Okay, should I get it for him?",
                "What does it look like?",
                "I found a medkit.",
                "Where is he?",
                "Here is the medkit"
            ]
        ),
        "{t}"
    );
    // Paper, section 5: the OWQG is over the room at the end of the
    // hallway; the robot walks the hallway to find it, then searches that
    // room, and no other.
    let actions: Vec<&str> = t
        .entries
        .iter()
        .filter_map(|e| match &e.kind {
            agent::EntryKind::Action { command, .. } => Some(command.as_str()),
            _ => None,
        })
        .collect();
    let walk = actions.iter().position(|c| c.starts_with("(walkalong"));
    let looks: Vec<&&str> = actions
        .iter()
        .filter(|c| c.starts_with("(lookfor"))
        .collect();
    assert!(walk.is_some(), "{t}");
    assert_eq!(looks, [&"(lookfor cindy medkit!1 room4)"], "{t}");
    assert!(holds(&t, "cmdrZ has mk1"), "{t}");
}

#[test]
fn s3_finds_both_medkits_and_asks_nothing() {
    let t = run("s3");
    assert_eq!(
        t.robot_lines()
            .filter(|l| *l == "I found a medkit.")
            .count(),
        2,
        "{t}"
    );
    assert!(!t.robot_lines().any(|l| l.contains('?')), "{t}");
}

#[test]
fn s4_delivers_the_one_medkit() {
    let t = run("s4");
    assert!(holds(&t, "cmdrZ has mk1"), "{t}");
}

#[test]
fn s5_plans_nothing_to_fetch() {
    for name in ["s5", "s5-insists"] {
        let t = run(name);
        let acted = t.entries.iter().any(|e| {
            matches!(
                e.kind,
                agent::EntryKind::Action { .. } | agent::EntryKind::Plan { .. }
            )
        });
        assert!(!acted, "{name} planned or acted:\n{t}");
        assert!(t.outcome.holdings.is_empty());
    }
}

#[test]
fn the_commander_moving_mid_task_is_followed() {
    let t = run("s4-commander-moved");
    assert!(holds(&t, "cmdrZ has mk1"), "{t}");
    assert_eq!(t.outcome.robot_at, "room1");
}

#[test]
fn s5_insists_refuses_without_promising_first() {
    let t = run("s5-insists");
    assert!(
        !t.robot_lines().any(|l| l.contains("I will get")),
        "the robot promised what it refuses:\n{t}"
    );
    assert!(
        !t.robot_lines().any(|l| l.contains("look like")),
        "nobody asks what a break looks like:\n{t}"
    );
    assert!(
        !t.robot_lines()
            .any(|l| l.to_lowercase().contains("should i get")),
        "a need alone is no offer (paper, section 3):\n{t}"
    );
    assert!(
        said_in_order(&t, &["I have not asked anything", "I do not know a break"]),
        "{t}"
    );
}

#[test]
fn where_is_the_commander_is_asked_once_the_robot_holds_the_medkit() {
    let t = run("s1-where-is-commander");
    assert!(
        said_in_order(
            &t,
            &[
                "What does it look like?",
                "I found a medkit.",
                "Where is he?",
                "Here is the medkit, Commander Z."
            ]
        ),
        "{t}"
    );
    let asked_at = t
        .entries
        .iter()
        .find(|e| matches!(&e.kind, agent::EntryKind::Robot { text } if text.contains("Where is he?")))
        .map(|e| e.time);
    let picked_at = t
        .entries
        .iter()
        .find(|e| matches!(&e.kind, agent::EntryKind::Action { command, .. } if command.starts_with("(pickup")))
        .map(|e| e.time);
    assert!(asked_at.is_some() && asked_at >= picked_at, "{t}");
    assert!(holds(&t, "cmdrZ has mk1"), "{t}");
}

#[test]
fn forget_the_medkit_mid_task_withdraws_the_goal_and_the_robot_stops() {
    let t = run("s2-forget");
    let heard_at = t
        .entries
        .iter()
        .find(|e| matches!(&e.kind, agent::EntryKind::Human { text, .. } if text == "Forget the medkit."))
        .map(|e| e.time)
        .unwrap_or(f64::NAN);
    assert!(
        heard_at >= 12.0,
        "heard between two actions, after it was said:\n{t}"
    );
    assert!(
        t.entries.iter().any(|e| matches!(&e.kind, agent::EntryKind::Goal { text } if text.starts_with("withdraw goal(self, have(cmdrZ, medkit), high)"))),
        "{t}"
    );
    // Nothing is done after the withdrawal.
    assert!(
        !t.entries
            .iter()
            .any(|e| e.time > heard_at && matches!(e.kind, agent::EntryKind::Action { .. })),
        "{t}"
    );
    assert!(t.outcome.holdings.is_empty(), "{t}");
    // Only finding the room at the end of the hallway was achieved, not
    // the withdrawn goal's fetch.
    assert!(
        t.outcome
            .goals
            .iter()
            .all(|g| !g.contains("achieved") || g.contains("(endof ")),
        "{t}"
    );
}

#[test]
fn cancel_that_mid_task_stops_a_search_of_every_room() {
    let t = run("s3-cancel");
    assert!(
        t.entries.iter().any(|e| matches!(&e.kind, agent::EntryKind::Goal { text } if text.starts_with("withdraw goal(self, found_all(medkit)"))),
        "{t}"
    );
    assert!(t.outcome.holdings.is_empty(), "{t}");
}

#[test]
fn a_newer_deadline_replaces_the_older_one_mid_task() {
    let t = run("s2-hurry");
    let deadlines: Vec<&str> = t
        .entries
        .iter()
        .filter_map(|e| match &e.kind {
            agent::EntryKind::Goal { text } if text.starts_with("deadline") => Some(text.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(deadlines.len(), 2, "{t}");
    // The end room is found and searched in time; nobody says where
    // Commander Z is, so the robot asks and keeps the medkit.
    assert!(holds(&t, "cindy holds mk1"), "{t}");
    assert!(!holds(&t, "cmdrZ has mk1"), "{t}");
    assert!(
        said_in_order(&t, &["I found a medkit.", "Where is he?"]),
        "{t}"
    );
}

#[test]
fn hurry_mid_task_sets_the_kbs_deadline_and_the_robot_makes_it() {
    let t = run("s1-hurry");
    assert!(
        t.entries.iter().any(
            |e| matches!(&e.kind, agent::EntryKind::Goal { text } if text.starts_with("deadline"))
        ),
        "{t}"
    );
    assert!(holds(&t, "cmdrZ has mk1"), "{t}");
}

#[test]
fn same_scenario_and_seed_give_identical_output() {
    for name in ["s1", "s3-relocated", "s2-door-blocked", "s2-forget"] {
        let path = scenario_path("usar", name);
        let a = play_with(&path, &RunConfig::default());
        let b = play_with(&path, &RunConfig::default());
        assert_eq!(a.to_string(), b.to_string(), "{name}");
        let ja = serde_json::to_string(&a).expect("the transcript serialises");
        let jb = serde_json::to_string(&b).expect("the transcript serialises");
        assert_eq!(ja, jb, "{name}");
    }
}

#[test]
fn a_scenario_plans_with_its_own_domain_file_and_reports_its_mistakes() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/scenarios/broken-domain.scenario");
    let mut sources = Sources::new();
    let (prepared, diagnostics) = cindy::play::prepare(&path, &DiskLoader, &mut sources);
    assert!(prepared.is_none(), "a broken domain must stop the run");
    let rendered = cindy::diag::render(&diagnostics, &sources, false);
    assert!(rendered.contains("nowhere"), "{rendered}");
    assert!(rendered.contains("broken-domain.pddl:9"), "{rendered}");
}

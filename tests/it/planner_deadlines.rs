//! Hard goals that temporal relaxed reachability proves cannot hold in
//! time: by their `(within T g)` deadline, or at all when timed initial
//! literals close the windows their achievers need. The planner reports
//! them as unsolvable, with the reason, before it searches.
use cindy::ground::earliest::late_goals;
use cindy::ground::{GroundOptions, GroundTask, earliest_times, ground};
use cindy::source::Sources;

const DOMAIN: &str = "domains/usar/domain.pddl";
const HARD_DEADLINE: &str = "tests/fixtures/planner/usar/hard-deadline.pddl";
const CORRIDOR: &str = "tests/fixtures/planner/usar/corridor-closes.pddl";

fn load(problem: &str) -> GroundTask {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut sources = Sources::new();
    let dt = std::fs::read_to_string(root.join(DOMAIN)).expect("domain file");
    let pt = std::fs::read_to_string(root.join(problem)).expect("problem file");
    let did = sources.add(DOMAIN, dt.clone());
    let pid = sources.add(problem, pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    let task = task.unwrap_or_else(|| panic!("{problem} does not load: {diagnostics:?}"));
    ground(&task, &GroundOptions::default()).expect("grounds").0
}

fn fact(task: &GroundTask, name: &str) -> usize {
    task.facts
        .iter()
        .position(|f| f.name == name)
        .unwrap_or_else(|| panic!("no fact {name} in {:?}", task.facts))
}

#[test]
fn earliest_times_add_up_the_shortest_walk_and_the_look() {
    let task = load(HARD_DEADLINE);
    let t = earliest_times(&task);
    assert_eq!(t[fact(&task, "(at cindy room1)")], 0.0);
    assert_eq!(t[fact(&task, "(at cindy hall)")], 4.0);
    assert_eq!(t[fact(&task, "(at cindy room3)")], 12.0);
    assert_eq!(t[fact(&task, "(found mk1 room3)")], 17.0);
    let late = late_goals(&task);
    assert_eq!(late.len(), 1);
    assert_eq!(late[0].deadline, Some(10.0));
    assert_eq!(late[0].earliest, 17.0);
}

#[test]
fn a_timed_literal_closing_a_corridor_makes_the_rooms_behind_it_unreachable() {
    let task = load(CORRIDOR);
    let t = earliest_times(&task);
    // The corridor to room4 is open until 10 and the walk takes 12.
    assert!(t[fact(&task, "(at cindy room4)")].is_infinite());
    assert!(t[fact(&task, "(found mk1 room4)")].is_infinite());
    // The other rooms are unaffected.
    assert_eq!(t[fact(&task, "(at cindy room3)")], 12.0);
    let late = late_goals(&task);
    assert_eq!(late.len(), 1, "{late:?}");
    assert!(late[0].earliest.is_infinite() && late[0].deadline.is_none());
}

#[test]
fn no_deadlines_and_no_timed_literals_means_nothing_is_late() {
    let task = load("tests/fixtures/planner/usar/deliver.pddl");
    assert!(late_goals(&task).is_empty());
}

#[test]
fn plan_reports_goals_that_cannot_hold_in_time_as_unsolvable() {
    let mut report = String::new();
    for problem in [HARD_DEADLINE, CORRIDOR] {
        report.push_str(&format!("$ cindy plan {DOMAIN} {problem}\n"));
        let run = crate::common::cindy_report(&["plan", DOMAIN, problem]);
        // The one timing in the report: how long the (skipped) search took.
        let run = without_seconds(&run);
        report.push_str(&run);
        report.push('\n');
    }
    insta::assert_snapshot!("plan_unsolvable_by_deadline", report);
}

/// Replaces `after 0.000 s` with `after <t> s`.
fn without_seconds(text: &str) -> String {
    text.lines()
        .map(|l| match (l.find(" after "), l.find(" s;")) {
            (Some(a), Some(b)) if a < b => format!("{} after <t>{}", &l[..a], &l[b..]),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

//! Every turn is answered truthfully: the bare acknowledgement "Okay." is
//! said only for a turn that changed a belief, a goal or settled a
//! question. Checked over every dialogue fixture (the dialogue alone) and
//! every scenario turn (the whole robot, with its belief trace).

use cindy::agent::{EntryKind, RunConfig};
use cindy::cli::DiskLoader;
use cindy::dialogue::Dialogue;
use cindy::nl::discourse::NoMap;
use cindy::nl::sem::Sem;
use cindy::source::Sources;

const BARE: &str = "Okay.";

#[test]
fn no_bare_okay_without_a_change_in_the_dialogue_fixtures() {
    let files = crate::nl_support::shipped_files();
    let dir = crate::nl_support::root().join("tests/fixtures/dialogue");
    let fixtures = crate::nl_support::fixtures(&dir, "dlg");
    assert!(!fixtures.is_empty());
    let mut bare = 0;
    for path in fixtures {
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let (kb, beliefs) = crate::nl_support::build(&files);
        let mut dialogue = Dialogue::new(&kb, &NoMap, beliefs);
        let mut sources = Sources::new();
        for turn in cindy::cli::dialogue_turns(&text) {
            let id = sources.add("<turn>", turn.clone());
            let report = dialogue.hear(&Sem::sym("cmdrX"), &turn, id);
            if report.replies.iter().any(|r| r == BARE) {
                bare += 1;
                assert!(
                    report.sentences.iter().any(|s| s.changed),
                    "{}: \"{turn}\" got a bare \"Okay.\" but changed nothing:\n{report}",
                    path.display()
                );
            }
        }
    }
    assert!(
        bare > 0,
        "no fixture turn got \"Okay.\": the check checked nothing"
    );
}

#[test]
fn no_bare_okay_without_a_change_in_the_scenarios() {
    let root = crate::nl_support::root();
    let scenarios: Vec<_> = ["domains/usar/scenarios", "domains/household/scenarios"]
        .iter()
        .flat_map(|dir| crate::nl_support::fixtures(&root.join(dir), "scenario"))
        .collect();
    assert!(scenarios.len() >= 20);
    let config = RunConfig {
        trace: true,
        ..RunConfig::default()
    };
    for path in scenarios {
        let mut sources = Sources::new();
        let (prepared, _) = cindy::play::prepare(&path, &DiskLoader, &mut sources);
        let Some(prepared) = prepared else {
            panic!("{} did not load", path.display());
        };
        let (transcript, _) = cindy::play::run(prepared, &config);
        // Between a human turn and the robot's reply to it, the trace shows
        // the turn's belief changes and the goal manager's decisions.
        let mut heard: Option<String> = None;
        let mut changed = false;
        for entry in &transcript.entries {
            match &entry.kind {
                EntryKind::Human { text, .. } => {
                    heard = Some(text.clone());
                    changed = false;
                }
                EntryKind::Belief { .. } | EntryKind::Goal { .. } => changed = true,
                EntryKind::Robot { text } => {
                    if let Some(turn) = heard.take() {
                        assert!(
                            text != BARE || changed,
                            "{}: \"{turn}\" got a bare \"Okay.\" but changed nothing",
                            path.display()
                        );
                    }
                }
                _ => {}
            }
        }
    }
}

//! `cindy chat` driven through stdin (not a terminal: lines are read as
//! they are): a person's turns in S1's world, time passing with empty
//! lines and `:wait`, `:state`, a mid-task "Forget the medkit.", and clear
//! messages for bad commands and a missing scenario.

use crate::common::cindy_bounded;

/// Runs `cindy chat ARGS` with `input` as what Commander X types.
fn chat(args: &[&str], input: &str) -> (i32, String, String) {
    let args: Vec<&str> = std::iter::once("chat")
        .chain(args.iter().copied())
        .collect();
    let run = cindy_bounded(&args, input);
    (run.code.unwrap_or(-1), run.stdout, run.stderr)
}

const S1: &str = "domains/usar/scenarios/s1.scenario";

#[test]
fn a_person_talks_the_robot_through_s1_while_time_passes() {
    let input = "\
Cindy, Commander Z really needs a medical kit. There should be one in the room you are in.
Yes. He is in the room with the green door.
It is a white box with a red cross on it.

:wait 5
:state
:run
:state
:quit
";
    let (code, stdout, stderr) = chat(&["--scenario", S1], input);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("Here is the medkit, Commander Z."),
        "{stdout}"
    );
    assert!(stdout.contains("cmdrZ has mk1"), "{stdout}");
    insta::assert_snapshot!(stdout);
}

#[test]
fn forget_the_medkit_while_the_robot_carries_it() {
    let input = "\
Cindy, Commander Z really needs a medical kit. There should be one in the room you are in.
Yes. He is in the room with the green door.
It is a white box with a red cross on it.
:wait 8
Forget the medkit.
:run
:state
";
    let (code, stdout, stderr) = chat(&["--scenario", S1, "--tick", "4"], input);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("I will not get a medkit for him."),
        "{stdout}"
    );
    assert!(!stdout.contains("cmdrZ has mk1"), "{stdout}");
    insta::assert_snapshot!(stdout);
}

#[test]
fn bad_commands_get_a_message_and_the_chat_goes_on() {
    let input = ":frobnicate\n:wait soon\n:help\n:as cmdrZ\n";
    let (code, stdout, stderr) = chat(&["--scenario", S1], input);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("unknown command `:frobnicate`; `:help` lists them"),
        "{stdout}"
    );
    assert!(
        stdout.contains("`:wait` takes a number of seconds"),
        "{stdout}"
    );
    assert!(stdout.contains(":state"), "{stdout}");
    assert!(stdout.contains("`:as` takes a speaker"), "{stdout}");
}

#[test]
fn a_missing_scenario_is_an_error_and_a_bad_tick_a_usage_error() {
    let (code, _, stderr) = chat(&["--scenario", "no/such.scenario"], "");
    assert_eq!(code, 1);
    assert!(stderr.contains("cannot read the scenario"), "{stderr}");
    let (code, _, stderr) = chat(&["--scenario", S1, "--tick", "0"], "");
    assert_eq!(code, 2);
    assert!(stderr.contains("--tick"), "{stderr}");
}

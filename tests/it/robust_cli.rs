//! The command line under hostile values: simulated times that do not fall
//! on a millisecond or are out of range (`:wait 0.0004`, `--tick 1e300`,
//! `at 0.0004`, `limit 1e308`) end instead of spinning; timeouts out of
//! range are usage errors; spans inside multi-byte characters render; a
//! closed or full stdout ends the program without a panic. Every run has a
//! wall-clock bound, so a hang fails the test instead of stalling it.

use std::path::{Path, PathBuf};

use crate::common::{Run, cindy_bounded as cindy};
use std::process::{Command, Stdio};

const S1: &str = "domains/usar/scenarios/s1.scenario";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// S1 with `edit` applied, written to a scratch directory with absolute
/// paths to its map, KB and domain.
fn s1_variant(name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(root().join(S1)).expect("s1");
    let usar = root().join("domains/usar");
    let text = text
        .replace("map ../maps/", &format!("map {}/maps/", usar.display()))
        .replace("kb ../../../kb", &format!("kb {}/kb", root().display()))
        .replace(
            "domain ../domain.pddl",
            &format!("domain {}/domain.pddl", usar.display()),
        );
    let dir = std::env::temp_dir().join(format!("cindy-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let path = dir.join(format!("{name}.scenario"));
    std::fs::write(&path, edit(&text)).expect("scenario written");
    path
}

fn assert_no_panic(run: &Run, what: &str) {
    assert!(
        !run.stderr.contains("panicked"),
        "{what}: {}\n{}",
        run.stderr,
        run.stdout
    );
}

#[test]
fn chat_times_that_fall_between_milliseconds_end() {
    let cases: &[(&[&str], &str)] = &[
        (&["--scripted"], "\n\n:quit\n"),
        (&[], ":wait 0.0004\n:quit\n"),
        (&[], ":wait 25.0019999\n\n\n:quit\n"),
        (&["--tick", "0.001"], "\n\n:run\n:quit\n"),
        (&["--tick", "1e9"], "\n:run\n:quit\n"),
        (
            &[],
            "Cindy, Commander Z really needs a medical kit. There should be one in the room you are in.\n\
             Yes. He is in the room with the green door.\n\
             It is a white box with a red cross on it.\n\n\n\n\n:state\n:quit\n",
        ),
    ];
    for (flags, input) in cases {
        let mut args = vec!["chat", "--scenario", S1];
        args.extend_from_slice(flags);
        let run = cindy(&args, input);
        assert_eq!(run.code, Some(0), "{flags:?} {input:?}: {}", run.stderr);
        assert_no_panic(&run, input);
        eprintln!("chat {flags:?} {input:?}: {} ms", run.took.as_millis());
    }
    let run = cindy(
        &["chat", "--scenario", S1],
        "Cindy, Commander Z really needs a medical kit. There should be one in the room you are in.\n\
         Yes. He is in the room with the green door.\n\
         It is a white box with a red cross on it.\n\n\n\n\n:state\n:quit\n",
    );
    assert!(run.stdout.contains("cmdrZ has mk1"), "{}", run.stdout);
}

#[test]
fn chat_times_out_of_range_are_refused_with_the_range() {
    let run = cindy(
        &["chat", "--scenario", S1],
        ":wait 1e300\n:wait inf\n:quit\n",
    );
    assert_eq!(run.code, Some(0));
    assert!(
        run.stdout.contains("`:wait 1e300` is too long"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("`:wait inf` is too long"),
        "{}",
        run.stdout
    );
    for tick in ["0.0004", "1e300", "inf", "NaN", "-1"] {
        let flag = format!("--tick={tick}");
        let run = cindy(&["chat", "--scenario", S1, &flag], "");
        assert_eq!(run.code, Some(2), "--tick {tick}");
        assert!(
            run.stderr.contains("from 0.001 to 1000000000"),
            "--tick {tick}: {}",
            run.stderr
        );
    }
}

#[test]
fn a_scenario_turn_between_milliseconds_ends_and_an_out_of_range_limit_is_an_error() {
    let early = s1_variant("early", |t| {
        t.replace(
            "after \"Should I get one for him?\" H: Yes.",
            "at 0.0004 H: Yes.",
        )
    });
    let run = cindy(&["run", &early.display().to_string()], "");
    assert_no_panic(&run, "at 0.0004");
    assert!(run.stdout.contains("outcome after"), "{}", run.stdout);
    eprintln!("run at 0.0004: {} ms", run.took.as_millis());
    let chat = cindy(
        &[
            "chat",
            "--scripted",
            "--scenario",
            &early.display().to_string(),
        ],
        "\n\n:run\n:quit\n",
    );
    assert_eq!(chat.code, Some(0), "{}", chat.stderr);
    for limit in ["1e308", "1e10"] {
        let huge = s1_variant("huge", |t| format!("{t}limit {limit}\n"));
        let run = cindy(&["run", &huge.display().to_string()], "");
        assert_eq!(run.code, Some(1), "{}", run.stdout);
        assert!(
            run.stderr.contains("out of range for a time limit"),
            "{}",
            run.stderr
        );
        assert!(run.stderr.contains("huge.scenario:17:7"), "{}", run.stderr);
    }
    let fine = s1_variant("fine", |t| format!("{t}limit 999999999.9996\n"));
    let run = cindy(&["run", &fine.display().to_string()], "");
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn timeouts_out_of_range_are_usage_errors_not_panics() {
    let d = "domains/usar/domain.pddl";
    let p = "tests/fixtures/planner/usar/deliver.pddl";
    assert!(root().join(d).exists() && root().join(p).exists());
    for value in ["1e308", "1e19", "inf", "NaN", "-1", "0"] {
        for command in ["plan", "execute"] {
            let flag = format!("--timeout={value}");
            let mut args = vec![command, d, p, &flag];
            if command == "execute" {
                args.extend(["--observations", "/dev/null"]);
            }
            let run = cindy(&args, "");
            assert_no_panic(&run, value);
            assert_eq!(
                run.code,
                Some(2),
                "{command} --timeout {value}: {}",
                run.stderr
            );
            assert!(
                run.stderr.contains("from 0.001 to 1000000000"),
                "{command} --timeout {value}: {}",
                run.stderr
            );
        }
    }
    let run = cindy(&["plan", d, p, "--timeout", "1e9"], "");
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn patterns_with_multi_byte_characters_get_a_diagnostic() {
    for (command, pattern, column) in [
        ("query", "→", "1:1"),
        ("why", "commander(X) é", "1:14"),
        ("query", "p(é, →)", "1:6"),
        ("why", "ü(→)", "1:3"),
    ] {
        let run = cindy(&[command, "--kb", "kb", pattern], "");
        assert_no_panic(&run, pattern);
        assert_eq!(run.code, Some(1), "{pattern}: {}", run.stderr);
        assert!(run.stderr.contains("E0420"), "{pattern}: {}", run.stderr);
        assert!(
            run.stderr.contains(&format!("<pattern>:{column}")),
            "{pattern}: {}",
            run.stderr
        );
    }
}

/// Runs `cindy ARGS` with stdout a pipe whose reader is already gone.
fn with_closed_stdout(args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cindy"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the cindy binary runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("cindy ends");
    (
        out.status,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    use std::os::unix::process::ExitStatusExt;
    let d = "domains/usar/domain.pddl";
    let p = "tests/fixtures/planner/usar/deliver.pddl";
    let runs: &[&[&str]] = &[
        &["run", S1],
        &["plan", d, p],
        &["ground", d, p],
        &["query", "--kb", "kb", "word(W, C, M)"],
        &["check", "kb"],
        &["validate", "--help"],
    ];
    for args in runs {
        let (status, stderr) = with_closed_stdout(args);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            status.success() || status.signal() == Some(13),
            "{args:?}: {status:?} {stderr}"
        );
    }
}

#[test]
fn a_full_disk_is_one_error_line_not_a_panic() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    let out = Command::new(env!("CARGO_BIN_EXE_cindy"))
        .args(["run", S1])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .expect("cindy ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains("error: cannot write the output"),
        "{stderr}"
    );
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn the_memory_limit_is_the_process_and_is_reported() {
    let d = "tests/fixtures/planner/validate/either-way.domain.pddl";
    let p = "tests/fixtures/planner/validate/either-way.problem.pddl";
    let run = cindy(&["plan", d, p, "--memory", "1"], "");
    assert_eq!(run.code, Some(1), "{}{}", run.stdout, run.stderr);
    assert!(
        run.stdout
            .contains("; memory limit 1 MB reached after 0 expansions"),
        "{}",
        run.stdout
    );
    let run = cindy(&["plan", d, p, "--memory", "4096"], "");
    assert_eq!(run.code, Some(0), "{}{}", run.stdout, run.stderr);
}

//! `cindy chat --scenario FILE` — talk to the robot live in a scenario's
//! world (its map, faults, seed, KB and domain; its scripted turns only
//! with `--scripted`). Each line is what the human says; the robot hears it
//! between two actions, then simulated time advances by one tick while it
//! acts, and its speech, actions and replans print as they happen. An
//! empty line lets a tick pass; `:help` lists the commands.
//!
//! On a terminal the line editor keeps a history file; otherwise (a pipe,
//! a test) lines are read from stdin as they are, so a script can drive a
//! conversation and its output can be compared.

use super::fs::DiskLoader;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK};
use crate::agent::{RunConfig, Session};
use crate::goals::PlaceView;
use crate::play;
use crate::sim::Simulator;
use crate::source::Sources;
use crate::world::Time;
use std::io::{BufRead, IsTerminal, Write};
use std::path::PathBuf;

/// Arguments of `cindy chat`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario whose world to talk in (see docs/scenarios.md).
    #[arg(long)]
    scenario: PathBuf,
    /// Seconds of simulated time each line lets pass (at least 0.001:
    /// simulated time is in whole milliseconds).
    #[arg(long, default_value = "10", value_parser = super::values::parse_time_step)]
    tick: Time,
    /// Who the human is.
    #[arg(long, default_value = "cmdrX")]
    speaker: String,
    /// Also play the scenario's own `at`/`after` turns.
    #[arg(long)]
    scripted: bool,
    /// Also print every stage: belief changes, problem updates.
    #[arg(long)]
    trace: bool,
    /// The line editor's history file (on a terminal); default
    /// `~/.cindy_history`.
    #[arg(long)]
    history: Option<PathBuf>,
}

const HELP: &str = "\
Type what the human says; the robot answers, then acts while simulated time passes.
  (empty line)   let one tick of simulated time pass
  :wait N        let N seconds pass
  :run           let time pass until the robot has nothing left to do
  :state         where the robot is, who has what, each goal's status
  :as NAME TEXT  say TEXT as someone else (`:as cmdrZ I moved to room1.`)
  :help          this list
  :quit          leave (so does end of input)";

/// What one input line asks for.
#[derive(Debug, PartialEq)]
enum Input {
    Say {
        speaker: Option<String>,
        text: String,
    },
    Wait(Option<Time>),
    Run,
    State,
    Help,
    Quit,
    Bad(String),
}

fn parse_input(line: &str) -> Input {
    let line = line.trim();
    if line.is_empty() {
        return Input::Wait(None);
    }
    let Some(command) = line.strip_prefix(':') else {
        return Input::Say {
            speaker: None,
            text: line.to_string(),
        };
    };
    let (name, rest) = command
        .split_once(char::is_whitespace)
        .map_or((command, ""), |(n, r)| (n, r.trim()));
    match name {
        "help" | "h" | "?" => Input::Help,
        "quit" | "q" | "exit" => Input::Quit,
        "state" | "s" => Input::State,
        "run" => Input::Run,
        "wait" | "w" if rest.is_empty() => Input::Wait(None),
        "wait" | "w" => match rest.parse::<f64>().map(Time::parse_seconds) {
            Ok(Ok(t)) => Input::Wait(Some(t)),
            Ok(Err(e)) if e.seconds > 0.0 => Input::Bad(format!(
                "`:wait {rest}` is too long: simulated time goes up to {} s",
                Time::MAX.0 / 1000
            )),
            _ => Input::Bad(format!(
                "`:wait` takes a number of seconds (`:wait 30`), not `{rest}`"
            )),
        },
        "as" => match rest.split_once(char::is_whitespace) {
            Some((who, text)) if !text.trim().is_empty() => Input::Say {
                speaker: Some(who.to_string()),
                text: text.trim().to_string(),
            },
            _ => Input::Bad("`:as` takes a speaker and what they say (`:as cmdrZ Hello.`)".into()),
        },
        other => Input::Bad(format!("unknown command `:{other}`; `:help` lists them")),
    }
}

/// Where lines come from: the line editor on a terminal, stdin otherwise.
enum Lines {
    Editor(Box<rustyline::DefaultEditor>, Option<PathBuf>),
    Piped(std::io::StdinLock<'static>),
}

impl Lines {
    fn open(history: Option<PathBuf>) -> Lines {
        if std::io::stdin().is_terminal()
            && let Ok(mut editor) = rustyline::DefaultEditor::new()
        {
            let history = history.or_else(|| {
                std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cindy_history"))
            });
            if let Some(path) = &history {
                // A first session has no history yet.
                let _ = editor.load_history(path);
            }
            return Lines::Editor(Box::new(editor), history);
        }
        Lines::Piped(std::io::stdin().lock())
    }

    /// The next line, or `None` at the end of input.
    fn next(&mut self, prompt: &str) -> Option<String> {
        match self {
            Lines::Editor(editor, _) => match editor.readline(prompt) {
                Ok(line) => {
                    if !line.trim().is_empty() {
                        let _ = editor.add_history_entry(line.as_str());
                    }
                    Some(line)
                }
                Err(rustyline::error::ReadlineError::Interrupted) => Some(":quit".into()),
                Err(_) => None,
            },
            Lines::Piped(stdin) => {
                let mut line = String::new();
                match stdin.read_line(&mut line) {
                    Ok(0) | Err(_) => None,
                    Ok(_) => Some(line),
                }
            }
        }
    }

    fn close(self) {
        if let Lines::Editor(mut editor, Some(path)) = self
            && let Err(e) = editor.save_history(&path)
        {
            eprintln!("note: cannot save the history to {}: {e}", path.display());
        }
    }
}

/// Prints the transcript entries after the first `from`; returns the new
/// count.
fn print_new(session: &Session<'_, Simulator>, from: usize) -> usize {
    let entries = &session.transcript().entries;
    let mut out = std::io::stdout().lock();
    for e in entries.iter().skip(from) {
        let _ = write!(out, "{e}");
    }
    let _ = out.flush();
    entries.len()
}

/// At most this many ticks per `:run`, so that a robot that stays busy
/// without reaching the scenario's limit still gives the prompt back.
const MAX_RUN_TICKS: usize = 10_000;

/// Runs `cindy chat`.
pub fn run(args: Args) -> u8 {
    let mut sources = Sources::new();
    let (prepared, diagnostics) = play::prepare(&args.scenario, &DiskLoader, &mut sources);
    if !diagnostics.is_empty() {
        print_diagnostics(&diagnostics, &sources, Format::Human);
    }
    let Some(prepared) = prepared else {
        return EXIT_ERRORS;
    };
    let start = play::robot_start(&prepared.model);
    let types = play::domain_types(&prepared.domain);
    let view = PlaceView {
        map: &start.map,
        here: None,
        words: &prepared.mappings.places,
        types: &types,
    };
    let scenario: &crate::agent::Scenario = &prepared.scenario;
    let mut config = RunConfig {
        trace: args.trace,
        ..RunConfig::default()
    };
    config.exec.plan.limits.memory_probe = Some(super::memory::probe());
    let mut session = play::session(&prepared, &view, &config);
    if args.scripted {
        session.script(&scenario.turns);
    }
    println!(
        "scenario {}: {}\n{} is in {}. Type what {} says; :help lists the commands.\n",
        scenario.name,
        scenario.title,
        start.robot,
        play::outcome(&session, &[]).robot_at,
        args.speaker
    );
    let mut shown = 0;
    let mut lines = Lines::open(args.history.clone());
    while let Some(line) = lines.next(&format!("{:.1} s> ", session.now().seconds())) {
        let now = session.now();
        match parse_input(&line) {
            Input::Quit => break,
            Input::Help => println!("{HELP}"),
            Input::Bad(message) => println!("{message}"),
            Input::State => {
                shown = print_new(&session, shown);
                print!("{}", play::outcome(&session, &[]));
            }
            Input::Say { speaker, text } => {
                let speaker = speaker.as_deref().unwrap_or(&args.speaker);
                session.hear_now(speaker, &text);
                shown = print_new(&session, shown);
                session.advance(now.after(args.tick));
            }
            Input::Wait(time) => session.advance(now.after(time.unwrap_or(args.tick))),
            Input::Run => {
                // Bounded by the scenario's time limit and a number of ticks.
                let mut ticks = 0;
                while session.busy() && session.now() < scenario.limit {
                    if ticks == MAX_RUN_TICKS {
                        println!("(:run stopped after {ticks} ticks; the robot is still busy)");
                        break;
                    }
                    ticks += 1;
                    let now = session.now();
                    session.advance(now.after(args.tick).min(scenario.limit));
                    shown = print_new(&session, shown);
                }
            }
        }
        shown = print_new(&session, shown);
    }
    lines.close();
    EXIT_OK
}

#[cfg(test)]
mod tests {
    use super::{Input, parse_input};
    use crate::world::Time;

    #[test]
    fn commands_and_utterances_are_told_apart() {
        assert_eq!(parse_input("  \n"), Input::Wait(None));
        assert_eq!(
            parse_input(":wait 30"),
            Input::Wait(Some(Time::from_millis(30_000)))
        );
        assert_eq!(parse_input(":wait 0.0004"), Input::Wait(Some(Time(0))));
        assert!(matches!(parse_input(":wait 1e300"), Input::Bad(m) if m.contains("too long")));
        assert!(matches!(parse_input(":wait inf"), Input::Bad(_)));
        assert!(matches!(parse_input(":wait NaN"), Input::Bad(_)));
        assert!(matches!(parse_input(":wait soon"), Input::Bad(_)));
        assert!(matches!(parse_input(":wait -3"), Input::Bad(_)));
        assert_eq!(parse_input(":q"), Input::Quit);
        assert!(matches!(parse_input(":frobnicate"), Input::Bad(m) if m.contains(":help")));
        assert_eq!(
            parse_input(":as cmdrZ I am in room1."),
            Input::Say {
                speaker: Some("cmdrZ".into()),
                text: "I am in room1.".into()
            }
        );
        assert_eq!(
            parse_input("Forget the medkit.\n"),
            Input::Say {
                speaker: None,
                text: "Forget the medkit.".into()
            }
        );
    }
}

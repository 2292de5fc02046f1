//! `cindy run SCENARIO [--format json] [--trace] [--seed N] [--html FILE]`
//! — runs a scenario end to end (dialogue, beliefs, goals, plans, the
//! simulated world) and prints the transcript with times, the executed
//! actions, replans and goal outcomes; `--html` also writes the run as one
//! self-contained page (`crate::report`).

use super::fs::DiskLoader;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK};
use crate::agent::{self, RunConfig, Transcript};
use crate::source::Sources;
use std::path::{Path, PathBuf};

/// Arguments of `cindy run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario file (see docs/scenarios.md).
    scenario: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
    /// Also print every stage: belief changes, problem updates.
    #[arg(long)]
    trace: bool,
    /// Override the scenario's simulator seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Print the real time each stage took (to stderr).
    #[arg(long)]
    timings: bool,
    /// Also write the run as one self-contained HTML page: the map with
    /// everyone's paths, a time slider, what the robot knew, the dialogue,
    /// a Gantt chart of actions and plans, the goal outcomes.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
}

/// Loads and runs a scenario; `Err` carries the exit status after the
/// diagnostics were printed.
pub fn run_scenario(
    path: &Path,
    config: &RunConfig,
    seed: Option<u64>,
    format: Format,
) -> Result<(Transcript, agent::StageTimes), u8> {
    play_scenario(path, config, seed, format).map(|p| (p.transcript, p.times))
}

/// [`run_scenario`] keeping what a report of the run needs.
fn play_scenario(
    path: &Path,
    config: &RunConfig,
    seed: Option<u64>,
    format: Format,
) -> Result<crate::play::Played, u8> {
    let mut sources = Sources::new();
    if let Some(d) = super::check_kinds::scenario_not_utf8(path, &mut sources) {
        print_diagnostics(&[d], &sources, format);
        return Err(EXIT_ERRORS);
    }
    let (prepared, diagnostics) = crate::play::prepare(path, &DiskLoader, &mut sources);
    if !diagnostics.is_empty() {
        print_diagnostics(&diagnostics, &sources, format);
    }
    let Some(mut prepared) = prepared else {
        return Err(EXIT_ERRORS);
    };
    if let Some(seed) = seed {
        prepared.scenario.seed = seed;
    }
    Ok(crate::play::play(prepared, config))
}

/// Writes `report` as a page to `path`; the error is printed.
pub(super) fn write_report(path: &Path, report: &crate::report::Report) -> Result<(), u8> {
    let page = crate::report::html(report).map_err(|e| {
        eprintln!("error: cannot write the report as JSON: {e}");
        EXIT_ERRORS
    })?;
    std::fs::write(path, page).map_err(|e| {
        eprintln!("error: cannot write {}: {e}", path.display());
        super::EXIT_USAGE
    })
}

/// Runs `cindy run`.
pub fn run(args: Args) -> u8 {
    // The report shows belief changes and problem updates, which only a
    // traced run records; the printed transcript keeps to `--trace`.
    let mut config = RunConfig {
        trace: args.trace || args.html.is_some(),
        ..RunConfig::default()
    };
    config.exec.plan.limits.memory_probe = Some(super::memory::probe());
    let played = match play_scenario(&args.scenario, &config, args.seed, args.format) {
        Ok(p) => p,
        Err(code) => return code,
    };
    if let Some(path) = &args.html
        && let Err(code) = write_report(path, &crate::report::from_run(&played))
    {
        return code;
    }
    let times = played.times;
    let transcript = if args.trace {
        played.transcript
    } else {
        played.transcript.without_trace()
    };
    match args.format {
        Format::Human => print!("{transcript}"),
        Format::Json => match serde_json::to_string_pretty(&transcript) {
            Ok(text) => println!("{text}"),
            Err(e) => {
                eprintln!("error: cannot write the transcript as JSON: {e}");
                return EXIT_ERRORS;
            }
        },
    }
    if args.timings {
        eprintln!(
            "real time: dialogue {:.3} ms, goals {:.3} ms, executive {:.3} ms ({} planning rounds)",
            times.dialogue.as_secs_f64() * 1e3,
            times.goals.as_secs_f64() * 1e3,
            times.executive.as_secs_f64() * 1e3,
            times.rounds
        );
    }
    if transcript.outcome.failed_expectations.is_empty() {
        EXIT_OK
    } else {
        EXIT_ERRORS
    }
}

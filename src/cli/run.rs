//! `cindy run SCENARIO [--format json] [--trace] [--seed N]` — runs a
//! scenario end to end (dialogue, beliefs, goals, plans, the simulated
//! world) and prints the transcript with times, the executed actions,
//! replans and goal outcomes.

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
}

/// Loads and runs a scenario; `Err` carries the exit status after the
/// diagnostics were printed.
pub fn run_scenario(
    path: &Path,
    config: &RunConfig,
    seed: Option<u64>,
    format: Format,
) -> Result<(Transcript, agent::StageTimes), u8> {
    let mut sources = Sources::new();
    if let Some(d) = super::check_kinds::scenario_not_utf8(path, &mut sources) {
        print_diagnostics(&[d], &sources, format);
        return Err(EXIT_ERRORS);
    }
    let (prepared, diagnostics) = agent::prepare(path, &DiskLoader, &mut sources);
    if !diagnostics.is_empty() {
        print_diagnostics(&diagnostics, &sources, format);
    }
    let Some(mut prepared) = prepared else {
        return Err(EXIT_ERRORS);
    };
    if let Some(seed) = seed {
        prepared.scenario.seed = seed;
    }
    Ok(agent::run(prepared, config))
}

/// Runs `cindy run`.
pub fn run(args: Args) -> u8 {
    let config = RunConfig {
        trace: args.trace,
        ..RunConfig::default()
    };
    let (transcript, times) = match run_scenario(&args.scenario, &config, args.seed, args.format) {
        Ok(t) => t,
        Err(code) => return code,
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

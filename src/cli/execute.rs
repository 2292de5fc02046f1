//! `cindy execute DOMAIN PROBLEM --observations FILE [--format json]` — run
//! the executive against a scripted observation file (docs/execute.md) and
//! print the timeline of plans, actions, observations and replans, then
//! each goal's status.

use super::ground::read_source;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK};
use crate::executive::observed::{ObservedWorld, parse_script};
use crate::executive::{ExecConfig, Updates, execute_with, validate_round};
use crate::owq::{Grounder, from_task};
use crate::planner::{Limits, PlanConfig};
use crate::source::Sources;
use crate::world::{Atom, Command};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

/// Arguments of `cindy execute`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The domain file.
    domain: PathBuf,
    /// The problem file (may have `:open` blocks).
    problem: PathBuf,
    /// The scripted observation file.
    #[arg(long, value_name = "FILE")]
    observations: PathBuf,
    /// Time limit per planning round, in seconds (0.001 to 1e9).
    #[arg(long, default_value = "10", value_parser = super::values::parse_timeout)]
    timeout: Duration,
    /// At most this many planning rounds.
    #[arg(long, default_value_t = 50)]
    rounds: usize,
    /// Replan cold: do not warm-start each round from the previous plan's
    /// uncommitted suffix.
    #[arg(long)]
    cold: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
    /// Also write the run as one self-contained HTML page: a Gantt chart of
    /// plans and actions, what the executive knew over time, goal outcomes.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: Args) -> u8 {
    let mut sources = Sources::new();
    let ids = (
        read_source(&mut sources, &args.domain),
        read_source(&mut sources, &args.problem),
        read_source(&mut sources, &args.observations),
    );
    let (Ok(d), Ok(p), Ok(o)) = ids else {
        return super::EXIT_USAGE;
    };
    let (task, mut diagnostics) = crate::pddl::load(
        &sources.get(d).text.clone(),
        d,
        &sources.get(p).text.clone(),
        p,
    );
    diagnostics.retain(crate::diag::Diagnostic::is_error);
    let (rules, updates, more) = parse_script(&sources.get(o).text.clone(), o);
    diagnostics.extend(more);
    let lowered = task.as_ref().map(from_task);
    if let Some(Err(errors)) = &lowered {
        diagnostics.extend(errors.iter().cloned());
    }
    let Some(Ok((domain, mut problem))) = lowered.filter(|_| diagnostics.is_empty()) else {
        print_diagnostics(&diagnostics, &sources, format_of(&args));
        return EXIT_ERRORS;
    };
    let durations = durations(&domain, &problem.values);
    let mut world = ObservedWorld::new(rules, durations);
    let mut grounder = Grounder::new(domain);
    let config = ExecConfig {
        plan: PlanConfig {
            limits: Limits {
                time: Some(args.timeout),
                memory_probe: Some(super::memory::probe()),
                ..Limits::default()
            },
            anytime: false,
            ..PlanConfig::default()
        },
        max_rounds: args.rounds,
        warm_start: !args.cold,
    };
    let mut updates = Updates::new(updates);
    let run = execute_with(
        &mut world,
        &mut grounder,
        &mut problem,
        &config,
        &mut updates,
    );
    let invalid: Vec<String> = run
        .rounds
        .iter()
        .enumerate()
        .filter_map(|(k, r)| {
            validate_round(r)
                .err()
                .map(|e| format!("plan {}: {e}", k + 1))
        })
        .collect();
    if let Some(path) = &args.html {
        let title = format!("{} on {}", args.problem.display(), args.domain.display());
        let report = crate::report::from_execution(&title, &run);
        if let Err(code) = super::run::write_report(path, &report) {
            return code;
        }
    }
    match args.format {
        Format::Json => {
            let goals: BTreeMap<String, _> = run
                .goals
                .iter()
                .map(|(id, g)| (format!("g{}", id.0), g))
                .collect();
            let value = serde_json::json!({
                "events": run.events,
                "goals": goals,
                "stop": run.stop,
                "invalid_plans": invalid,
            });
            println!(
                "{}",
                serde_json::to_string_pretty(&value).unwrap_or_default()
            );
        }
        Format::Human => {
            print!("{run}");
            for i in &invalid {
                println!("; invalid {i}");
            }
        }
    }
    if invalid.is_empty() {
        EXIT_OK
    } else {
        EXIT_ERRORS
    }
}

fn format_of(args: &Args) -> Format {
    args.format
}

/// Durations of commands from the domain's actions and the problem's
/// function values (the scripted world takes the time the plan expects).
fn durations(
    domain: &crate::owq::Domain,
    values: &BTreeMap<Atom, f64>,
) -> Box<dyn Fn(&Command) -> f64> {
    let domain = domain.clone();
    let values = values.clone();
    Box::new(move |c: &Command| domain.duration_of(c, &values).unwrap_or(0.0))
}

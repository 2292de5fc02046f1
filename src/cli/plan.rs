//! `cindy plan DOMAIN PROBLEM [--timeout S] [--memory MB] [--nodes N]
//! [--anytime] [--output FILE] [--format json]` — plan and print the plan in
//! the IPC format, followed by a comment line with its value and the search
//! statistics.
//!
//! The files are read and lowered once; a problem with `:open` blocks is
//! planned by the open-world planner ([`crate::owq`]), which honours the
//! same limits and search flags and refuses `--anytime`.

use super::ground::{Loaded, LoadedTask, ground_loaded, load_task};
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::ground::GroundOptions;
use crate::ground::expr::fmt_num;
use crate::owq::{Grounder, from_task};
use crate::planner::{self, FoundPlan, Limits, PlanConfig, PlanOutcome, plan::fmt_time};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `cindy plan`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// Time limit in seconds (wall clock, including grounding), 0.001 to
    /// 1e9.
    #[arg(long, default_value = "60", value_parser = super::values::parse_timeout)]
    timeout: Duration,
    /// Memory limit of the process (its resident set), in MB: the search
    /// stops when it is reached.
    #[arg(long, default_value_t = 4096)]
    memory: usize,
    /// Limit on expanded search nodes.
    #[arg(long)]
    nodes: Option<u64>,
    /// Keep improving the plan until the time limit, printing each
    /// improvement (not for problems with `:open` blocks, whose plan is
    /// the first sensing round's).
    #[arg(long)]
    anytime: bool,
    /// Without --anytime: do not follow the first plan with a short
    /// search for a shorter one (by default up to four times as many
    /// expansions again as the first plan took, plus 150, at most 3,000, and for no longer
    /// than the first plan took, plus 30 ms).
    /// A problem with `:open` blocks is never polished: its plan ends at
    /// the first sensing action.
    #[arg(long)]
    no_polish: bool,
    /// Evaluate successors eagerly (when generated) instead of lazily.
    #[arg(long)]
    eager: bool,
    /// Break ties between equally long relaxed plans by insertion order
    /// only, instead of by the temporal makespan estimate.
    #[arg(long)]
    length_only: bool,
    /// Also write the best plan (IPC format only) to this file.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Also write the best plan as one self-contained HTML page: a Gantt
    /// chart with one lane per concurrently running action and the makespan.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// The comment line after a plan: value, search statistics, time.
fn summary(found: &FoundPlan, outcome_stats: &planner::SearchStats) -> String {
    let v = &found.value;
    let metric = v
        .metric
        .map(|m| format!(", metric {}", fmt_num(m)))
        .unwrap_or_default();
    format!(
        "; makespan {}, cost {}, net benefit {}{metric}; {} expanded, {} generated, {} evaluated, \
         {} dead ends, {} searches; found after {:.3} s",
        fmt_time(v.makespan),
        fmt_num(v.cost),
        fmt_num(v.net_benefit),
        outcome_stats.expanded,
        outcome_stats.generated,
        outcome_stats.evaluated,
        outcome_stats.dead_ends,
        outcome_stats.searches,
        found.seconds
    )
}

fn print_human_end(outcome: &PlanOutcome, memory_mb: usize) {
    for s in &outcome.skipped {
        println!(
            "; soft goal {} [{}] skipped: {}",
            s.name,
            fmt_num(s.reward),
            s.reason
        );
    }
    for r in &outcome.unsolvable_reasons {
        println!("; unsolvable: {r}");
    }
    if let Some(l) = &outcome.landmarks {
        println!(
            "; landmarks: {} ({} disjunctive), {} orderings, generated in {:.3} s{}",
            l.landmarks,
            l.disjunctive,
            l.orderings,
            l.seconds,
            if l.truncated { ", budget reached" } else { "" }
        );
    }
    if outcome.stop == planner::StopReason::MemoryLimit {
        println!(
            "; memory limit {memory_mb} MB reached after {} expansions",
            outcome.stats.expanded
        );
    }
    match &outcome.best {
        Some(_) => println!(
            "; stopped: {} after {:.3} s ({} plan(s) found)",
            outcome.stop,
            outcome.seconds,
            outcome.improvements.len()
        ),
        None => println!(
            "; no plan found: {} after {:.3} s; {} expanded, {} evaluated",
            outcome.stop, outcome.seconds, outcome.stats.expanded, outcome.stats.evaluated
        ),
    }
}

/// Runs `cindy plan`.
pub fn run(args: Args) -> u8 {
    let started = Instant::now();
    let loaded = match load_task(&args.domain, &args.problem, args.format) {
        Ok(l) => l,
        Err(code) => return code,
    };
    if !loaded.task.open.is_empty() {
        return plan_open_world(&args, loaded, started);
    }
    let loaded = match ground_loaded(loaded, args.format, &GroundOptions::default()) {
        Ok(l) => l,
        Err(code) => return code,
    };
    warn_unenforced_constraints(&loaded, args.format);
    let config = PlanConfig {
        anytime: args.anytime,
        polish: !args.no_polish,
        ..search_config(&args, started)
    };
    let human = args.format == Format::Human;
    let mut count = 0usize;
    let mut stats_so_far = planner::SearchStats::default();
    let outcome = planner::plan_with(&loaded.task, &config, &mut |found| {
        count += 1;
        if human && args.anytime {
            print!("{}", found.plan);
            stats_so_far.searches = count as u64;
            println!(
                "; plan {count}: makespan {}, net benefit {}, found after {:.3} s",
                fmt_time(found.value.makespan),
                fmt_num(found.value.net_benefit),
                found.seconds
            );
        }
    });
    if let Err(code) =
        write_output(&args, outcome.best.as_ref()).and_then(|()| write_html(&args, &outcome))
    {
        return code;
    }
    match args.format {
        Format::Human => {
            if let Some(best) = &outcome.best {
                if args.anytime {
                    println!("; best plan:");
                }
                print!("{}", best.plan);
                println!("{}", summary(best, &outcome.stats));
            }
            print_human_end(&outcome, args.memory);
        }
        Format::Json => {
            let json = serde_json::json!({
                "outcome": outcome,
                "grounding": loaded.stats,
            });
            println!(
                "{}",
                serde_json::to_string_pretty(&json).unwrap_or_else(|_| "{}".into())
            );
        }
    }
    let _ = &loaded.sources;
    if outcome.best.is_some() {
        EXIT_OK
    } else {
        EXIT_ERRORS
    }
}

/// The limits and search flags of `args`, with the time left of the
/// timeout since `started`; neither anytime nor polishing.
fn search_config(args: &Args, started: Instant) -> PlanConfig {
    PlanConfig {
        limits: Limits {
            time: Some(args.timeout.saturating_sub(started.elapsed())),
            memory_bytes: Some(args.memory.saturating_mul(1 << 20)),
            memory_probe: Some(super::memory::probe()),
            nodes: args.nodes,
        },
        anytime: false,
        polish: false,
        evaluation: if args.eager {
            planner::search::Evaluation::Eager
        } else {
            planner::search::Evaluation::Lazy
        },
        guidance: if args.length_only {
            planner::search::Guidance::Length
        } else {
            planner::search::Guidance::Makespan
        },
    }
}

/// Writes the best plan to `--output`, if asked; `Err` carries the exit
/// status.
fn write_output(args: &Args, best: Option<&FoundPlan>) -> Result<(), u8> {
    if let (Some(path), Some(best)) = (&args.output, best)
        && let Err(e) = std::fs::write(path, best.plan.to_string())
    {
        eprintln!("error: cannot write {}: {e}", path.display());
        return Err(EXIT_USAGE);
    }
    Ok(())
}

/// Writes the best plan as an HTML page to `--html`, if asked (or says
/// that no plan was found); `Err` carries the exit status.
fn write_html(args: &Args, outcome: &PlanOutcome) -> Result<(), u8> {
    let Some(path) = &args.html else {
        return Ok(());
    };
    let Some(best) = &outcome.best else {
        eprintln!(
            "note: no plan was found, so {} was not written",
            path.display()
        );
        return Ok(());
    };
    let title = format!("{} on {}", args.problem.display(), args.domain.display());
    let stop = outcome.stop.to_string();
    let report = crate::report::from_plan(&title, best, &outcome.skipped, &stop);
    super::run::write_report(path, &report)
}

/// `cindy plan` on a problem with `:open` blocks: compiles the OWQGs into
/// runtime objects, plans under the same limits and search flags, and
/// prints the plan with the point where execution stops for sensing.
fn plan_open_world(args: &Args, loaded: LoadedTask, started: Instant) -> u8 {
    if args.anytime {
        eprintln!(
            "error: --anytime: {} has `:open` blocks, whose plan is only good up to the first \
             sensing action and is not improved; plan it without --anytime \
             (`cindy execute` replans after each sensing)",
            args.problem.display()
        );
        return EXIT_USAGE;
    }
    let LoadedTask {
        sources,
        task,
        errors,
    } = loaded;
    if !errors.is_empty() && args.format == Format::Human {
        print_diagnostics(&errors, &sources, args.format);
    }
    let (domain, problem) = match from_task(&task) {
        Ok(x) => x,
        Err(errors) => {
            print_diagnostics(&errors, &sources, args.format);
            return EXIT_ERRORS;
        }
    };
    let config = search_config(args, started);
    let mut grounder = Grounder::new(domain);
    let round = crate::owq::replan(&mut grounder, &problem, &config);
    if let Err(code) = write_output(args, round.outcome.best.as_ref())
        .and_then(|()| write_html(args, &round.outcome))
    {
        return code;
    }
    match args.format {
        Format::Json => {
            let value = serde_json::json!({
                "outcome": round.outcome,
                "prefix": round.cut.prefix,
                "sensing": round.cut.sensing.as_ref().map(|s| s.name.clone()),
                "runtime_objects": problem.instances.values().map(|i| i.runtime.clone()).collect::<Vec<_>>(),
            });
            println!(
                "{}",
                serde_json::to_string_pretty(&value).unwrap_or_default()
            );
        }
        Format::Human => print_open_world(&round, &problem),
    }
    if round.outcome.best.is_some() {
        EXIT_OK
    } else {
        EXIT_ERRORS
    }
}

/// The human output of an open-world round: the runtime objects, the plan
/// and its value, where execution stops to sense, the skipped soft goals.
fn print_open_world(round: &crate::owq::Replan, problem: &crate::owq::OpenProblem) {
    for i in problem.instances.values() {
        println!("; runtime object {} (system generated)", i.runtime);
    }
    if let Some(best) = &round.outcome.best {
        print!("{}", best.plan);
        println!(
            "; makespan {}, net benefit {}",
            fmt_time(best.value.makespan),
            fmt_num(best.value.net_benefit)
        );
    }
    if let Some(s) = &round.cut.sensing {
        println!(
            "; execute up to and including {s}: {} step(s), then replan on what it senses",
            round.cut.prefix.steps.len()
        );
    }
    for s in &round.outcome.skipped {
        println!("; soft goal {} skipped: {}", s.name, s.reason);
    }
}

/// The search does not enforce hard `:constraints` (its plans are validated
/// against them): say so on stderr before planning, in human output only, so
/// that JSON on stdout stays one document.
fn warn_unenforced_constraints(loaded: &Loaded, format: Format) {
    if format != Format::Human {
        return;
    }
    if let Some(warning) = crate::ground::constraints::unenforced_constraints(&loaded.task) {
        print_diagnostics(&[warning], &loaded.sources, format);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    fn config_of(flags: &[&str]) -> PlanConfig {
        let argv = ["plan", "d.pddl", "p.pddl"].iter().chain(flags);
        let cli = Cli::try_parse_from(argv).expect("flags parse");
        search_config(&cli.args, Instant::now())
    }

    /// Both branches plan with `search_config`: every limit and search flag
    /// reaches the planner's configuration.
    #[test]
    fn every_search_flag_reaches_the_configuration() {
        let default = config_of(&[]);
        assert_eq!(default.evaluation, planner::search::Evaluation::Lazy);
        assert_eq!(default.guidance, planner::search::Guidance::Makespan);
        assert_eq!(default.limits.nodes, None);
        let config = config_of(&[
            "--eager",
            "--length-only",
            "--nodes",
            "7",
            "--memory",
            "3",
            "--timeout",
            "5",
        ]);
        assert_eq!(config.evaluation, planner::search::Evaluation::Eager);
        assert_eq!(config.guidance, planner::search::Guidance::Length);
        assert_eq!(config.limits.nodes, Some(7));
        assert_eq!(config.limits.memory_bytes, Some(3 << 20));
        assert!(
            config
                .limits
                .time
                .is_some_and(|t| t <= Duration::from_secs(5))
        );
        assert!(!config.anytime && !config.polish);
    }
}

//! `cindy plan DOMAIN PROBLEM [--timeout S] [--memory MB] [--nodes N]
//! [--anytime] [--output FILE] [--format json]` — plan and print the plan in
//! the IPC format, followed by a comment line with its value and the search
//! statistics.

use super::ground::Loaded;
use super::ground::load_and_ground;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::ground::expr::fmt_num;
use crate::planner::{self, FoundPlan, Limits, PlanConfig, PlanOutcome, plan::fmt_time};
use std::path::PathBuf;
use std::time::Duration;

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
    /// improvement.
    #[arg(long)]
    anytime: bool,
    /// Without --anytime: do not follow the first plan with a short
    /// search for a shorter one (by default up to four times as many
    /// expansions again as the first plan took, plus 150, at most 3,000, and no longer than the
    /// first plan took, at least 0.5 s).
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
    if let Some(code) = super::execute::plan_open_world(
        &args.domain,
        &args.problem,
        args.format,
        args.timeout,
        args.html.as_deref(),
    ) {
        return code;
    }
    let started = std::time::Instant::now();
    let loaded = match load_and_ground(&args.domain, &args.problem, args.format) {
        Ok(l) => l,
        Err(code) => return code,
    };
    warn_unenforced_constraints(&loaded, args.format);
    let left = args.timeout.saturating_sub(started.elapsed());
    let config = PlanConfig {
        limits: Limits {
            time: Some(left),
            memory_bytes: Some(args.memory.saturating_mul(1 << 20)),
            memory_probe: Some(super::memory::probe()),
            nodes: args.nodes,
        },
        anytime: args.anytime,
        polish: !args.no_polish,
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
    if let (Some(path), Some(best)) = (&args.output, &outcome.best)
        && let Err(e) = std::fs::write(path, best.plan.to_string())
    {
        eprintln!("error: cannot write {}: {e}", path.display());
        return EXIT_USAGE;
    }
    if let (Some(path), None) = (&args.html, &outcome.best) {
        eprintln!(
            "note: no plan was found, so {} was not written",
            path.display()
        );
    }
    if let (Some(path), Some(best)) = (&args.html, &outcome.best) {
        let title = format!("{} on {}", args.problem.display(), args.domain.display());
        let stop = outcome.stop.to_string();
        let report = crate::report::from_plan(&title, best, &outcome.skipped, &stop);
        if let Err(code) = super::run::write_report(path, &report) {
            return code;
        }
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

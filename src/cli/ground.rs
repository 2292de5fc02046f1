//! `cindy ground DOMAIN PROBLEM [--stats] [--format json]` — ground a task by
//! relaxed reachability and print the ground task.
//!
//! Also holds the loading pipeline the planning commands share:
//! files → [`crate::pddl::load`] → [`crate::ground::ground`].

use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::Diagnostic;
use crate::ground::{GroundOptions, GroundStats, GroundTask, ground};
use crate::source::{SourceId, Sources};
use std::path::{Path, PathBuf};

/// Arguments of `cindy ground`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// Also print counts and phase times.
    #[arg(long)]
    stats: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// A loaded and grounded task, with its sources.
pub struct Loaded {
    /// The texts read (for rendering diagnostics).
    pub sources: Sources,
    /// The ground task.
    pub task: GroundTask,
    /// Grounding statistics.
    pub stats: GroundStats,
}

/// Reads a file into `sources`, or prints why it cannot.
pub fn read_source(sources: &mut Sources, path: &Path) -> Result<SourceId, u8> {
    use super::check::kb_io::{ReadFailure, read_positioned};
    match read_positioned(path, sources) {
        Ok(id) => Ok(id),
        Err(ReadFailure::NotUtf8(d)) => {
            print_diagnostics(&[d], sources, Format::Human);
            Err(super::EXIT_ERRORS)
        }
        Err(ReadFailure::Io(e)) => {
            let why = match e {
                crate::source::LoadError::NotFound => "no such file".to_string(),
                crate::source::LoadError::IsDirectory => "it is a directory".to_string(),
                crate::source::LoadError::NotUtf8 { offset } => {
                    format!("not UTF-8 text (bad byte at offset {offset})")
                }
                crate::source::LoadError::Io(m) => m,
            };
            eprintln!("error: cannot read {}: {why}", path.display());
            Err(EXIT_USAGE)
        }
    }
}

/// Loads, checks and grounds DOMAIN and PROBLEM, printing diagnostics.
/// `Err` carries the exit status.
pub fn load_and_ground(domain: &Path, problem: &Path, format: Format) -> Result<Loaded, u8> {
    load_and_ground_with(domain, problem, format, &GroundOptions::default())
}

/// [`load_and_ground`] with the grounder's `options`.
pub fn load_and_ground_with(
    domain: &Path,
    problem: &Path,
    format: Format,
    options: &GroundOptions,
) -> Result<Loaded, u8> {
    ground_loaded(load_task(domain, problem, format)?, format, options)
}

/// A lowered (not yet ground) task, with its sources and the front end's
/// errors that did not stop lowering.
pub struct LoadedTask {
    /// The texts read (for rendering diagnostics).
    pub sources: Sources,
    /// The typed task.
    pub task: crate::pddl::Task,
    /// The front end's errors; its warnings are `cindy check`'s business.
    pub errors: Vec<Diagnostic>,
}

/// Reads and lowers DOMAIN and PROBLEM once, printing the diagnostics when
/// they do not lower. `Err` carries the exit status.
pub fn load_task(domain: &Path, problem: &Path, format: Format) -> Result<LoadedTask, u8> {
    let mut sources = Sources::new();
    let d = read_source(&mut sources, domain)?;
    let p = read_source(&mut sources, problem)?;
    let (task, mut diagnostics) = crate::pddl::load(
        &sources.get(d).text.clone(),
        d,
        &sources.get(p).text.clone(),
        p,
    );
    let Some(task) = task else {
        print_diagnostics(&diagnostics, &sources, format);
        return Err(EXIT_ERRORS);
    };
    diagnostics.retain(Diagnostic::is_error);
    Ok(LoadedTask {
        sources,
        task,
        errors: diagnostics,
    })
}

/// Grounds a loaded task with the grounder's `options`, printing the
/// front end's errors and the grounder's warnings (human output) or the
/// refusal.
pub fn ground_loaded(
    loaded: LoadedTask,
    format: Format,
    options: &GroundOptions,
) -> Result<Loaded, u8> {
    let LoadedTask {
        sources,
        task,
        errors: mut diagnostics,
    } = loaded;
    match ground(&task, options) {
        Ok((ground_task, stats, warnings)) => {
            diagnostics.extend(warnings);
            if !diagnostics.is_empty() && format == Format::Human {
                print_diagnostics(&diagnostics, &sources, format);
            }
            Ok(Loaded {
                sources,
                task: ground_task,
                stats,
            })
        }
        Err(e) => {
            diagnostics.push(e);
            print_diagnostics(&diagnostics, &sources, format);
            Err(EXIT_ERRORS)
        }
    }
}

/// The statistics as `; `-comment lines.
pub fn stats_text(s: &GroundStats) -> String {
    let mut out = format!(
        "; schemas {}, ground actions {} (of {} instantiated), facts {}, fluents {}, reachable atoms {}, fixpoint rounds {}\n",
        s.schemas, s.actions, s.instantiated, s.facts, s.fluents, s.reachable_atoms, s.rounds
    );
    out.push_str(&format!(
        "; static predicates compiled away: {}\n",
        if s.static_predicates.is_empty() {
            "none".to_string()
        } else {
            s.static_predicates.join(" ")
        }
    ));
    if !s.static_functions.is_empty() {
        out.push_str(&format!(
            "; static functions compiled away: {}\n",
            s.static_functions.join(" ")
        ));
    }
    if s.mutex_skipped {
        out.push_str("; mutexes: skipped (more facts than the analysis limit)\n");
    } else {
        out.push_str(&format!(
            "; mutexes: {} pairs, {} unreachable facts, {} actions pruned\n",
            s.mutex_pairs, s.unreachable_facts, s.mutex_pruned
        ));
    }
    let phases: Vec<String> = s
        .phases
        .iter()
        .map(|(n, t)| format!("{n} {t:.6} s"))
        .collect();
    out.push_str(&format!("; phases: {}\n", phases.join(", ")));
    out
}

/// Runs `cindy ground`.
pub fn run(args: Args) -> u8 {
    let loaded = match load_and_ground(&args.domain, &args.problem, args.format) {
        Ok(l) => l,
        Err(code) => return code,
    };
    match args.format {
        Format::Human => {
            print!("{}", loaded.task);
            if args.stats {
                print!("{}", stats_text(&loaded.stats));
            }
        }
        Format::Json => {
            let mut json = loaded.task.to_json();
            if args.stats
                && let Some(obj) = json.as_object_mut()
            {
                obj.insert(
                    "stats".into(),
                    serde_json::to_value(&loaded.stats).unwrap_or_default(),
                );
            }
            println!(
                "{}",
                serde_json::to_string_pretty(&json).unwrap_or_else(|_| "{}".into())
            );
        }
    }
    EXIT_OK
}

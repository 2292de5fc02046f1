//! `cindy sim MAP [--plan PLAN]` — load a map, show its topology, run a plan
//! open-loop in the simulator, print the trace and renderings.

use super::fs::DiskLoader;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::Diagnostic;
use crate::sim::describe;
use crate::sim::export::{self, Knowledge};
use crate::sim::{SimConfig, Simulator, map, model, render, run, trace};
use crate::source::{FileLoader, Sources};
use crate::syntax::plan::parse_plan;
use crate::world::{Time, World};
use std::path::{Path, PathBuf};

/// Arguments of `cindy sim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The map file (see docs/map-format.md).
    map: PathBuf,
    /// An IPC-format plan to run open-loop.
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Render the grid every T seconds of simulated time (and at start and end).
    /// At least 0.001: simulated time is in whole milliseconds.
    #[arg(long, value_name = "T", value_parser = super::values::parse_time_step)]
    render_every: Option<Time>,
    /// Seed of the failure-probability generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The PDDL domain whose actions the simulator runs (default: the map's
    /// `domain` line, relative to the map).
    #[arg(long, value_name = "FILE")]
    domain: Option<PathBuf>,
    /// A side file of `fault …` lines added to the map's faults.
    #[arg(long, value_name = "FILE")]
    faults: Option<PathBuf>,
    /// Print the topology, the PDDL facts the robot starts with and the
    /// places the dialogue can refer to.
    #[arg(long)]
    topology: bool,
    /// A location or human the robot does not know at the start, or
    /// `endroom` (added to the map's `unknown` lines; for --topology).
    #[arg(long, value_name = "NAME")]
    unknown: Vec<String>,
    /// Write an HTML page with an SVG frame per rendered moment.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Output format: human text, or JSON lines (trace events and frames).
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

fn load(path: &Path, sources: &mut Sources) -> Result<crate::source::SourceId, u8> {
    match DiskLoader.load(path) {
        Ok(text) => Ok(sources.add(path.display().to_string(), text)),
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            Err(EXIT_USAGE)
        }
    }
}

/// Runs the command and returns the exit status.
pub fn run(args: Args) -> u8 {
    match run_inner(&args) {
        Ok(status) | Err(status) => status,
    }
}

fn run_inner(args: &Args) -> Result<u8, u8> {
    let mut sources = Sources::new();
    let map_id = load(&args.map, &mut sources)?;
    let (model, mut diagnostics) = model::load_map(&sources.get(map_id).text.clone(), map_id);
    let mut model = model;
    if let (Some(path), Some(m)) = (&args.faults, model.as_mut()) {
        let id = load(path, &mut sources)?;
        let (faults, mut more) = map::parse_faults(&sources.get(id).text.clone(), id);
        if !more.iter().any(Diagnostic::is_error) {
            model::add_faults(m, &faults, &mut more);
        }
        diagnostics.extend(more);
    }
    let domain = match model.as_ref() {
        Some(m) => {
            let path = args.domain.clone().or_else(|| {
                m.domain
                    .as_ref()
                    .map(|d| args.map.parent().unwrap_or(Path::new("")).join(d))
            });
            let Some(path) = path else {
                eprintln!(
                    "error: {} names no domain: add a line `domain FILE` to the map or pass --domain FILE",
                    args.map.display()
                );
                return Err(EXIT_USAGE);
            };
            let id = load(&path, &mut sources)?;
            let (task, more) = crate::pddl::load_domain(&sources.get(id).text.clone(), id);
            diagnostics.extend(more.into_iter().filter(Diagnostic::is_error));
            if let Some(t) = &task {
                diagnostics.extend(crate::sim::domain_check::check(m, t));
            }
            task
        }
        None => None,
    };
    let plan = match &args.plan {
        Some(path) => {
            let id = load(path, &mut sources)?;
            let (plan, more) = parse_plan(&sources.get(id).text.clone(), id);
            diagnostics.extend(more);
            Some(plan)
        }
        None => None,
    };
    if let (Some(m), Some(d), Some(p)) = (model.as_ref(), domain.as_ref(), plan.as_ref()) {
        diagnostics.extend(run::check_plan(m, d, p));
    }
    crate::diag::sort(&mut diagnostics);
    let failed = diagnostics.iter().any(Diagnostic::is_error);
    if !diagnostics.is_empty() {
        match args.format {
            // One JSON line, so stdout stays JSON lines.
            Format::Json => out(&serde_json::json!({
                "event": "diagnostics",
                "diagnostics": crate::diag::to_json(&super::output::capped(&diagnostics, &sources), &sources),
            })
            .to_string()),
            Format::Human => print_diagnostics(&diagnostics, &sources, args.format),
        }
    }
    let (Some(model), Some(domain)) = (model.filter(|_| !failed), domain) else {
        return Err(EXIT_ERRORS);
    };
    if args.topology && args.format == Format::Human {
        out(&model.topology.to_string());
        let mut knowledge = Knowledge::of_map(&model);
        knowledge.unknown.extend(args.unknown.iter().cloned());
        out(&export::export(&model, &knowledge).to_string());
        out(&references(&model, &knowledge));
    }
    let mut sim = Simulator::new(model, &domain, SimConfig { seed: args.seed });
    let Some(plan) = plan else {
        print_frame(
            &sim,
            &run::Frame {
                time: sim.now(),
                state: sim.state().clone(),
            },
            args.format,
        );
        return Ok(EXIT_OK);
    };
    let every = args.render_every;
    let report = run::run_plan(&mut sim, &plan, every);
    print_run(&sim, &report, args.format);
    if let Some(path) = &args.html {
        let frames: Vec<String> = report
            .frames
            .iter()
            .map(|f| render::svg(sim.model(), &f.state))
            .collect();
        let page = render::html(&sim.model().topology.name, &frames);
        if let Err(e) = std::fs::write(path, page) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return Err(EXIT_USAGE);
        }
    }
    Ok(EXIT_OK)
}

/// Writes to stdout, ignoring a closed pipe (`cindy sim … | head`).
fn out(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout().lock(), "{text}");
}

fn print_frame(sim: &Simulator, frame: &run::Frame, format: Format) {
    let ascii = render::ascii(sim.model(), &frame.state);
    match format {
        Format::Human => out(&ascii),
        Format::Json => out(
            &serde_json::json!({"time": frame.time.seconds(), "event": "render", "ascii": ascii})
                .to_string(),
        ),
    }
}

/// Prints trace events and frames merged in time order (frames first at
/// equal times).
fn print_run(sim: &Simulator, report: &run::RunReport, format: Format) {
    let events = sim.trace();
    let mut e = 0;
    for frame in &report.frames {
        while e < events.len() && Time::from_seconds(events[e].time) < frame.time {
            print_event(&events[e], format);
            e += 1;
        }
        print_frame(sim, frame, format);
    }
    for event in &events[e..] {
        print_event(event, format);
    }
    if format == Format::Human {
        out(&format!(
            "{} step(s), {} failed or rejected, finished at t={}",
            report.steps.len(),
            report.failures,
            sim.state().now
        ));
    }
}

fn print_event(event: &trace::TraceEvent, format: Format) {
    match format {
        Format::Human => out(&event.to_string()),
        Format::Json => out(&event.to_json_line()),
    }
}

/// What each location can be called from the robot's start.
fn references(model: &crate::sim::MapModel, knowledge: &Knowledge) -> String {
    let mut text = String::from("references from the robot's start:\n");
    for (l, loc) in model.topology.locations.iter().enumerate() {
        let names: Vec<String> = describe::describe(model, model.robot_start, knowledge, l)
            .iter()
            .map(ToString::to_string)
            .collect();
        if !names.is_empty() {
            text.push_str(&format!("  {}: {}\n", loc.name, names.join("; ")));
        }
    }
    text
}

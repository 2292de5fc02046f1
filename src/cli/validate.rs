//! `cindy validate DOMAIN PROBLEM PLAN [--tolerance T] [--strict] [--format json]`
//! — check a plan with PDDL 2.1 semantics, reading close happenings as VAL
//! does (or strictly, ε-separated); exit 0 when it is valid.

use super::ground::{load_and_ground_with, read_source};
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK};
use crate::diag::Diagnostic;
use crate::ground::expr::fmt_num;
use crate::planner::validate::{DEFAULT_TOLERANCE, ValidateOptions, validate_with};
use crate::planner::{PlanStep, plan::fmt_time};
use std::path::PathBuf;

/// Diagnostic code of an invalid plan.
pub const E_INVALID_PLAN: &str = "E0920";
/// Diagnostic code of a plan step naming a runtime object (`medkit!1`).
pub const E_RUNTIME_OBJECT: &str = "E0921";

/// Arguments of `cindy validate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// The plan file (IPC format).
    plan: PathBuf,
    /// Tolerance: durations may miss their constraint by this much; as in
    /// VAL's `-t`, happenings within a tenth of it are simultaneous (with
    /// `--strict`: interfering happenings must be at least this far apart).
    #[arg(long, default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance)]
    tolerance: f64,
    /// Strict PDDL 2.1 reading: interfering happenings at different times
    /// must be at least the tolerance (ε) apart, as the planner's own plans
    /// are; without it, close happenings are read as VAL reads them.
    #[arg(long)]
    strict: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// A tolerance must be a positive finite number of seconds.
fn parse_tolerance(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        _ => Err(format!(
            "expected a positive number of seconds, e.g. 0.001 (got `{s}`)"
        )),
    }
}

/// Classical planners print bare steps, `(a x)` one per line; give each the
/// time of its position (`i.000: (a x)`) so the IPC plan parser reads them
/// as a sequence. Timed plans are returned unchanged. (Columns of
/// diagnostics on such lines shift by the inserted prefix.)
fn timed_sequence(text: &str) -> String {
    let bare = |l: &str| l.trim_start().starts_with('(');
    if !text.lines().any(bare) || text.lines().any(|l| l.contains(": (")) {
        return text.to_string();
    }
    let mut step = 0;
    let mut out = String::with_capacity(text.len() + 16 * text.lines().count());
    for line in text.lines() {
        if bare(line) {
            out.push_str(&format!("{step}.000: {}\n", line.trim_start()));
            step += 1;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Runs `cindy validate`.
pub fn run(args: Args) -> u8 {
    // The full task: a valid plan may use actions no goal needs.
    let options = crate::ground::GroundOptions {
        keep_all_actions: true,
        ..Default::default()
    };
    let mut loaded = match load_and_ground_with(&args.domain, &args.problem, args.format, &options)
    {
        Ok(l) => l,
        Err(code) => return code,
    };
    let plan_id = match read_source(&mut loaded.sources, &args.plan) {
        Ok(id) => id,
        Err(code) => return code,
    };
    let text = timed_sequence(&loaded.sources.get(plan_id).text);
    let (plan, diagnostics) = crate::syntax::plan::parse_plan(&text, plan_id);
    if diagnostics.iter().any(Diagnostic::is_error) {
        print_diagnostics(&diagnostics, &loaded.sources, args.format);
        return EXIT_ERRORS;
    }
    let steps: Vec<PlanStep> = plan
        .steps
        .iter()
        .map(|s| {
            let mut name = s.name.text.clone();
            for a in &s.args {
                name.push(' ');
                name.push_str(&a.text);
            }
            PlanStep {
                time: s.start,
                name,
                duration: s.duration,
                action: None,
            }
        })
        .collect();
    let options = if args.strict {
        ValidateOptions::strict(args.tolerance)
    } else {
        ValidateOptions {
            tolerance: args.tolerance,
            ..ValidateOptions::default()
        }
    };
    match validate_with(&loaded.task, &steps, &options) {
        Ok(v) => {
            match args.format {
                Format::Human => {
                    let metric = v
                        .metric
                        .map(|m| format!(", metric {}", fmt_num(m)))
                        .unwrap_or_default();
                    println!(
                        "valid: {} steps, makespan {}, cost {}, net benefit {}{metric}",
                        steps.len(),
                        fmt_time(v.makespan),
                        fmt_num(v.cost),
                        fmt_num(v.net_benefit)
                    );
                    if !v.violated.is_empty() {
                        println!("soft goals not reached: {}", v.violated.join(" "));
                    }
                }
                Format::Json => println!(
                    "{}",
                    serde_json::to_string_pretty(&serde_json::json!({"valid": true, "value": v}))
                        .unwrap_or_default()
                ),
            }
            EXIT_OK
        }
        Err(invalid) => {
            if let Some(d) = runtime_object(&invalid, &plan) {
                print_diagnostics(&[d], &loaded.sources, args.format);
                return EXIT_ERRORS;
            }
            let mut d =
                Diagnostic::error(E_INVALID_PLAN, format!("the plan is invalid: {invalid}"));
            d = match invalid.step.and_then(|i| plan.steps.get(i)) {
                Some(step) => d.with_primary(step.span, invalid.reason.clone()),
                None => d.with_help(
                    "a plan must reach every hard goal; add the missing actions".to_string(),
                ),
            };
            match args.format {
                Format::Human => print_diagnostics(&[d], &loaded.sources, args.format),
                Format::Json => println!(
                    "{}",
                    serde_json::to_string_pretty(
                        &serde_json::json!({"valid": false, "failure": invalid})
                    )
                    .unwrap_or_default()
                ),
            }
            EXIT_ERRORS
        }
    }
}

/// The diagnostic for a step the task has no action for because it names a
/// runtime object (`medkit!1`): the planner's stand-in for an object an
/// open-world goal is still looking for, which no closed-world task has.
fn runtime_object(
    invalid: &crate::planner::Invalid,
    plan: &crate::syntax::plan::Plan,
) -> Option<Diagnostic> {
    let step = plan.steps.get(invalid.step?)?;
    let arg = step.args.iter().find(|a| a.text.contains('!'))?;
    Some(
        Diagnostic::error(
            E_RUNTIME_OBJECT,
            format!(
                "`{}` is a runtime object of an open-world goal, which a closed-world validator \
                 cannot check",
                arg.text
            ),
        )
        .with_primary(arg.span, "a runtime object, not an object of the problem")
        .with_note(
            "the planner names an object an open-world goal is still looking for (an `:open` \
             block) with a runtime object; what it stands for is known only once it is sensed",
        )
        .with_help(
            "validate the plan as executed: `cindy execute DOMAIN PROBLEM --observations FILE` \
             validates every executed prefix against what was sensed",
        ),
    )
}

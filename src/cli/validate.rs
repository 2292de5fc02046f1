//! `cindy validate DOMAIN PROBLEM PLAN [--format json]` — check a plan with
//! PDDL 2.1 semantics; exit 0 when it is valid.

use super::ground::{load_and_ground, read_source};
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK};
use crate::diag::Diagnostic;
use crate::ground::expr::fmt_num;
use crate::planner::{self, PlanStep, plan::fmt_time};
use std::path::PathBuf;

/// Diagnostic code of an invalid plan.
pub const E_INVALID_PLAN: &str = "E0920";

/// Arguments of `cindy validate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// The plan file (IPC format).
    plan: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// Runs `cindy validate`.
pub fn run(args: Args) -> u8 {
    let mut loaded = match load_and_ground(&args.domain, &args.problem, args.format) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let plan_id = match read_source(&mut loaded.sources, &args.plan) {
        Ok(id) => id,
        Err(code) => return code,
    };
    let text = loaded.sources.get(plan_id).text.clone();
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
    match planner::validate(&loaded.task, &steps) {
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

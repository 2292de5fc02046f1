//! The command line: argument parsing, file loading and output.
//!
//! This is the only module that reads files or writes to the terminal. Each
//! subcommand lives in its own file and turns library values into text.

mod chat;
mod check;
mod check_kinds;
mod dialogue;
mod execute;
mod explain;
mod fmt;
mod fs;
mod ground;
mod lsp;
mod memory;
mod output;
mod pipe;
mod plan;
mod query;
mod run;
mod sim;
mod test;
mod validate;
mod values;
mod why;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub use dialogue::turns_of as dialogue_turns;
pub use fs::DiskLoader;
pub use output::Format;

/// Exit status: success.
pub const EXIT_OK: u8 = 0;
/// Exit status: the input has errors (or warnings under `--deny warnings`).
pub const EXIT_ERRORS: u8 = 1;
/// Exit status: the command line itself is wrong (bad flag, missing file).
pub const EXIT_USAGE: u8 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "cindy",
    version,
    about = "A toolchain for robots that take instructions from human teammates in open worlds"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Most diagnostics of one code shown per file (then one "… and N more"
    /// note); 0 shows every one.
    #[arg(long, global = true, value_name = "N", default_value_t = crate::diag::Caps::DEFAULT_PER_CODE)]
    max_diagnostics: usize,
    /// Most diagnostics shown per file, whatever their codes; 0 shows every one.
    #[arg(long, global = true, value_name = "N", default_value_t = crate::diag::Caps::DEFAULT_PER_FILE)]
    max_file_diagnostics: usize,
    /// Largest input file read, in MiB (a larger one is refused with a
    /// diagnostic); 0: no limit.
    #[arg(long, global = true, value_name = "MIB", default_value_t = fs::DEFAULT_MAX_FILE_MB)]
    max_file_mb: u64,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check knowledge bases (.kb) and planning files (.pddl) for mistakes.
    Check(check::Args),
    /// Print knowledge base files (.kb) in canonical form (`--write` rewrites them).
    Fmt(fmt::Args),
    /// Run the executive against a scripted observation file.
    Execute(execute::Args),
    /// Run a plan open-loop in the grid-world simulator.
    Sim(sim::Args),
    /// Talk to the robot: read human turns, print its replies (and with --trace every stage).
    Dialogue(dialogue::Args),
    /// Print every fact a knowledge base supports that matches a pattern, with its confidence.
    Query(query::Args),
    /// Explain how each fact matching a pattern is derived (rules, premises, origins).
    Why(why::Args),
    /// Ground a planning task by relaxed reachability and print it.
    Ground(ground::Args),
    /// Plan: print a temporal plan in the IPC format.
    Plan(plan::Args),
    /// Validate a plan with PDDL 2.1 semantics (exit 0 when valid).
    Validate(validate::Args),
    /// Run a scenario end to end: dialogue, goals, plans, the simulated world.
    Run(run::Args),
    /// Run every scenario of a directory and compare with the stored expectations.
    Test(test::Args),
    /// Talk to the robot live in a scenario's world while simulated time passes.
    Chat(chat::Args),
    /// Explain a diagnostic code (`cindy explain E0101`; `--list` prints every code).
    Explain(explain::Args),
    /// Serve the Language Server Protocol over stdio for .kb, .pddl, .map and .scenario files.
    Lsp(lsp::Args),
}

/// Parses the process arguments and runs the chosen subcommand.
pub fn main() -> ExitCode {
    pipe::end_quietly_on_closed_pipe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            let usage = err.use_stderr();
            let _ = err.print();
            return ExitCode::from(if usage { EXIT_USAGE } else { EXIT_OK });
        }
    };
    output::set_caps(crate::diag::Caps {
        per_code: cli.max_diagnostics,
        per_file: cli.max_file_diagnostics,
    });
    fs::set_max_file_mb(cli.max_file_mb);
    let status = match cli.command {
        Command::Check(args) => check::run(args),
        Command::Fmt(args) => fmt::run(args),
        Command::Execute(args) => execute::run(args),
        Command::Sim(args) => sim::run(args),
        Command::Dialogue(args) => dialogue::run(args),
        Command::Query(args) => query::run(args),
        Command::Why(args) => why::run(args),
        Command::Ground(args) => ground::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Validate(args) => validate::run(args),
        Command::Run(args) => run::run(args),
        Command::Test(args) => test::run(args),
        Command::Chat(args) => chat::run(args),
        Command::Explain(args) => explain::run(args),
        Command::Lsp(args) => lsp::run(args),
    };
    ExitCode::from(status)
}

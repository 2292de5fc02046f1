//! `cindy why --kb PATH 'pattern'` — the derivation tree of every fact
//! matching a pattern: rule names, premises, and where each rule and fact
//! came from (`file:line`).

use super::output::Format;
use super::query::{EngineArgs, load_and_parse, locate};
use super::{EXIT_ERRORS, EXIT_OK};
use crate::logic::explain;

/// Arguments of `cindy why`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The pattern, in KB term syntax: `itk(self, G)`.
    pattern: String,
    #[command(flatten)]
    engine: EngineArgs,
}

/// Explains every match and returns the exit status (1 when nothing
/// matches: there is nothing to explain).
pub fn run(args: Args) -> u8 {
    let (loaded, pat, nvars) = match load_and_parse(&args.engine, &args.pattern) {
        Ok(x) => x,
        Err(status) => return status,
    };
    let engine = &loaded.engine;
    let sources = &loaded.sources;
    let found = engine.query(&pat, nvars);
    let trees: Vec<_> = found
        .iter()
        .filter_map(|(fact, _)| explain(engine, *fact, &|span| locate(sources, span)))
        .collect();
    match args.engine.format {
        Format::Human => {
            let texts: Vec<String> = trees.iter().map(|t| t.to_text()).collect();
            print!("{}", texts.join("\n"));
            if trees.is_empty() {
                eprintln!("no fact matches `{}`", args.pattern);
            }
        }
        Format::Json => {
            println!(
                "{}",
                serde_json::to_string_pretty(&trees).unwrap_or_else(|_| "[]".into())
            );
        }
    }
    if trees.is_empty() {
        EXIT_ERRORS
    } else {
        EXIT_OK
    }
}

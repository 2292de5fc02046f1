//! `cindy explain CODE` — what a diagnostic code means and where it is
//! explained; `cindy explain --list` prints every code.

use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};

/// Arguments of `cindy explain`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The code, such as E0101 (case does not matter).
    #[arg(required_unless_present = "list")]
    code: Option<String>,
    /// Print every code, one a line.
    #[arg(long, conflicts_with = "code")]
    list: bool,
}

fn line(c: &crate::codes::Code) -> String {
    format!("{} {}: {} (see {})", c.code, c.severity, c.summary, c.doc)
}

/// Runs `cindy explain`.
pub fn run(args: Args) -> u8 {
    if args.list {
        for c in crate::codes::all() {
            println!("{}", line(&c));
        }
        return EXIT_OK;
    }
    let Some(code) = args.code else {
        return EXIT_USAGE;
    };
    match crate::codes::lookup(&code) {
        Some(c) => {
            println!("{}", line(&c));
            EXIT_OK
        }
        None => {
            eprintln!(
                "error: no diagnostic code `{code}`; `cindy explain --list` prints every code"
            );
            EXIT_ERRORS
        }
    }
}

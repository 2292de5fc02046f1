//! A closed stdout ends the program quietly, for every command at once.
//!
//! Rust ignores `SIGPIPE`, so writing to a closed pipe (`cindy run S | head
//! -1`) is an error, which `println!` turns into a panic. Like cargo, the
//! command line restores the default disposition on Linux: the process
//! ends at its first write to a closed pipe, silently, as `cat` does. Where
//! that is not available, a panic hook ends such a panic with status 0 and
//! no message, as ripgrep does with the error. Any other failed write
//! (a full disk) is one line on stderr and status 2, not a panic.

use std::io::Write;

/// Makes a write to a closed stdout or stderr end the program quietly.
/// Called once, before any output.
pub fn end_quietly_on_closed_pipe() {
    #[cfg(target_os = "linux")]
    // SAFETY: called once at the start of `main`, before any thread is
    // started; `SIG_DFL` is a valid disposition for `SIGPIPE`.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| match print_failure(info) {
        Some(m) if m.to_lowercase().contains("broken pipe") => {
            std::process::exit(super::EXIT_OK.into())
        }
        // Another write error (a full disk): say so, without a backtrace.
        Some(m) => {
            let _ = writeln!(std::io::stderr(), "error: cannot write the output: {m}");
            std::process::exit(super::EXIT_USAGE.into())
        }
        None => default(info),
    }));
}

/// The error of a panic by `println!` (or `eprintln!`) that could not
/// write: "failed printing to stdout: …".
fn print_failure(info: &std::panic::PanicHookInfo<'_>) -> Option<String> {
    let payload = info.payload();
    let message = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())?;
    let rest = message.strip_prefix("failed printing to std")?;
    Some(rest.split_once(": ").map_or(rest, |(_, e)| e).to_string())
}

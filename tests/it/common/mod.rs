//! Helpers shared by the integration tests that run the `cindy` binary.

pub mod owq;

use std::path::Path;
use std::process::Command;

/// Runs the `cindy` binary from the crate root with colour off and returns
/// `(exit code, stdout, stderr)`; a signal death reads as exit code -1.
pub fn cindy(args: &[&str]) -> (i32, String, String) {
    cindy_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Runs the `cindy` binary in `dir` (relative paths in `args` resolve there).
pub fn cindy_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cindy"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the cindy binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// One run as a single text for a snapshot: the status, then both streams.
pub fn cindy_report(args: &[&str]) -> String {
    let (code, stdout, stderr) = cindy(args);
    format!("status: {code}\n--- stdout\n{stdout}--- stderr\n{stderr}")
}

/// Runs `cindy execute` on the USAR domain with `problem` against the
/// observation file `observations`, requiring exit 0 and no invalid round
/// (the command validates every plan prefix); returns the timeline.
pub fn execute_usar(name: &str, problem: &str, observations: &str) -> String {
    let (code, out, err) = cindy(&[
        "execute",
        "domains/usar/domain.pddl",
        problem,
        "--observations",
        observations,
    ]);
    assert_eq!(code, 0, "{name}: {err}\n{out}");
    assert!(!out.contains("; invalid"), "{name}\n{out}");
    out
}

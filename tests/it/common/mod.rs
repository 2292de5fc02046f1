//! Helpers shared by the integration tests that run the `cindy` binary.

pub mod cases;
pub mod owq;
pub mod scenario;
pub mod usar;
pub mod world;

use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Plays every scenario of the folder `dir` (relative to the project) as its
/// own case: its `expect` lines must hold and its transcript must match its
/// `.expected`, as `cindy test` checks; at least `at_least` must run.
pub fn play_every_scenario(dir: &str, at_least: usize) {
    let mut cases = cases::Cases::new();
    cases.each(&cases::files(dir, "scenario"), |path| {
        scenario::assert_expected(path, &scenario::play_checked(path))
    });
    cases.finish(at_least);
}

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

/// Longest a run may take (the dev profile on a loaded machine); a hang
/// is a run past it.
pub const BOUND: Duration = Duration::from_secs(60);

/// A finished run of the binary.
pub struct Run {
    /// The exit code; `None` after a signal.
    pub code: Option<i32>,
    /// What it printed.
    pub stdout: String,
    /// What it printed on stderr.
    pub stderr: String,
    /// How long it ran.
    pub took: Duration,
}

/// Runs `cindy ARGS` with `input` on stdin, killed after [`BOUND`].
pub fn cindy_bounded(args: &[&str], input: &str) -> Run {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_cindy"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the cindy binary runs");
    let mut stdin = child.stdin.take().expect("stdin");
    let input = input.to_string();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(input.as_bytes());
    });
    let mut stdout = child.stdout.take().expect("stdout");
    let mut stderr = child.stderr.take().expect("stderr");
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stdout.read_to_string(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > BOUND {
            let _ = child.kill();
            let _ = child.wait();
            panic!("cindy {args:?} hung (killed after {BOUND:?})");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let _ = writer.join();
    Run {
        code: status.code(),
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        took: started.elapsed(),
    }
}

/// The IPC benchmarks of the shared checkout: `CINDY_IPC_DIR`, else
/// `shared/benchmarks/ipc` next to the crate or one folder further up.
/// `None` (after saying on stderr that `test` is skipped and why) when
/// none of them is there, so that a checkout without the benchmarks runs
/// every other test.
pub fn ipc_benchmarks(test: &str) -> Option<std::path::PathBuf> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let found = [
        std::env::var_os("CINDY_IPC_DIR").map(std::path::PathBuf::from),
        Some(manifest.join("../shared/benchmarks/ipc")),
        Some(manifest.join("../../shared/benchmarks/ipc")),
    ]
    .into_iter()
    .flatten()
    .find(|p| p.is_dir());
    if found.is_none() {
        eprintln!(
            "skipped {test}: the IPC benchmarks are not in ../shared/benchmarks/ipc or \
             ../../shared/benchmarks/ipc; set CINDY_IPC_DIR to run it"
        );
    }
    found
}

/// The typed task of `domains/usar/domain.pddl`, for the simulator.
pub fn usar_task() -> cindy::pddl::Task {
    let text = include_str!("../../../domains/usar/domain.pddl");
    cindy::pddl::load_domain(text, cindy::source::SourceId(0))
        .0
        .expect("the USAR domain loads")
}

pub use usar::usar_domain;

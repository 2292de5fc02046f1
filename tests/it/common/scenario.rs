//! The scenario player the scenario tests share (and `benches/agent_s1`,
//! which includes this file): load a `.scenario` file as `cindy run` does,
//! play it, and compare its transcript with the stored `.expected` as
//! `cindy test` does.

use cindy::agent::{RunConfig, Transcript};
use cindy::cli::DiskLoader;
use cindy::play::{self, Prepared};
use cindy::source::Sources;
use std::path::{Path, PathBuf};

/// The scenario `name` of `domains/{domain}/scenarios`.
pub fn scenario_path(domain: &str, name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("domains")
        .join(domain)
        .join("scenarios")
        .join(format!("{name}.scenario"))
}

/// The scenario at `path`, loaded; panics naming the load errors.
pub fn prepare(path: &Path) -> Prepared {
    let mut sources = Sources::new();
    let (prepared, diagnostics) = play::prepare(path, &DiskLoader, &mut sources);
    let errors: Vec<String> = diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect();
    assert!(errors.is_empty(), "{}: {errors:?}", path.display());
    prepared.unwrap_or_else(|| panic!("{} did not load", path.display()))
}

/// The scenario at `path` played with `config`, whatever its expectations.
pub fn play_with(path: &Path, config: &RunConfig) -> Transcript {
    play::run(prepare(path), config).0
}

/// The scenario at `path` played; every `expect` line of it must hold.
pub fn play_checked(path: &Path) -> Transcript {
    let t = play_with(path, &RunConfig::default());
    assert!(
        t.outcome.failed_expectations.is_empty(),
        "{}: {:?}\n{t}",
        path.display(),
        t.outcome.failed_expectations
    );
    t
}

/// The transcript must be the stored `.expected` beside the scenario.
pub fn assert_expected(path: &Path, t: &Transcript) {
    let expected = std::fs::read_to_string(path.with_extension("expected")).unwrap_or_default();
    assert_eq!(
        expected,
        t.to_string(),
        "{}: run `cindy test --bless` after checking the diff",
        path.display()
    );
}

//! Every IPC domain and problem in `../shared/benchmarks/ipc/` must parse,
//! lower and check without errors. The test lists every failure.

use cindy::diag::render;
use cindy::source::Sources;
use std::path::{Path, PathBuf};

/// (domain, problem) pairs: `pNN.pddl` goes with `domain-pNN.pddl` when
/// that exists, else with `domain.pddl`.
fn pairs(root: &Path) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = Vec::new();
    for track in std::fs::read_dir(root).unwrap().flatten() {
        if track.path().is_dir() {
            for d in std::fs::read_dir(track.path()).unwrap().flatten() {
                if d.path().is_dir() {
                    dirs.push(d.path());
                }
            }
        }
    }
    dirs.sort();
    for dir in dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .collect();
        files.sort();
        for f in &files {
            let name = f.file_name().unwrap().to_string_lossy().to_string();
            if name.starts_with("domain") || !name.ends_with(".pddl") {
                continue;
            }
            let own = dir.join(format!("domain-{name}"));
            let domain = if own.exists() {
                own
            } else {
                dir.join("domain.pddl")
            };
            out.push((domain, f.clone()));
        }
    }
    out
}

#[test]
fn every_ipc_benchmark_loads_without_errors() {
    let Some(root) = crate::common::ipc_benchmarks("every_ipc_benchmark_loads_without_errors")
    else {
        return;
    };
    let pairs = pairs(&root);
    assert!(
        pairs.len() >= 300,
        "expected the 300 IPC problems, found {}",
        pairs.len()
    );
    let mut failures = Vec::new();
    for (domain, problem) in &pairs {
        let mut sources = Sources::new();
        let dt = std::fs::read_to_string(domain).unwrap();
        let pt = std::fs::read_to_string(problem).unwrap();
        let did = sources.add(domain.display().to_string(), dt.clone());
        let pid = sources.add(problem.display().to_string(), pt.clone());
        let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
        let errors: Vec<_> = diagnostics
            .iter()
            .filter(|d| d.is_error())
            .cloned()
            .collect();
        if task.is_none() || !errors.is_empty() {
            failures.push(format!(
                "{}:\n{}",
                problem.display(),
                render(&errors, &sources, false)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} problems fail:\n{}",
        failures.len(),
        pairs.len(),
        failures.join("\n")
    );
}

/// Printing the AST and parsing the print gives the same print: the parser
/// keeps everything the printer shows, on every IPC file and the USAR files.
#[test]
fn every_file_round_trips_through_the_ast_printer() {
    use cindy::syntax::pddl::{ParseLimits, parse};
    let Some(root) =
        crate::common::ipc_benchmarks("every_file_round_trips_through_the_ast_printer")
    else {
        return;
    };
    let mut files: Vec<PathBuf> = pairs(&root).into_iter().flat_map(|(d, p)| [d, p]).collect();
    let usar = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/usar");
    files.push(usar.join("domain.pddl"));
    for f in std::fs::read_dir(usar.join("problems")).unwrap().flatten() {
        files.push(f.path());
    }
    let ok = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/pddl/ok");
    for f in std::fs::read_dir(ok).unwrap().flatten() {
        files.push(f.path());
    }
    files.sort();
    files.dedup();
    let mut failures = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let limits = ParseLimits::default();
        let (first, _) = parse(&text, cindy::source::SourceId(0), &limits);
        let Some(first) = first else {
            failures.push(format!("{}: does not parse", path.display()));
            continue;
        };
        let printed = first.to_string();
        let (second, diags) = parse(&printed, cindy::source::SourceId(1), &limits);
        match second {
            Some(second)
                if second.to_string() == printed && diags.iter().all(|d| !d.is_error()) => {}
            _ => failures.push(format!(
                "{}: the print does not read back:\n{printed}",
                path.display()
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

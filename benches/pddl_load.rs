//! Parsing, lowering and checking PDDL: the whole IPC set in one batch, and
//! the largest files alone. Run with `cargo bench --bench pddl_load`; the
//! figures are medians of criterion's samples.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::{Path, PathBuf};

fn ipc_pairs() -> Vec<(String, String)> {
    let root = [
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/ipc"),
        PathBuf::from("/work/shared/benchmarks/ipc"),
    ]
    .into_iter()
    .find(|p| p.is_dir());
    let Some(root) = root else { return Vec::new() };
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .into_iter()
        .flatten()
        .flatten()
        .flat_map(|t| std::fs::read_dir(t.path()).into_iter().flatten().flatten())
        .map(|d| d.path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .collect();
        files.sort();
        for f in &files {
            let name = f
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            if name.starts_with("domain") || !name.ends_with(".pddl") {
                continue;
            }
            let own = dir.join(format!("domain-{name}"));
            let domain = if own.exists() {
                own
            } else {
                dir.join("domain.pddl")
            };
            if let (Ok(d), Ok(p)) = (std::fs::read_to_string(domain), std::fs::read_to_string(f)) {
                out.push((d, p));
            }
        }
    }
    out
}

fn load_all(c: &mut Criterion) {
    let pairs = ipc_pairs();
    if pairs.is_empty() {
        eprintln!("the IPC benchmarks are missing; nothing to measure");
        return;
    }
    let bytes: usize = pairs.iter().map(|(d, p)| d.len() + p.len()).sum();
    eprintln!(
        "{} domain/problem pairs, {} KB of PDDL per iteration",
        pairs.len(),
        bytes / 1024
    );
    c.bench_function("ipc/load_all_pairs", |b| {
        b.iter(|| {
            let mut tasks = 0;
            for (d, p) in &pairs {
                let (task, _) =
                    cindy::pddl::load(d, cindy::source::SourceId(0), p, cindy::source::SourceId(1));
                tasks += usize::from(task.is_some());
            }
            assert_eq!(tasks, pairs.len());
        })
    });
    let largest = pairs.iter().max_by_key(|(d, p)| d.len() + p.len()).cloned();
    if let Some((d, p)) = largest {
        c.bench_function("ipc/largest_pair", |b| {
            b.iter(|| {
                cindy::pddl::load(
                    &d,
                    cindy::source::SourceId(0),
                    &p,
                    cindy::source::SourceId(1),
                )
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = load_all
}
criterion_main!(benches);

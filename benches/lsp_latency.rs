//! Benchmark: the language server's latency on the shipped `kb/` and on a
//! generated KB of 100,000 rules in 100 files. Prints, for each, the first
//! load (open a file, publish the KB's diagnostics), a keystroke followed by
//! the diagnostics (re-parse the file, re-lint the KB), a keystroke followed
//! by a hover (re-parse only), and a hover on an unchanged text. Run with
//! `cargo bench --bench lsp_latency`; `LSP_BENCH_RULES` sets the KB's size.

use cindy::lsp::{MemoryWorkspace, Server};
use lsp_server::{Message, Notification, Request, RequestId};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const RUNS: usize = 7;
const FILES: usize = 100;
const PREDICATES: usize = 500;

fn generate(rules: usize) -> Vec<(String, String)> {
    let per_file = rules.div_ceil(FILES);
    let mut files = Vec::new();
    let mut facts = String::from("external sensed(agent, term) from perception.\n");
    for k in 0..PREDICATES {
        facts.push_str(&format!(
            "q{k}(a{k}, {k}).\nseed{k}: sensed(A, T) => p{k}(A, have(T, kit)).\n"
        ));
    }
    for k in 0..50 {
        facts.push_str(&format!("s{k}(b{k}).\n"));
    }
    files.push(("facts.kb".to_string(), facts));
    for f in 0..FILES {
        let mut text = String::new();
        for i in f * per_file..((f + 1) * per_file).min(rules) {
            let (a, b, c, s) = (
                i % PREDICATES,
                (i + 1) % PREDICATES,
                (i + 7) % PREDICATES,
                i % 50,
            );
            text.push_str(&format!(
                "r{i} [0.9]: p{a}(X, have(Y, kit)), q{b}(Y, Z), not s{s}(X), Z > {i} => p{c}(X, have(Z, kit)).\n"
            ));
        }
        files.push((format!("rules{f:03}.kb"), text));
    }
    files
}

struct Bench {
    server: Server,
    next: i32,
    version: i32,
}

impl Bench {
    fn request(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let out = self.server.handle(Message::Request(Request::new(
            RequestId::from(self.next),
            method.into(),
            params,
        )));
        match out.messages.into_iter().next() {
            Some(Message::Response(r)) => r.response_result.expect("an answer"),
            other => panic!("{other:?}"),
        }
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.server.handle(Message::Notification(Notification::new(
            method.into(),
            params,
        )));
    }

    /// Types one character at the end of the text (a position past the
    /// last line is the end), in a comment so the KB stays the same.
    fn type_char(&mut self, uri: &str) {
        self.version += 1;
        let end = json!({"line": 1_000_000, "character": 0});
        let text = if self.version == 2 { "%" } else { "x" };
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": self.version},
                   "contentChanges": [{"range": {"start": end, "end": end}, "text": text}]}),
        );
    }
}

fn median(mut times: Vec<Duration>) -> Duration {
    times.sort();
    times[times.len() / 2]
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1e3)
}

/// Measures one KB: `files` under `dir`, `open` the file edited, `hover_at`
/// a position on a predicate of it.
fn measure(
    label: &str,
    dir: &Path,
    files: Vec<(PathBuf, String)>,
    open: &Path,
    hover_at: (u32, u32),
) {
    let mut workspace = MemoryWorkspace::default();
    for (path, text) in &files {
        workspace.files.insert(path.clone(), text.clone());
    }
    let text = workspace.files[open].clone();
    let uri = format!("file://{}", open.display());
    let mut bench = Bench {
        server: Server::new(Box::new(workspace)),
        next: 0,
        version: 1,
    };
    bench.request("initialize", json!({"capabilities": {}}));
    let start = Instant::now();
    bench.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "cindy-kb", "version": 1, "text": text}}),
    );
    let published = bench.server.flush();
    let first = start.elapsed();
    let hover = json!({"textDocument": {"uri": uri}, "position": {"line": hover_at.0, "character": hover_at.1}});
    let (mut diagnose, mut reparse, mut steady) = (Vec::new(), Vec::new(), Vec::new());
    for run in 0..RUNS {
        let start = Instant::now();
        bench.type_char(&uri);
        bench.server.flush();
        diagnose.push(start.elapsed());
        let start = Instant::now();
        bench.type_char(&uri);
        let answer = bench.request("textDocument/hover", hover.clone());
        reparse.push(start.elapsed());
        assert!(
            !answer.is_null(),
            "a hover answer at {hover_at:?} (run {run})"
        );
        let start = Instant::now();
        bench.request("textDocument/hover", hover.clone());
        steady.push(start.elapsed());
    }
    let _ = dir;
    println!(
        "| {label} | {} | {} | {} | {} | {} |",
        files.len(),
        ms(first),
        ms(median(diagnose)),
        ms(median(reparse)),
        ms(median(steady)),
    );
    let _ = published;
}

fn main() {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "load average at start: {}",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!("median of {RUNS} runs (wall clock, one thread for the server's own work)\n");
    println!(
        "| KB | files | first load + diagnostics | keystroke → diagnostics | keystroke → hover | hover |"
    );
    println!("|---|---:|---:|---:|---:|---:|");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let kb = root.join("kb");
    let mut shipped = Vec::new();
    let mut stack = vec![kb.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("kb/ is readable").flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "kb") {
                shipped.push((path.clone(), std::fs::read_to_string(&path).unwrap()));
            }
        }
    }
    // `adopt: want(_Speaker, …)`: hover on `want` (line 4, column 8).
    measure(
        "shipped `kb/`",
        &kb,
        shipped,
        &kb.join("beliefs.kb"),
        (4, 8),
    );
    let rules: usize = std::env::var("LSP_BENCH_RULES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    let dir = PathBuf::from("/bench/kb");
    let generated: Vec<(PathBuf, String)> = generate(rules)
        .into_iter()
        .map(|(n, t)| (dir.join(n), t))
        .collect();
    // `r0 [0.9]: p0(X, …`: hover on `p0` (line 0, column 11).
    measure(
        &format!("generated, {rules} rules"),
        &dir,
        generated,
        &dir.join("rules000.kb"),
        (0, 11),
    );
}

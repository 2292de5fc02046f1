//! `cindy query --kb PATH [--facts FILE] 'pattern'` — every fact matching a
//! pattern, with its confidence, one per line, sorted.
//!
//! Also home of the loading shared with `cindy why`: KB files (and an
//! optional facts file in the same language) are loaded, lowered and
//! evaluated to a fixpoint.

use super::fs::collect_files;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::Diagnostic;
use crate::logic::{Config, Engine, Limits, Pat, TermStore, lower, lower_pattern};
use crate::source::{Sources, Span};
use std::path::{Path, PathBuf};

/// Options shared by `query` and `why`.
#[derive(clap::Args, Debug, Clone)]
pub struct EngineArgs {
    /// The knowledge base: a .kb file (with its includes) or a directory of
    /// .kb files.
    #[arg(long, value_name = "PATH")]
    pub kb: PathBuf,
    /// More facts (and rules), in the KB language, loaded after the KB.
    #[arg(long, value_name = "FILE")]
    pub facts: Vec<PathBuf>,
    /// Adoption threshold: derived conclusions with lower belief become
    /// `itk(self, P)` (questions) instead of beliefs.
    #[arg(long, default_value_t = 0.0)]
    pub threshold: f64,
    /// Most facts the engine may hold.
    #[arg(long, default_value_t = Limits::default().max_facts)]
    pub max_facts: usize,
    /// Deepest term a rule may build.
    #[arg(long, default_value_t = Limits::default().max_depth)]
    pub max_depth: u32,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Arguments of `cindy query`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The pattern, in KB term syntax: `bel(self, X)`, `itk(self, G)`.
    pattern: String,
    #[command(flatten)]
    engine: EngineArgs,
}

/// A loaded, evaluated engine with the texts its spans point into.
pub struct Loaded {
    /// The engine at its fixpoint.
    pub engine: Engine,
    /// Every text loaded (KB files, facts files, the pattern).
    pub sources: Sources,
}

/// Loads the KB and facts, evaluates, and parses the pattern. On failure
/// the diagnostics are printed and the exit status returned.
pub fn load_and_parse(args: &EngineArgs, pattern: &str) -> Result<(Loaded, Pat, usize), u8> {
    let mut sources = Sources::new();
    let mut diagnostics = Vec::new();
    let entries = match entries(&args.kb) {
        Ok(entries) => entries,
        Err(unreadable) => {
            eprintln!("error: cannot read the knowledge base {unreadable}");
            return Err(EXIT_USAGE);
        }
    };
    let mut files = Vec::new();
    let root = if args.kb.is_dir() {
        args.kb.clone()
    } else {
        parent(&args.kb)
    };
    load_into(&entries, root, &mut sources, &mut diagnostics, &mut files);
    for f in &args.facts {
        if !f.is_file() {
            eprintln!("error: no such file: {}", f.display());
            return Err(EXIT_USAGE);
        }
        load_into(
            std::slice::from_ref(f),
            parent(f),
            &mut sources,
            &mut diagnostics,
            &mut files,
        );
    }
    let mut store = TermStore::new();
    let asts: Vec<&crate::syntax::kb::ast::KbFile> = files.iter().collect();
    let (lowered, found) = lower(&mut store, &asts);
    diagnostics.extend(found);
    let pattern_id = sources.add("<pattern>", pattern);
    let mut reader = crate::logic::text::PatParser::with_source(pattern, pattern_id);
    let term = match reader.term() {
        Ok(t) => Some(t),
        Err(e) => {
            // The offending character, whole (it may be several bytes).
            let at = pattern.floor_char_boundary(e.offset.min(pattern.len()));
            let width = pattern[at..].chars().next().map_or(0, char::len_utf8);
            let span = Span::new(pattern_id, at, at + width);
            diagnostics.push(
                Diagnostic::error(crate::logic::codes::PATTERN_NOT_TERM, "the pattern is not a term")
                    .with_primary(span, e.message)
                    .with_help("write a term in KB syntax, e.g. 'itk(self, G)'; capitalised names are variables"),
            );
            None
        }
    };
    if diagnostics.iter().any(Diagnostic::is_error) {
        crate::diag::sort(&mut diagnostics);
        print_diagnostics(&diagnostics, &sources, args.format);
        return Err(EXIT_ERRORS);
    }
    let config = Config {
        threshold: args.threshold,
        limits: Limits {
            max_facts: args.max_facts,
            max_depth: args.max_depth,
            ..Limits::default()
        },
    };
    let mut engine = match Engine::new(store, &lowered.program, config) {
        Ok(e) => e,
        Err(mut found) => {
            crate::diag::sort(&mut found);
            print_diagnostics(&found, &sources, args.format);
            return Err(EXIT_ERRORS);
        }
    };
    if let Err(e) = engine.load(lowered.facts) {
        print_diagnostics(&[e.to_diagnostic()], &sources, args.format);
        return Err(EXIT_ERRORS);
    }
    let Some(term) = term else {
        return Err(EXIT_ERRORS);
    };
    let (pat, names) = lower_pattern(engine.store_mut(), &term);
    Ok((Loaded { engine, sources }, pat, names.len()))
}

fn parent(path: &Path) -> PathBuf {
    path.parent().map(PathBuf::from).unwrap_or_default()
}

/// The .kb files of `kb` (a file, whatever it is, is read and judged by the
/// loader: a device or a link loop gets a diagnostic naming it), or why the
/// path names nothing.
fn entries(kb: &Path) -> Result<Vec<PathBuf>, super::fs::Unreadable> {
    let (files, mut missing) = collect_files(&[kb.to_path_buf()], &["kb"]);
    match missing.pop() {
        Some(unreadable) => Err(unreadable),
        None => Ok(files),
    }
}

fn load_into(
    entries: &[PathBuf],
    root: PathBuf,
    sources: &mut Sources,
    diagnostics: &mut Vec<Diagnostic>,
    files: &mut Vec<crate::syntax::kb::ast::KbFile>,
) {
    let loader = super::check::kb_io::Utf8ReportingLoader::default();
    let options = crate::syntax::kb::LoadOptions::with_root(root);
    let (kb, found) = crate::syntax::kb::load(entries, &loader, sources, &options);
    diagnostics.extend(loader.fix_positions(found, sources));
    files.extend(kb.files.into_iter().map(|f| f.ast));
}

/// `file:line` of a span.
pub fn locate(sources: &Sources, span: Span) -> String {
    let file = sources.get(span.source);
    let (line, _) = file.line_col(span.start as usize);
    format!("{}:{line}", file.name)
}

/// Runs the query and returns the exit status.
pub fn run(args: Args) -> u8 {
    let (loaded, pat, nvars) = match load_and_parse(&args.engine, &args.pattern) {
        Ok(x) => x,
        Err(status) => return status,
    };
    let engine = &loaded.engine;
    let found = engine.query(&pat, nvars);
    match args.engine.format {
        Format::Human => {
            for (fact, conf) in &found {
                println!("{} {conf}", engine.store().show(*fact));
            }
        }
        Format::Json => {
            let rows: Vec<serde_json::Value> = found
                .iter()
                .map(|(fact, conf)| {
                    serde_json::json!({
                        "fact": engine.store().show(*fact).to_string(),
                        "conf": conf,
                    })
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&rows).unwrap_or_else(|_| "[]".into())
            );
        }
    }
    EXIT_OK
}

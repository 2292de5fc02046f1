//! `cindy check PATH...` — lint knowledge bases and planning files.

use super::fs::DiskLoader;
use super::fs::collect_files;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::{Diagnostic, Tally};
use crate::pddl::{self, codes};
use crate::source::FileLoader;
use crate::source::Sources;
use crate::syntax::pddl::{ParseLimits, ast, parse};
use std::path::{Path, PathBuf};

/// Arguments of `cindy check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Files or directories (directories are searched recursively for .kb and
    /// .pddl files).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
    /// Treat these diagnostic classes as errors (`warnings`).
    #[arg(long, value_name = "CLASS")]
    deny: Vec<DenyClass>,
    /// The domain for every PDDL problem given (otherwise each problem is
    /// paired with the domain of its `(:domain NAME)` in the same directory).
    #[arg(long, value_name = "FILE")]
    domain: Option<PathBuf>,
}

/// What `--deny` can promote to errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum DenyClass {
    /// Every warning.
    Warnings,
}

/// Runs the check and returns the exit status.
pub fn run(args: Args) -> u8 {
    let (files, missing) = collect_files(&args.paths, &["kb", "pddl"]);
    if !missing.is_empty() {
        for path in &missing {
            eprintln!("error: no such file or directory: {}", path.display());
        }
        return EXIT_USAGE;
    }
    let mut sources = Sources::new();
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
    let kb_files: Vec<_> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "kb"))
        .cloned()
        .collect();
    let pddl_files: Vec<_> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "pddl"))
        .cloned()
        .collect();
    diagnostics.extend(check_kb(&kb_files, &mut sources));
    diagnostics.extend(check_pddl(
        &pddl_files,
        args.domain.as_deref(),
        &mut sources,
    ));
    crate::diag::sort(&mut diagnostics);
    print_diagnostics(&diagnostics, &sources, args.format);
    let tally = Tally::of(&diagnostics);
    let deny_warnings = args.deny.contains(&DenyClass::Warnings);
    if args.format == Format::Human && (tally.errors > 0 || tally.warnings > 0) {
        eprintln!(
            "{} error(s), {} warning(s) in {} file(s)",
            tally.errors,
            tally.warnings,
            files.len()
        );
    }
    if tally.errors > 0 || (deny_warnings && tally.warnings > 0) {
        EXIT_ERRORS
    } else {
        EXIT_OK
    }
}

/// Placeholder until the KB checker lands: loads nothing.
fn check_kb(_files: &[PathBuf], _sources: &mut Sources) -> Vec<Diagnostic> {
    Vec::new()
}

/// Checks PDDL files: each problem with its domain (`--domain`, or the
/// domain its `(:domain …)` names, looked for among the files given, in the
/// problem's directory and in its parent), and each domain no problem came
/// with on its own. A predicate counts as unused only if no problem of the
/// run uses it.
fn check_pddl(files: &[PathBuf], domain: Option<&Path>, sources: &mut Sources) -> Vec<Diagnostic> {
    let mut pddl = PddlFiles::default();
    let mut diagnostics = Vec::new();
    let forced = domain.and_then(|d| pddl.load(d, sources, &mut diagnostics));
    if domain.is_some() && forced.is_none() {
        return diagnostics;
    }
    let given: Vec<usize> = files
        .iter()
        .filter_map(|p| pddl.load(p, sources, &mut diagnostics))
        .collect();
    let mut runs: Vec<(usize, Option<usize>)> = Vec::new();
    for &i in &given {
        if let Some(ast::PddlFile::Problem(p)) = pddl.files[i].ast.clone() {
            let d = forced.or_else(|| pddl.domain_for(i, &p, &given, sources, &mut diagnostics));
            runs.extend(d.map(|d| (d, Some(i))));
        }
    }
    // A domain given without its problems is checked with the problems next
    // to it (same directory or `problems/`) that name it, reporting only on
    // the domain; with none, alone.
    let mut domain_only: Vec<usize> = Vec::new();
    for &i in &given {
        let is_domain = matches!(pddl.files[i].ast, Some(ast::PddlFile::Domain(_)));
        if is_domain && !runs.iter().any(|(d, _)| *d == i) {
            let problems = pddl.problems_for(i, sources);
            if problems.is_empty() {
                runs.push((i, None));
            } else {
                runs.extend(problems.into_iter().map(|p| (i, Some(p))));
                domain_only.push(i);
            }
        }
    }
    // Unused-predicate warnings, counted per domain: kept if every run says so.
    let mut unused: Vec<(usize, Diagnostic, usize)> = Vec::new();
    for &(d, p) in &runs {
        let Some(ast::PddlFile::Domain(domain)) = &pddl.files[d].ast else {
            if let Some(ast::PddlFile::Problem(problem)) =
                p.and_then(|p| pddl.files[p].ast.as_ref())
            {
                diagnostics.push(
                    Diagnostic::error(
                        codes::E_DOMAIN_MISMATCH,
                        "the file given with `--domain` is not a domain",
                    )
                    .with_primary(problem.domain.span, "this problem needs a domain"),
                );
            }
            continue;
        };
        let problem = match p.and_then(|p| pddl.files[p].ast.as_ref()) {
            Some(ast::PddlFile::Problem(problem)) => Some(problem),
            _ => None,
        };
        let domain_source = domain.source;
        for diag in pddl::lower(domain, problem).1 {
            if domain_only.contains(&d)
                && diag
                    .primary_span()
                    .is_none_or(|s| s.source != domain_source)
            {
                continue;
            }
            if diag.code != codes::W_UNUSED_PREDICATE {
                diagnostics.push(diag);
            } else if let Some(entry) = unused.iter_mut().find(|(i, x, _)| *i == d && *x == diag) {
                entry.2 += 1;
            } else {
                unused.push((d, diag, 1));
            }
        }
    }
    for (d, diag, count) in unused {
        if count == runs.iter().filter(|(i, _)| *i == d).count() {
            diagnostics.push(diag);
        }
    }
    diagnostics.sort_by_cached_key(|d| format!("{d:?}"));
    diagnostics.dedup();
    diagnostics
}

/// PDDL files read so far, each parsed once.
#[derive(Default)]
struct PddlFiles {
    files: Vec<LoadedPddl>,
    /// Index into `files` by canonical path.
    by_path: std::collections::HashMap<PathBuf, usize>,
}

struct LoadedPddl {
    path: PathBuf,
    ast: Option<ast::PddlFile>,
}

impl PddlFiles {
    /// Reads and parses `path` (once); returns its index, or `None` (with a
    /// diagnostic) when it cannot be read.
    fn load(
        &mut self,
        path: &Path,
        sources: &mut Sources,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<usize> {
        let identity = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        if let Some(&i) = self.by_path.get(&identity) {
            return Some(i);
        }
        let text = match DiskLoader.load(path) {
            Ok(text) => text,
            Err(err) => {
                diagnostics.push(Diagnostic::error(
                    codes::E_NOT_DEFINE,
                    format!("cannot read {}: {err}", path.display()),
                ));
                return None;
            }
        };
        let id = sources.add(path.display().to_string(), text);
        let (ast, diags) = parse(&sources.get(id).text, id, &ParseLimits::default());
        diagnostics.extend(diags);
        self.by_path.insert(identity.clone(), self.files.len());
        self.files.push(LoadedPddl {
            path: identity,
            ast,
        });
        Some(self.files.len() - 1)
    }

    /// Problems in the domain's directory and its `problems/` subdirectory
    /// whose `(:domain …)` names it.
    fn problems_for(&mut self, domain: usize, sources: &mut Sources) -> Vec<usize> {
        let Some(ast::PddlFile::Domain(d)) = &self.files[domain].ast else {
            return Vec::new();
        };
        let wanted = d.name.text.to_ascii_lowercase();
        let dir = self.files[domain]
            .path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let mut out = Vec::new();
        for d in [dir.clone(), dir.join("problems")] {
            let Ok(entries) = std::fs::read_dir(&d) else {
                continue;
            };
            let mut paths: Vec<PathBuf> =
                entries.filter_map(Result::ok).map(|e| e.path()).collect();
            paths.sort();
            for p in paths
                .iter()
                .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "pddl"))
            {
                let mut quiet = Vec::new();
                // A problem with its own `domain-<problem>` file belongs to that one.
                let own = p
                    .file_name()
                    .map(|n| p.with_file_name(format!("domain-{}", n.to_string_lossy())));
                let elsewhere = own.is_some_and(|o| {
                    o.exists()
                        && std::fs::canonicalize(&o).ok().as_ref() != Some(&self.files[domain].path)
                });
                if let Some(i) = self.load(p, sources, &mut quiet)
                    && !elsewhere
                    && matches!(&self.files[i].ast, Some(ast::PddlFile::Problem(p)) if p.domain.text.to_ascii_lowercase() == wanted)
                {
                    out.push(i);
                }
            }
        }
        out
    }

    /// The domain a problem names: in the problem's directory, then in its
    /// parent, then among the files given. When several files define
    /// it, `domain-<problem file>` wins (IPC per-problem domains).
    fn domain_for(
        &mut self,
        problem: usize,
        ast_problem: &ast::Problem,
        given: &[usize],
        sources: &mut Sources,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<usize> {
        let path = self.files[problem].path.clone();
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let wanted = ast_problem.domain.text.to_ascii_lowercase();
        let own = path
            .file_name()
            .map(|n| format!("domain-{}", n.to_string_lossy()));
        let named = |files: &PddlFiles, i: usize| matches!(&files.files[i].ast, Some(ast::PddlFile::Domain(d)) if d.name.text.to_ascii_lowercase() == wanted);
        let mut candidates: Vec<Vec<usize>> = Vec::new();
        for d in [Some(dir.as_path()), dir.parent()].into_iter().flatten() {
            let mut found = Vec::new();
            let Ok(entries) = std::fs::read_dir(d) else {
                continue;
            };
            let mut paths: Vec<PathBuf> =
                entries.filter_map(Result::ok).map(|e| e.path()).collect();
            paths.sort();
            for p in paths
                .iter()
                .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "pddl"))
            {
                let mut quiet = Vec::new();
                if let Some(i) = self.load(p, sources, &mut quiet)
                    && named(self, i)
                {
                    found.push(i);
                }
            }
            candidates.push(found);
        }
        candidates.push(given.iter().copied().filter(|&i| named(self, i)).collect());
        for group in candidates {
            let preferred = group.iter().copied().find(|&i| {
                self.files[i]
                    .path
                    .file_name()
                    .map(|n| n.to_string_lossy().to_string())
                    == own
            });
            if let Some(i) = preferred.or(group.first().copied()) {
                return Some(i);
            }
        }
        diagnostics.push(
            Diagnostic::error(codes::E_DOMAIN_MISMATCH, format!("no domain named `{}` next to this problem", ast_problem.domain.text))
                .with_primary(ast_problem.domain.span, "this domain is not found")
                .with_help("put the domain file next to the problem (or one directory up), or pass it with `--domain FILE`"),
        );
        None
    }
}

//! `cindy check PATH...` — lint knowledge bases and planning files.

use super::check_kinds::{self, Kind};
use super::fs::collect_files;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::diag::{Diagnostic, Tally};
use crate::pddl::{self, codes};
use crate::source::Sources;
use crate::syntax::pddl::{ParseLimits, ast, parse};
use std::path::{Path, PathBuf};

/// Arguments of `cindy check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Files or directories (directories are searched recursively for .kb,
    /// .pddl, .map, .scenario, .faults, .obs and .plan files).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
    /// Treat these diagnostic classes as errors (`warnings`).
    #[arg(long, value_name = "CLASS")]
    deny: Vec<DenyClass>,
    /// Deepest nesting of terms accepted in a knowledge base.
    #[arg(long, default_value_t = crate::syntax::kb::ParseOptions::DEFAULT_MAX_DEPTH)]
    max_depth: usize,
    /// The domain for every PDDL problem given (otherwise each problem is
    /// paired with the domain of its `(:domain NAME)` in the same directory);
    /// knowledge bases' goal mappings are checked against it too.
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
    let (files, missing) = collect_files(&args.paths, &Kind::extensions());
    let unknown: Vec<&PathBuf> = files.iter().filter(|p| Kind::of(p).is_none()).collect();
    if !missing.is_empty() || !unknown.is_empty() {
        for unreadable in &missing {
            eprintln!("error: cannot check {unreadable}");
        }
        for path in unknown {
            eprintln!(
                "error: cannot check {}: not {}",
                path.display(),
                Kind::known_list()
            );
        }
        return EXIT_USAGE;
    }
    let mut sources = Sources::new();
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
    let of_kind = |kind: Kind| -> Vec<PathBuf> {
        files
            .iter()
            .filter(|p| Kind::of(p) == Some(kind))
            .cloned()
            .collect()
    };
    let vocabulary = args
        .domain
        .as_deref()
        .and_then(|d| domain_vocabulary(d, &mut sources, &mut diagnostics));
    diagnostics.extend(check_kb(
        &args.paths,
        &of_kind(Kind::Kb),
        args.max_depth,
        vocabulary.as_ref(),
        &mut sources,
    ));
    diagnostics.extend(check_pddl(
        &of_kind(Kind::Pddl),
        args.domain.as_deref(),
        &mut sources,
    ));
    for path in &files {
        match Kind::of(path) {
            Some(Kind::Kb | Kind::Pddl) | None => {}
            Some(kind) => diagnostics.extend(check_kinds::check_file(kind, path, &mut sources)),
        }
    }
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

/// Loads and lints the knowledge bases among `files`.
///
/// Each file's KB root is the command-line directory it was found in (or,
/// for a file named directly, its own directory): includes may not leave
/// it. Files of one root are loaded together, so a file that another
/// includes is read once.
fn check_kb(
    args: &[PathBuf],
    files: &[PathBuf],
    max_depth: usize,
    domain: Option<&crate::lint::DomainVocabulary>,
    sources: &mut Sources,
) -> Vec<Diagnostic> {
    let mut by_root: std::collections::BTreeMap<PathBuf, Vec<PathBuf>> = Default::default();
    for file in files {
        let root = args
            .iter()
            .filter(|a| a.is_dir() && file.starts_with(a))
            .max_by_key(|a| a.components().count())
            .cloned()
            .unwrap_or_else(|| file.parent().map(PathBuf::from).unwrap_or_default());
        by_root.entry(root).or_default().push(file.clone());
    }
    let mut diagnostics = Vec::new();
    for (root, entries) in by_root {
        let loader = kb_io::Utf8ReportingLoader::default();
        let mut options = crate::syntax::kb::LoadOptions::with_root(root);
        options.parse.max_depth = max_depth;
        let (kb, found) = crate::syntax::kb::load(&entries, &loader, sources, &options);
        diagnostics.extend(loader.fix_positions(found, sources));
        diagnostics.extend(crate::lint::check_against(&kb, domain, 0));
        let sections: Vec<_> = kb
            .items()
            .filter_map(|i| match i {
                crate::syntax::kb::ast::Item::Section(s) => Some(s),
                _ => None,
            })
            .collect();
        diagnostics.extend(crate::goals::GoalMappings::load(&sections).1);
    }
    diagnostics
}

/// The vocabulary of the domain file `path` for the goal-mapping lint;
/// its own diagnostics are reported by the PDDL check.
fn domain_vocabulary(
    path: &Path,
    sources: &mut Sources,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<crate::lint::DomainVocabulary> {
    let text = match crate::source::FileLoader::load(&super::DiskLoader, path) {
        Ok(t) => t,
        Err(_) => {
            diagnostics.push(
                Diagnostic::error(
                    codes::E_NOT_DEFINE,
                    format!("cannot read the domain {}", path.display()),
                )
                .with_help("`--domain` names a PDDL domain file"),
            );
            return None;
        }
    };
    let id = sources.add(path.display().to_string(), text.clone());
    let (task, _) = pddl::load_domain(&text, id);
    task.map(|t| crate::lint::DomainVocabulary::of_task(&t))
}

pub(super) mod kb_io {
    //! Reading KB files for `check` and `fmt`, with positions for bytes that
    //! are not UTF-8.

    use super::super::DiskLoader;
    use crate::diag::Diagnostic;
    use crate::source::{FileLoader, LoadError, Sources, Span};
    use crate::syntax::kb::codes;
    use std::cell::RefCell;
    use std::path::{Path, PathBuf};

    /// A [`DiskLoader`] that remembers, for every file that is not UTF-8, its
    /// lossy text and the offset of the first bad byte, so that the error can
    /// point at a line and column.
    #[derive(Default)]
    pub struct Utf8ReportingLoader {
        bad: RefCell<Vec<(PathBuf, usize, String)>>,
    }

    impl FileLoader for Utf8ReportingLoader {
        fn load(&self, path: &Path) -> Result<String, LoadError> {
            let result = DiskLoader.load(path);
            if let Err(LoadError::NotUtf8 { offset }) = &result
                && let Ok(bytes) = std::fs::read(path)
            {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                self.bad
                    .borrow_mut()
                    .push((path.to_path_buf(), *offset, text));
            }
            result
        }

        fn canonicalize(&self, path: &Path) -> Option<PathBuf> {
            DiskLoader.canonicalize(path)
        }
    }

    impl Utf8ReportingLoader {
        /// Gives each "not UTF-8" diagnostic the line and column of the
        /// first bad byte: an entry file's points there; an included file's
        /// keeps pointing at the include and shows the bad byte beside it.
        pub fn fix_positions(
            &self,
            diagnostics: Vec<Diagnostic>,
            sources: &mut Sources,
        ) -> Vec<Diagnostic> {
            let bad = self.bad.borrow();
            diagnostics
                .into_iter()
                .map(|d| {
                    if d.code != codes::NOT_UTF8 {
                        return d;
                    }
                    let Some((path, offset, text)) = bad
                        .iter()
                        .find(|(p, _, _)| d.message == not_utf8_message(p))
                    else {
                        return d;
                    };
                    match d.primary_span() {
                        None => not_utf8(path, *offset, text, sources),
                        Some(include) => included_not_utf8(path, include, *offset, text, sources),
                    }
                })
                .collect()
        }
    }

    impl Utf8ReportingLoader {
        /// A positioned diagnostic for every non-UTF-8 file read so far.
        pub fn not_utf8_diagnostics(&self, sources: &mut Sources) -> Vec<Diagnostic> {
            self.bad
                .borrow()
                .iter()
                .map(|(path, offset, text)| not_utf8(path, *offset, text, sources))
                .collect()
        }
    }

    /// The message of every "not UTF-8" diagnostic of `path` (the library
    /// writes the same one).
    fn not_utf8_message(path: &Path) -> String {
        format!("{} is not UTF-8 text", path.display())
    }

    /// The first bad byte of `path` (at `offset`), shown in its lossy text.
    fn bad_byte(path: &Path, offset: usize, lossy: &str, sources: &mut Sources) -> Span {
        let id = sources.add(path.display().to_string(), lossy.to_string());
        let len = lossy[offset..].chars().next().map_or(0, char::len_utf8);
        Span::new(id, offset, offset + len)
    }

    /// The diagnostic for `path`, whose first bad byte is at `offset`.
    pub fn not_utf8(path: &Path, offset: usize, lossy: &str, sources: &mut Sources) -> Diagnostic {
        not_utf8_coded(codes::NOT_UTF8, path, offset, lossy, sources)
    }

    /// [`not_utf8`] under the code of the file's own front end.
    pub fn not_utf8_coded(
        code: &'static str,
        path: &Path,
        offset: usize,
        lossy: &str,
        sources: &mut Sources,
    ) -> Diagnostic {
        let at = bad_byte(path, offset, lossy, sources);
        Diagnostic::error(code, not_utf8_message(path))
            .with_primary(at, format!("byte {offset} is not valid UTF-8"))
            .with_help("save the file as UTF-8")
    }

    /// The "not UTF-8" code of the front end that reads `path`'s kind.
    pub fn not_utf8_code(path: &Path) -> &'static str {
        use super::super::fs::has_extension;
        if has_extension(path, &["pddl"]) {
            crate::pddl::codes::E_NOT_UTF8
        } else if has_extension(path, &["scenario"]) {
            crate::agent::scenario::codes::E_NOT_UTF8
        } else if has_extension(path, &["map", "faults"]) {
            crate::sim::map::codes::NOT_UTF8
        } else if has_extension(path, &["plan"]) {
            crate::syntax::plan::codes::NOT_UTF8
        } else if has_extension(path, &["obs"]) {
            crate::executive::observed::E_NOT_UTF8
        } else {
            codes::NOT_UTF8
        }
    }

    /// Reads `path` into `sources`. A file that is not UTF-8 gets a
    /// diagnostic at the line and column of its first bad byte under its
    /// own front end's code; any other failure, the loader's reason.
    pub fn read_positioned(
        path: &Path,
        sources: &mut Sources,
    ) -> Result<crate::source::SourceId, ReadFailure> {
        match DiskLoader.load(path) {
            Ok(text) => Ok(sources.add(path.display().to_string(), text)),
            Err(LoadError::NotUtf8 { offset }) => {
                let bytes = std::fs::read(path).unwrap_or_default();
                let lossy = String::from_utf8_lossy(&bytes).into_owned();
                let offset = offset.min(lossy.len());
                Err(ReadFailure::NotUtf8(not_utf8_coded(
                    not_utf8_code(path),
                    path,
                    offset,
                    &lossy,
                    sources,
                )))
            }
            Err(other) => Err(ReadFailure::Io(other)),
        }
    }

    /// Why [`read_positioned`] failed.
    pub enum ReadFailure {
        /// Bytes that are not UTF-8, as a positioned diagnostic.
        NotUtf8(Diagnostic),
        /// The file could not be read at all.
        Io(LoadError),
    }

    /// The diagnostic for an included `path` that is not UTF-8: at the
    /// include, with the bad byte's line and column in the included file.
    fn included_not_utf8(
        path: &Path,
        include: Span,
        offset: usize,
        lossy: &str,
        sources: &mut Sources,
    ) -> Diagnostic {
        let at = bad_byte(path, offset, lossy, sources);
        let (line, column) = sources.get(at.source).line_col(offset);
        Diagnostic::error(codes::NOT_UTF8, not_utf8_message(path))
            .with_primary(include, "this file is not UTF-8 text")
            .with_secondary(
                at,
                format!("byte {offset} (line {line}, column {column}) is not valid UTF-8"),
            )
            .with_help(format!(
                "save {} as UTF-8 (for a Latin-1 file: `iconv -f latin1 -t utf-8`)",
                path.display()
            ))
    }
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
    // Equal diagnostics (one domain checked with several problems) end up
    // side by side; the debug text breaks ties only, so a flood of
    // warnings is not printed into keys.
    diagnostics.sort_by(|a, b| {
        crate::diag::order(a, b).then_with(|| format!("{a:?}").cmp(&format!("{b:?}")))
    });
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
        let id = match kb_io::read_positioned(path, sources) {
            Ok(id) => id,
            Err(kb_io::ReadFailure::NotUtf8(d)) => {
                diagnostics.push(d);
                return None;
            }
            Err(kb_io::ReadFailure::Io(err)) => {
                diagnostics.push(Diagnostic::error(
                    codes::E_NOT_DEFINE,
                    format!("cannot read {}: {err}", path.display()),
                ));
                return None;
            }
        };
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
            for p in &pddl_files_in(&d) {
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
            for p in &pddl_files_in(d) {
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

/// The `.pddl` files directly in `dir`, sorted (none if it cannot be read).
fn pddl_files_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "pddl"))
        .collect();
    paths.sort();
    paths
}

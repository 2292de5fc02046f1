//! Loading a scenario: the scenario file, its map with the faults, its
//! planning domain and its KB, each checked, with every problem a
//! diagnostic pointing at the line that named the file.

use crate::agent::scenario::{self, Scenario, parse_scenario};
use crate::diag::Diagnostic;
use crate::dialogue::DialogueKb;
use crate::dialogue::beliefs::EngineBeliefs;
use crate::goals::GoalMappings;
use crate::logic::Config;
use crate::owq::Domain;
use crate::sim::{MapModel, load_map};
use crate::source::{FileLoader, LoadError, SourceId, Sources, Span};
use crate::syntax::kb::{LoadOptions, load};
use std::path::{Path, PathBuf};

/// Everything a run needs, loaded and checked.
pub struct Prepared {
    /// The scenario.
    pub scenario: Scenario,
    /// The map with the scenario's faults.
    pub model: MapModel,
    /// Lexicon, templates, pragmatic rules.
    pub kb: DialogueKb,
    /// The belief engine with the KB's rules and facts.
    pub beliefs: EngineBeliefs,
    /// The planning domain.
    pub domain: Domain,
    /// How believed goals become planner goals (the KB's `section goals`).
    pub mappings: GoalMappings,
}

fn read(
    loader: &dyn FileLoader,
    sources: &mut Sources,
    path: &Path,
    why: &str,
    span: Option<Span>,
) -> Result<(SourceId, String), Diagnostic> {
    match loader.load(path) {
        Ok(text) => Ok((sources.add(path.display().to_string(), text.clone()), text)),
        Err(e) => {
            let reason = match e {
                LoadError::NotFound => "no such file".to_string(),
                LoadError::IsDirectory => "it is a directory".to_string(),
                LoadError::NotUtf8 { offset } => format!("not UTF-8 (bad byte at offset {offset})"),
                LoadError::Io(m) => m,
            };
            let d = Diagnostic::error(
                scenario::codes::E_FILE,
                format!("cannot read the {why} {}: {reason}", path.display()),
            )
            .with_help("paths in a scenario are relative to the scenario file");
            Err(match span {
                Some(s) => d.with_primary(s, "named here"),
                None => d,
            })
        }
    }
}

/// Loads a scenario and everything it names through `loader`.
pub fn prepare(
    path: &Path,
    loader: &dyn FileLoader,
    sources: &mut Sources,
) -> (Option<Prepared>, Vec<Diagnostic>) {
    let (id, text) = match read(loader, sources, path, "scenario", None) {
        Ok(x) => x,
        Err(d) => return (None, vec![d]),
    };
    let (scenario, mut diagnostics) = parse_scenario(&text, id);
    let Some(mut scenario) = scenario else {
        return (None, diagnostics);
    };
    if scenario.name.is_empty() {
        scenario.name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
    }
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let line_of = |needle: &str| {
        text.find(needle)
            .map(|at| Span::new(id, at, at + needle.len()))
    };
    // The map, with the scenario's faults added.
    let map_path = base.join(&scenario.map);
    let model = match read(loader, sources, &map_path, "map", line_of(&scenario.map)) {
        Ok((map_id, map_text)) => {
            let (model, more) = load_map(&map_text, map_id);
            diagnostics.extend(more);
            model.map(|mut m| {
                let (faults, more) = crate::sim::map::parse_faults(&scenario.fault_text, id);
                diagnostics.extend(more);
                crate::sim::model::add_faults(&mut m, &faults, &mut diagnostics);
                m
            })
        }
        Err(d) => {
            diagnostics.push(d);
            None
        }
    };
    // The executive plans with the scenario's own domain file, lowered
    // through the typed task model (the parser requires the line).
    let mut planning_domain = None;
    let mut domain_task = None;
    if let Some(domain) = &scenario.domain {
        planning_domain = match read(
            loader,
            sources,
            &base.join(domain),
            "domain",
            line_of(domain),
        ) {
            Ok((id, text)) => load_planning_domain(&text, id, &mut diagnostics, &mut domain_task),
            Err(d) => {
                diagnostics.push(d);
                None
            }
        };
    }
    let (kb, beliefs, mappings) = load_kb(
        &base.join(&scenario.kb),
        loader,
        sources,
        &mut diagnostics,
        line_of(&scenario.kb),
    );
    // The map must speak the domain's language, and so must the KB's goal mappings.
    if let (Some(task), Some(m)) = (&domain_task, &model) {
        diagnostics.extend(crate::sim::domain_check::check(m, task));
    }
    if let Some(task) = &domain_task {
        let vocabulary = crate::lint::DomainVocabulary::of_task(task);
        diagnostics.extend(crate::lint::check_mappings(&mappings, &vocabulary));
    }
    crate::diag::sort(&mut diagnostics);
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (None, diagnostics);
    }
    match (model, kb, beliefs, planning_domain) {
        (Some(model), Some(kb), Some(beliefs), Some(domain)) => (
            Some(Prepared {
                scenario,
                model,
                kb,
                beliefs,
                domain,
                mappings,
            }),
            diagnostics,
        ),
        _ => (None, diagnostics),
    }
}

/// The planning domain of a domain file: PDDL → typed task → the
/// open-world planner's domain. Errors are the front end's diagnostics.
fn load_planning_domain(
    text: &str,
    id: SourceId,
    diagnostics: &mut Vec<Diagnostic>,
    typed: &mut Option<crate::pddl::Task>,
) -> Option<Domain> {
    let (task, found) = crate::pddl::load_domain(text, id);
    // Lints of the domain on its own (e.g. predicates only problems use)
    // are `cindy check`'s business; a run reports what stops it.
    diagnostics.extend(found.into_iter().filter(Diagnostic::is_error));
    let task = task?;
    let lowered = crate::owq::from_task(&task);
    *typed = Some(task);
    match lowered {
        Ok((domain, _)) => Some(domain),
        Err(errors) => {
            diagnostics.extend(errors);
            None
        }
    }
}

fn load_kb(
    path: &Path,
    loader: &dyn FileLoader,
    sources: &mut Sources,
    diagnostics: &mut Vec<Diagnostic>,
    span: Option<Span>,
) -> (Option<DialogueKb>, Option<EngineBeliefs>, GoalMappings) {
    let is_file = path.extension().is_some_and(|e| e == "kb");
    let entry: PathBuf = if is_file {
        path.to_path_buf()
    } else {
        path.join("robot.kb")
    };
    if let Err(d) = read(loader, sources, &entry, "knowledge base", span) {
        diagnostics.push(d.with_note("`kb` names a directory with robot.kb, or a .kb file"));
        return (None, None, GoalMappings::default());
    }
    let root = entry.parent().map(Path::to_path_buf).unwrap_or_default();
    let (loaded, more) = load(&[entry], loader, sources, &LoadOptions::with_root(root));
    diagnostics.extend(more);
    let files: Vec<_> = loaded.files.iter().map(|f| &f.ast).collect();
    let (kb, more) = DialogueKb::from_files(&files);
    diagnostics.extend(more);
    let config = Config {
        threshold: EngineBeliefs::kb_threshold(&files).unwrap_or(0.0),
        ..Config::default()
    };
    let (beliefs, more) = EngineBeliefs::from_files(&files, config);
    diagnostics.extend(more);
    let sections: Vec<_> = files
        .iter()
        .flat_map(|f| &f.items)
        .filter_map(|i| match i {
            crate::syntax::kb::ast::Item::Section(s) => Some(s),
            _ => None,
        })
        .collect();
    let (mappings, more) = GoalMappings::load(&sections);
    diagnostics.extend(more);
    (Some(kb), beliefs, mappings)
}

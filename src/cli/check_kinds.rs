//! The kinds of file `cindy check` knows, and the checks of the kinds other
//! than knowledge bases and PDDL: maps, scenarios, fault files, observation
//! files and plans, each read by the parser the command that runs it uses
//! (`cindy sim`, `cindy run`, `cindy execute`), so `check` finds what they
//! would.

use super::check::kb_io::{ReadFailure, read_positioned};
use super::fs::{DiskLoader, has_extension};
use crate::diag::Diagnostic;
use crate::source::{FileLoader, LoadError, SourceId, Sources};
use std::path::Path;

/// A kind of input file, by extension (compared without regard to case).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    /// A knowledge base (`.kb`).
    Kb,
    /// A PDDL domain or problem (`.pddl`).
    Pddl,
    /// A grid-world map (`.map`, docs/map-format.md).
    Map,
    /// A scenario (`.scenario`, docs/scenarios.md), with the map, KB and
    /// domain it names.
    Scenario,
    /// A side file of `fault` lines (`.faults`, for `cindy sim --faults`).
    Faults,
    /// An observation file of `cindy execute` (`.obs`, docs/execute.md).
    Observations,
    /// An IPC plan (`.plan`, for `cindy sim --plan` and `cindy validate`).
    Plan,
}

/// Every kind with its extension, in the order messages list them.
const KINDS: &[(Kind, &str)] = &[
    (Kind::Kb, "kb"),
    (Kind::Pddl, "pddl"),
    (Kind::Map, "map"),
    (Kind::Scenario, "scenario"),
    (Kind::Faults, "faults"),
    (Kind::Observations, "obs"),
    (Kind::Plan, "plan"),
];

impl Kind {
    /// The kind of `path` by its last extension (`beliefs.kb.bak` is no
    /// KB), ignoring case (`broken.PDDL` is PDDL).
    pub fn of(path: &Path) -> Option<Kind> {
        KINDS
            .iter()
            .find(|(_, ext)| has_extension(path, &[ext]))
            .map(|(kind, _)| *kind)
    }

    /// Every known extension, for directory walks.
    pub fn extensions() -> Vec<&'static str> {
        KINDS.iter().map(|(_, ext)| *ext).collect()
    }

    /// "a .kb, .pddl, … or .plan file", for the error on an unknown kind.
    pub fn known_list() -> String {
        let names: Vec<String> = KINDS.iter().map(|(_, ext)| format!(".{ext}")).collect();
        let (last, rest) = names.split_last().expect("kinds are listed");
        format!("a {} or {last} file", rest.join(", "))
    }
}

/// The diagnostics of one map, scenario, faults, observation or plan file.
pub fn check_file(kind: Kind, path: &Path, sources: &mut Sources) -> Vec<Diagnostic> {
    if kind == Kind::Scenario {
        return check_scenario(path, sources);
    }
    let id = match read(path, sources) {
        Ok(id) => id,
        Err(d) => return vec![d],
    };
    let text = sources.get(id).text.clone();
    match kind {
        Kind::Map => crate::sim::model::load_map(&text, id).1,
        Kind::Faults => crate::sim::map::parse_faults(&text, id).1,
        Kind::Observations => crate::executive::observed::parse_script(&text, id).2,
        Kind::Plan => crate::syntax::plan::parse_plan(&text, id).1,
        Kind::Kb | Kind::Pddl | Kind::Scenario => Vec::new(),
    }
}

/// A scenario as `cindy run` loads it: the scenario file, then its map,
/// faults, domain and knowledge base.
fn check_scenario(path: &Path, sources: &mut Sources) -> Vec<Diagnostic> {
    if let Some(d) = scenario_not_utf8(path, sources) {
        return vec![d];
    }
    crate::play::prepare(path, &DiskLoader, sources).1
}

/// The positioned diagnostic of a scenario file that is not UTF-8 (E1108),
/// which the scenario loader, reading through [`FileLoader`], can only
/// report by offset.
pub fn scenario_not_utf8(path: &Path, sources: &mut Sources) -> Option<Diagnostic> {
    match DiskLoader.load(path) {
        Err(LoadError::NotUtf8 { .. }) => match read_positioned(path, sources) {
            Err(ReadFailure::NotUtf8(d)) => Some(d),
            _ => None,
        },
        _ => None,
    }
}

/// Reads `path`, or the diagnostic saying why it cannot be read.
fn read(path: &Path, sources: &mut Sources) -> Result<SourceId, Diagnostic> {
    match read_positioned(path, sources) {
        Ok(id) => Ok(id),
        Err(ReadFailure::NotUtf8(d)) => Err(d),
        Err(ReadFailure::Io(e)) => Err(Diagnostic::error(
            crate::agent::scenario::codes::E_FILE,
            format!("cannot read {}: {e}", path.display()),
        )),
    }
}

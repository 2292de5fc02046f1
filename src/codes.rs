//! The registry of every diagnostic code the program can emit: its
//! severity, a one-line meaning and the document section that explains it.
//!
//! Each area keeps its codes beside the code that emits them (the KB front
//! end's [`crate::syntax::kb::codes`], the lints' [`crate::lint::REGISTRY`],
//! PDDL's [`crate::pddl::codes`], the belief engine's
//! [`crate::logic::codes`], the map and plan readers, the scenario format…);
//! [`all`] gathers them into one table, sorted by code, that
//! `cindy explain CODE` and `docs/diagnostics.md` are made from. Tests keep
//! it complete: every code literal in `src/` is here, every entry is in
//! `docs/diagnostics.md`, and every section named exists.
//!
//! Codes are stable: `E…` errors, `W…` warnings, a range per area
//! (`E01xx` KB syntax, `E02xx` lints, `E03xx` PDDL, `E04xx` belief engine,
//! `E07xx` maps and plans, `E08xx` lexicon, generation, beliefs, goal
//! mappings, open-world lowering and observations, `E09xx` grounding and
//! validation, `E11xx` scenarios).

use crate::diag::Severity;

/// One diagnostic code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Code {
    /// The stable code (`E0101`…).
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// What it means, in one line.
    pub summary: &'static str,
    /// The document (and section anchor) that explains it, relative to the
    /// repository root: `docs/pddl.md#diagnostic-codes`.
    pub doc: &'static str,
}

const KB: &str = "docs/kb-language.md#diagnostics";
const GOALS: &str = "docs/kb-language.md#section-goals-goal-mappings";
const PDDL: &str = "docs/pddl.md#diagnostic-codes";
const GROUNDING: &str = "docs/pddl.md#grounding-cindy-ground-cindyground";
const MAP: &str = "docs/map-format.md";
const LEXICON: &str = "docs/kb-authoring.md#a-word";
const GENERATION: &str = "docs/kb-authoring.md";
const OPEN: &str = "docs/execute.md#goals-beyond-atoms";
const OBSERVATIONS: &str = "docs/execute.md#the-observation-file";
const VALIDATE: &str = "docs/validate.md";
const SCENARIO: &str = "docs/scenarios.md#format";

/// The severity a code's letter stands for.
fn severity_of(code: &str) -> Severity {
    if code.starts_with('W') {
        Severity::Warning
    } else {
        Severity::Error
    }
}

fn code(code: &'static str, summary: &'static str, doc: &'static str) -> Code {
    Code {
        code,
        severity: severity_of(code),
        summary,
        doc,
    }
}

/// The codes whose areas keep no table of their own.
fn others() -> Vec<Code> {
    use crate::logic::codes as logic;
    use crate::sim::map::codes as map;
    use crate::syntax::plan::codes as plan;
    vec![
        code(
            logic::FACT_NOT_GROUND,
            "a fact with a variable, `_` or arithmetic in it",
            KB,
        ),
        code(logic::ARITHMETIC_IN_ATOM, "arithmetic inside an atom", KB),
        code(
            logic::BAD_LITERAL,
            "a rule literal that is not an atom (a body literal may be a variable), or a rule without a head",
            KB,
        ),
        code(
            logic::LIMIT,
            "a rule grew without bound: an engine limit was exceeded",
            KB,
        ),
        code(
            logic::PATTERN_NOT_TERM,
            "a query pattern that is not a term",
            KB,
        ),
        code(
            map::UNKNOWN_KEYWORD,
            "a map line starts with an unknown keyword",
            MAP,
        ),
        code(
            map::BAD_DECLARATION,
            "a map declaration lacks a word or has a wrong one",
            MAP,
        ),
        code(
            map::UNDECLARED_CELL,
            "a grid cell uses a character nobody declared",
            MAP,
        ),
        code(
            map::DUPLICATE_CELL_CHAR,
            "two declarations claim one cell character",
            MAP,
        ),
        code(
            map::DUPLICATE_NAME,
            "two things of the map share a name",
            MAP,
        ),
        code(
            map::LOCATION_NOT_DRAWN,
            "a declared location is not drawn",
            MAP,
        ),
        code(
            map::LOCATION_SPLIT,
            "a location is drawn in two separate pieces",
            MAP,
        ),
        code(
            map::BAD_DOOR,
            "a door does not join exactly two locations",
            MAP,
        ),
        code(
            map::UNKNOWN_NAME,
            "a name refers to nothing declared (or to the wrong kind of thing)",
            MAP,
        ),
        code(map::ROBOT_COUNT, "no robot, or more than one", MAP),
        code(
            map::BAD_NUMBER,
            "a number in a map is malformed or out of range",
            MAP,
        ),
        code(
            map::BAD_CELL_CHAR,
            "a cell literal is not one quoted character, or a reserved one",
            MAP,
        ),
        code(
            map::BAD_GRID,
            "the grid block is missing, empty, unclosed or given twice",
            MAP,
        ),
        code(
            map::NO_PASSAGE,
            "a fault names two locations with no passage between them",
            MAP,
        ),
        code(
            map::BAD_ENTRANCE,
            "a hallway's entrance is not drawn exactly once inside it",
            MAP,
        ),
        code(
            map::NOT_UTF8,
            "the map or faults file is not UTF-8 text",
            MAP,
        ),
        code(
            map::END_ROOM_MISMATCH,
            "a declared `endroom` is not the room at the end of the hallway",
            MAP,
        ),
        code(
            map::UNREACHABLE,
            "a location the robot can never reach",
            MAP,
        ),
        code(
            map::PLAN_STEP_REJECTED,
            "a plan step the simulator will reject on this map",
            MAP,
        ),
        code(
            map::NOT_IN_DOMAIN,
            "a map `object` or `fact` names a type, predicate or action the domain lacks, or has the wrong arity",
            MAP,
        ),
        code(
            map::FACT_TYPE,
            "a map `fact` argument whose type does not fit the predicate's parameter",
            MAP,
        ),
        code(
            plan::EXPECTED_TIME,
            "a plan step does not start with a time",
            MAP,
        ),
        code(
            plan::EXPECTED_COLON,
            "a plan step's time is not followed by `:`",
            MAP,
        ),
        code(
            plan::EXPECTED_ACTION,
            "no `(` where a plan step's action should start",
            MAP,
        ),
        code(
            plan::EXPECTED_NAME,
            "a plan step's `(` is followed by no action name",
            MAP,
        ),
        code(
            plan::UNCLOSED_ACTION,
            "a plan step's `(` is never closed on its line",
            MAP,
        ),
        code(
            plan::BAD_DURATION,
            "a plan step's duration is missing, unclosed or not a number",
            MAP,
        ),
        code(plan::TRAILING_TEXT, "text after a plan step", MAP),
        code(
            plan::NEGATIVE_TIME,
            "a negative start time or duration in a plan",
            MAP,
        ),
        code(plan::NOT_UTF8, "the plan file is not UTF-8 text", MAP),
        code("E0801", "a malformed entry of `section lexicon`", LEXICON),
        code(
            "E0811",
            "a malformed entry of `section generation`",
            GENERATION,
        ),
        code(
            "E0821",
            "loading the KB's facts into the belief engine hit a limit",
            KB,
        ),
        code(
            crate::goals::mapping::E_MAPPING,
            "a malformed entry of `section goals`",
            GOALS,
        ),
        code(
            crate::owq::lower::E_UNSUPPORTED,
            "a problem construct the open-world planner does not support",
            OPEN,
        ),
        code(
            crate::executive::observed::E_OBSERVATION_SYNTAX,
            "a malformed line of an observation file",
            OBSERVATIONS,
        ),
        code(
            crate::executive::observed::E_NOT_UTF8,
            "the observation file is not UTF-8 text",
            OBSERVATIONS,
        ),
        code(
            crate::ground::grounder::codes::E_UNSUPPORTED,
            "the task uses a feature the grounder does not support",
            GROUNDING,
        ),
        code(
            crate::ground::grounder::codes::E_TOO_LARGE,
            "grounding would exceed the action limit",
            GROUNDING,
        ),
        code(
            crate::ground::grounder::codes::W_IGNORED,
            "a part of the task the grounder ignores",
            GROUNDING,
        ),
        code(
            crate::ground::constraints::W_UNENFORCED,
            "hard trajectory constraints are checked on plans, not enforced by the search",
            GROUNDING,
        ),
        code(
            "E0920",
            "the plan is invalid (names the failing happening and why)",
            VALIDATE,
        ),
        code(
            "E0921",
            "the plan names a runtime object of an open-world goal",
            VALIDATE,
        ),
        code(
            crate::agent::scenario::codes::E_DIRECTIVE,
            "an unknown scenario directive",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_ARGUMENT,
            "a scenario directive's argument is missing or malformed",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_MISSING,
            "a required scenario directive (`map`, `kb`, `domain`) is missing",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_DUPLICATE,
            "a scenario directive that may appear once appears twice",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_EMPTY_TURN,
            "a scenario turn's text is empty",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_FILE,
            "a file the scenario names cannot be read",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_EXPECTATION,
            "a scenario expectation failed at the end of the run",
            SCENARIO,
        ),
        code(
            crate::agent::scenario::codes::E_NOT_UTF8,
            "the scenario file is not UTF-8 text",
            SCENARIO,
        ),
    ]
}

/// Every code, sorted by code.
pub fn all() -> Vec<Code> {
    let kb_syntax = crate::syntax::kb::codes::ALL
        .iter()
        .map(|&(c, summary)| code(c, summary, KB));
    let lints = crate::lint::REGISTRY.iter().map(|l| Code {
        code: l.code,
        severity: l.severity,
        summary: l.summary,
        doc: KB,
    });
    let pddl = crate::pddl::codes::REGISTRY
        .iter()
        .map(|&(c, summary)| code(c, summary, PDDL));
    let mut codes: Vec<Code> = kb_syntax.chain(lints).chain(pddl).chain(others()).collect();
    codes.sort_by_key(|c| c.code);
    codes
}

/// The entry of `code` (case-insensitive: `e0101` finds `E0101`).
pub fn lookup(code: &str) -> Option<Code> {
    all()
        .into_iter()
        .find(|c| c.code.eq_ignore_ascii_case(code))
}

/// `docs/diagnostics.md`: every code with its severity, meaning and the
/// section that explains it, one table.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Diagnostic codes\n\n\
         Every code cindy can emit, made from the registry in `src/codes.rs` (a test\n\
         keeps this file equal to it; `cindy explain CODE` prints one entry). Codes are\n\
         stable: `E…` errors, `W…` warnings (which fail `cindy check` only under\n\
         `--deny warnings`).\n\n\
         | code | severity | meaning | explained in |\n|---|---|---|---|\n",
    );
    for c in all() {
        let link = c.doc.strip_prefix("docs/").unwrap_or(c.doc);
        out.push_str(&format!(
            "| `{}` | {} | {} | [{}]({link}) |\n",
            c.code,
            c.severity,
            c.summary.replace('|', "\\|"),
            c.doc
        ));
    }
    out
}

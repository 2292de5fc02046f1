//! The map file: a grid drawing plus declarations (see `docs/map-format.md`).
//!
//! This module holds the map's syntax tree; `parser` is its hand-written,
//! line-based parser (`words` splits a line into spanned words, `faults`
//! reads fault lines, in a map or a side file). The format is a drawing, so a grammar generator buys little: the
//! grid block is taken verbatim, and every other line is a keyword followed by
//! words. The parser keeps going after a bad line so one run reports every
//! mistake; meaning (undeclared cells, unknown names, doors that join nothing)
//! is checked later by [`super::topology`].

mod faults;
mod parser;
mod words;

pub use faults::parse_faults;

use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use parser::MapParser;

/// A name as written, with its span.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    /// The text.
    pub text: String,
    /// Where it is.
    pub span: Span,
}

/// A number as written, with its span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Number {
    /// The value.
    pub value: f64,
    /// Where it is.
    pub span: Span,
}

/// A cell character declared in the legend (`'a'`), with its span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellChar {
    /// The character.
    pub ch: char,
    /// Where the literal is.
    pub span: Span,
}

/// One row of the grid drawing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GridRow {
    /// Byte offset of the row's first character in the source.
    pub offset: usize,
    /// The row's characters (trailing spaces and `\r` removed).
    pub text: String,
}

/// The kind a room is declared with (the PDDL type of its object).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum RoomKind {
    /// An ordinary room (`room`).
    Room,
    /// A room at the end of a hallway (`endroom`, a subtype of `room`).
    EndRoom,
}

impl RoomKind {
    /// The PDDL type name.
    pub fn type_name(self) -> &'static str {
        match self {
            RoomKind::Room => "room",
            RoomKind::EndRoom => "endroom",
        }
    }
}

/// `room NAME 'c' [KIND]` or `hallway NAME 'c' [entrance 'e']`.
#[derive(Clone, Debug, PartialEq)]
pub struct LocationDecl {
    /// The location's name (a PDDL object).
    pub name: Name,
    /// The character its cells are drawn with.
    pub cell: CellChar,
    /// `None` for a hallway, the declared kind for a room.
    pub kind: Option<RoomKind>,
    /// For a hallway: the character of its entrance cell, if declared.
    pub entrance: Option<CellChar>,
    /// The whole declaration.
    pub span: Span,
}

/// `door 'c' COLOUR [unknown]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DoorDecl {
    /// The character door cells are drawn with.
    pub cell: CellChar,
    /// The colour of every door drawn with that character.
    pub colour: Name,
    /// `unknown`: the world knows the colour, the robot does not until it
    /// looks at the door.
    pub colour_unknown: bool,
    /// The whole declaration.
    pub span: Span,
}

/// `robot NAME in LOC` or `human NAME in LOC`.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentDecl {
    /// The agent's name.
    pub name: Name,
    /// Where it starts.
    pub location: Name,
    /// The whole declaration.
    pub span: Span,
}

/// `item NAME TYPE in LOC [color C] [shape S] [symbol S]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ItemDecl {
    /// The item's name in the hidden truth.
    pub name: Name,
    /// Its type (`medkit`, or a new subtype of `item`).
    pub type_name: Name,
    /// The location it is really in.
    pub location: Name,
    /// Visual attributes: (`hascolor` | `hasshape` | `hassymbol`, value).
    pub attributes: Vec<(&'static str, Name)>,
    /// The whole declaration.
    pub span: Span,
}

/// `object NAME TYPE in LOCATION`: a thing the robot knows from the start
/// (furniture, a container, an appliance), of a type of the domain.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDecl {
    /// The object's name (a PDDL object).
    pub name: Name,
    /// Its type in the domain.
    pub type_name: Name,
    /// The location it stands in.
    pub location: Name,
    /// The whole declaration.
    pub span: Span,
}

/// `fact PREDICATE ARG…`: an initial fact of the world in the domain's
/// vocabulary (`fact closed cab1`, `fact in cup1 cab1`). A fact naming an
/// item is hidden truth; the robot knows every other one from the start.
#[derive(Clone, Debug, PartialEq)]
pub struct FactDecl {
    /// The predicate.
    pub predicate: Name,
    /// Its arguments, declared names of the map.
    pub args: Vec<Name>,
    /// The whole declaration.
    pub span: Span,
}

/// `duration ACTION SECONDS`: how long a non-move action takes.
#[derive(Clone, Debug, PartialEq)]
pub struct DurationDecl {
    /// An action of the domain.
    pub action: Name,
    /// Seconds of simulated time.
    pub seconds: Number,
}

/// A scripted fault.
#[derive(Clone, Debug, PartialEq)]
pub enum FaultDecl {
    /// `fault block A B from T`: the passage between two locations closes.
    Block {
        /// One side.
        a: Name,
        /// The other side.
        b: Name,
        /// From when.
        from: Number,
    },
    /// `fault absent ITEM [at T]`: the item is not where the map says.
    Absent {
        /// Which item.
        item: Name,
        /// When it vanishes (start of the run if omitted).
        at: Option<Number>,
    },
    /// `fault relocate ITEM to LOC [at T]`: the item is elsewhere.
    Relocate {
        /// Which item.
        item: Name,
        /// Where it really is.
        to: Name,
        /// When it moves (start of the run if omitted).
        at: Option<Number>,
    },
    /// `fault move HUMAN to LOC at T`: a human walks away.
    MoveHuman {
        /// Who.
        human: Name,
        /// Where to.
        to: Name,
        /// When.
        at: Number,
    },
    /// `fault fail ACTION with P`: each run of the action fails with
    /// probability P.
    Fail {
        /// Which action.
        action: Name,
        /// Probability in [0, 1].
        probability: Number,
    },
}

/// One parsed map file.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFile {
    /// The text it came from.
    pub source: SourceId,
    /// `map NAME`.
    pub name: Option<Name>,
    /// `scale SECONDS`: seconds per grid step (default 1).
    pub scale: Option<Number>,
    /// The grid rows, top to bottom.
    pub grid: Vec<GridRow>,
    /// Where the `grid` keyword is (for diagnostics about the grid as a whole).
    pub grid_span: Option<Span>,
    /// Rooms and hallways in declaration order.
    pub locations: Vec<LocationDecl>,
    /// Door characters.
    pub doors: Vec<DoorDecl>,
    /// The robot(s) (exactly one is allowed; extra ones are reported).
    pub robots: Vec<AgentDecl>,
    /// Humans.
    pub humans: Vec<AgentDecl>,
    /// Items of the hidden truth.
    pub items: Vec<ItemDecl>,
    /// Things the robot knows from the start (`object` lines).
    pub objects: Vec<ObjectDecl>,
    /// Initial facts (`fact` lines), in declaration order.
    pub facts: Vec<FactDecl>,
    /// `domain PATH`: the domain file the map's world follows, relative to
    /// the map (read by `cindy sim`).
    pub domain: Option<Name>,
    /// Action durations.
    pub durations: Vec<DurationDecl>,
    /// Names the robot does not know at the start (`unknown NAME…`).
    pub unknown: Vec<Name>,
    /// Scripted faults.
    pub faults: Vec<FaultDecl>,
}

/// Diagnostic codes of the map parser and checker (E0701–E0718, W0701–W0703).
pub mod codes {
    /// A line starts with an unknown keyword.
    pub const UNKNOWN_KEYWORD: &str = "E0701";
    /// A declaration lacks a word or has a wrong one.
    pub const BAD_DECLARATION: &str = "E0702";
    /// The map (or faults) file is not UTF-8 text.
    pub const NOT_UTF8: &str = "E0716";
    /// A grid cell uses a character nobody declared.
    pub const UNDECLARED_CELL: &str = "E0703";
    /// Two declarations claim one cell character.
    pub const DUPLICATE_CELL_CHAR: &str = "E0704";
    /// Two things share a name.
    pub const DUPLICATE_NAME: &str = "E0705";
    /// A declared location is not drawn.
    pub const LOCATION_NOT_DRAWN: &str = "E0706";
    /// A location is drawn in two separate pieces.
    pub const LOCATION_SPLIT: &str = "E0707";
    /// A door does not join exactly two locations.
    pub const BAD_DOOR: &str = "E0708";
    /// A name refers to nothing declared (or to the wrong kind of thing).
    pub const UNKNOWN_NAME: &str = "E0709";
    /// No robot, or more than one.
    pub const ROBOT_COUNT: &str = "E0710";
    /// A number is malformed or out of range.
    pub const BAD_NUMBER: &str = "E0711";
    /// A cell literal is not one quoted character, or uses a reserved one.
    pub const BAD_CELL_CHAR: &str = "E0712";
    /// The grid block is missing, empty, unclosed or given twice.
    pub const BAD_GRID: &str = "E0713";
    /// A fault names two locations with no passage between them.
    pub const NO_PASSAGE: &str = "E0714";
    /// A hallway's entrance is not drawn exactly once or not inside it.
    pub const BAD_ENTRANCE: &str = "E0715";
    /// A declared `endroom` is not the room the topology puts at the end of
    /// the hallway.
    pub const END_ROOM_MISMATCH: &str = "W0701";
    /// A location the robot can never reach.
    pub const UNREACHABLE: &str = "W0702";
    /// A plan step the simulator will reject (checked against the map).
    pub const PLAN_STEP_REJECTED: &str = "W0703";
    /// A `fact`, `object`, `duration` or `fault fail` line does not fit the
    /// domain: an unknown predicate, type or action, or a wrong arity.
    pub const NOT_IN_DOMAIN: &str = "E0717";
    /// A `fact` argument's type does not fit the predicate's parameter.
    pub const FACT_TYPE: &str = "E0718";
}

/// The grid characters with a built-in meaning.
pub const WALL: char = '#';
/// Outside the building (nothing there).
pub const OUTSIDE: char = ' ';

/// Parses a map file. Returns what could be read plus a diagnostic for each
/// bad line; an empty or partial [`MapFile`] is still returned on errors.
pub fn parse_map(text: &str, source: SourceId) -> (MapFile, Vec<Diagnostic>) {
    let mut parser = MapParser {
        source,
        map: MapFile {
            source,
            name: None,
            scale: None,
            grid: Vec::new(),
            grid_span: None,
            locations: Vec::new(),
            doors: Vec::new(),
            robots: Vec::new(),
            humans: Vec::new(),
            items: Vec::new(),
            objects: Vec::new(),
            facts: Vec::new(),
            domain: None,
            durations: Vec::new(),
            unknown: Vec::new(),
            faults: Vec::new(),
        },
        diagnostics: Vec::new(),
    };
    parser.run(text);
    (parser.map, parser.diagnostics)
}

//! The map file: a grid drawing plus declarations (see `docs/map-format.md`).
//!
//! This module holds the map's syntax tree and its hand-written, line-based
//! parser. The format is a drawing, so a grammar generator buys little: the
//! grid block is taken verbatim, and every other line is a keyword followed by
//! words. The parser keeps going after a bad line so one run reports every
//! mistake; meaning (undeclared cells, unknown names, doors that join nothing)
//! is checked later by [`super::topology`].

use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};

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

/// `door 'c' COLOUR`.
#[derive(Clone, Debug, PartialEq)]
pub struct DoorDecl {
    /// The character door cells are drawn with.
    pub cell: CellChar,
    /// The colour of every door drawn with that character.
    pub colour: Name,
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

/// `duration ACTION SECONDS`: how long a non-move action takes.
#[derive(Clone, Debug, PartialEq)]
pub struct DurationDecl {
    /// `lookfor`, `pickup` or `handover`.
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
    /// Action durations.
    pub durations: Vec<DurationDecl>,
    /// Names the robot does not know at the start (`unknown NAME…`).
    pub unknown: Vec<Name>,
    /// Scripted faults.
    pub faults: Vec<FaultDecl>,
}

/// Diagnostic codes of the map parser and checker (E0701–E0715, W0701–W0703).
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
            durations: Vec::new(),
            unknown: Vec::new(),
            faults: Vec::new(),
        },
        diagnostics: Vec::new(),
    };
    parser.run(text);
    (parser.map, parser.diagnostics)
}

struct MapParser {
    source: SourceId,
    map: MapFile,
    diagnostics: Vec<Diagnostic>,
}

/// A word of a declaration line with its span.
#[derive(Clone, Debug)]
struct Word<'a> {
    text: &'a str,
    span: Span,
}

/// The words of one declaration line, consumed front to back.
struct Words<'a> {
    words: Vec<Word<'a>>,
    next: usize,
    /// Points one past the line's end (for "expected … here").
    end: Span,
    line: Span,
    keyword: &'a str,
}

type LineResult<T> = Result<T, Box<Diagnostic>>;

impl<'a> Words<'a> {
    fn peek(&self) -> Option<&Word<'a>> {
        self.words.get(self.next)
    }

    fn missing(&self, what: &str, form: &str) -> Box<Diagnostic> {
        let span = self.peek().map_or(self.end, |w| w.span);
        let found = self.peek().map_or("the end of the line".to_string(), |w| {
            format!("`{}`", w.text)
        });
        Box::new(
            Diagnostic::error(
                codes::BAD_DECLARATION,
                format!("expected {what} in the `{}` declaration", self.keyword),
            )
            .with_primary(span, format!("found {found}"))
            .with_help(format!("write it as `{form}`")),
        )
    }

    fn name(&mut self, what: &str, form: &str) -> LineResult<Name> {
        match self.peek() {
            Some(w) if is_identifier(w.text) => {
                let name = Name {
                    text: w.text.to_string(),
                    span: w.span,
                };
                self.next += 1;
                Ok(name)
            }
            _ => Err(self.missing(what, form)),
        }
    }

    fn keyword(&mut self, keyword: &str, form: &str) -> LineResult<()> {
        match self.peek() {
            Some(w) if w.text == keyword => {
                self.next += 1;
                Ok(())
            }
            _ => Err(self.missing(&format!("`{keyword}`"), form)),
        }
    }

    fn optional_keyword(&mut self, keyword: &str) -> bool {
        if self.peek().is_some_and(|w| w.text == keyword) {
            self.next += 1;
            true
        } else {
            false
        }
    }

    fn number(&mut self, what: &str, form: &str) -> LineResult<Number> {
        let Some(w) = self.peek() else {
            return Err(self.missing(what, form));
        };
        match w.text.parse::<f64>() {
            Ok(value) if value.is_finite() && value >= 0.0 => {
                let n = Number {
                    value,
                    span: w.span,
                };
                self.next += 1;
                Ok(n)
            }
            _ => Err(Box::new(
                Diagnostic::error(
                    codes::BAD_NUMBER,
                    format!("expected {what}, a number not below 0"),
                )
                .with_primary(w.span, format!("`{}` is not such a number", w.text))
                .with_help(format!("write it as `{form}`")),
            )),
        }
    }

    fn cell_char(&mut self, form: &str) -> LineResult<CellChar> {
        let Some(w) = self.peek() else {
            return Err(self.missing("a quoted cell character such as `'a'`", form));
        };
        let inner = w.text.strip_prefix('\'').and_then(|t| t.strip_suffix('\''));
        let mut chars = inner.map(|t| t.chars());
        let ch = match chars.as_mut().map(|c| (c.next(), c.next())) {
            Some((Some(c), None)) => c,
            _ => {
                return Err(Box::new(
                    Diagnostic::error(
                        codes::BAD_CELL_CHAR,
                        "expected one character in single quotes",
                    )
                    .with_primary(w.span, "not a cell character")
                    .with_help(format!("write it as `{form}`, e.g. `'a'`")),
                ));
            }
        };
        if ch == WALL || ch == OUTSIDE || ch == '\'' {
            return Err(Box::new(
                Diagnostic::error(
                    codes::BAD_CELL_CHAR,
                    format!("the cell character {ch:?} is reserved"),
                )
                .with_primary(w.span, "reserved")
                .with_help("`#` draws walls and a space is outside; choose another character"),
            ));
        }
        let c = CellChar { ch, span: w.span };
        self.next += 1;
        Ok(c)
    }

    fn finish(&self, form: &str) -> LineResult<()> {
        match self.peek() {
            None => Ok(()),
            Some(w) => Err(Box::new(
                Diagnostic::error(
                    codes::BAD_DECLARATION,
                    format!(
                        "unexpected `{}` in the `{}` declaration",
                        w.text, self.keyword
                    ),
                )
                .with_primary(w.span, "not expected here")
                .with_help(format!("the declaration is `{form}`")),
            )),
        }
    }
}

fn is_identifier(text: &str) -> bool {
    let mut chars = text.chars();
    chars.next().is_some_and(|c| c.is_alphabetic())
        && chars.all(|c| c.is_alphanumeric() || c == '_' || c == '-')
}

const KEYWORDS: &str =
    "map, scale, grid, hallway, room, door, robot, human, item, duration, unknown, fault";

impl MapParser {
    fn run(&mut self, text: &str) {
        let mut lines = LineIter::new(text);
        while let Some((offset, line)) = lines.next() {
            let code = line.split(';').next().unwrap_or("");
            if code.trim().is_empty() {
                continue;
            }
            let words = self.words(offset, code, line.len());
            if words.keyword == "grid" {
                self.grid(&words, &mut lines);
                continue;
            }
            if let Err(d) = self.declaration(words) {
                self.diagnostics.push(*d);
            }
        }
        if self.map.grid_span.is_none() {
            self.diagnostics.push(
                Diagnostic::error(codes::BAD_GRID, "the map has no grid")
                    .with_primary(Span::new(self.source, 0, 0), "expected a `grid` block")
                    .with_help("draw the building between a line `grid` and a line `end`"),
            );
        }
    }

    fn words<'a>(&self, offset: usize, code: &'a str, line_len: usize) -> Words<'a> {
        let mut words = Vec::new();
        let mut start = None;
        for (i, c) in code
            .char_indices()
            .chain(std::iter::once((code.len(), ' ')))
        {
            match (c.is_whitespace(), start) {
                (false, None) => start = Some(i),
                (true, Some(s)) => {
                    words.push(Word {
                        text: &code[s..i],
                        span: Span::new(self.source, offset + s, offset + i),
                    });
                    start = None;
                }
                _ => {}
            }
        }
        let end_pos = offset + code.trim_end().len();
        let keyword = words.first().map_or("", |w| w.text);
        Words {
            next: 1,
            end: Span::new(self.source, end_pos, end_pos + 1),
            line: Span::new(self.source, offset, offset + line_len),
            keyword,
            words,
        }
    }

    /// Reads rows verbatim up to a line that is `end`.
    fn grid(&mut self, words: &Words<'_>, lines: &mut LineIter<'_>) {
        let keyword_span = words.words[0].span;
        if let Err(d) = words.finish("grid") {
            self.diagnostics.push(*d);
        }
        let duplicate = self.map.grid_span.is_some();
        if let Some(first) = self.map.grid_span.filter(|_| duplicate) {
            self.diagnostics.push(
                Diagnostic::error(codes::BAD_GRID, "the map has a second grid")
                    .with_primary(keyword_span, "second grid")
                    .with_secondary(first, "first grid")
                    .with_help("a map draws one building in one grid"),
            );
        } else {
            self.map.grid_span = Some(keyword_span);
        }
        let mut rows = Vec::new();
        let mut closed = false;
        for (offset, line) in lines.by_ref() {
            if line.trim() == "end" {
                closed = true;
                break;
            }
            rows.push(GridRow {
                offset,
                text: line.trim_end().to_string(),
            });
        }
        if !closed {
            // Guess where the drawing stops: at the first row that reads like
            // a declaration; parse the rest as declarations again.
            let stop = rows.iter().position(|r| {
                let first = r.text.split_whitespace().next().unwrap_or("");
                KEYWORDS.split(", ").any(|k| k == first)
            });
            let mut d = Diagnostic::error(codes::BAD_GRID, "the grid is never closed")
                .with_primary(keyword_span, "this grid")
                .with_help("end the drawing with a line that says `end`");
            if let Some(k) = stop {
                let row = &rows[k];
                let span = Span::new(self.source, row.offset, row.offset + row.text.len());
                d = d.with_secondary(span, "the drawing seems to end before this declaration");
                lines.pos = row.offset;
                rows.truncate(k);
            }
            self.diagnostics.push(d);
        }
        while rows.last().is_some_and(|r| r.text.is_empty()) {
            rows.pop();
        }
        if rows.is_empty() && closed {
            self.diagnostics.push(
                Diagnostic::error(codes::BAD_GRID, "the grid is empty")
                    .with_primary(keyword_span, "no rows follow")
                    .with_help("draw walls `#`, rooms and doors between `grid` and `end`"),
            );
        }
        if !duplicate {
            self.map.grid = rows;
        }
    }

    fn declaration(&mut self, mut w: Words<'_>) -> LineResult<()> {
        let line = w.line;
        match w.keyword {
            "map" => {
                let form = "map NAME";
                self.map.name = Some(w.name("the map's name", form)?);
                w.finish(form)
            }
            "scale" => {
                let form = "scale SECONDS-PER-CELL";
                self.map.scale = Some(w.number("the seconds per grid step", form)?);
                w.finish(form)
            }
            "hallway" => {
                let form = "hallway NAME 'c' [entrance 'e']";
                let name = w.name("the hallway's name", form)?;
                let cell = w.cell_char(form)?;
                let entrance = if w.optional_keyword("entrance") {
                    Some(w.cell_char(form)?)
                } else {
                    None
                };
                w.finish(form)?;
                self.map.locations.push(LocationDecl {
                    name,
                    cell,
                    kind: None,
                    entrance,
                    span: line,
                });
                Ok(())
            }
            "room" => {
                let form = "room NAME 'c' [room|endroom]";
                let name = w.name("the room's name", form)?;
                let cell = w.cell_char(form)?;
                let kind = match w.peek().map(|x| (x.text, x.span)) {
                    None => RoomKind::Room,
                    Some(("room", _)) => RoomKind::Room,
                    Some(("endroom", _)) => RoomKind::EndRoom,
                    Some((other, span)) => {
                        return Err(Box::new(
                            Diagnostic::error(
                                codes::BAD_DECLARATION,
                                format!("unknown room kind `{other}`"),
                            )
                            .with_primary(span, "not a room kind")
                            .with_help("the kinds are `room` (the default) and `endroom`"),
                        ));
                    }
                };
                if w.peek().is_some() {
                    w.next += 1;
                }
                w.finish(form)?;
                self.map.locations.push(LocationDecl {
                    name,
                    cell,
                    kind: Some(kind),
                    entrance: None,
                    span: line,
                });
                Ok(())
            }
            "door" => {
                let form = "door 'c' COLOUR";
                let cell = w.cell_char(form)?;
                let colour = w.name("the door's colour", form)?;
                w.finish(form)?;
                self.map.doors.push(DoorDecl {
                    cell,
                    colour,
                    span: line,
                });
                Ok(())
            }
            "robot" | "human" => {
                let form = format!("{} NAME in LOCATION", w.keyword);
                let name = w.name("a name", &form)?;
                w.keyword("in", &form)?;
                let location = w.name("a location", &form)?;
                w.finish(&form)?;
                let decl = AgentDecl {
                    name,
                    location,
                    span: line,
                };
                if w.keyword == "robot" {
                    self.map.robots.push(decl);
                } else {
                    self.map.humans.push(decl);
                }
                Ok(())
            }
            "item" => self.item(w),
            "duration" => {
                let form = "duration lookfor|pickup|handover SECONDS";
                let action = w.name("an action", form)?;
                if !["lookfor", "pickup", "handover"].contains(&action.text.as_str()) {
                    return Err(Box::new(
                        Diagnostic::error(
                            codes::BAD_DECLARATION,
                            format!("`{}` has no fixed duration", action.text),
                        )
                        .with_primary(action.span, "not lookfor, pickup or handover")
                        .with_help("moves take the shortest-path distance; only lookfor, pickup and handover have a declared duration"),
                    ));
                }
                let seconds = w.number("the duration in seconds", form)?;
                w.finish(form)?;
                self.map.durations.push(DurationDecl { action, seconds });
                Ok(())
            }
            "unknown" => {
                let form = "unknown NAME…";
                self.map.unknown.push(w.name("a name", form)?);
                while w.peek().is_some() {
                    self.map.unknown.push(w.name("a name", form)?);
                }
                Ok(())
            }
            "fault" => {
                let fault = parse_fault(&mut w)?;
                self.map.faults.push(fault);
                Ok(())
            }
            "end" => Err(Box::new(
                Diagnostic::error(codes::BAD_GRID, "`end` without a `grid`")
                    .with_primary(w.words[0].span, "nothing to end")
                    .with_help("a grid block starts with a line `grid`"),
            )),
            other => Err(Box::new(
                Diagnostic::error(
                    codes::UNKNOWN_KEYWORD,
                    format!("unknown declaration `{other}`"),
                )
                .with_primary(w.words[0].span, "not a map keyword")
                .with_help(format!("a line starts with one of: {KEYWORDS}"))
                .with_note("comments start with `;`"),
            )),
        }
    }

    fn item(&mut self, mut w: Words<'_>) -> LineResult<()> {
        let form = "item NAME TYPE in LOCATION [color C] [shape S] [symbol S]";
        let name = w.name("the item's name", form)?;
        let type_name = w.name("the item's type", form)?;
        w.keyword("in", form)?;
        let location = w.name("a location", form)?;
        let mut attributes = Vec::new();
        while let Some(word) = w.peek().cloned() {
            let predicate = match word.text {
                "color" | "colour" => "hascolor",
                "shape" => "hasshape",
                "symbol" => "hassymbol",
                other => {
                    return Err(Box::new(
                        Diagnostic::error(
                            codes::BAD_DECLARATION,
                            format!("unknown visual attribute `{other}`"),
                        )
                        .with_primary(word.span, "not an attribute")
                        .with_help("items have `color`, `shape` and `symbol`"),
                    ));
                }
            };
            w.next += 1;
            let value = w.name("the attribute's value", form)?;
            attributes.push((predicate, value));
        }
        self.map.items.push(ItemDecl {
            name,
            type_name,
            location,
            attributes,
            span: w.line,
        });
        Ok(())
    }
}

/// Parses the words after `fault` (also used for a side file of faults).
fn parse_fault(w: &mut Words<'_>) -> LineResult<FaultDecl> {
    let forms = "block A B from T | absent ITEM [at T] | relocate ITEM to LOC [at T] | move HUMAN to LOC at T | fail ACTION with P";
    let Some(kind) = w.peek().cloned() else {
        return Err(w.missing("a kind of fault", &format!("fault {forms}")));
    };
    w.next += 1;
    let fault = match kind.text {
        "block" => {
            let form = "fault block A B from T";
            let a = w.name("a location", form)?;
            let b = w.name("a location", form)?;
            w.keyword("from", form)?;
            let from = w.number("a time in seconds", form)?;
            w.finish(form)?;
            FaultDecl::Block { a, b, from }
        }
        "absent" => {
            let form = "fault absent ITEM [at T]";
            let item = w.name("an item", form)?;
            let at = optional_time(w, form)?;
            FaultDecl::Absent { item, at }
        }
        "relocate" => {
            let form = "fault relocate ITEM to LOCATION [at T]";
            let item = w.name("an item", form)?;
            w.keyword("to", form)?;
            let to = w.name("a location", form)?;
            let at = optional_time(w, form)?;
            FaultDecl::Relocate { item, to, at }
        }
        "move" => {
            let form = "fault move HUMAN to LOCATION at T";
            let human = w.name("a human", form)?;
            w.keyword("to", form)?;
            let to = w.name("a location", form)?;
            w.keyword("at", form)?;
            let at = w.number("a time in seconds", form)?;
            w.finish(form)?;
            FaultDecl::MoveHuman { human, to, at }
        }
        "fail" => {
            let form = "fault fail ACTION with P";
            let action = w.name("an action", form)?;
            w.keyword("with", form)?;
            let probability = w.number("a probability", form)?;
            if probability.value > 1.0 {
                return Err(Box::new(
                    Diagnostic::error(codes::BAD_NUMBER, "a probability cannot exceed 1")
                        .with_primary(probability.span, "above 1")
                        .with_help("write a probability between 0 and 1, e.g. `0.25`"),
                ));
            }
            w.finish(form)?;
            FaultDecl::Fail {
                action,
                probability,
            }
        }
        other => {
            return Err(Box::new(
                Diagnostic::error(codes::BAD_DECLARATION, format!("unknown fault `{other}`"))
                    .with_primary(kind.span, "not a kind of fault")
                    .with_help(format!("a fault is one of: {forms}")),
            ));
        }
    };
    Ok(fault)
}

fn optional_time(w: &mut Words<'_>, form: &str) -> LineResult<Option<Number>> {
    let at = if w.optional_keyword("at") {
        Some(w.number("a time in seconds", form)?)
    } else {
        None
    };
    w.finish(form)?;
    Ok(at)
}

/// Parses a side file of faults: `fault …` lines and comments only.
pub fn parse_faults(text: &str, source: SourceId) -> (Vec<FaultDecl>, Vec<Diagnostic>) {
    let (map, mut diagnostics) = parse_map(text, source);
    diagnostics.retain(|d| d.code != codes::BAD_GRID || map.grid_span.is_some());
    let stray = map.grid_span.into_iter().chain(
        map.locations
            .iter()
            .map(|l| l.span)
            .chain(map.doors.iter().map(|d| d.span))
            .chain(map.robots.iter().chain(&map.humans).map(|a| a.span))
            .chain(map.items.iter().map(|i| i.span)),
    );
    for span in stray {
        diagnostics.push(
            Diagnostic::error(
                codes::BAD_DECLARATION,
                "a faults file holds only `fault` lines",
            )
            .with_primary(span, "not a fault")
            .with_help("move this declaration into the map"),
        );
    }
    crate::diag::sort(&mut diagnostics);
    (map.faults, diagnostics)
}

/// Lines with their byte offsets, without the line terminator.
struct LineIter<'a> {
    text: &'a str,
    pos: usize,
}

impl<'a> LineIter<'a> {
    fn new(text: &'a str) -> Self {
        LineIter { text, pos: 0 }
    }
}

impl<'a> Iterator for LineIter<'a> {
    type Item = (usize, &'a str);

    fn next(&mut self) -> Option<(usize, &'a str)> {
        if self.pos >= self.text.len() {
            return None;
        }
        let start = self.pos;
        let rest = &self.text[start..];
        let (line, advance) = match rest.find('\n') {
            Some(i) => (&rest[..i], i + 1),
            None => (rest, rest.len()),
        };
        self.pos += advance;
        Some((start, line.trim_end_matches('\r')))
    }
}

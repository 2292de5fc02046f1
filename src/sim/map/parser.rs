//! The line-based parser of map files: the grid block verbatim, then one
//! declaration per line; it goes on after a bad line.

use super::faults::parse_fault;
use super::words::{LineIter, LineResult, Word, Words};
use super::*;
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};

pub(super) struct MapParser {
    pub(super) source: SourceId,
    pub(super) map: MapFile,
    pub(super) diagnostics: Vec<Diagnostic>,
}

const KEYWORDS: &str = "map, scale, domain, grid, hallway, room, door, robot, human, item, object, fact, duration, unknown, fault";

impl MapParser {
    pub(super) fn run(&mut self, text: &str) {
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
                let form = "door 'c' COLOUR [unknown]";
                let cell = w.cell_char(form)?;
                let colour = w.name("the door's colour", form)?;
                let colour_unknown = w.optional_keyword("unknown");
                w.finish(form)?;
                self.map.doors.push(DoorDecl {
                    cell,
                    colour,
                    colour_unknown,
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
                let form = "duration ACTION SECONDS";
                let action = w.name("an action", form)?;
                let seconds = w.number("the duration in seconds", form)?;
                w.finish(form)?;
                self.map.durations.push(DurationDecl { action, seconds });
                Ok(())
            }
            "object" => {
                let form = "object NAME TYPE in LOCATION";
                let name = w.name("the object's name", form)?;
                let type_name = w.name("the object's type", form)?;
                w.keyword("in", form)?;
                let location = w.name("a location", form)?;
                w.finish(form)?;
                self.map.objects.push(ObjectDecl {
                    name,
                    type_name,
                    location,
                    span: line,
                });
                Ok(())
            }
            "fact" => {
                let form = "fact PREDICATE ARG…";
                let predicate = w.name("a predicate of the domain", form)?;
                let mut args = Vec::new();
                while w.peek().is_some() {
                    args.push(w.name("a declared name", form)?);
                }
                self.map.facts.push(FactDecl {
                    predicate,
                    args,
                    span: line,
                });
                Ok(())
            }
            "domain" => {
                let form = "domain PATH";
                let path = w.path("the domain file", form)?;
                w.finish(form)?;
                self.map.domain = Some(path);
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

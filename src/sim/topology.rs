//! The topology derived from the grid: locations, doors, passages, distances
//! and which room is at the end of each hallway.
//!
//! Definitions (also in `docs/map-format.md`):
//! - A *location* is the set of cells drawn with its character (a hallway's
//!   entrance character counts as the hallway). It must be one 4-connected
//!   piece. Its *anchor* is the cell nearest its centroid (ties: reading
//!   order); the robot stands there.
//! - A *door* is a 4-connected group of cells drawn with one door character;
//!   it must touch exactly two locations, which it connects.
//! - Two locations whose cells touch directly are connected by open floor.
//! - The *cost* of a passage is the number of grid steps of the shortest walk
//!   from one anchor to the other through the passage, times the map's scale
//!   (seconds per step). Distances between any two locations are shortest
//!   paths (Dijkstra over the passage graph, petgraph).
//! - The *room at the end of a hallway* is the room whose passage into the
//!   hallway is farthest, in grid steps walked inside the hallway, from the
//!   hallway's entrance cell (the cell drawn with the `entrance` character,
//!   or else the hallway's first cell in reading order). Ties go to the room
//!   whose name sorts first.

use super::map::{self, CellChar, LocationDecl, MapFile, RoomKind, codes};
use crate::diag::Diagnostic;
use crate::source::Span;
use petgraph::graph::{NodeIndex, UnGraph};
use std::collections::{BTreeMap, VecDeque};

/// Index of a location in [`Topology::locations`].
pub type LocId = usize;

/// A grid cell as (row, column), both from 0 at the top left of the drawing.
pub type Cell = (usize, usize);

/// What a location is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum LocationKind {
    /// A hallway.
    Hallway,
    /// A room of a declared kind.
    Room(RoomKind),
}

impl LocationKind {
    /// The PDDL type name (`hallway`, `room`, `endroom`).
    pub fn type_name(self) -> &'static str {
        match self {
            LocationKind::Hallway => "hallway",
            LocationKind::Room(kind) => kind.type_name(),
        }
    }

    /// Whether this is a room of either kind.
    pub fn is_room(self) -> bool {
        matches!(self, LocationKind::Room(_))
    }
}

/// A room or hallway.
#[derive(Clone, Debug, PartialEq)]
pub struct Location {
    /// Its name (a PDDL object).
    pub name: String,
    /// Hallway, room or endroom, as declared.
    pub kind: LocationKind,
    /// Its cells in reading order.
    pub cells: Vec<Cell>,
    /// The cell the robot stands on.
    pub anchor: Cell,
    /// Where it was declared.
    pub span: Span,
}

/// A door: a group of door cells joining two locations.
#[derive(Clone, Debug, PartialEq)]
pub struct Door {
    /// Its colour.
    pub colour: String,
    /// Its cells in reading order.
    pub cells: Vec<Cell>,
    /// The two locations it joins (lower index first).
    pub joins: (LocId, LocId),
}

/// A way between two locations: through a door or over open floor.
#[derive(Clone, Debug, PartialEq)]
pub struct Passage {
    /// The two locations (lower index first).
    pub joins: (LocId, LocId),
    /// The door, if any (an index into [`Topology::doors`]).
    pub door: Option<usize>,
    /// Grid steps from anchor to anchor.
    pub steps: u32,
}

/// The end of a hallway.
#[derive(Clone, Debug, PartialEq)]
pub struct HallwayEnd {
    /// The hallway.
    pub hallway: LocId,
    /// The entrance cell distances are measured from.
    pub entrance: Cell,
    /// The room at the end, with the steps from the entrance to its passage;
    /// `None` when no room opens onto the hallway.
    pub room: Option<(LocId, u32)>,
}

/// The grid-derived structure of a map.
#[derive(Clone, Debug)]
pub struct Topology {
    /// The map's name.
    pub name: String,
    /// Seconds per grid step.
    pub scale: f64,
    /// The drawing, row by row, padded to a rectangle with spaces.
    pub rows: Vec<Vec<char>>,
    /// Locations in declaration order.
    pub locations: Vec<Location>,
    /// Doors in reading order of their first cell.
    pub doors: Vec<Door>,
    /// Passages sorted by the locations they join; at most one per pair (the
    /// shortest).
    pub passages: Vec<Passage>,
    /// One entry per hallway, in declaration order.
    pub hallway_ends: Vec<HallwayEnd>,
    /// Shortest-path seconds between every pair (`None`: unreachable).
    distances: Vec<Vec<Option<f64>>>,
    by_name: BTreeMap<String, LocId>,
}

impl Topology {
    /// The location called `name`.
    pub fn find(&self, name: &str) -> Option<LocId> {
        self.by_name.get(name).copied()
    }

    /// The shortest-path distance in seconds from `a` to `b`.
    pub fn distance(&self, a: LocId, b: LocId) -> Option<f64> {
        self.distances.get(a)?.get(b).copied().flatten()
    }

    /// The passage directly joining `a` and `b`, if any.
    pub fn passage(&self, a: LocId, b: LocId) -> Option<&Passage> {
        let key = (a.min(b), a.max(b));
        self.passages
            .binary_search_by(|p| p.joins.cmp(&key))
            .ok()
            .map(|i| &self.passages[i])
    }

    /// The seconds a move along the passage between `a` and `b` takes.
    pub fn passage_seconds(&self, a: LocId, b: LocId) -> Option<f64> {
        self.passage(a, b).map(|p| p.steps as f64 * self.scale)
    }

    /// Locations directly connected to `a`, sorted.
    pub fn neighbours(&self, a: LocId) -> Vec<LocId> {
        let mut out: Vec<LocId> = self
            .passages
            .iter()
            .filter_map(|p| match p.joins {
                (x, y) if x == a => Some(y),
                (x, y) if y == a => Some(x),
                _ => None,
            })
            .collect();
        out.sort_unstable();
        out
    }

    /// The colours of the doors of location `a`, sorted and deduplicated.
    pub fn door_colours(&self, a: LocId) -> Vec<&str> {
        let mut out: Vec<&str> = self
            .doors
            .iter()
            .filter(|d| d.joins.0 == a || d.joins.1 == a)
            .map(|d| d.colour.as_str())
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The room at the end of the first hallway, if there is one.
    pub fn end_room(&self) -> Option<LocId> {
        self.hallway_ends
            .iter()
            .find_map(|h| h.room.map(|(r, _)| r))
    }

    /// The location whose cells include `cell`.
    pub fn location_at(&self, cell: Cell) -> Option<LocId> {
        self.locations
            .iter()
            .position(|l| l.cells.binary_search(&cell).is_ok())
    }
}

/// What a grid cell is, once the legend is applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CellKind {
    Blocked,
    Location(LocId),
    Door(usize),
}

/// Builds the topology from a parsed map; every problem becomes a
/// diagnostic and the result is `None` when the grid cannot be interpreted.
pub fn build(map: &MapFile) -> (Option<Topology>, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    if map.grid_span.is_none() {
        return (None, diagnostics);
    }
    let legend = Legend::new(map, &mut diagnostics);
    let rows = padded_rows(map);
    let kinds = classify(map, &rows, &legend, &mut diagnostics);
    let mut grouped = group_cells(&kinds, map.locations.len());
    let mut locations = Vec::new();
    for (id, decl) in map.locations.iter().enumerate() {
        let cells = std::mem::take(&mut grouped[id]);
        if legend.rejected.contains(&id) {
            continue;
        }
        if let Some(location) = location(map, &kinds, id, decl, cells, &mut diagnostics) {
            locations.push(location);
        }
    }
    if locations.len() != map.locations.len() || has_errors(&diagnostics) {
        return (None, diagnostics);
    }
    let doors = doors(map, &kinds, &mut diagnostics);
    if has_errors(&diagnostics) {
        return (None, diagnostics);
    }
    let passages = passages(&kinds, &locations, &doors);
    let hallway_ends = hallway_ends(
        map,
        &rows,
        &kinds,
        &locations,
        &passages,
        &doors,
        &mut diagnostics,
    );
    let name = map
        .name
        .as_ref()
        .map_or_else(|| "map".to_string(), |n| n.text.clone());
    let scale = map.scale.map_or(1.0, |s| s.value);
    let distances = all_pairs(locations.len(), &passages, scale);
    let by_name = locations
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.clone(), i))
        .collect();
    let topology = Topology {
        name,
        scale,
        rows,
        locations,
        doors,
        passages,
        hallway_ends,
        distances,
        by_name,
    };
    (Some(topology), diagnostics)
}

fn has_errors(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(Diagnostic::is_error)
}

/// Which character means what.
struct Legend {
    /// Locations whose character was already taken (reported once, as a
    /// duplicate, not again as "not drawn").
    rejected: std::collections::BTreeSet<LocId>,
    locations: BTreeMap<char, LocId>,
    entrances: BTreeMap<char, LocId>,
    doors: BTreeMap<char, usize>,
}

impl Legend {
    fn new(map: &MapFile, diagnostics: &mut Vec<Diagnostic>) -> Legend {
        let mut seen: BTreeMap<char, Span> = BTreeMap::new();
        let mut claim = |c: CellChar, diagnostics: &mut Vec<Diagnostic>| -> bool {
            if let Some(first) = seen.get(&c.ch) {
                diagnostics.push(
                    Diagnostic::error(
                        codes::DUPLICATE_CELL_CHAR,
                        format!("the cell character '{}' is declared twice", c.ch),
                    )
                    .with_primary(c.span, "declared again here")
                    .with_secondary(*first, "first declared here")
                    .with_help(
                        "give every room, hallway, entrance and door character its own character",
                    ),
                );
                false
            } else {
                seen.insert(c.ch, c.span);
                true
            }
        };
        let mut legend = Legend {
            rejected: std::collections::BTreeSet::new(),
            locations: BTreeMap::new(),
            entrances: BTreeMap::new(),
            doors: BTreeMap::new(),
        };
        for (id, decl) in map.locations.iter().enumerate() {
            if claim(decl.cell, diagnostics) {
                legend.locations.insert(decl.cell.ch, id);
            } else {
                legend.rejected.insert(id);
            }
            if let Some(e) = decl.entrance
                && claim(e, diagnostics)
            {
                legend.entrances.insert(e.ch, id);
            }
        }
        for (id, decl) in map.doors.iter().enumerate() {
            if claim(decl.cell, diagnostics) {
                legend.doors.insert(decl.cell.ch, id);
            }
        }
        legend
    }
}

fn padded_rows(map: &MapFile) -> Vec<Vec<char>> {
    let width = map
        .grid
        .iter()
        .map(|r| r.text.chars().count())
        .max()
        .unwrap_or(0);
    map.grid
        .iter()
        .map(|r| {
            let mut row: Vec<char> = r.text.chars().collect();
            row.resize(width, map::OUTSIDE);
            row
        })
        .collect()
}

fn classify(
    map: &MapFile,
    rows: &[Vec<char>],
    legend: &Legend,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Vec<CellKind>> {
    let mut undeclared: BTreeMap<char, (Span, usize)> = BTreeMap::new();
    let mut kinds = Vec::with_capacity(rows.len());
    for (r, row) in rows.iter().enumerate() {
        let mut kind_row = Vec::with_capacity(row.len());
        let source_row = &map.grid[r];
        let mut byte_offsets = source_row.text.char_indices().map(|(i, _)| i);
        for &ch in row {
            let offset = byte_offsets.next().unwrap_or(source_row.text.len());
            let kind = if ch == map::WALL || ch == map::OUTSIDE {
                CellKind::Blocked
            } else if let Some(&id) = legend.locations.get(&ch).or(legend.entrances.get(&ch)) {
                CellKind::Location(id)
            } else if let Some(&id) = legend.doors.get(&ch) {
                CellKind::Door(id)
            } else {
                let at = source_row.offset + offset;
                let span = Span::new(map.source, at, at + ch.len_utf8());
                undeclared.entry(ch).or_insert((span, 0)).1 += 1;
                CellKind::Blocked
            };
            kind_row.push(kind);
        }
        kinds.push(kind_row);
    }
    for (ch, (span, count)) in undeclared {
        let mut d = Diagnostic::error(
            codes::UNDECLARED_CELL,
            format!("the grid uses the character {ch:?}, which no declaration gives a meaning"),
        )
        .with_primary(span, "undeclared cell character")
        .with_help(format!(
            "declare it, e.g. `room r1 '{ch}'`, `hallway h1 '{ch}'` or `door '{ch}' green`; `#` is a wall and a space is outside"
        ));
        if count > 1 {
            d = d.with_note(format!("it is used in {count} cells"));
        }
        diagnostics.push(d);
    }
    kinds
}

fn neighbours4(cell: Cell, height: usize, width: usize) -> impl Iterator<Item = Cell> {
    let (r, c) = cell;
    [
        (r.wrapping_sub(1), c),
        (r + 1, c),
        (r, c.wrapping_sub(1)),
        (r, c + 1),
    ]
    .into_iter()
    .filter(move |&(r, c)| r < height && c < width)
}

fn location(
    map: &MapFile,
    kinds: &[Vec<CellKind>],
    id: LocId,
    decl: &LocationDecl,
    cells: Vec<Cell>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Location> {
    let what = if decl.kind.is_some() {
        "room"
    } else {
        "hallway"
    };
    if cells.is_empty() {
        diagnostics.push(
            Diagnostic::error(
                codes::LOCATION_NOT_DRAWN,
                format!("the {what} `{}` is declared but not drawn", decl.name.text),
            )
            .with_primary(
                decl.cell.span,
                format!("no grid cell uses '{}'", decl.cell.ch),
            )
            .with_help("draw its cells in the grid, or remove the declaration"),
        );
        return None;
    }
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let reached = flood(&cells[..1], height, width, |c| {
        kinds[c.0][c.1] == CellKind::Location(id)
    });
    if reached.len() != cells.len() {
        let stray = cells
            .iter()
            .find(|c| reached.binary_search(c).is_err())
            .copied()
            .unwrap_or(cells[0]);
        diagnostics.push(
            Diagnostic::error(
                codes::LOCATION_SPLIT,
                format!("the {what} `{}` is drawn in separate pieces", decl.name.text),
            )
            .with_primary(grid_span(map, stray), "this cell is cut off from the rest")
            .with_secondary(grid_span(map, cells[0]), "first piece starts here")
            .with_help(format!(
                "a {what} is one connected area; join the pieces or give the other piece its own declaration"
            )),
        );
        return None;
    }
    if let Some(entrance) = decl.entrance {
        let count = cells
            .iter()
            .filter(|c| map_char(map, **c) == Some(entrance.ch))
            .count();
        if count != 1 {
            diagnostics.push(
                Diagnostic::error(
                    codes::BAD_ENTRANCE,
                    format!(
                        "the entrance of `{}` must be drawn exactly once, not {count} times",
                        decl.name.text
                    ),
                )
                .with_primary(entrance.span, "entrance character")
                .with_help("draw the entrance character on one cell of the hallway"),
            );
        }
    }
    let anchor = anchor(&cells);
    Some(Location {
        name: decl.name.text.clone(),
        kind: decl.kind.map_or(LocationKind::Hallway, LocationKind::Room),
        cells,
        anchor,
        span: decl.span,
    })
}

fn map_char(map: &MapFile, cell: Cell) -> Option<char> {
    map.grid.get(cell.0)?.text.chars().nth(cell.1)
}

/// The span of a grid cell in the map source.
fn grid_span(map: &MapFile, cell: Cell) -> Span {
    let row = &map.grid[cell.0];
    let offset = row
        .text
        .char_indices()
        .nth(cell.1)
        .map_or(row.text.len(), |(i, _)| i);
    let len = row.text[offset..].chars().next().map_or(1, char::len_utf8);
    Span::new(map.source, row.offset + offset, row.offset + offset + len)
}

/// The cells of every location, each list in reading order.
fn group_cells(kinds: &[Vec<CellKind>], n: usize) -> Vec<Vec<Cell>> {
    let mut out = vec![Vec::new(); n];
    for (r, row) in kinds.iter().enumerate() {
        for (c, &k) in row.iter().enumerate() {
            if let CellKind::Location(id) = k {
                out[id].push((r, c));
            }
        }
    }
    out
}

/// Cells reachable from `seeds` through cells satisfying `inside`, sorted.
fn flood(seeds: &[Cell], height: usize, width: usize, inside: impl Fn(Cell) -> bool) -> Vec<Cell> {
    let mut seen = std::collections::BTreeSet::new();
    let mut queue: VecDeque<Cell> = seeds.iter().copied().collect();
    seen.extend(seeds.iter().copied());
    while let Some(cell) = queue.pop_front() {
        for n in neighbours4(cell, height, width) {
            if inside(n) && seen.insert(n) {
                queue.push_back(n);
            }
        }
    }
    seen.into_iter().collect()
}

fn anchor(cells: &[Cell]) -> Cell {
    let n = cells.len() as f64;
    let (sr, sc) = cells
        .iter()
        .fold((0.0, 0.0), |(a, b), &(r, c)| (a + r as f64, b + c as f64));
    let (cr, cc) = (sr / n, sc / n);
    let mut best = cells[0];
    let mut best_d = f64::INFINITY;
    for &(r, c) in cells {
        let d = (r as f64 - cr).powi(2) + (c as f64 - cc).powi(2);
        if d < best_d - 1e-9 {
            best = (r, c);
            best_d = d;
        }
    }
    best
}

fn doors(map: &MapFile, kinds: &[Vec<CellKind>], diagnostics: &mut Vec<Diagnostic>) -> Vec<Door> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let mut assigned = vec![vec![false; width]; height];
    let mut out = Vec::new();
    for (r, row) in kinds.iter().enumerate() {
        for (c, &kind) in row.iter().enumerate() {
            let CellKind::Door(decl) = kind else { continue };
            if assigned[r][c] {
                continue;
            }
            let cells = flood(&[(r, c)], height, width, |x| kinds[x.0][x.1] == kind);
            let mut touches: Vec<LocId> = cells
                .iter()
                .flat_map(|&x| neighbours4(x, height, width))
                .filter_map(|x| match kinds[x.0][x.1] {
                    CellKind::Location(l) => Some(l),
                    _ => None,
                })
                .collect();
            touches.sort_unstable();
            touches.dedup();
            for &(x, y) in &cells {
                assigned[x][y] = true;
            }
            if touches.len() != 2 {
                let names: Vec<&str> = touches
                    .iter()
                    .map(|&l| map.locations[l].name.text.as_str())
                    .collect();
                let found = if names.is_empty() {
                    "no location".to_string()
                } else {
                    format!("{} location(s): {}", names.len(), names.join(", "))
                };
                diagnostics.push(
                    Diagnostic::error(
                        codes::BAD_DOOR,
                        format!("a door must join exactly two locations, this one touches {found}"),
                    )
                    .with_primary(grid_span(map, cells[0]), "this door")
                    .with_secondary(map.doors[decl].cell.span, "door character declared here")
                    .with_help("put a door in a wall between two locations (a room and the hallway, or two rooms)"),
                );
                continue;
            }
            out.push(Door {
                colour: map.doors[decl].colour.text.clone(),
                cells,
                joins: (touches[0], touches[1]),
            });
        }
    }
    out
}

/// BFS steps from a location's anchor to each of its cells.
fn inner_distances(location: &Location, kinds: &[Vec<CellKind>], id: LocId) -> BTreeMap<Cell, u32> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let mut dist = BTreeMap::new();
    dist.insert(location.anchor, 0);
    let mut queue = VecDeque::from([location.anchor]);
    while let Some(cell) = queue.pop_front() {
        let d = dist[&cell];
        for n in neighbours4(cell, height, width) {
            if kinds[n.0][n.1] == CellKind::Location(id) && !dist.contains_key(&n) {
                dist.insert(n, d + 1);
                queue.push_back(n);
            }
        }
    }
    dist
}

fn passages(kinds: &[Vec<CellKind>], locations: &[Location], doors: &[Door]) -> Vec<Passage> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let inner: Vec<BTreeMap<Cell, u32>> = locations
        .iter()
        .enumerate()
        .map(|(id, l)| inner_distances(l, kinds, id))
        .collect();
    let mut best: BTreeMap<(LocId, LocId), Passage> = BTreeMap::new();
    let mut offer = |p: Passage| {
        let entry = best.entry(p.joins).or_insert_with(|| p.clone());
        if p.steps < entry.steps {
            *entry = p;
        }
    };
    // Open floor: two locations' cells side by side.
    for (a, loc) in locations.iter().enumerate() {
        for &cell in &loc.cells {
            for n in neighbours4(cell, height, width) {
                if let CellKind::Location(b) = kinds[n.0][n.1]
                    && b > a
                {
                    offer(Passage {
                        joins: (a, b),
                        door: None,
                        steps: inner[a][&cell] + 1 + inner[b][&n],
                    });
                }
            }
        }
    }
    // Doors: anchor → door cells → anchor.
    for (d, door) in doors.iter().enumerate() {
        let (a, b) = door.joins;
        let steps = through_door(door, kinds, &inner[a], a, &inner[b], b, height, width);
        if let Some(steps) = steps {
            offer(Passage {
                joins: (a, b),
                door: Some(d),
                steps,
            });
        }
    }
    best.into_values().collect()
}

#[allow(clippy::too_many_arguments)]
fn through_door(
    door: &Door,
    kinds: &[Vec<CellKind>],
    from: &BTreeMap<Cell, u32>,
    a: LocId,
    to: &BTreeMap<Cell, u32>,
    b: LocId,
    height: usize,
    width: usize,
) -> Option<u32> {
    let side = |cell: Cell, dist: &BTreeMap<Cell, u32>, loc: LocId| -> Option<u32> {
        neighbours4(cell, height, width)
            .filter(|n| kinds[n.0][n.1] == CellKind::Location(loc))
            .filter_map(|n| dist.get(&n).map(|d| d + 1))
            .min()
    };
    // Dijkstra-free relaxation: door groups are tiny, so iterate to a fixpoint.
    let mut cost: BTreeMap<Cell, u32> = door
        .cells
        .iter()
        .filter_map(|&c| side(c, from, a).map(|d| (c, d)))
        .collect();
    let mut changed = true;
    while changed {
        changed = false;
        for &c in &door.cells {
            let via = neighbours4(c, height, width)
                .filter_map(|n| cost.get(&n).map(|d| d + 1))
                .min();
            if let Some(v) = via
                && cost.get(&c).is_none_or(|&old| v < old)
            {
                cost.insert(c, v);
                changed = true;
            }
        }
    }
    door.cells
        .iter()
        .filter_map(|&c| Some(cost.get(&c)? + side(c, to, b)?))
        .min()
}

#[allow(clippy::too_many_arguments)]
fn hallway_ends(
    map: &MapFile,
    rows: &[Vec<char>],
    kinds: &[Vec<CellKind>],
    locations: &[Location],
    passages: &[Passage],
    doors: &[Door],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<HallwayEnd> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let mut out = Vec::new();
    for (h, hallway) in locations.iter().enumerate() {
        if hallway.kind != LocationKind::Hallway {
            continue;
        }
        let entrance_char = map.locations[h].entrance.map(|e| e.ch);
        let entrance = hallway
            .cells
            .iter()
            .copied()
            .find(|c| Some(rows[c.0][c.1]) == entrance_char)
            .unwrap_or(hallway.cells[0]);
        let along = {
            let start = Location {
                anchor: entrance,
                ..hallway.clone()
            };
            inner_distances(&start, kinds, h)
        };
        let mut best: Option<(LocId, u32)> = None;
        for p in passages {
            let room = match p.joins {
                (x, y) if x == h => y,
                (x, y) if y == h => x,
                _ => continue,
            };
            if !locations[room].kind.is_room() {
                continue;
            }
            let contact: Vec<Cell> = match p.door {
                Some(d) => doors[d].cells.clone(),
                None => locations[room].cells.clone(),
            };
            let Some(steps) = contact
                .iter()
                .flat_map(|&c| neighbours4(c, height, width))
                .filter_map(|n| along.get(&n).copied())
                .min()
            else {
                continue;
            };
            let better = match best {
                None => true,
                Some((r, s)) => {
                    steps > s || (steps == s && locations[room].name < locations[r].name)
                }
            };
            if better {
                best = Some((room, steps));
            }
        }
        end_room_check(map, locations, h, best, diagnostics);
        out.push(HallwayEnd {
            hallway: h,
            entrance,
            room: best,
        });
    }
    out
}

fn end_room_check(
    map: &MapFile,
    locations: &[Location],
    hallway: LocId,
    end: Option<(LocId, u32)>,
    diagnostics: &mut Vec<Diagnostic>,
) {
    for (id, loc) in locations.iter().enumerate() {
        let declared_end = loc.kind == LocationKind::Room(RoomKind::EndRoom);
        let opens_here = end.is_some_and(|(r, _)| r == id);
        if declared_end && !opens_here && end.is_some() {
            let actual = end.map_or("", |(r, _)| locations[r].name.as_str());
            diagnostics.push(
                Diagnostic::warning(
                    codes::END_ROOM_MISMATCH,
                    format!(
                        "`{}` is declared `endroom`, but the room at the end of `{}` is `{actual}`",
                        loc.name, locations[hallway].name
                    ),
                )
                .with_primary(map.locations[id].span, "declared endroom")
                .with_help("the end of a hallway is the room whose door is farthest along it from its entrance; move the entrance or the declaration"),
            );
        }
    }
}

fn all_pairs(n: usize, passages: &[Passage], scale: f64) -> Vec<Vec<Option<f64>>> {
    let mut graph: UnGraph<LocId, f64> = UnGraph::with_capacity(n, passages.len());
    let nodes: Vec<NodeIndex> = (0..n).map(|i| graph.add_node(i)).collect();
    for p in passages {
        graph.add_edge(nodes[p.joins.0], nodes[p.joins.1], p.steps as f64 * scale);
    }
    (0..n)
        .map(|a| {
            let reached = petgraph::algo::dijkstra(&graph, nodes[a], None, |e| *e.weight());
            (0..n).map(|b| reached.get(&nodes[b]).copied()).collect()
        })
        .collect()
}

impl std::fmt::Display for Topology {
    /// A stable dump: locations, doors, passages, hallway ends, distances.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let height = self.rows.len();
        let width = self.rows.first().map_or(0, Vec::len);
        writeln!(
            f,
            "map {}: {width}x{height} cells, {} s per step",
            self.name, self.scale
        )?;
        writeln!(f, "locations:")?;
        for l in &self.locations {
            writeln!(
                f,
                "  {} {} cells={} anchor={:?}",
                l.name,
                l.kind.type_name(),
                l.cells.len(),
                l.anchor
            )?;
        }
        writeln!(f, "doors:")?;
        for d in &self.doors {
            writeln!(
                f,
                "  {} door at {:?} joins {} and {}",
                d.colour,
                d.cells[0],
                self.locations[d.joins.0].name,
                self.locations[d.joins.1].name
            )?;
        }
        writeln!(f, "passages:")?;
        for p in &self.passages {
            let via = p.door.map_or("open floor".to_string(), |d| {
                format!("{} door", self.doors[d].colour)
            });
            writeln!(
                f,
                "  {} -- {} via {via}: {} steps, {:.3} s",
                self.locations[p.joins.0].name,
                self.locations[p.joins.1].name,
                p.steps,
                p.steps as f64 * self.scale
            )?;
        }
        for h in &self.hallway_ends {
            match h.room {
                Some((r, s)) => writeln!(
                    f,
                    "end of {} (entrance {:?}): {} ({s} steps along the hallway)",
                    self.locations[h.hallway].name, h.entrance, self.locations[r].name
                )?,
                None => writeln!(
                    f,
                    "end of {} (entrance {:?}): no room opens onto it",
                    self.locations[h.hallway].name, h.entrance
                )?,
            }
        }
        writeln!(f, "distances (s):")?;
        for (a, la) in self.locations.iter().enumerate() {
            write!(f, "  {}:", la.name)?;
            for (b, lb) in self.locations.iter().enumerate() {
                if a != b {
                    match self.distance(a, b) {
                        Some(d) => write!(f, " {}={d:.3}", lb.name)?,
                        None => write!(f, " {}=unreachable", lb.name)?,
                    }
                }
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

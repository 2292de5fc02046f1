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

mod cells;
mod ends;
mod passages;

use super::map::{MapFile, RoomKind};
use crate::diag::Diagnostic;
use crate::source::Span;
use cells::{Legend, classify, group_cells, location, padded_rows};
use ends::hallway_ends;
use passages::{all_pairs, doors, passages};
use std::collections::BTreeMap;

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
    /// Whether the robot does not know the colour at the start (`door 'c'
    /// COLOUR unknown`): the world knows it, the robot sees it by looking.
    pub colour_unknown: bool,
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
pub(super) enum CellKind {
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

//! The map part of a report: the grid with its locations and doors, the
//! hallways' ends, and where the robot, the humans and the items (hidden
//! truth) were over time, replayed from the simulator's history.

use crate::sim::MapModel;
use crate::sim::engine::{ItemPlace, State};
use crate::sim::topology::{LocId, Topology};
use serde::Serialize;
use std::collections::{BTreeSet, VecDeque};

/// A grid cell as `[row, column]`.
pub type Cell = [usize; 2];

/// Codes of [`MapView::grid`] that are not a location index.
const OUTSIDE: i32 = -1;
const WALL: i32 = -2;
/// Door `k` is `DOOR - k`.
const DOOR: i32 = -3;

/// The map and everything that moved on it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapView {
    /// The map's name.
    pub name: String,
    /// Rows of cell codes: a location index, -1 outside, -2 wall, -3 - k
    /// door k.
    pub grid: Vec<Vec<i32>>,
    /// Locations in declaration order.
    pub locations: Vec<LocationView>,
    /// Doors.
    pub doors: Vec<DoorView>,
    /// Each hallway's entrance and the room at its end.
    pub hallway_ends: Vec<HallwayEndView>,
    /// The robot's path.
    pub robot: Track,
    /// Each human's path (hidden truth where the robot did not see them).
    pub humans: Vec<Track>,
    /// Where each item really was (hidden truth).
    pub items: Vec<ItemTrack>,
    /// Doors blocked by faults, from when (hidden truth until the robot
    /// tries them).
    pub blocked: Vec<Blocked>,
}

/// A room or hallway.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LocationView {
    /// Its name.
    pub name: String,
    /// `hallway`, `room` or `endroom`.
    pub kind: &'static str,
    /// The cell the robot stands on.
    pub anchor: Cell,
    /// The centre of its cells (where its name is written), in cells.
    pub centre: [f64; 2],
}

/// A door.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DoorView {
    /// Its colour as the map names it.
    pub colour: String,
    /// The two locations it joins.
    pub joins: [String; 2],
}

/// A hallway's end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HallwayEndView {
    /// The hallway.
    pub hallway: String,
    /// Its entrance cell.
    pub entrance: Cell,
    /// The room at the far end from the entrance.
    pub end_room: Option<String>,
}

/// Someone's path: a start cell and the walks after it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Track {
    /// The robot's or human's name.
    pub name: String,
    /// Where they start.
    pub start: Cell,
    /// Each walk, in time order.
    pub legs: Vec<Leg>,
}

/// One walk from a location to another.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Leg {
    /// When it starts, seconds.
    pub start: f64,
    /// When it arrives (equal to `start` for a move the map scripts as a
    /// jump, such as a human's).
    pub end: f64,
    /// The cells walked, anchor to anchor.
    pub path: Vec<Cell>,
}

/// Where an item really was.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ItemTrack {
    /// Its name.
    pub name: String,
    /// Its type.
    pub type_name: String,
    /// Its visual attributes (`color white`).
    pub attributes: Vec<String>,
    /// Each change of where it is, from time 0.
    pub places: Vec<ItemAt>,
}

/// An item's place from a time on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ItemAt {
    /// Seconds.
    pub time: f64,
    /// Where.
    #[serde(flatten)]
    pub place: Place,
}

/// Where an item is.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "place", rename_all = "snake_case")]
pub enum Place {
    /// Lying in a location.
    At {
        /// The location's name.
        location: String,
        /// The cell it is drawn on.
        cell: Cell,
    },
    /// In the robot's hand.
    Held,
    /// Handed to a human (an index into [`MapView::humans`]).
    With {
        /// The human.
        human: usize,
    },
    /// Not in the world any more.
    Gone,
}

/// A door blocked from a time on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Blocked {
    /// Seconds.
    pub time: f64,
    /// The door (an index into [`MapView::doors`]), if the passage has one.
    pub door: Option<usize>,
    /// The two locations.
    pub between: [String; 2],
}

/// The map view of a run from the simulator's `history`.
pub fn view(model: &MapModel, history: &[State]) -> MapView {
    let topology = &model.topology;
    let name = |l: LocId| model.location_name(l).to_string();
    MapView {
        name: topology.name.clone(),
        grid: grid(topology),
        locations: topology
            .locations
            .iter()
            .map(|l| LocationView {
                name: l.name.clone(),
                kind: l.kind.type_name(),
                anchor: cell(l.anchor),
                centre: centre(&l.cells),
            })
            .collect(),
        doors: topology
            .doors
            .iter()
            .map(|d| DoorView {
                colour: d.colour.clone(),
                joins: [name(d.joins.0), name(d.joins.1)],
            })
            .collect(),
        hallway_ends: topology
            .hallway_ends
            .iter()
            .map(|h| HallwayEndView {
                hallway: name(h.hallway),
                entrance: cell(h.entrance),
                end_room: h.room.map(|(r, _)| name(r)),
            })
            .collect(),
        robot: robot_track(model, history),
        humans: (0..model.humans.len())
            .map(|h| human_track(model, history, h))
            .collect(),
        items: (0..model.items.len())
            .map(|i| item_track(model, history, i))
            .collect(),
        blocked: blocked(model, history),
    }
}

fn cell((r, c): (usize, usize)) -> Cell {
    [r, c]
}

fn centre(cells: &[(usize, usize)]) -> [f64; 2] {
    let n = cells.len().max(1) as f64;
    let (r, c) = cells
        .iter()
        .fold((0.0, 0.0), |(r, c), &(a, b)| (r + a as f64, c + b as f64));
    [r / n, c / n]
}

fn grid(topology: &Topology) -> Vec<Vec<i32>> {
    let mut grid: Vec<Vec<i32>> = topology
        .rows
        .iter()
        .map(|row| {
            row.iter()
                .map(|&ch| {
                    if ch == crate::sim::map::WALL {
                        WALL
                    } else {
                        OUTSIDE
                    }
                })
                .collect()
        })
        .collect();
    for (k, l) in topology.locations.iter().enumerate() {
        for &(r, c) in &l.cells {
            grid[r][c] = k as i32;
        }
    }
    for (k, d) in topology.doors.iter().enumerate() {
        for &(r, c) in &d.cells {
            grid[r][c] = DOOR - k as i32;
        }
    }
    grid
}

/// The robot's walks: a move's leg runs from its start (the snapshot with
/// the move running) to the snapshot where the robot is elsewhere.
fn robot_track(model: &MapModel, history: &[State]) -> Track {
    let topology = &model.topology;
    let mut legs = Vec::new();
    let mut at = model.robot_start;
    let mut moving_since = None;
    for state in history {
        if state.running.as_ref().is_some_and(|c| c.name == "move") {
            moving_since.get_or_insert(state.now.seconds());
            continue;
        }
        if state.robot_at != at {
            let end = state.now.seconds();
            legs.push(Leg {
                start: moving_since.unwrap_or(end),
                end,
                path: path(topology, at, state.robot_at),
            });
            at = state.robot_at;
        }
        if state.running.is_none() {
            moving_since = None;
        }
    }
    Track {
        name: model.robot.clone(),
        start: cell(topology.locations[model.robot_start].anchor),
        legs,
    }
}

fn human_track(model: &MapModel, history: &[State], h: usize) -> Track {
    let topology = &model.topology;
    let (name, start) = &model.humans[h];
    let mut at = *start;
    let mut legs = Vec::new();
    for state in history {
        let now = state.humans[h];
        if now != at {
            let t = state.now.seconds();
            legs.push(Leg {
                start: t,
                end: t,
                path: path(topology, at, now),
            });
            at = now;
        }
    }
    Track {
        name: name.clone(),
        start: cell(topology.locations[*start].anchor),
        legs,
    }
}

fn item_track(model: &MapModel, history: &[State], i: usize) -> ItemTrack {
    let item = &model.items[i];
    let topology = &model.topology;
    let place_of = |p: ItemPlace| match p {
        ItemPlace::At(l) => Place::At {
            location: model.location_name(l).to_string(),
            cell: item_cell(topology, l, i),
        },
        ItemPlace::Held => Place::Held,
        ItemPlace::With(h) => Place::With { human: h },
        ItemPlace::Gone => Place::Gone,
    };
    let mut places = vec![ItemAt {
        time: 0.0,
        place: place_of(ItemPlace::At(item.location)),
    }];
    let mut last = ItemPlace::At(item.location);
    for state in history {
        if state.items[i] != last {
            last = state.items[i];
            places.push(ItemAt {
                time: state.now.seconds(),
                place: place_of(last),
            });
        }
    }
    ItemTrack {
        name: item.name.clone(),
        type_name: item.type_name.clone(),
        attributes: item
            .attributes
            .iter()
            .map(|(p, v)| format!("{p} {v}"))
            .collect(),
        places,
    }
}

/// An item's cell in a location: off the anchor (where the robot stands),
/// one cell further in reading order per item, so items do not cover
/// each other.
fn item_cell(topology: &Topology, l: LocId, item: usize) -> Cell {
    let loc = &topology.locations[l];
    let start = loc.cells.iter().position(|&c| c == loc.anchor).unwrap_or(0);
    let k = (start + 1 + item) % loc.cells.len().max(1);
    cell(loc.cells.get(k).copied().unwrap_or(loc.anchor))
}

fn blocked(model: &MapModel, history: &[State]) -> Vec<Blocked> {
    let topology = &model.topology;
    let mut seen: BTreeSet<(LocId, LocId)> = BTreeSet::new();
    let mut out = Vec::new();
    for state in history {
        for &joins in &state.blocked {
            if seen.insert(joins) {
                out.push(Blocked {
                    time: state.now.seconds(),
                    door: topology.doors.iter().position(|d| d.joins == joins),
                    between: [
                        model.location_name(joins.0).to_string(),
                        model.location_name(joins.1).to_string(),
                    ],
                });
            }
        }
    }
    out
}

/// The cells from `from`'s anchor to `to`'s: a shortest 4-connected walk
/// through the two locations and the doors between them, else through any
/// floor, else the two anchors.
fn path(topology: &Topology, from: LocId, to: LocId) -> Vec<Cell> {
    let a = topology.locations[from].anchor;
    let b = topology.locations[to].anchor;
    let joins = (from.min(to), from.max(to));
    let near = |c: (usize, usize)| match topology.location_at(c) {
        Some(l) => l == from || l == to,
        None => topology
            .doors
            .iter()
            .any(|d| d.joins == joins && d.cells.contains(&c)),
    };
    let any = |c: (usize, usize)| {
        topology.location_at(c).is_some() || topology.doors.iter().any(|d| d.cells.contains(&c))
    };
    bfs(topology, a, b, &near)
        .or_else(|| bfs(topology, a, b, &any))
        .unwrap_or_else(|| vec![a, b])
        .into_iter()
        .map(cell)
        .collect()
}

fn bfs(
    topology: &Topology,
    from: (usize, usize),
    to: (usize, usize),
    walkable: &dyn Fn((usize, usize)) -> bool,
) -> Option<Vec<(usize, usize)>> {
    let rows = topology.rows.len();
    let cols = topology.rows.first().map_or(0, Vec::len);
    let mut back = vec![vec![None; cols]; rows];
    let mut queue = VecDeque::from([from]);
    back[from.0][from.1] = Some(from);
    while let Some((r, c)) = queue.pop_front() {
        if (r, c) == to {
            let mut out = vec![to];
            let mut at = to;
            while at != from {
                at = back[at.0][at.1]?;
                out.push(at);
            }
            out.reverse();
            return Some(out);
        }
        let next = [
            (r.wrapping_sub(1), c),
            (r + 1, c),
            (r, c.wrapping_sub(1)),
            (r, c + 1),
        ];
        for n in next {
            if n.0 < rows && n.1 < cols && back[n.0][n.1].is_none() && walkable(n) {
                back[n.0][n.1] = Some((r, c));
                queue.push_back(n);
            }
        }
    }
    None
}

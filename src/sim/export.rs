//! The map as PDDL objects and init facts for a USAR problem, limited to
//! what the robot may know at the start.
//!
//! What is exported (the map's vocabulary, [`super::truth`]): the robot,
//! humans, known locations and the map's `object`s as typed objects; door
//! colours as `color` objects; `(at cindy L)`, `(at H L)` for humans whose
//! place is known, `(at O L)` for objects; the `fact` lines that name no
//! item and nothing unknown; `(connected A B)` both ways for every passage between known
//! locations; `(doorcolor R C)`; `(= (distance A B) S)` for every connected
//! pair, from the shortest walk through the passage. Never exported: items
//! (they are hidden until sensed), blocked doors and other faults, door
//! colours the map hides (`door 'c' COLOUR unknown`, `unknown doorcolor`).
//! When `endroom` is unknown, the room at the end of the hallway is typed
//! `room`.

use super::model::MapModel;
use super::topology::{Door, LocId, LocationKind, Topology};
use crate::world::Atom;
use crate::world::map::{EndRoom, HallwayEnd, KnownLocation, KnownMap, PlaceKind};
use std::collections::{BTreeMap, BTreeSet};

/// What the robot does not know at the start.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Knowledge {
    /// Unknown location and human names, and `endroom` for "which room is
    /// at the end of the hallway".
    pub unknown: BTreeSet<String>,
}

impl Knowledge {
    /// The knowledge the map declares (its `unknown` lines).
    pub fn of_map(model: &MapModel) -> Knowledge {
        Knowledge {
            unknown: model.unknown.clone(),
        }
    }

    /// Whether the robot knows `name`.
    pub fn knows(&self, name: &str) -> bool {
        !self.unknown.contains(name)
    }

    /// Whether the robot knows a door's colour at the start: neither the
    /// door (`door 'c' COLOUR unknown`) nor every door (`unknown
    /// doorcolor`) hides it.
    pub fn knows_colour(&self, door: &Door) -> bool {
        !door.colour_unknown && self.knows(DOOR_COLOURS)
    }
}

/// The `unknown` word that hides the colour of every door.
const DOOR_COLOURS: &str = "doorcolor";

/// The colours of location `l`'s doors that the robot knows, sorted, and
/// how many of its doors have a colour it does not know.
fn door_colours<'t>(
    topology: &'t Topology,
    l: LocId,
    knowledge: &Knowledge,
) -> (Vec<&'t str>, usize) {
    let doors = topology
        .doors
        .iter()
        .filter(|d| d.joins.0 == l || d.joins.1 == l);
    let (seen, unseen): (Vec<&Door>, Vec<&Door>) = doors.partition(|d| knowledge.knows_colour(d));
    let mut colours: Vec<&str> = seen.iter().map(|d| d.colour.as_str()).collect();
    colours.sort_unstable();
    colours.dedup();
    (colours, unseen.len())
}

pub use crate::world::known::{InitFact, ProblemFacts};

/// Exports what the robot may know of `model`.
pub fn export(model: &MapModel, knowledge: &Knowledge) -> ProblemFacts {
    let topology = &model.topology;
    let known = |l: LocId| knowledge.knows(&topology.locations[l].name);
    let end_room = topology.end_room();
    let mut objects: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut add = |t: &str, n: &str| {
        objects
            .entry(t.to_string())
            .or_default()
            .push(n.to_string())
    };
    add("robot", &model.robot);
    for (l, loc) in topology.locations.iter().enumerate() {
        if !known(l) {
            continue;
        }
        add(export_type(loc, Some(l) == end_room, knowledge), &loc.name);
    }
    for (human, _) in &model.humans {
        add("human", human);
    }
    for thing in &model.objects {
        add(&thing.type_name, &thing.name);
    }
    let mut atoms = BTreeSet::new();
    let robot_at = topology.locations[model.robot_start].name.as_str();
    atoms.insert(Atom::new("at", &[&model.robot, robot_at]));
    for fact in &model.facts {
        let known_arg = |a: &String| {
            !model.is_item(a) && knowledge.knows(a) && topology.find(a).is_none_or(&known)
        };
        if fact.atom.args.iter().all(known_arg) {
            atoms.insert(fact.atom.clone());
        }
    }
    for thing in &model.objects {
        if known(thing.location) {
            atoms.insert(Atom::new(
                "at",
                &[&thing.name, &topology.locations[thing.location].name],
            ));
        }
    }
    for (human, l) in &model.humans {
        if knowledge.knows(human) && known(*l) {
            atoms.insert(Atom::new("at", &[human, &topology.locations[*l].name]));
        }
    }
    let mut colours = BTreeSet::new();
    let mut distances = Vec::new();
    for p in &topology.passages {
        let (a, b) = p.joins;
        if !known(a) || !known(b) {
            continue;
        }
        let (na, nb) = (&topology.locations[a].name, &topology.locations[b].name);
        atoms.insert(Atom::new("connected", &[na, nb]));
        atoms.insert(Atom::new("connected", &[nb, na]));
        let seconds = p.steps as f64 * topology.scale;
        distances.push(InitFact::Distance(na.clone(), nb.clone(), seconds));
        distances.push(InitFact::Distance(nb.clone(), na.clone(), seconds));
    }
    for (l, loc) in topology.locations.iter().enumerate() {
        if known(l) && loc.kind.is_room() {
            for colour in door_colours(topology, l, knowledge).0 {
                if topology
                    .doors
                    .iter()
                    .any(|d| d.colour == colour && known(d.joins.0) && known(d.joins.1))
                {
                    atoms.insert(Atom::new("doorcolor", &[&loc.name, colour]));
                    colours.insert(colour.to_string());
                }
            }
        }
    }
    for c in colours {
        add("color", &c);
    }
    for names in objects.values_mut() {
        names.sort();
        names.dedup();
    }
    distances.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
    let mut init: Vec<InitFact> = atoms.into_iter().map(InitFact::Atom).collect();
    init.extend(distances);
    ProblemFacts { objects, init }
}

/// The type a known location is exported as: the room at the hallway's
/// end is an `endroom` only when the robot knows which room that is.
fn export_type(
    loc: &super::topology::Location,
    is_end: bool,
    knowledge: &Knowledge,
) -> &'static str {
    match loc.kind {
        LocationKind::Room(_) if is_end && knowledge.knows("endroom") => "endroom",
        LocationKind::Room(_) => "room",
        LocationKind::Hallway => "hallway",
    }
}

/// The building as the robot knows it (`world::map::KnownMap`): known
/// locations with their door colours and which room ends each hallway
/// when the robot knows that. Never items, never faults.
pub fn known_map(model: &MapModel, knowledge: &Knowledge) -> KnownMap {
    let topology = &model.topology;
    let known = |l: LocId| knowledge.knows(&topology.locations[l].name);
    let locations = topology
        .locations
        .iter()
        .enumerate()
        .filter(|(l, _)| known(*l))
        .map(|(l, loc)| {
            let (colours, unseen) = door_colours(topology, l, knowledge);
            KnownLocation {
                name: loc.name.clone(),
                type_name: export_type(loc, Some(l) == topology.end_room(), knowledge).to_string(),
                kind: if loc.kind.is_room() {
                    PlaceKind::Room
                } else {
                    PlaceKind::Hallway
                },
                door_colours: colours.into_iter().map(str::to_string).collect(),
                unseen_doors: unseen,
            }
        })
        .collect();
    let hallway_ends = topology
        .hallway_ends
        .iter()
        .map(|h| HallwayEnd {
            hallway: topology.locations[h.hallway].name.clone(),
            room: match h.room {
                _ if !knowledge.knows("endroom") => EndRoom::Unknown,
                Some((r, _)) if known(r) => EndRoom::Known(topology.locations[r].name.clone()),
                Some(_) => EndRoom::Unknown,
                None => EndRoom::None,
            },
        })
        .collect();
    KnownMap {
        locations,
        hallway_ends,
    }
}

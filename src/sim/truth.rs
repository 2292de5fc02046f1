//! The world's true state as ground facts of the domain, built from the map.
//!
//! The map speaks a small fixed vocabulary of its own, which a domain uses by
//! declaring predicates and types of these names (domains/usar does):
//! [`PLACED`] `(at X L)` for whatever a line puts in a location (the robot,
//! humans, items, objects), [`CONNECTED`] `(connected A B)` both ways for
//! every passage, [`DISTANCE`] `(= (distance A B) S)` for its walking time,
//! [`DOOR_COLOUR`] `(doorcolor R C)`, [`END_OF`] `(endof R H)` for the room
//! the topology puts at the end of hallway H, [`OPENS_ONTO`] `(opensonto R L)`
//! for a door of room R into L (true, never said of an object by itself: a
//! sensing action that claims it sees only the doors where it stands), and the types [`ROBOT`], [`HUMAN`],
//! [`ITEM`], `room`/`endroom`/`hallway` and [`COLOUR`]. Facts of predicates
//! the domain lacks are left out; `fact` lines add any other fact of the
//! domain. Nothing here names an action or a predicate of a particular
//! domain: what an action needs and does comes from the domain's PDDL.

use super::model::MapModel;
use super::topology::LocationKind;
use crate::pddl::{Task, TypeId};
use crate::world::Atom;
use std::collections::{BTreeMap, BTreeSet};

/// `(at X L)`: X is in location L.
pub const PLACED: &str = "at";
/// `(connected A B)`: a passage leads from A to B.
pub const CONNECTED: &str = "connected";
/// `(distance A B)`: seconds to walk from A to B through their passage.
pub const DISTANCE: &str = "distance";
/// `(doorcolor R C)`: a door of room R has colour C.
pub const DOOR_COLOUR: &str = "doorcolor";
/// `(endof R H)`: room R is at the end of hallway H (the map's topology).
pub const END_OF: &str = "endof";
/// `(opensonto R L)`: a door of room R opens onto location L, so whoever
/// stands in L sees that door.
pub const OPENS_ONTO: &str = "opensonto";
/// The type of the map's robot.
pub const ROBOT: &str = "robot";
/// The type of the map's humans.
pub const HUMAN: &str = "human";
/// The type an item falls back to when the domain lacks the item's own type.
pub const ITEM: &str = "item";
/// The type of door colours.
pub const COLOUR: &str = "color";

/// The objects of the world, their types and the true facts and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Truth {
    /// Every object of the world with its type name, in world order: the
    /// robot, locations, humans, items, objects.
    pub objects: Vec<(String, String)>,
    /// Where each object is in `objects`.
    pub index: BTreeMap<String, usize>,
    /// The true facts.
    pub facts: BTreeSet<Atom>,
    /// The true numeric values.
    pub values: BTreeMap<Atom, f64>,
    /// The initial facts in the map's order (for reporting what the robot
    /// sees of an object in a stable order).
    pub ordered: Vec<Atom>,
}

impl Truth {
    /// The world of `model` in `domain`'s vocabulary.
    pub fn of_map(model: &MapModel, domain: &Task) -> Truth {
        let topology = &model.topology;
        let mut objects = vec![(model.robot.clone(), ROBOT.to_string())];
        for loc in &topology.locations {
            let kind = match loc.kind {
                LocationKind::Room(kind) => kind.type_name(),
                LocationKind::Hallway => "hallway",
            };
            objects.push((loc.name.clone(), kind.to_string()));
        }
        for (human, _) in &model.humans {
            objects.push((human.clone(), HUMAN.to_string()));
        }
        for item in &model.items {
            let ty = if domain.type_id(&item.type_name).is_some() {
                item.type_name.clone()
            } else {
                ITEM.to_string()
            };
            objects.push((item.name.clone(), ty));
        }
        for thing in &model.objects {
            objects.push((thing.name.clone(), thing.type_name.clone()));
        }
        let index = objects
            .iter()
            .enumerate()
            .map(|(i, (n, _))| (n.clone(), i))
            .collect();
        let name = |l: usize| topology.locations[l].name.as_str();
        let mut ordered = vec![Atom::new(PLACED, &[&model.robot, name(model.robot_start)])];
        for (human, l) in &model.humans {
            ordered.push(Atom::new(PLACED, &[human, name(*l)]));
        }
        for item in &model.items {
            ordered.push(Atom::new(PLACED, &[&item.name, name(item.location)]));
            for (predicate, value) in &item.attributes {
                ordered.push(Atom::new(predicate, &[&item.name, value]));
            }
        }
        for thing in &model.objects {
            ordered.push(Atom::new(PLACED, &[&thing.name, name(thing.location)]));
        }
        let mut values = BTreeMap::new();
        for p in &topology.passages {
            let (a, b) = p.joins;
            let seconds = p.steps as f64 * topology.scale;
            for (x, y) in [(a, b), (b, a)] {
                ordered.push(Atom::new(CONNECTED, &[name(x), name(y)]));
                values.insert(Atom::new(DISTANCE, &[name(x), name(y)]), seconds);
            }
        }
        for (l, loc) in topology.locations.iter().enumerate() {
            if loc.kind.is_room() {
                for colour in topology.door_colours(l) {
                    ordered.push(Atom::new(DOOR_COLOUR, &[&loc.name, colour]));
                }
            }
        }
        for end in &topology.hallway_ends {
            if let Some((room, _)) = end.room {
                ordered.push(Atom::new(END_OF, &[name(room), name(end.hallway)]));
            }
        }
        ordered.extend(model.facts.iter().map(|f| f.atom.clone()));
        ordered.retain(|a| {
            domain
                .predicate_id(&a.predicate)
                .is_some_and(|p| domain.predicate(p).params.len() == a.args.len())
        });
        values.retain(|a, _| domain.function_id(&a.predicate).is_some());
        let mut seen = BTreeSet::new();
        ordered.retain(|a| seen.insert(a.clone()));
        seen.extend(opens_onto(model, domain));
        Truth {
            objects,
            index,
            facts: seen,
            values,
            ordered,
        }
    }

    /// The type of object `name`, if the world has it.
    pub fn type_of(&self, name: &str) -> Option<&str> {
        self.index.get(name).map(|&i| self.objects[i].1.as_str())
    }

    /// Whether object `name` is of one of `types` in `domain`.
    pub fn has_type(&self, domain: &Task, name: &str, types: &[TypeId]) -> bool {
        let Some(ty) = self.type_of(name).and_then(|t| domain.type_id(t)) else {
            return false;
        };
        types.is_empty() || types.iter().any(|&t| domain.is_subtype(ty, t))
    }

    /// The location `who` is placed in, if any.
    pub fn place_of(&self, who: &str) -> Option<&str> {
        self.facts
            .iter()
            .find(|a| a.predicate == PLACED && a.args.len() == 2 && a.args[0] == who)
            .map(|a| a.args[1].as_str())
    }
}

/// `(opensonto R L)` for each door of a room R into L, when the domain has
/// the predicate.
fn opens_onto(model: &MapModel, domain: &Task) -> Vec<Atom> {
    let declared = domain
        .predicate_id(OPENS_ONTO)
        .is_some_and(|p| domain.predicate(p).params.len() == 2);
    if !declared {
        return Vec::new();
    }
    let topology = &model.topology;
    let name = |l: usize| topology.locations[l].name.as_str();
    let mut out = Vec::new();
    for d in &topology.doors {
        let (a, b) = d.joins;
        for (room, onto) in [(a, b), (b, a)] {
            if topology.locations[room].kind.is_room() {
                out.push(Atom::new(OPENS_ONTO, &[name(room), name(onto)]));
            }
        }
    }
    out
}

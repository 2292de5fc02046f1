//! Descriptions of places for the dialogue's reference resolution: "the room
//! you are in", "the room with the green door", "the room at the end of the
//! hallway".
//!
//! [`describe`] lists the descriptions that pick out one location uniquely
//! (for generating answers). It resolves them as cognition does: through
//! the map the robot knows ([`super::export::known_map`]), never the
//! simulator's own, so a description the robot could not resolve is never
//! offered.

use super::export::{Knowledge, known_map};
use super::model::MapModel;
use super::topology::LocId;
use crate::world::map::{PlaceQuery, Resolution};

/// A description of a place, as the dialogue produces it.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Place {
    /// A location by its name (`r2`).
    Named(String),
    /// "the room you are in" (the robot's current location, if a room).
    RobotIsIn,
    /// "the room with the green door".
    WithDoor {
        /// The door's colour.
        colour: String,
    },
    /// "the room at the end of the hallway" (the first hallway if `None`).
    EndOfHallway {
        /// Which hallway.
        hallway: Option<String>,
    },
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Place::Named(n) => write!(f, "{n}"),
            Place::RobotIsIn => write!(f, "the room you are in"),
            Place::WithDoor { colour } => write!(f, "the room with the {colour} door"),
            Place::EndOfHallway { hallway: None } => {
                write!(f, "the room at the end of the hallway")
            }
            Place::EndOfHallway { hallway: Some(h) } => {
                write!(f, "the room at the end of hallway {h}")
            }
        }
    }
}

/// Every description (other than its name) that picks out `location`
/// uniquely for a robot at `robot_at`, in a fixed order.
pub fn describe(
    model: &MapModel,
    robot_at: LocId,
    knowledge: &Knowledge,
    location: LocId,
) -> Vec<Place> {
    let topology = &model.topology;
    let name = &topology.locations[location].name;
    let map = known_map(model, knowledge);
    let here = Some(topology.locations[robot_at].name.clone());
    let mut options = vec![Place::RobotIsIn, Place::EndOfHallway { hallway: None }];
    for colour in topology.door_colours(location) {
        options.push(Place::WithDoor {
            colour: colour.to_string(),
        });
    }
    options
        .into_iter()
        .filter(|p| map.resolve(&query_of(p, &here)) == Resolution::Unique(name.clone()))
        .collect()
}

/// What `place` picks out for a robot at `robot_at` that knows
/// `knowledge`: the known map's answer ([`crate::world::map::KnownMap::resolve`]).
pub fn resolve(
    model: &MapModel,
    robot_at: LocId,
    knowledge: &Knowledge,
    place: &Place,
) -> Resolution {
    let here = Some(model.topology.locations[robot_at].name.clone());
    known_map(model, knowledge).resolve(&query_of(place, &here))
}

/// The known map's query for a description, for a robot at `here` (the
/// end of the first hallway for any hallway: [`describe`] offers no
/// other).
fn query_of(place: &Place, here: &Option<String>) -> PlaceQuery {
    match place {
        Place::Named(n) => PlaceQuery::Named(n.clone()),
        Place::RobotIsIn => PlaceQuery::RobotIsIn { here: here.clone() },
        Place::WithDoor { colour } => PlaceQuery::WithDoor {
            colour: colour.clone(),
        },
        Place::EndOfHallway { .. } => PlaceQuery::EndOfHallway,
    }
}

//! Descriptions of places for the dialogue's reference resolution: "the room
//! you are in", "the room with the green door", "the room at the end of the
//! hallway".
//!
//! [`resolve`] maps a [`Place`] description to the locations it fits, given
//! where the robot is and what it knows; [`describe`] lists the descriptions
//! that pick out one location uniquely (for generating answers).

use super::export::Knowledge;
use super::model::MapModel;
use super::topology::LocId;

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

/// What a description refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Resolution {
    /// Exactly one location.
    Unique(String),
    /// Several fit; the names, sorted.
    Ambiguous(Vec<String>),
    /// Nothing fits.
    Nothing,
    /// The robot does not know (e.g. which room ends the hallway when
    /// `endroom` is unknown): it must go and look, or ask.
    Unknown,
}

impl std::fmt::Display for Resolution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Resolution::Unique(n) => write!(f, "{n}"),
            Resolution::Ambiguous(ns) => write!(f, "one of {}", ns.join(", ")),
            Resolution::Nothing => write!(f, "nothing"),
            Resolution::Unknown => write!(f, "unknown to the robot"),
        }
    }
}

/// Resolves `place` for a robot at `robot_at` that knows `knowledge`.
pub fn resolve(
    model: &MapModel,
    robot_at: LocId,
    knowledge: &Knowledge,
    place: &Place,
) -> Resolution {
    let topology = &model.topology;
    let known = |l: &LocId| knowledge.knows(&topology.locations[*l].name);
    let candidates: Vec<LocId> = match place {
        Place::Named(name) => topology.find(name).filter(known).into_iter().collect(),
        Place::RobotIsIn => Some(robot_at)
            .filter(|&l| topology.locations[l].kind.is_room())
            .into_iter()
            .collect(),
        Place::WithDoor { colour } => (0..topology.locations.len())
            .filter(|l| known(l) && topology.locations[*l].kind.is_room())
            .filter(|&l| topology.door_colours(l).contains(&colour.as_str()))
            .collect(),
        Place::EndOfHallway { hallway } => {
            if !knowledge.knows("endroom") {
                return Resolution::Unknown;
            }
            let end = topology.hallway_ends.iter().find(|h| {
                hallway
                    .as_ref()
                    .is_none_or(|name| topology.locations[h.hallway].name == *name)
            });
            match end.and_then(|h| h.room) {
                Some((room, _)) if known(&room) => vec![room],
                Some(_) => return Resolution::Unknown,
                None => Vec::new(),
            }
        }
    };
    let mut names: Vec<String> = candidates
        .iter()
        .map(|&l| topology.locations[l].name.clone())
        .collect();
    names.sort();
    match names.len() {
        0 => Resolution::Nothing,
        1 => Resolution::Unique(names.remove(0)),
        _ => Resolution::Ambiguous(names),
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
    let mut options = vec![Place::RobotIsIn, Place::EndOfHallway { hallway: None }];
    for colour in topology.door_colours(location) {
        options.push(Place::WithDoor {
            colour: colour.to_string(),
        });
    }
    options
        .into_iter()
        .filter(|p| resolve(model, robot_at, knowledge, p) == Resolution::Unique(name.clone()))
        .collect()
}

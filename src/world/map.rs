//! The map as the robot knows it: what a world tells the robot of its
//! building at the start, and nothing it has not been told or sensed.
//!
//! The simulator builds a [`KnownMap`] from its map and the robot's
//! knowledge (`sim::export::known_map`); cognition (the goal manager, the
//! dialogue's place references) sees the building only through it, so it
//! cannot resolve a description with what the robot has never observed.
//! Items are never part of it.

use serde::Serialize;

/// What kind of place a known location is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum PlaceKind {
    /// A room (something is searched room by room).
    Room,
    /// A hallway.
    Hallway,
}

/// One location the robot knows.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct KnownLocation {
    /// Its name (`room2`, `kitchen`).
    pub name: String,
    /// Room or hallway.
    pub kind: PlaceKind,
    /// The type the world gives it in the planning problem, which place
    /// words name (a KB's `place_word` entries).
    pub type_name: String,
    /// The colours of its doors, as far as the robot knows them.
    pub door_colours: Vec<String>,
    /// How many of its doors have a colour the robot does not know (it
    /// learns one by looking at the door).
    #[serde(skip_serializing_if = "is_zero")]
    pub unseen_doors: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Which room is at the end of a hallway, as far as the robot knows.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub enum EndRoom {
    /// This room.
    Known(String),
    /// The robot does not know which room it is.
    Unknown,
    /// No room opens onto the hallway's end.
    None,
}

/// A hallway and the room at its end.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct HallwayEnd {
    /// The hallway's name.
    pub hallway: String,
    /// The room at its end.
    pub room: EndRoom,
}

/// The building as the robot knows it.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct KnownMap {
    /// Known locations, in the map's order.
    pub locations: Vec<KnownLocation>,
    /// The hallways' ends, in the map's order.
    pub hallway_ends: Vec<HallwayEnd>,
}

/// A description of a place, in the map's own terms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlaceQuery {
    /// A location by its name.
    Named(String),
    /// Every location of the kind asked for.
    Any,
    /// The room the robot is in (`here`).
    RobotIsIn {
        /// Where the robot believes it is.
        here: Option<String>,
    },
    /// The rooms with a door of this colour.
    WithDoor {
        /// The colour.
        colour: String,
    },
    /// The room at the end of the (first) hallway.
    EndOfHallway,
}

/// What a query picks out of the known map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Resolution {
    /// Exactly one location.
    Unique(String),
    /// Several fit; the names, sorted.
    Ambiguous(Vec<String>),
    /// Nothing the robot knows fits.
    Nothing,
    /// The robot cannot tell without looking (which room ends the hallway,
    /// which door has a colour it has not seen).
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

impl KnownMap {
    /// The known location called `name`.
    pub fn location(&self, name: &str) -> Option<&KnownLocation> {
        self.locations.iter().find(|l| l.name == name)
    }

    /// Resolves a query among the rooms.
    pub fn resolve(&self, query: &PlaceQuery) -> Resolution {
        self.resolve_among(query, &|l| l.kind == PlaceKind::Room)
    }

    /// Resolves a query among the locations `fits` accepts (a named
    /// location is found whatever its kind).
    pub fn resolve_among(
        &self,
        query: &PlaceQuery,
        fits: &dyn Fn(&KnownLocation) -> bool,
    ) -> Resolution {
        let among = || self.locations.iter().filter(|l| fits(l));
        let mut names: Vec<String> = match query {
            PlaceQuery::Named(n) => self
                .location(n)
                .map(|l| l.name.clone())
                .into_iter()
                .collect(),
            PlaceQuery::Any => among().map(|l| l.name.clone()).collect(),
            PlaceQuery::RobotIsIn { here } => here
                .as_deref()
                .and_then(|h| self.location(h))
                .filter(|l| fits(l))
                .map(|l| l.name.clone())
                .into_iter()
                .collect(),
            PlaceQuery::WithDoor { colour } => {
                let found: Vec<String> = among()
                    .filter(|l| l.door_colours.iter().any(|c| c == colour))
                    .map(|l| l.name.clone())
                    .collect();
                // No door the robot has seen has the colour, but some it
                // has not seen might.
                if found.is_empty() && among().any(|l| l.unseen_doors > 0) {
                    return Resolution::Unknown;
                }
                found
            }
            PlaceQuery::EndOfHallway => match self.hallway_ends.first().map(|h| &h.room) {
                Some(EndRoom::Known(r)) => vec![r.clone()],
                Some(EndRoom::Unknown) => return Resolution::Unknown,
                Some(EndRoom::None) | None => Vec::new(),
            },
        };
        names.sort();
        match names.len() {
            0 => Resolution::Nothing,
            1 => Resolution::Unique(names.remove(0)),
            _ => Resolution::Ambiguous(names),
        }
    }
}

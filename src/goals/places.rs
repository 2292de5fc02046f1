//! Places through the robot's own map: a place term of the dialogue
//! (`room2`, `described(room, has(door, hascolor(green)))`) resolved
//! against the [`KnownMap`], which holds only what the robot knows.
//!
//! [`PlaceView`] is also the dialogue's [`PlaceMap`], so a description
//! resolves the same way in both stages.

use crate::nl::discourse::{PlaceDescription, PlaceMap};
use crate::nl::sem::Sem;
use crate::world::map::{KnownMap, PlaceKind, PlaceQuery, Resolution};

/// The known map with where the robot believes it is.
#[derive(Clone, Copy, Debug)]
pub struct PlaceView<'a> {
    /// The map.
    pub map: &'a KnownMap,
    /// The robot's location, if it knows it.
    pub here: Option<&'a str>,
}

/// What a place term comes to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Placed {
    /// These known locations (one, or several that fit).
    At(Vec<String>),
    /// The robot cannot tell which place is meant without looking (which
    /// room ends the hallway, when it does not know): the search covers
    /// every place of the mapping's type.
    Unknown,
    /// Nothing the robot knows fits the description: it says so.
    Nothing,
}

impl PlaceView<'_> {
    /// Resolves a place term of the dialogue.
    pub fn place(&self, term: &Sem) -> Placed {
        let query = match term.functor() {
            Some(("described", [kind, constraint])) => {
                self.query(kind.as_sym().unwrap_or(""), Some(constraint))
            }
            Some(("described", [kind])) => self.query(kind.as_sym().unwrap_or(""), None),
            _ => term.as_sym().map(|s| PlaceQuery::Named(s.to_string())),
        };
        let Some(query) = query else {
            return Placed::Nothing;
        };
        match self.map.resolve(&query) {
            Resolution::Unique(r) => Placed::At(vec![r]),
            Resolution::Ambiguous(rs) => Placed::At(rs),
            Resolution::Nothing => Placed::Nothing,
            Resolution::Unknown => Placed::Unknown,
        }
    }

    /// The query a description makes: a place word that is a known
    /// location's name is that location ("the kitchen"); `room` and
    /// `hallway` with a constraint pick by the constraint.
    fn query(&self, kind: &str, constraint: Option<&Sem>) -> Option<PlaceQuery> {
        let Some(c) = constraint else {
            return Some(match kind {
                "room" => PlaceQuery::Any(PlaceKind::Room),
                "hallway" => PlaceQuery::Any(PlaceKind::Hallway),
                name => PlaceQuery::Named(name.to_string()),
            });
        };
        match c.functor()? {
            ("contains", [who]) if who.as_sym() == Some("self") => Some(PlaceQuery::RobotIsIn {
                here: self.here.map(str::to_string),
            }),
            ("end_of", [_]) => Some(PlaceQuery::EndOfHallway),
            // "room 3": the place the map names by its kind and number.
            ("numbered", [n]) => Some(PlaceQuery::Named(format!("{kind}{n}"))),
            ("has", [door, colour]) if door.as_sym() == Some("door") => match colour.functor()? {
                ("hascolor", [c]) => Some(PlaceQuery::WithDoor {
                    colour: c.as_sym()?.to_string(),
                }),
                _ => None,
            },
            _ => None,
        }
    }
}

impl PlaceView<'_> {
    /// A known location as words can name it: by its door's colour when no
    /// other known room has a door of that colour ("the room with the blue
    /// door"), else by its name.
    pub fn words_for(&self, name: &str) -> Sem {
        let Some(location) = self.map.location(name) else {
            return Sem::sym(name);
        };
        let unique = location.door_colours.iter().find(|c| {
            matches!(
                self.map.resolve(&PlaceQuery::WithDoor {
                    colour: (*c).clone()
                }),
                Resolution::Unique(_)
            )
        });
        match (location.kind, unique) {
            (PlaceKind::Room, Some(c)) => Sem::app(
                "described",
                vec![
                    Sem::sym("room"),
                    Sem::app(
                        "has",
                        vec![Sem::sym("door"), Sem::app("hascolor", vec![Sem::sym(c)])],
                    ),
                ],
            ),
            _ => Sem::sym(name),
        }
    }
}

impl PlaceMap for PlaceView<'_> {
    fn resolve(&self, description: &PlaceDescription) -> Option<Sem> {
        match self.place(&description.described()) {
            Placed::At(rs) if rs.len() == 1 => rs.first().map(|r| Sem::sym(r)),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nl::discourse::PlaceConstraint;
    use crate::world::map::{EndRoom, HallwayEnd, KnownLocation};

    fn map() -> KnownMap {
        let room = |name: &str, colour: &str| KnownLocation {
            name: name.into(),
            kind: PlaceKind::Room,
            door_colours: vec![colour.into()],
        };
        KnownMap {
            locations: vec![
                room("kitchen", "green"),
                room("lab", "blue"),
                KnownLocation {
                    name: "hall".into(),
                    kind: PlaceKind::Hallway,
                    door_colours: Vec::new(),
                },
            ],
            hallway_ends: vec![HallwayEnd {
                hallway: "hall".into(),
                room: EndRoom::Unknown,
            }],
        }
    }

    #[test]
    fn map_names_door_colours_and_the_robots_room_resolve() {
        let map = map();
        let view = PlaceView {
            map: &map,
            here: Some("lab"),
        };
        let kitchen = PlaceDescription {
            kind: "kitchen".into(),
            constraints: Vec::new(),
        };
        assert_eq!(view.resolve(&kitchen), Some(Sem::sym("kitchen")));
        let green = PlaceDescription {
            kind: "room".into(),
            constraints: vec![PlaceConstraint::Has {
                part: Sem::sym("door"),
                properties: vec![Sem::app("hascolor", vec![Sem::sym("green")])],
            }],
        };
        assert_eq!(view.resolve(&green), Some(Sem::sym("kitchen")));
        let here = PlaceDescription {
            kind: "room".into(),
            constraints: vec![PlaceConstraint::Contains(Sem::sym("self"))],
        };
        assert_eq!(view.resolve(&here), Some(Sem::sym("lab")));
    }

    #[test]
    fn what_the_robot_cannot_know_is_not_guessed() {
        let map = map();
        let view = PlaceView {
            map: &map,
            here: Some("hall"),
        };
        let end = Sem::app(
            "described",
            vec![
                Sem::sym("room"),
                Sem::app("end_of", vec![Sem::sym("hallway")]),
            ],
        );
        assert_eq!(view.place(&end), Placed::Unknown);
        let purple = Sem::app(
            "described",
            vec![
                Sem::sym("room"),
                Sem::app(
                    "has",
                    vec![
                        Sem::sym("door"),
                        Sem::app("hascolor", vec![Sem::sym("purple")]),
                    ],
                ),
            ],
        );
        assert_eq!(view.place(&purple), Placed::Nothing);
        assert_eq!(view.place(&Sem::sym("cellar")), Placed::Nothing);
        // The robot is in the hallway: "the room you are in" is no room.
        let here = Sem::app(
            "described",
            vec![
                Sem::sym("room"),
                Sem::app("contains", vec![Sem::sym("self")]),
            ],
        );
        assert_eq!(view.place(&here), Placed::Nothing);
    }
}

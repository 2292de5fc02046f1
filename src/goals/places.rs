//! Places through the robot's own map: a place term of the dialogue
//! (`room2`, `described(room, has(door, hascolor(green)))`) resolved
//! against the [`KnownMap`], which holds only what the robot knows.
//!
//! [`PlaceView`] is also the dialogue's [`PlaceMap`], so a description
//! resolves the same way in both stages.

use super::mapping::PlaceWords;
use crate::nl::discourse::{PlaceDescription, PlaceMap};
use crate::nl::sem::Sem;
use crate::world::map::{KnownLocation, KnownMap, PlaceKind, PlaceQuery, Resolution};
use std::collections::BTreeMap;

/// The known map with where the robot believes it is, read with the KB's
/// place words.
#[derive(Clone, Copy, Debug)]
pub struct PlaceView<'a> {
    /// The map.
    pub map: &'a KnownMap,
    /// The robot's location, if it knows it.
    pub here: Option<&'a str>,
    /// What the words of a description name (`place_word`, `door_colour`).
    pub words: &'a PlaceWords,
    /// The domain's types, type → parent, for "a room" covering its
    /// subtypes.
    pub types: &'a BTreeMap<String, String>,
}

/// What a place term comes to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Placed {
    /// These known locations (one, or several that fit).
    At(Vec<String>),
    /// The robot cannot tell which place is meant without looking (which
    /// room ends the hallway, when it does not know).
    Unknown,
    /// Nothing the robot knows fits the description: it says so.
    Nothing,
}

/// Whether `sub` is `sup` or below it in `types` (type → parent).
pub fn is_subtype(types: &BTreeMap<String, String>, sub: &str, sup: &str) -> bool {
    let mut t = sub;
    for _ in 0..=types.len() {
        if t == sup {
            return true;
        }
        match types.get(t) {
            Some(parent) => t = parent,
            None => return false,
        }
    }
    false
}

impl PlaceView<'_> {
    /// Resolves a place term of the dialogue.
    pub fn place(&self, term: &Sem) -> Placed {
        let (query, kind) = match term.functor() {
            Some(("described", [kind, constraint])) => {
                let kind = kind.as_sym().unwrap_or("");
                (self.query(kind, Some(constraint)), self.words.kind(kind))
            }
            Some(("described", [kind])) => {
                let kind = kind.as_sym().unwrap_or("");
                (self.query(kind, None), self.words.kind(kind))
            }
            _ => (
                term.as_sym().map(|s| PlaceQuery::Named(s.to_string())),
                None,
            ),
        };
        let Some(query) = query else {
            return Placed::Nothing;
        };
        let fits = |l: &KnownLocation| kind.is_none_or(|k| self.is_a(l, k));
        match self.map.resolve_among(&query, &fits) {
            Resolution::Unique(r) => Placed::At(vec![r]),
            Resolution::Ambiguous(rs) => Placed::At(rs),
            Resolution::Nothing => Placed::Nothing,
            Resolution::Unknown => Placed::Unknown,
        }
    }

    /// Whether a known location is of the domain type `kind` or below.
    fn is_a(&self, location: &KnownLocation, kind: &str) -> bool {
        is_subtype(self.types, &location.type_name, kind)
    }

    /// The query a description makes: a word the KB declares a place word
    /// (`place_word(room, room)`) picks by the constraint, any other word
    /// is a known location's name ("the kitchen").
    fn query(&self, kind: &str, constraint: Option<&Sem>) -> Option<PlaceQuery> {
        let Some(c) = constraint else {
            return Some(match self.words.kind(kind) {
                Some(_) => PlaceQuery::Any,
                None => PlaceQuery::Named(kind.to_string()),
            });
        };
        match c.functor()? {
            ("contains", [who]) if who.as_sym() == Some("self") => Some(PlaceQuery::RobotIsIn {
                here: self.here.map(str::to_string),
            }),
            ("end_of", [_]) => Some(PlaceQuery::EndOfHallway),
            // "room 3": the place the map names by its kind and number.
            ("numbered", [n]) => Some(PlaceQuery::Named(format!("{kind}{n}"))),
            ("has", [part, property]) => {
                let (property, [colour]) = property.functor()? else {
                    return None;
                };
                self.words
                    .is_door_colour(part.as_sym()?, property)
                    .then(|| PlaceQuery::WithDoor {
                        colour: colour.as_sym().unwrap_or("").to_string(),
                    })
            }
            _ => None,
        }
    }
}

impl PlaceView<'_> {
    /// A known room as words can name it: by its door's colour when no
    /// other known location of its kind has a door of that colour ("the
    /// room with the blue door"), else by its name.
    pub fn words_for(&self, name: &str) -> Sem {
        let Some(location) = self
            .map
            .location(name)
            .filter(|l| l.kind == PlaceKind::Room)
        else {
            return Sem::sym(name);
        };
        let (Some((word, kind, _)), Some((part, property))) = (
            self.words
                .kinds
                .iter()
                .find(|(_, k, _)| self.is_a(location, k)),
            self.words.doors.first(),
        ) else {
            return Sem::sym(name);
        };
        let fits = |l: &KnownLocation| self.is_a(l, kind);
        let unique = location.door_colours.iter().find(|c| {
            let query = PlaceQuery::WithDoor {
                colour: (*c).clone(),
            };
            self.map.resolve_among(&query, &fits) == Resolution::Unique(name.to_string())
        });
        match unique {
            Some(c) => Sem::app(
                "described",
                vec![
                    Sem::sym(word),
                    Sem::app(
                        "has",
                        vec![Sem::sym(part), Sem::app(property, vec![Sem::sym(c)])],
                    ),
                ],
            ),
            None => Sem::sym(name),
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

    /// The first place word (in the KB's order) whose type the known
    /// location is of: `room` for a room or an end room, `hallway` for a
    /// hallway.
    fn kind_of(&self, name: &str) -> Option<String> {
        let location = self.map.location(name)?;
        self.words
            .kinds
            .iter()
            .find(|(_, kind, _)| self.is_a(location, kind))
            .map(|(word, _, _)| word.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nl::discourse::PlaceConstraint;
    use crate::source::Span;
    use crate::world::map::{EndRoom, HallwayEnd};

    fn map() -> KnownMap {
        let room = |name: &str, colour: &str| KnownLocation {
            name: name.into(),
            kind: PlaceKind::Room,
            type_name: "room".into(),
            door_colours: vec![colour.into()],
            unseen_doors: 0,
        };
        KnownMap {
            locations: vec![
                room("kitchen", "green"),
                room("lab", "blue"),
                KnownLocation {
                    name: "hall".into(),
                    kind: PlaceKind::Hallway,
                    type_name: "hallway".into(),
                    door_colours: vec!["green".into(), "blue".into()],
                    unseen_doors: 0,
                },
            ],
            hallway_ends: vec![HallwayEnd {
                hallway: "hall".into(),
                room: EndRoom::Unknown,
            }],
        }
    }

    fn words() -> PlaceWords {
        PlaceWords {
            kinds: vec![
                (
                    "room".into(),
                    "room".into(),
                    Span::new(crate::source::SourceId(0), 0, 0),
                ),
                (
                    "hallway".into(),
                    "hallway".into(),
                    Span::new(crate::source::SourceId(0), 0, 0),
                ),
            ],
            doors: vec![("door".into(), "hascolor".into())],
        }
    }

    fn types() -> BTreeMap<String, String> {
        [
            ("room", "location"),
            ("hallway", "location"),
            ("location", "object"),
        ]
        .into_iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
    }

    fn with_door(colour: &str) -> Sem {
        Sem::app(
            "described",
            vec![
                Sem::sym("room"),
                Sem::app(
                    "has",
                    vec![
                        Sem::sym("door"),
                        Sem::app("hascolor", vec![Sem::sym(colour)]),
                    ],
                ),
            ],
        )
    }

    #[test]
    fn map_names_door_colours_and_the_robots_room_resolve() {
        let (map, words, types) = (map(), words(), types());
        let view = PlaceView {
            map: &map,
            here: Some("lab"),
            words: &words,
            types: &types,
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
        assert_eq!(view.words_for("lab"), with_door("blue"));
        assert_eq!(view.words_for("hall"), Sem::sym("hall"));
    }

    #[test]
    fn a_known_place_is_of_the_kind_its_type_falls_under() {
        let (map, words) = (map(), words());
        // An end room is a room; the words know only `room` and `hallway`.
        let mut types = types();
        types.insert("endroom".into(), "room".into());
        let mut map = map;
        map.locations[1].type_name = "endroom".into();
        let view = PlaceView {
            map: &map,
            here: None,
            words: &words,
            types: &types,
        };
        assert_eq!(view.kind_of("kitchen").as_deref(), Some("room"));
        assert_eq!(view.kind_of("lab").as_deref(), Some("room"));
        assert_eq!(view.kind_of("hall").as_deref(), Some("hallway"));
        assert_eq!(view.kind_of("cellar"), None);
    }

    #[test]
    fn the_kb_words_decide_what_a_description_names() {
        let (map, types) = (map(), types());
        // Another vocabulary: "chamber" for rooms, a "gate" with a "tint".
        let words = PlaceWords {
            kinds: vec![(
                "chamber".into(),
                "room".into(),
                Span::new(crate::source::SourceId(0), 0, 0),
            )],
            doors: vec![("gate".into(), "tint".into())],
        };
        let view = PlaceView {
            map: &map,
            here: None,
            words: &words,
            types: &types,
        };
        let tinted = Sem::app(
            "described",
            vec![
                Sem::sym("chamber"),
                Sem::app(
                    "has",
                    vec![Sem::sym("gate"), Sem::app("tint", vec![Sem::sym("blue")])],
                ),
            ],
        );
        assert_eq!(view.place(&tinted), Placed::At(vec!["lab".into()]));
        // `door`/`hascolor` mean nothing to this KB.
        assert_eq!(view.place(&with_door("blue")), Placed::Nothing);
        let chambers = Sem::app("described", vec![Sem::sym("chamber")]);
        assert_eq!(
            view.place(&chambers),
            Placed::At(vec!["kitchen".into(), "lab".into()])
        );
    }

    #[test]
    fn what_the_robot_cannot_know_is_not_guessed() {
        let (map, words, types) = (map(), words(), types());
        let view = PlaceView {
            map: &map,
            here: Some("hall"),
            words: &words,
            types: &types,
        };
        let end = Sem::app(
            "described",
            vec![
                Sem::sym("room"),
                Sem::app("end_of", vec![Sem::sym("hallway")]),
            ],
        );
        assert_eq!(view.place(&end), Placed::Unknown);
        assert_eq!(view.place(&with_door("purple")), Placed::Nothing);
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

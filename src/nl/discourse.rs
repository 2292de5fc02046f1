//! References: the discourse model with salience, and place descriptions
//! resolved against what the robot knows of the map.
//!
//! Every sentence's mentions enter the model in order, the latest most
//! salient. Pronouns in the surface semantics are replaced: `pro(one)` by
//! the last mentioned type (a new instance of it: "There should be one"),
//! `pro(it)`/`pro(they)` by the last thing or type, `pro(he)`/`pro(she)` by
//! the last person other than the speaker and the listener; `addressee` and
//! `speaker` by who they are. A definite description of a place
//! (`the(where(room, end_of(the(hallway))))`) is handed to a [`PlaceMap`];
//! when the map does not know the place it stays described:
//! `described(room, end_of(hallway))`.

use super::sem::Sem;
use std::collections::BTreeSet;
use std::fmt;

/// What kind of thing a discourse entity is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum EntityKind {
    /// A person (named, or with a title).
    Person,
    /// A type of thing ("a medical kit": the type `medkit`).
    Type,
    /// A place.
    Place,
}

/// One entity the dialogue has mentioned.
#[derive(Clone, Debug, PartialEq)]
pub struct Entity {
    /// What it denotes.
    pub id: Sem,
    /// Its kind.
    pub kind: EntityKind,
    /// What else is known of it: a person's title kind (`commander`), so
    /// "the commander" can refer to Commander Z.
    pub sort: Option<String>,
}

/// One constraint of a place description.
#[derive(Clone, Debug, PartialEq)]
pub enum PlaceConstraint {
    /// "the room you are in": the place contains this agent.
    Contains(Sem),
    /// "the room at the end of the hallway".
    EndOf(Sem),
    /// "the room with the green door": a part of this type with properties.
    Has {
        /// The part's type (`door`).
        part: Sem,
        /// Its properties (`hascolor(green)`).
        properties: Vec<Sem>,
    },
    /// Any other relation, kept as written.
    Other(Sem),
}

impl PlaceConstraint {
    /// The constraint as a term: `contains(self)`, `end_of(hallway)`,
    /// `has(door, hascolor(green))`.
    pub fn to_sem(&self) -> Sem {
        match self {
            PlaceConstraint::Contains(a) => Sem::app("contains", vec![a.clone()]),
            PlaceConstraint::EndOf(p) => Sem::app("end_of", vec![p.clone()]),
            PlaceConstraint::Has { part, properties } => {
                let mut args = vec![part.clone()];
                args.extend(properties.iter().cloned());
                Sem::app("has", args)
            }
            PlaceConstraint::Other(s) => s.clone(),
        }
    }
}

/// A definite description of a place.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaceDescription {
    /// The place type (`room`).
    pub kind: String,
    /// What is said of it.
    pub constraints: Vec<PlaceConstraint>,
}

impl PlaceDescription {
    /// `described(room, end_of(hallway))`: a location the robot does not
    /// know yet. Several constraints become `and(…)`.
    pub fn described(&self) -> Sem {
        let mut args = vec![Sem::sym(&self.kind)];
        match self.constraints.as_slice() {
            [] => {}
            [one] => args.push(one.to_sem()),
            many => args.push(Sem::app(
                "and",
                many.iter().map(PlaceConstraint::to_sem).collect(),
            )),
        }
        Sem::app("described", args)
    }
}

impl fmt::Display for PlaceDescription {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.described())
    }
}

/// What the robot knows of the map, as the language stage needs it. The
/// simulator's topology implements this; [`KnownPlaces`] is a small table.
pub trait PlaceMap {
    /// The known place a description picks out, if exactly one fits.
    fn resolve(&self, description: &PlaceDescription) -> Option<Sem>;

    /// The place word for what a known place is (`room` for the map's
    /// `lab`), if the map has a place of that name: "the lab" names it
    /// even when no word entry says so, and the belief rules about
    /// located things need to know it is a room.
    fn kind_of(&self, name: &str) -> Option<String>;
}

/// A map that knows no places: every description stays described.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoMap;

impl PlaceMap for NoMap {
    fn resolve(&self, _: &PlaceDescription) -> Option<Sem> {
        None
    }

    fn kind_of(&self, _: &str) -> Option<String> {
        None
    }
}

/// A known place: its identifier, type and what holds of it.
#[derive(Clone, Debug, PartialEq)]
pub struct KnownPlace {
    /// Identifier (`room1`).
    pub id: String,
    /// Type (`room`).
    pub kind: String,
    /// Constraints that hold of it.
    pub facts: Vec<PlaceConstraint>,
}

/// A table of known places: a description picks the one place of its type
/// for which every stated constraint holds.
#[derive(Clone, Debug, Default)]
pub struct KnownPlaces {
    /// The places.
    pub places: Vec<KnownPlace>,
}

impl PlaceMap for KnownPlaces {
    fn resolve(&self, description: &PlaceDescription) -> Option<Sem> {
        let mut fits = self.places.iter().filter(|p| {
            p.kind == description.kind
                && description.constraints.iter().all(|c| p.facts.contains(c))
        });
        let first = fits.next()?;
        if fits.next().is_some() {
            return None;
        }
        Some(Sem::sym(&first.id))
    }

    fn kind_of(&self, name: &str) -> Option<String> {
        self.places
            .iter()
            .find(|p| p.id == name)
            .map(|p| p.kind.clone())
    }
}

/// How one reference was resolved (for the trace).
#[derive(Clone, Debug, PartialEq)]
pub struct Resolution {
    /// What was written (`pro(it)`, `the(room)`).
    pub from: Sem,
    /// What it means now.
    pub to: Sem,
}

impl fmt::Display for Resolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} -> {}", self.from, self.to)
    }
}

/// The words a teammate last used for a thing, kept so replies can say it
/// back as they said it ("survivors", "the kitchenette") rather than by
/// the domain's name for it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Wording {
    /// The words as written (a type's noun without its determiner, a
    /// place's whole description: "survivors", "the room with the green
    /// door").
    pub words: String,
    /// Whether the noun was a plural form.
    pub plural: bool,
}

/// The discourse model: mentioned entities, most salient last, and how
/// the teammates worded them.
#[derive(Clone, Debug, Default)]
pub struct Discourse {
    entities: Vec<Entity>,
    wordings: Vec<(Sem, Wording)>,
}

/// Who is talking to whom, for `speaker`/`addressee`.
#[derive(Clone, Debug, PartialEq)]
pub struct Participants {
    /// The speaker.
    pub speaker: Sem,
    /// The listener.
    pub listener: Sem,
}

impl Discourse {
    /// The entities, least salient first.
    pub fn entities(&self) -> &[Entity] {
        &self.entities
    }

    /// Makes `id` the most salient entity.
    pub fn mention(&mut self, id: Sem, kind: EntityKind) {
        let sort = self
            .entities
            .iter()
            .find(|e| e.id == id)
            .and_then(|e| e.sort.clone());
        self.entities.retain(|e| e.id != id);
        self.entities.push(Entity { id, kind, sort });
    }

    /// Remembers that a teammate called `id` by `wording` (the latest
    /// wording of a thing is the one said back).
    pub fn word(&mut self, id: Sem, wording: Wording) {
        self.wordings.retain(|(w, _)| *w != id);
        self.wordings.push((id, wording));
    }

    /// How a teammate last called `id`, if they did.
    pub fn wording(&self, id: &Sem) -> Option<&Wording> {
        self.wordings
            .iter()
            .rev()
            .find(|(w, _)| w == id)
            .map(|(_, words)| words)
    }

    /// Makes `id` the most salient person, of sort `sort`.
    pub fn mention_person(&mut self, id: Sem, sort: Option<String>) {
        self.mention(id, EntityKind::Person);
        if let (Some(last), Some(sort)) = (self.entities.last_mut(), sort) {
            last.sort = Some(sort);
        }
    }

    /// The most salient entity of one of `kinds`, skipping `except`.
    pub fn salient(&self, kinds: &[EntityKind], except: &[&Sem]) -> Option<&Entity> {
        self.entities
            .iter()
            .rev()
            .find(|e| kinds.contains(&e.kind) && !except.contains(&&e.id))
    }

    /// Whether `id` is the most salient entity of its kind (so generation
    /// may use a pronoun for it).
    pub fn is_salient(&self, id: &Sem) -> bool {
        self.entities
            .iter()
            .rev()
            .find(|e| e.id == *id)
            .is_some_and(|e| self.salient(&[e.kind], &[]).is_some_and(|s| s.id == *id))
    }

    /// Resolves the references in `sem`, returning the new term and what was
    /// resolved. Unresolvable pronouns stay as they are (and are listed).
    pub fn resolve(
        &self,
        sem: &Sem,
        who: &Participants,
        places: &dyn PlaceMap,
        place_kinds: &BTreeSet<String>,
    ) -> (Sem, Vec<Resolution>) {
        let mut resolutions = Vec::new();
        let out = self.walk(sem, who, places, place_kinds, &mut resolutions);
        (out, resolutions)
    }

    fn walk(
        &self,
        sem: &Sem,
        who: &Participants,
        places: &dyn PlaceMap,
        kinds: &BTreeSet<String>,
        out: &mut Vec<Resolution>,
    ) -> Sem {
        if let Some(to) = self.resolve_one(sem, who, places, kinds) {
            out.push(Resolution {
                from: sem.clone(),
                to: to.clone(),
            });
            return to;
        }
        match sem {
            Sem::App(f, args) => Sem::App(
                f.clone(),
                args.iter()
                    .map(|a| self.walk(a, who, places, kinds, out))
                    .collect(),
            ),
            Sem::Set(items) => Sem::Set(
                items
                    .iter()
                    .map(|a| self.walk(a, who, places, kinds, out))
                    .collect(),
            ),
            Sem::Lam(v, b) => Sem::Lam(v.clone(), Box::new(self.walk(b, who, places, kinds, out))),
            other => other.clone(),
        }
    }

    fn resolve_one(
        &self,
        sem: &Sem,
        who: &Participants,
        places: &dyn PlaceMap,
        kinds: &BTreeSet<String>,
    ) -> Option<Sem> {
        match sem {
            Sem::Sym(s) if s == "addressee" => Some(who.listener.clone()),
            Sem::Sym(s) if s == "speaker" => Some(who.speaker.clone()),
            Sem::App(f, args) if f == "pro" => {
                let which = args.first()?.as_sym()?;
                let people = [&who.speaker, &who.listener];
                let found = match which {
                    "one" => self.salient(&[EntityKind::Type], &[]),
                    "it" | "they" | "them" => self.salient(&[EntityKind::Type], &[]),
                    "he" | "him" | "she" | "her" => self.salient(&[EntityKind::Person], &people),
                    _ => None,
                };
                found.map(|e| e.id.clone())
            }
            Sem::App(f, args) if f == "the" && args.len() == 1 => {
                let inner = self.walk(&args[0], who, places, kinds, &mut Vec::new());
                if let Sem::Sym(sort) = &inner
                    && !kinds.contains(sort)
                {
                    // "the commander": the most salient person of that
                    // sort; "the lab": the known place of that name (the
                    // name itself); "the medkit": the type itself.
                    let person = self.entities.iter().rev().find(|e| {
                        e.kind == EntityKind::Person && e.sort.as_deref() == Some(sort.as_str())
                    });
                    return Some(person.map_or(inner.clone(), |e| e.id.clone()));
                }
                let description = place_description(&inner, kinds)?;
                Some(
                    places
                        .resolve(&description)
                        .unwrap_or_else(|| description.described()),
                )
            }
            _ => None,
        }
    }
}

/// Reads a place description out of a noun meaning: `room`,
/// `that(room, lam(X, at(self, X)))`, `where(room, end_of(P))`,
/// `has(room, with(door, hascolor(green)))`.
pub fn place_description(sem: &Sem, kinds: &BTreeSet<String>) -> Option<PlaceDescription> {
    match sem {
        Sem::Sym(kind) if kinds.contains(kind) => Some(PlaceDescription {
            kind: kind.clone(),
            constraints: Vec::new(),
        }),
        Sem::App(f, args) if args.len() == 2 => {
            let mut base = place_description(&args[0], kinds)?;
            base.constraints.push(constraint(f, &args[1]));
            Some(base)
        }
        _ => None,
    }
}

fn constraint(relation: &str, arg: &Sem) -> PlaceConstraint {
    match (relation, arg) {
        ("that", Sem::Lam(v, body)) => match body.as_ref() {
            Sem::App(at, xs) if at == "at" && xs.len() == 2 && xs[1] == Sem::Var(v.clone()) => {
                PlaceConstraint::Contains(xs[0].clone())
            }
            _ => PlaceConstraint::Other(Sem::app("that", vec![arg.clone()]).canonical()),
        },
        ("where", Sem::App(e, xs)) if e == "end_of" && xs.len() == 1 => {
            PlaceConstraint::EndOf(strip_the(&xs[0]))
        }
        ("has", part) => {
            let (part, properties) = split_with(&strip_the(part));
            PlaceConstraint::Has { part, properties }
        }
        _ => PlaceConstraint::Other(Sem::app(relation, vec![arg.clone()])),
    }
}

fn strip_the(sem: &Sem) -> Sem {
    match sem {
        Sem::App(f, args) if f == "the" && args.len() == 1 => strip_the(&args[0]),
        Sem::App(f, args) if f == "described" && args.len() == 1 => args[0].clone(),
        other => other.clone(),
    }
}

/// `with(with(door, p), q)` → `(door, [p, q])`.
pub fn split_with(sem: &Sem) -> (Sem, Vec<Sem>) {
    match sem {
        Sem::App(f, args) if f == "with" && args.len() == 2 => {
            let (base, mut props) = split_with(&args[0]);
            props.push(args[1].clone());
            (base, props)
        }
        other => (other.clone(), Vec::new()),
    }
}

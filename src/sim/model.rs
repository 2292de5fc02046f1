//! The checked map: topology plus the hidden truth (robot, humans, items),
//! action durations, what the robot does not know, and scripted faults.

use super::map::{self, FaultDecl, MapFile, Name, codes};
use super::topology::{self, LocId, Topology};
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use crate::world::{Atom, Time};
use std::collections::{BTreeMap, BTreeSet};

/// An item of the hidden truth.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// Its name.
    pub name: String,
    /// Its type.
    pub type_name: String,
    /// Where the map puts it.
    pub location: LocId,
    /// Visual attributes as (predicate, value), in declaration order.
    pub attributes: Vec<(&'static str, String)>,
}

/// A thing the robot knows from the start (an `object` line).
#[derive(Clone, Debug, PartialEq)]
pub struct Thing {
    /// Its name.
    pub name: String,
    /// Its type in the domain.
    pub type_name: String,
    /// Where it stands.
    pub location: LocId,
    /// Where its type is written (for the domain check).
    pub type_span: Span,
}

/// An initial fact of the world (a `fact` line).
#[derive(Clone, Debug, PartialEq)]
pub struct MapFact {
    /// The fact.
    pub atom: Atom,
    /// Where it is written (for the domain check).
    pub span: Span,
}

/// A resolved fault.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// The passage between two locations is blocked from a time on.
    Block {
        /// The passage's two locations.
        joins: (LocId, LocId),
        /// From when.
        from: Time,
    },
    /// An item disappears at a time.
    Absent {
        /// Index into [`MapModel::items`].
        item: usize,
        /// When.
        at: Time,
    },
    /// An item is really somewhere else from a time on.
    Relocate {
        /// Index into [`MapModel::items`].
        item: usize,
        /// Where.
        to: LocId,
        /// When.
        at: Time,
    },
    /// A human walks to another location at a time.
    MoveHuman {
        /// Index into [`MapModel::humans`].
        human: usize,
        /// Where.
        to: LocId,
        /// When.
        at: Time,
    },
    /// Each run of an action fails with a probability.
    Fail {
        /// The action's name, as written (checked against the domain by
        /// [`super::domain_check`]).
        action: map::Name,
        /// The probability.
        probability: f64,
    },
}

/// A map ready to simulate.
#[derive(Clone, Debug)]
pub struct MapModel {
    /// Locations, doors, passages, distances.
    pub topology: Topology,
    /// The robot's name.
    pub robot: String,
    /// Where the robot starts.
    pub robot_start: LocId,
    /// Humans and where they start, in declaration order.
    pub humans: Vec<(String, LocId)>,
    /// Items of the hidden truth, in declaration order.
    pub items: Vec<Item>,
    /// Things the robot knows from the start, in declaration order.
    pub objects: Vec<Thing>,
    /// Initial facts of the `fact` lines, in declaration order.
    pub facts: Vec<MapFact>,
    /// The `domain` line's path (relative to the map), if any.
    pub domain: Option<String>,
    /// Seconds per action declared by the map's `duration` lines (they
    /// override the domain's duration expressions), with where each is
    /// written.
    pub durations: BTreeMap<String, (f64, Span)>,
    /// Names the robot does not know at the start (locations, humans,
    /// `endroom`, `doorcolor`).
    pub unknown: BTreeSet<String>,
    /// Scripted faults in declaration order.
    pub faults: Vec<Fault>,
}

impl MapModel {
    /// The duration in seconds the map declares for `action`, if any.
    pub fn duration(&self, action: &str) -> Option<f64> {
        self.durations.get(action).map(|d| d.0)
    }

    /// Whether `name` is an item (hidden until sensed).
    pub fn is_item(&self, name: &str) -> bool {
        self.items.iter().any(|i| i.name == name)
    }

    /// The name of location `id`.
    pub fn location_name(&self, id: LocId) -> &str {
        &self.topology.locations[id].name
    }
}

/// Parses and checks a map. The model is `None` when any error was found.
pub fn load_map(text: &str, source: SourceId) -> (Option<MapModel>, Vec<Diagnostic>) {
    let (map, mut diagnostics) = map::parse_map(text, source);
    let (topology, more) = topology::build(&map);
    diagnostics.extend(more);
    let model = topology.and_then(|t| check(&map, t, &mut diagnostics));
    crate::diag::sort(&mut diagnostics);
    let failed = diagnostics.iter().any(Diagnostic::is_error);
    (if failed { None } else { model }, diagnostics)
}

/// Adds side-file faults (already parsed with [`map::parse_faults`]) to a
/// model, checking their names against it.
pub fn add_faults(model: &mut MapModel, faults: &[FaultDecl], diagnostics: &mut Vec<Diagnostic>) {
    let names = Names::of_model(model);
    for f in faults {
        if let Some(fault) = resolve_fault(f, model, &names, diagnostics) {
            model.faults.push(fault);
        }
    }
}

/// Every declared name and what it is.
struct Names {
    /// Every declared name (locations, robot, humans, items, objects).
    all: BTreeSet<String>,
    locations: BTreeMap<String, LocId>,
    humans: BTreeMap<String, usize>,
    items: BTreeMap<String, usize>,
}

impl Names {
    fn of_model(model: &MapModel) -> Names {
        let all = std::iter::once(model.robot.clone())
            .chain(model.topology.locations.iter().map(|l| l.name.clone()))
            .chain(model.humans.iter().map(|h| h.0.clone()))
            .chain(model.items.iter().map(|i| i.name.clone()))
            .chain(model.objects.iter().map(|o| o.name.clone()))
            .collect();
        Names {
            all,
            locations: model
                .topology
                .locations
                .iter()
                .enumerate()
                .map(|(i, l)| (l.name.clone(), i))
                .collect(),
            humans: model
                .humans
                .iter()
                .enumerate()
                .map(|(i, h)| (h.0.clone(), i))
                .collect(),
            items: model
                .items
                .iter()
                .enumerate()
                .map(|(i, it)| (it.name.clone(), i))
                .collect(),
        }
    }
}

fn unknown_name(name: &Name, what: &str, known: Vec<&String>) -> Diagnostic {
    let list = if known.is_empty() {
        "none is declared".to_string()
    } else {
        format!(
            "declared: {}",
            known
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    Diagnostic::error(
        codes::UNKNOWN_NAME,
        format!("`{}` is not a declared {what}", name.text),
    )
    .with_primary(name.span, format!("no {what} of this name"))
    .with_help(list)
}

fn check(map: &MapFile, topology: Topology, diagnostics: &mut Vec<Diagnostic>) -> Option<MapModel> {
    duplicate_names(map, diagnostics);
    let locate = |name: &Name, diagnostics: &mut Vec<Diagnostic>| -> Option<LocId> {
        let found = topology.find(&name.text);
        if found.is_none() {
            let known = topology.locations.iter().map(|l| &l.name).collect();
            diagnostics.push(unknown_name(name, "location", known));
        }
        found
    };
    let robot = match map.robots.as_slice() {
        [] => {
            diagnostics.push(
                Diagnostic::error(codes::ROBOT_COUNT, "the map has no robot")
                    .with_primary(
                        map.grid_span
                            .unwrap_or(crate::source::Span::new(map.source, 0, 0)),
                        "in this map",
                    )
                    .with_help("declare where the robot starts: `robot cindy in r1`"),
            );
            None
        }
        [one, rest @ ..] => {
            for extra in rest {
                diagnostics.push(
                    Diagnostic::error(codes::ROBOT_COUNT, "the map declares a second robot")
                        .with_primary(extra.name.span, "second robot")
                        .with_secondary(one.name.span, "first robot")
                        .with_help("the simulator runs one robot"),
                );
            }
            locate(&one.location, diagnostics).map(|l| (one.name.text.clone(), l))
        }
    };
    let humans: Vec<(String, LocId)> = map
        .humans
        .iter()
        .filter_map(|h| Some((h.name.text.clone(), locate(&h.location, diagnostics)?)))
        .collect();
    let items: Vec<Item> = map
        .items
        .iter()
        .filter_map(|i| {
            Some(Item {
                name: i.name.text.clone(),
                type_name: i.type_name.text.clone(),
                location: locate(&i.location, diagnostics)?,
                attributes: i
                    .attributes
                    .iter()
                    .map(|(p, v)| (*p, v.text.clone()))
                    .collect(),
            })
        })
        .collect();
    let objects: Vec<Thing> = map
        .objects
        .iter()
        .filter_map(|o| {
            Some(Thing {
                name: o.name.text.clone(),
                type_name: o.type_name.text.clone(),
                location: locate(&o.location, diagnostics)?,
                type_span: o.type_name.span,
            })
        })
        .collect();
    let (robot, robot_start) = robot?;
    let mut model = MapModel {
        topology,
        robot,
        robot_start,
        humans,
        items,
        objects,
        facts: Vec::new(),
        domain: map.domain.as_ref().map(|d| d.text.clone()),
        durations: map
            .durations
            .iter()
            .map(|d| (d.action.text.clone(), (d.seconds.value, d.action.span)))
            .collect(),
        unknown: BTreeSet::new(),
        faults: Vec::new(),
    };
    let names = Names::of_model(&model);
    model.facts = facts(map, &names, diagnostics);
    for u in &map.unknown {
        let known = u.text == "endroom"
            || u.text == "doorcolor"
            || names.locations.contains_key(&u.text)
            || names.humans.contains_key(&u.text);
        if known {
            model.unknown.insert(u.text.clone());
        } else {
            diagnostics.push(
                Diagnostic::error(
                    codes::UNKNOWN_NAME,
                    format!(
                        "`{}` is not a location, a human, `endroom` or `doorcolor`",
                        u.text
                    ),
                )
                .with_primary(u.span, "cannot be unknown")
                .with_help("`unknown` lists locations and humans the robot does not know at the start, `endroom` (which room is at the end of the hallway) or `doorcolor` (the colour of every door; `door 'c' COLOUR unknown` hides one door's); items are always hidden"),
            );
        }
    }
    add_faults(&mut model, &map.faults, diagnostics);
    unreachable_warnings(map, &model, diagnostics);
    Some(model)
}

/// The `fact` lines whose arguments all name declared things.
fn facts(map: &MapFile, names: &Names, diagnostics: &mut Vec<Diagnostic>) -> Vec<MapFact> {
    let mut out = Vec::new();
    for f in &map.facts {
        let mut ok = true;
        for a in &f.args {
            if !names.all.contains(&a.text) {
                ok = false;
                diagnostics.push(unknown_name(a, "object", names.all.iter().collect()));
            }
        }
        if ok {
            let args: Vec<&str> = f.args.iter().map(|a| a.text.as_str()).collect();
            out.push(MapFact {
                atom: Atom::new(&f.predicate.text, &args),
                span: f.span,
            });
        }
    }
    out
}

fn duplicate_names(map: &MapFile, diagnostics: &mut Vec<Diagnostic>) {
    let mut seen: BTreeMap<&str, &Name> = BTreeMap::new();
    let all = map
        .locations
        .iter()
        .map(|l| &l.name)
        .chain(map.robots.iter().map(|a| &a.name))
        .chain(map.humans.iter().map(|a| &a.name))
        .chain(map.items.iter().map(|i| &i.name))
        .chain(map.objects.iter().map(|o| &o.name));
    for name in all {
        if let Some(first) = seen.get(name.text.as_str()) {
            diagnostics.push(
                Diagnostic::error(
                    codes::DUPLICATE_NAME,
                    format!("the name `{}` is declared twice", name.text),
                )
                .with_primary(name.span, "declared again here")
                .with_secondary(first.span, "first declared here")
                .with_help("locations, the robot, humans, items and objects share one namespace (they are PDDL objects)"),
            );
        } else {
            seen.insert(&name.text, name);
        }
    }
}

fn resolve_fault(
    fault: &FaultDecl,
    model: &MapModel,
    names: &Names,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Fault> {
    let mut location = |n: &Name| {
        let found = names.locations.get(&n.text).copied();
        if found.is_none() {
            diagnostics.push(unknown_name(
                n,
                "location",
                names.locations.keys().collect(),
            ));
        }
        found
    };
    let at = |n: &Option<map::Number>| n.map_or(Time(0), |n| Time::from_seconds(n.value));
    match fault {
        FaultDecl::Block { a, b, from } => {
            let (la, lb) = (location(a)?, location(b)?);
            if model.topology.passage(la, lb).is_none() {
                diagnostics.push(
                    Diagnostic::error(
                        codes::NO_PASSAGE,
                        format!("no door or open floor joins `{}` and `{}`", a.text, b.text),
                    )
                    .with_primary(a.span.to(b.span), "nothing to block")
                    .with_help("block two locations that the topology connects"),
                );
                return None;
            }
            Some(Fault::Block {
                joins: (la.min(lb), la.max(lb)),
                from: Time::from_seconds(from.value),
            })
        }
        FaultDecl::Absent { item, at: t } => Some(Fault::Absent {
            item: lookup(&names.items, item, "item", diagnostics)?,
            at: at(t),
        }),
        FaultDecl::Relocate { item, to, at: t } => {
            let to = location(to)?;
            Some(Fault::Relocate {
                item: lookup(&names.items, item, "item", diagnostics)?,
                to,
                at: at(t),
            })
        }
        FaultDecl::MoveHuman { human, to, at: t } => {
            let to = location(to)?;
            Some(Fault::MoveHuman {
                human: lookup(&names.humans, human, "human", diagnostics)?,
                to,
                at: Time::from_seconds(t.value),
            })
        }
        FaultDecl::Fail {
            action,
            probability,
        } => Some(Fault::Fail {
            action: action.clone(),
            probability: probability.value,
        }),
    }
}

fn lookup(
    table: &BTreeMap<String, usize>,
    name: &Name,
    what: &str,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<usize> {
    let found = table.get(&name.text).copied();
    if found.is_none() {
        diagnostics.push(unknown_name(name, what, table.keys().collect()));
    }
    found
}

fn unreachable_warnings(map: &MapFile, model: &MapModel, diagnostics: &mut Vec<Diagnostic>) {
    for (id, loc) in model.topology.locations.iter().enumerate() {
        if id != model.robot_start && model.topology.distance(model.robot_start, id).is_none() {
            diagnostics.push(
                Diagnostic::warning(
                    codes::UNREACHABLE,
                    format!("the robot can never reach `{}`", loc.name),
                )
                .with_primary(
                    map.locations[id].name.span,
                    "unreachable from the robot's start",
                )
                .with_help("add a door between it and a location the robot can reach"),
            );
        }
    }
}

//! Action schemas: the lifted domain the open-world grounder instantiates.
//!
//! A small, name-based form of a PDDL 2.1 durative-action domain
//! (conjunctive conditions and effects over atoms, fixed or
//! function-valued durations). It is what [`super::ground`] needs and no
//! more; the typed task model of `crate::pddl` lowers into it.

use super::problem::Template;
use std::collections::BTreeSet;
use std::fmt;

/// A condition literal.
#[derive(Clone, Debug, PartialEq)]
pub struct Literal {
    /// The atom.
    pub template: Template,
    /// `false` for `(not …)`.
    pub positive: bool,
}

impl Literal {
    /// A positive literal.
    pub fn pos(predicate: &str, args: &[&str]) -> Literal {
        Literal {
            template: Template::parse(predicate, args),
            positive: true,
        }
    }

    /// A negative literal.
    pub fn neg(predicate: &str, args: &[&str]) -> Literal {
        Literal {
            template: Template::parse(predicate, args),
            positive: false,
        }
    }
}

/// One instant of a durative action: conditions and effects.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Part {
    /// Conditions checked at this instant.
    pub pre: Vec<Literal>,
    /// Atoms made true.
    pub add: Vec<Template>,
    /// Atoms made false.
    pub del: Vec<Template>,
}

/// How long an action takes.
#[derive(Clone, Debug, PartialEq)]
pub enum DurationSpec {
    /// A fixed number of seconds.
    Const(f64),
    /// The value of a function, e.g. `(distance ?from ?to)`; actions whose
    /// value is undefined are not grounded.
    Function(Template),
}

/// A durative action schema.
#[derive(Clone, Debug, PartialEq)]
pub struct Schema {
    /// Name (`move`).
    pub name: String,
    /// Parameters and their types, in order.
    pub params: Vec<(String, String)>,
    /// Duration.
    pub duration: DurationSpec,
    /// At start.
    pub start: Part,
    /// Over all.
    pub over_all: Vec<Literal>,
    /// At end.
    pub end: Part,
}

impl Schema {
    /// Every condition literal of the schema.
    pub fn conditions(&self) -> impl Iterator<Item = &Literal> {
        self.start
            .pre
            .iter()
            .chain(&self.over_all)
            .chain(&self.end.pre)
    }

    /// Every effect atom (adds and deletes).
    pub fn effects(&self) -> impl Iterator<Item = &Template> {
        self.start
            .add
            .iter()
            .chain(&self.start.del)
            .chain(&self.end.add)
            .chain(&self.end.del)
    }
}

/// A domain: types and action schemas.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// Name.
    pub name: String,
    /// Type → parent.
    pub types: Vec<(String, String)>,
    /// The schemas.
    pub schemas: Vec<Schema>,
}

impl Domain {
    /// Predicates no action changes: the grounder compiles them away.
    pub fn static_predicates(&self) -> BTreeSet<String> {
        let changed: BTreeSet<&str> = self
            .schemas
            .iter()
            .flat_map(|s| s.effects().map(|t| t.predicate.as_str()))
            .collect();
        self.schemas
            .iter()
            .flat_map(|s| s.conditions().map(|l| l.template.predicate.clone()))
            .filter(|p| !changed.contains(p.as_str()))
            .collect()
    }

    /// The USAR domain of the paper, exactly as `domains/usar/domain.pddl`
    /// states it (same names, argument orders, conditions, effects and
    /// durations), for callers that have no PDDL front end at hand.
    pub fn usar() -> Domain {
        let t = Template::parse;
        let types = [
            ("location", "object"),
            ("locatable", "object"),
            ("color", "object"),
            ("symbol", "object"),
            ("shape", "object"),
            ("room", "location"),
            ("hallway", "location"),
            ("endroom", "room"),
            ("robot", "locatable"),
            ("human", "locatable"),
            ("item", "locatable"),
            ("medkit", "item"),
        ];
        let params = |ps: &[(&str, &str)]| {
            ps.iter()
                .map(|(v, t)| (v.to_string(), t.to_string()))
                .collect::<Vec<_>>()
        };
        let mv = Schema {
            name: "move".into(),
            params: params(&[("r", "robot"), ("from", "location"), ("to", "location")]),
            duration: DurationSpec::Function(t("distance", &["?from", "?to"])),
            start: Part {
                pre: vec![Literal::pos("at", &["?r", "?from"])],
                add: vec![],
                del: vec![t("at", &["?r", "?from"])],
            },
            over_all: vec![Literal::pos("connected", &["?from", "?to"])],
            end: Part {
                pre: vec![],
                add: vec![t("at", &["?r", "?to"])],
                del: vec![],
            },
        };
        let lookfor = Schema {
            name: "lookfor".into(),
            params: params(&[("r", "robot"), ("i", "item"), ("l", "room")]),
            duration: DurationSpec::Const(5.0),
            start: Part {
                pre: vec![Literal::neg("lookedfor", &["?i", "?l"])],
                ..Part::default()
            },
            over_all: vec![Literal::pos("at", &["?r", "?l"])],
            end: Part {
                pre: vec![],
                add: vec![
                    t("lookedfor", &["?i", "?l"]),
                    t("found", &["?i", "?l"]),
                    t("at", &["?i", "?l"]),
                ],
                del: vec![],
            },
        };
        let pickup = Schema {
            name: "pickup".into(),
            params: params(&[("r", "robot"), ("i", "item"), ("l", "location")]),
            duration: DurationSpec::Const(2.0),
            start: Part {
                pre: vec![
                    Literal::pos("at", &["?i", "?l"]),
                    Literal::pos("handempty", &["?r"]),
                ],
                add: vec![],
                del: vec![t("handempty", &["?r"]), t("at", &["?i", "?l"])],
            },
            over_all: vec![Literal::pos("at", &["?r", "?l"])],
            end: Part {
                pre: vec![],
                add: vec![t("holding", &["?r", "?i"])],
                del: vec![],
            },
        };
        let handover = Schema {
            name: "handover".into(),
            params: params(&[
                ("r", "robot"),
                ("i", "item"),
                ("h", "human"),
                ("l", "location"),
            ]),
            duration: DurationSpec::Const(2.0),
            start: Part {
                pre: vec![Literal::pos("holding", &["?r", "?i"])],
                ..Part::default()
            },
            over_all: vec![
                Literal::pos("at", &["?r", "?l"]),
                Literal::pos("at", &["?h", "?l"]),
            ],
            end: Part {
                pre: vec![],
                add: vec![t("handempty", &["?r"]), t("has", &["?h", "?i"])],
                del: vec![t("holding", &["?r", "?i"])],
            },
        };
        Domain {
            name: "usar".into(),
            types: types
                .iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect(),
            schemas: vec![mv, lookfor, pickup, handover],
        }
    }
}

impl fmt::Display for Domain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "domain {}", self.name)?;
        for s in &self.schemas {
            let ps: Vec<String> = s
                .params
                .iter()
                .map(|(v, t)| format!("?{v} - {t}"))
                .collect();
            writeln!(f, "  {} ({})", s.name, ps.join(" "))?;
        }
        Ok(())
    }
}

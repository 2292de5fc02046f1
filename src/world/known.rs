//! What a world tells the robot of itself at the start: the building as
//! the robot knows it ([`KnownMap`]) and the planning problem's objects and
//! init facts ([`ProblemFacts`]), never an item it has not sensed.
//!
//! Cognition (the goal manager, the agent's loop, owq) starts from a
//! [`RobotStart`]; a world (the simulator, `sim::export`) builds it, so
//! nothing in cognition needs the world's own model of itself.

use super::Atom;
use super::map::KnownMap;
use std::collections::BTreeMap;

/// Everything the robot knows when a run starts.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotStart {
    /// The robot's name in the planning problem.
    pub robot: String,
    /// The building as the robot knows it.
    pub map: KnownMap,
    /// The planning problem's objects and init facts.
    pub facts: ProblemFacts,
}

/// One init fact.
#[derive(Clone, Debug, PartialEq, PartialOrd)]
pub enum InitFact {
    /// A true atom.
    Atom(Atom),
    /// `(= (distance a b) seconds)`.
    Distance(String, String, f64),
}

impl std::fmt::Display for InitFact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InitFact::Atom(a) => write!(f, "{a}"),
            InitFact::Distance(a, b, s) => write!(f, "(= (distance {a} {b}) {s:.3})"),
        }
    }
}

/// The objects and init facts of a planning problem, as the robot knows
/// them.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemFacts {
    /// Objects by type, names sorted within each type.
    pub objects: BTreeMap<String, Vec<String>>,
    /// Init facts: atoms sorted, then distances sorted.
    pub init: Vec<InitFact>,
}

impl std::fmt::Display for ProblemFacts {
    /// PDDL `(:objects …)` and `(:init …)` sections.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "(:objects")?;
        for (type_name, names) in &self.objects {
            writeln!(f, "  {} - {type_name}", names.join(" "))?;
        }
        writeln!(f, ")")?;
        writeln!(f, "(:init")?;
        for fact in &self.init {
            writeln!(f, "  {fact}")?;
        }
        writeln!(f, ")")
    }
}

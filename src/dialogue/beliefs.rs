//! The dialogue's view of the belief engine: assert, retract and query
//! ground terms, and see what changed.
//!
//! The dialogue speaks [`Sem`] terms; [`EngineBeliefs`] translates them to
//! and from the belief engine's interned terms.

use crate::nl::sem::Sem;
use crate::syntax::kb::ast::Term;
use std::fmt;

/// How a belief changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ChangeKind {
    /// Newly supported.
    Added,
    /// Lost all support.
    Removed,
    /// Its confidence changed.
    Changed,
}

/// One change to the beliefs, as the engine reported it.
#[derive(Clone, Debug, PartialEq)]
pub struct BeliefChange {
    /// Added, removed or changed.
    pub kind: ChangeKind,
    /// The fact.
    pub fact: Sem,
    /// Its confidence as the engine prints it.
    pub confidence: String,
}

impl fmt::Display for BeliefChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = match self.kind {
            ChangeKind::Added => '+',
            ChangeKind::Removed => '-',
            ChangeKind::Changed => '~',
        };
        write!(f, "{sign} {} {}", self.fact, self.confidence)
    }
}

/// What the dialogue needs of a belief store.
pub trait Beliefs {
    /// Asserts a ground fact; returns every change it caused.
    fn assert(&mut self, fact: &Sem, label: &str) -> Result<Vec<BeliefChange>, String>;
    /// Retracts a fact asserted earlier; returns every change it caused.
    fn retract(&mut self, fact: &Sem) -> Result<Vec<BeliefChange>, String>;
    /// The facts matching a pattern, sorted.
    fn query(&mut self, pattern: &Term) -> Vec<Sem>;
}

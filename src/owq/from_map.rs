//! The initial open-world problem from what the robot knows of a map
//! ([`crate::world::known::ProblemFacts`]): objects, init atoms, distances.

use super::domain::Domain;
use super::problem::{OpenProblem, Origin};
use crate::world::Atom;
use crate::world::known::{InitFact, ProblemFacts};

/// A problem named `name` over `domain`'s types with the exported objects
/// and facts.
pub fn problem_from_map(name: &str, domain: &Domain, facts: &ProblemFacts) -> OpenProblem {
    let mut p = OpenProblem::new(name);
    for (t, parent) in &domain.types {
        p.add_type(t, parent);
    }
    for (type_name, names) in &facts.objects {
        for n in names {
            p.add_object(n, type_name, Origin::Known);
        }
    }
    for f in &facts.init {
        match f {
            InitFact::Atom(a) => p.add_fact(a.clone()),
            InitFact::Distance(a, b, s) => {
                p.set_value(Atom::new("distance", &[a, b]), *s);
            }
        }
    }
    p
}

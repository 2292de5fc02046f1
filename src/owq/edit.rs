//! The named operations through which the agent changes an
//! [`OpenProblem`] while the robot runs: submit and withdraw an OWQG (by
//! its stable [`OwqgId`]), add and withdraw a goal, set the deadline of
//! every goal, replace facts learned through dialogue, declare a type.
//! Each keeps the problem's invariants (a runtime object lives exactly as
//! long as its instance is open; a withdrawn OWQG makes no new instances).

pub use super::problem::OwqgId;
use super::problem::{GoalId, GoalSource, InstanceId, InstanceState, OpenProblem, Owqg};
use crate::world::Atom;

/// How an OWQG's instances stand: what the robot has sensed for it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OwqgProgress {
    /// Instances still to be sensed.
    pub open: usize,
    /// Real objects sensed for it.
    pub found: Vec<String>,
    /// Where it sensed and found nothing: each closure's arguments other
    /// than the runtime object (`[room1]` for `(lookedfor medkit!1 room1)`).
    pub empty: Vec<Vec<String>>,
}

impl OpenProblem {
    /// Adds an OWQG (instances over the objects known now) and returns its
    /// identity; its instances at places the robot has already sensed are
    /// closed at once from what it knows ([`super::sensed`]).
    pub fn submit_owqg(&mut self, owqg: Owqg) -> OwqgId {
        self.add_owqg(owqg);
        super::sensed::close_sensed(self, &mut super::SenseReport::default());
        OwqgId(self.owqgs.len() - 1)
    }

    /// The OWQG with this identity.
    pub fn owqg(&self, id: OwqgId) -> Option<&Owqg> {
        self.owqgs.get(id.0)
    }

    /// Withdraws an OWQG: its open instances are dropped (their runtime
    /// objects retired), the goals it made are removed, and it makes no
    /// new instances. Returns the removed goals.
    pub fn withdraw_owqg(&mut self, id: OwqgId, reason: &str) -> Vec<GoalId> {
        let open: Vec<_> = self
            .instances
            .iter()
            .filter(|(_, i)| i.owqg == id && i.state == InstanceState::Open)
            .map(|(k, _)| *k)
            .collect();
        for k in open {
            self.drop_instance(k, reason);
        }
        let made = self.goals_of_owqg(id);
        for k in &made {
            self.remove_goal(*k);
        }
        if let Some(o) = self.owqgs.get_mut(id.0) {
            o.goals.clear();
        }
        made
    }

    /// What the robot has sensed for an OWQG so far.
    pub fn owqg_progress(&self, id: OwqgId) -> OwqgProgress {
        let mut p = OwqgProgress::default();
        for (k, i) in self.instances.iter().filter(|(_, i)| i.owqg == id) {
            match &i.state {
                InstanceState::Open => p.open += 1,
                InstanceState::Closed { found } if found.is_empty() => {
                    p.empty.extend(self.searched_at(*k));
                }
                InstanceState::Closed { found } => p.found.extend(found.iter().cloned()),
                InstanceState::Dropped { .. } => {}
            }
        }
        p
    }

    /// The goals of the problem an OWQG's instances made.
    pub fn goals_of_owqg(&self, id: OwqgId) -> Vec<GoalId> {
        self.goals
            .iter()
            .filter(|(_, g)| matches!(g.source, GoalSource::Owqg { instance } if self.instances.get(&instance).is_some_and(|i| i.owqg == id)))
            .map(|(k, _)| *k)
            .collect()
    }

    /// Drops the open instances of an OWQG over places already searched
    /// (a wider search after a hint proved wrong does not look again
    /// where it looked).
    pub fn skip_searched(&mut self, id: OwqgId, searched: &[Vec<String>]) {
        let again: Vec<_> = self
            .instances
            .iter()
            .filter(|(_, i)| i.owqg == id && i.state == InstanceState::Open)
            .map(|(k, _)| *k)
            .filter(|k| {
                self.searched_at(*k)
                    .is_some_and(|at| searched.contains(&at))
            })
            .collect();
        for k in again {
            self.drop_instance(k, "already searched");
        }
    }

    /// Where an instance senses: its closure's arguments other than its
    /// runtime object.
    fn searched_at(&self, id: InstanceId) -> Option<Vec<String>> {
        let runtime = &self.instances.get(&id)?.runtime;
        let closure = self.closure_of(id)?;
        Some(closure.args.into_iter().filter(|a| a != runtime).collect())
    }

    /// Every goal, and every goal an OWQG will make, has this deadline.
    pub fn set_deadline_everywhere(&mut self, at: Option<f64>) {
        let ids: Vec<GoalId> = self.goals.keys().copied().collect();
        for id in ids {
            self.set_deadline(id, at);
        }
        for o in &mut self.owqgs {
            for g in &mut o.goals {
                g.deadline = at;
            }
        }
    }

    /// Replaces facts that a newer one contradicts (where someone is).
    pub fn replace_facts(&mut self, old: &[Atom], new: Atom) {
        for a in old {
            self.remove_fact(a);
        }
        self.add_fact(new);
    }

    /// The goals whose formula is exactly `atom`.
    pub fn goals_on(&self, atom: &Atom) -> Vec<GoalId> {
        self.goals
            .iter()
            .filter(|(_, g)| g.formula.as_atom().as_ref() == Some(atom))
            .map(|(k, _)| *k)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::owq::{Goal, GoalFormula, GoalTemplate, Origin, Quantifier, Template};

    fn problem() -> OpenProblem {
        let mut p = OpenProblem::new("t");
        p.add_type("room", "object");
        p.add_type("item", "object");
        p.add_type("box", "item");
        for r in ["r1", "r2"] {
            p.add_object(r, "room", Origin::Known);
        }
        p
    }

    fn search(deadline: Option<f64>) -> Owqg {
        Owqg {
            quantifier: Quantifier::Forall,
            over: vec![("r".into(), "room".into())],
            sense: ("b".into(), "box".into()),
            closure: Template::parse("searched", &["?b", "?r"]),
            within: Vec::new(),
            facts: Vec::new(),
            goals: vec![GoalTemplate {
                template: Template::parse("seen", &["?b", "?r"]),
                reward: Some(10.0),
                deadline,
            }],
        }
    }

    #[test]
    fn owqg_ids_stay_valid_after_a_withdrawal() {
        let mut p = problem();
        let first = p.submit_owqg(search(None));
        let second = p.submit_owqg(search(None));
        assert_ne!(first, second);
        let removed = p.withdraw_owqg(first, "withdrawn");
        assert!(removed.is_empty(), "no goals before sensing: {removed:?}");
        assert!(p.owqg(first).is_some_and(|o| o.goals.is_empty()));
        assert!(p.owqg(second).is_some_and(|o| !o.goals.is_empty()));
        let open_of = |p: &OpenProblem, id: OwqgId| {
            p.instances
                .values()
                .filter(|i| i.owqg == id && i.state == InstanceState::Open)
                .count()
        };
        assert_eq!(open_of(&p, first), 0);
        assert_eq!(open_of(&p, second), 2);
        // The withdrawn OWQG's runtime objects are gone, the other's stay.
        let runtime = p
            .objects
            .values()
            .filter(|o| matches!(o.origin, Origin::Runtime { .. }))
            .count();
        assert_eq!(runtime, 2);
    }

    #[test]
    fn a_deadline_reaches_goals_and_future_owqg_goals() {
        let mut p = problem();
        let id = p.add_goal(Goal {
            formula: GoalFormula::atom(&Atom::new("seen", &["x", "r1"])),
            reward: Some(1.0),
            deadline: None,
            source: GoalSource::Given,
        });
        let o = p.submit_owqg(search(None));
        p.set_deadline_everywhere(Some(30.0));
        assert_eq!(p.goals[&id].deadline, Some(30.0));
        assert!(
            p.owqg(o)
                .is_some_and(|o| o.goals.iter().all(|g| g.deadline == Some(30.0)))
        );
    }

    #[test]
    fn replacing_a_fact_removes_the_old_ones() {
        let mut p = problem();
        p.add_fact(Atom::new("at", &["h", "r1"]));
        p.replace_facts(
            &[Atom::new("at", &["h", "r1"])],
            Atom::new("at", &["h", "r2"]),
        );
        assert!(!p.facts.contains(&Atom::new("at", &["h", "r1"])));
        assert!(p.facts.contains(&Atom::new("at", &["h", "r2"])));
        assert_eq!(
            p.goals_on(&Atom::new("at", &["h", "r2"])),
            Vec::<GoalId>::new()
        );
    }
}

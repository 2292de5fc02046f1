//! Which submitted goals can no longer go on, and why: read from the
//! executive's goal records, what owq sensed for each OWQG, and the
//! world's last typed failure; the goal manager says it and asks for help
//! ([`crate::goals::Setback`]).

use super::Session;
use crate::executive::{GoalStatus, SkipCause};
use crate::goals::{GoalManager, Setback};
use crate::world::{Failure, World};

impl<W: World> Session<'_, W> {
    /// Tells the goal manager of every submitted goal that has stopped
    /// short; returns what the robot is to say.
    pub(super) fn report_setbacks(&mut self, spoken: &mut Vec<String>) {
        let stuck: Vec<_> = self
            .ledger
            .submitted
            .iter()
            .filter_map(|(key, s)| Some((key.0.clone(), self.setback_of(s)?)))
            .collect();
        for (key, why) in stuck {
            let decisions = {
                let ctx = crate::goals::Context {
                    map: &self.map,
                    robot: &self.robot,
                    problem: &self.problem,
                    now: self.world.now().seconds(),
                };
                GoalManager::setback(&mut self.goals, &key, &why, &ctx)
            };
            for d in decisions {
                self.apply(d, spoken);
            }
        }
    }

    /// The submitted belief goals none of whose planner goals was reached
    /// and whose setback was never said: at the end of a run, goals the
    /// robot dropped without a word (the outcome lists them, and the
    /// scenario tests require there are none).
    pub fn unreported(&self) -> Vec<String> {
        self.ledger
            .submitted
            .iter()
            .filter(|(key, s)| {
                let mut ids = s.goals.clone();
                if let Some(o) = s.owqg {
                    ids.extend(self.problem.goals_of_owqg(o));
                }
                let reached = ids.iter().any(|id| {
                    self.ledger
                        .records
                        .get(id)
                        .is_some_and(|r| matches!(r.status, GoalStatus::Achieved { .. }))
                });
                !reached && !self.goals.was_set_back(&key.0)
            })
            .map(|(key, _)| key.0.to_string())
            .collect()
    }

    /// Why a submission stopped short, or `None` while any of its goals is
    /// pursued, achieved or not yet planned for.
    fn setback_of(&self, s: &super::decide::Submitted) -> Option<Setback> {
        let mut ids = s.goals.clone();
        let progress = s.owqg.map(|o| {
            ids.extend(self.problem.goals_of_owqg(o));
            self.problem.owqg_progress(o)
        });
        let statuses: Vec<Option<&GoalStatus>> = ids
            .iter()
            .filter(|id| self.problem.goals.contains_key(id))
            .map(|id| self.ledger.records.get(id).map(|r| &r.status))
            .collect();
        let going = statuses.iter().any(|st| {
            matches!(
                st,
                None | Some(GoalStatus::Pursuing | GoalStatus::Achieved { .. })
            )
        });
        if going {
            return None;
        }
        if statuses.is_empty() {
            // The place the search was to start from was sensed for and
            // is not there (a hallway whose end has no room): the search
            // over it has nowhere to look.
            if let Some(r) = s.referent {
                let found = self.problem.owqg_progress(r);
                if found.open == 0 && found.found.is_empty() && !found.empty.is_empty() {
                    return Some(Setback::NoReferent);
                }
            }
            // Every goal is gone: an OWQG that sensed everywhere it could
            // and found nothing.
            let p = progress?;
            return (p.open == 0 && p.found.is_empty() && !p.empty.is_empty())
                .then_some(Setback::NothingFound);
        }
        let deadline = statuses.iter().any(|st| {
            matches!(
                st,
                Some(GoalStatus::Skipped {
                    cause: SkipCause::Deadline
                })
            )
        });
        let unreachable = statuses.iter().any(|st| {
            matches!(
                st,
                Some(
                    GoalStatus::Skipped {
                        cause: SkipCause::Unreachable
                    } | GoalStatus::Failed { .. }
                )
            )
        });
        if deadline {
            return Some(Setback::Deadline);
        }
        if !unreachable {
            return skipped_setback(&statuses);
        }
        Some(match &self.ledger.last_failure {
            Some(Failure::Blocked { from, to }) => Setback::Blocked {
                from: from.clone(),
                to: to.clone(),
            },
            Some(Failure::Unmet { atom, holds: false }) => {
                self.not_at_place(atom).unwrap_or(Setback::Unreachable)
            }
            _ => Setback::Unreachable,
        })
    }

    /// A failed condition saying that someone or something other than the
    /// robot is at a place the robot knows (`(at cmdrZ room2)` where a
    /// handover needs the person there) means it is not there.
    fn not_at_place(&self, atom: &crate::world::Atom) -> Option<Setback> {
        let [what, .., place] = atom.args.as_slice() else {
            return None;
        };
        if *what == self.robot || self.map.location(place).is_none() {
            return None;
        }
        Some(Setback::NotThere {
            what: what.clone(),
            place: place.clone(),
        })
    }
}

/// The setback of goals the planner skipped for its limits or their cost
/// (none of them pursued, achieved, failed or unreachable).
fn skipped_setback(statuses: &[Option<&GoalStatus>]) -> Option<Setback> {
    let skipped = |cause: SkipCause| {
        statuses
            .iter()
            .any(|st| matches!(st, Some(GoalStatus::Skipped { cause: c }) if *c == cause))
    };
    if skipped(SkipCause::Limits) {
        Some(Setback::NoPlan)
    } else if skipped(SkipCause::Unprofitable) {
        Some(Setback::Unprofitable)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_goal_skipped_for_the_limits_or_its_cost_is_a_setback() {
        let limits = GoalStatus::Skipped {
            cause: SkipCause::Limits,
        };
        let cost = GoalStatus::Skipped {
            cause: SkipCause::Unprofitable,
        };
        let superseded = GoalStatus::Skipped {
            cause: SkipCause::Superseded("found elsewhere".into()),
        };
        assert_eq!(skipped_setback(&[Some(&limits)]), Some(Setback::NoPlan));
        assert_eq!(
            skipped_setback(&[Some(&cost), Some(&superseded)]),
            Some(Setback::Unprofitable)
        );
        assert_eq!(skipped_setback(&[Some(&superseded)]), None);
    }
}

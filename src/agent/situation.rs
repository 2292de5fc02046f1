//! What the robot can tell about itself, for the dialogue's answers to
//! "Where are you?" and "What are you doing?": its place as the planning
//! problem has it (what the robot knows, never the simulator's truth) and
//! the belief goals the goal manager pursues.

use super::Session;
use crate::dialogue::answer::Situation;
use crate::goals::GoalState;
use crate::nl::sem::Sem;

impl<W: crate::world::World> Session<'_, W> {
    /// The robot's situation now: the known location a problem fact puts
    /// it in, and its goals submitted to the planner or waiting for an
    /// answer, most urgent first as the goal manager orders them.
    pub(super) fn situation(&self) -> Situation {
        let place = self
            .problem
            .facts
            .iter()
            .find_map(|fact| match fact.args.as_slice() {
                [who, place] if *who == self.robot && self.map.location(place).is_some() => {
                    Some(Sem::sym(place))
                }
                _ => None,
            });
        // Waiting comes first: it is what the robot does now.
        let paused = self
            .progress
            .paused
            .then(|| Sem::app(crate::executive::PAUSE_FORM, vec![Sem::sym("self")]));
        let doing = paused
            .into_iter()
            .chain(
                self.goals
                    .goals()
                    .iter()
                    .filter(|(slot, (_, state))| {
                        matches!(state, GoalState::Submitted | GoalState::Waiting(_))
                            && !self.reached(slot)
                    })
                    .filter_map(|(_, (key, _))| match key.functor() {
                        Some(("goal", [_, wanted, _])) => Some(wanted.clone()),
                        _ => None,
                    }),
            )
            .collect();
        Situation { place, doing }
    }
}

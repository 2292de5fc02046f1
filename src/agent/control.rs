//! The robot's own activity as goals: pausing ("Wait.") and saying that a
//! goal is reached.
//!
//! A pause is the belief `goal(self, paused(self), _)`, which the KB's
//! pragmatic rules give ("Wait.", "Hold on.") and take away
//! ("Continue."); no goal mapping covers it, since it asks nothing of the
//! planner but to hold still. While it is believed the executive is not
//! entered: the action under way when the turn was heard has finished
//! (turns are heard between actions, never in the middle of one) and no
//! new step starts. When the pause goes, the remaining goals are planned
//! afresh from where the robot is (the executive's first round replans
//! on the problem as it stands), so nothing is lost by waiting.
//!
//! A submitted goal whose planner goals all hold is said once with the
//! KB's `say(achieved(G), …)` template ("I am in room 3 now."); a goal
//! form without one (a handover, which its report already says) is
//! reached silently.

use super::Session;
use crate::dialogue::answer::WH;
use crate::dialogue::beliefs::{Beliefs, ChangeKind};
use crate::executive::{GoalStatus, is_pause_form};
use crate::goals::BeliefKey;
use crate::nl::sem::Sem;
use crate::world::World;

/// What the robot says when a pause ends with nothing left to do.
const IDLE: &str = "idle";

/// Whether `belief` is the robot's pause, `goal(self, paused(self), _)`.
pub(super) fn is_pause(belief: &Sem) -> bool {
    matches!(belief.functor(), Some(("goal", [me, wanted, _]))
        if me.as_sym() == Some("self")
            && matches!(wanted.functor(), Some((f, [who]))
                if is_pause_form(f, 1) && who.as_sym() == Some("self")))
}

impl<W: World> Session<'_, W> {
    /// Takes in a turn's pause beliefs: a new pause holds the executive, a
    /// withdrawn one lets it go on. Returns what the robot says of it.
    pub(super) fn pause_changes(&mut self, added: &[Sem], removed: &[Sem]) -> Vec<String> {
        let mut spoken = Vec::new();
        if let Some(pause) = added.iter().find(|b| is_pause(b)) {
            self.progress.paused = true;
            self.trace("executive", "paused: no new step starts".into());
            spoken.extend(self.dialogue.say(pause));
        }
        if let Some(pause) = removed.iter().find(|b| is_pause(b))
            && !added.iter().any(is_pause)
        {
            self.progress.paused = false;
            // The remaining goals are planned again from here; with none
            // left (the goals went with the pause: "Stop.") there is
            // nothing to go on with, and the withdrawals were said.
            let remaining = self.ledger.submitted.keys().any(|k| !self.reached(k));
            self.progress.dirty = remaining;
            if remaining {
                self.trace(
                    "executive",
                    "resumed: replanning the remaining goals".into(),
                );
                let withdrawn = Sem::app("withdrawn", vec![pause.clone()]);
                spoken.extend(self.dialogue.say(&withdrawn));
            } else {
                spoken.extend(self.dialogue.say(&Sem::sym(IDLE)));
            }
        }
        spoken
    }

    /// Whether every planner goal `key` became holds (it has at least one).
    pub(super) fn reached(&self, key: &BeliefKey) -> bool {
        let Some(s) = self.ledger.submitted.get(key) else {
            return false;
        };
        let mut ids = s.goals.clone();
        if let Some(o) = s.owqg {
            ids.extend(self.problem.goals_of_owqg(o));
        }
        !ids.is_empty()
            && ids.iter().all(|id| {
                matches!(
                    self.ledger.records.get(id).map(|r| &r.status),
                    Some(GoalStatus::Achieved { .. })
                )
            })
    }

    /// Says, once each, the submitted goals that are now reached and have
    /// a `say(achieved(G), …)` template.
    pub(super) fn report_reached(&mut self, spoken: &mut Vec<String>) {
        let reached: Vec<BeliefKey> = self
            .ledger
            .submitted
            .keys()
            .filter(|k| !self.ledger.announced.contains(*k) && self.reached(k))
            .cloned()
            .collect();
        for key in reached {
            let term = Sem::app("achieved", vec![key.0.clone()]);
            spoken.extend(self.dialogue.say(&term));
            self.ledger.announced.insert(key.clone());
            let plain = self
                .ledger
                .submitted
                .get(&key)
                .is_some_and(|s| s.owqg.is_none());
            if plain {
                self.fulfil(&key, spoken);
            }
        }
    }

    /// A reached goal with no open-world search behind it (a place to go
    /// to, a known thing handed over) is done: its support in the beliefs
    /// is taken back, so the goal manager withdraws it and the planner
    /// does not pursue it again once the robot moves on ("Go to the
    /// kitchen." is fulfilled on arrival, not a standing order).
    fn fulfil(&mut self, key: &BeliefKey, spoken: &mut Vec<String>) {
        let wanted = Sem::app("want", vec![Sem::sym(WH), key.0.clone()]);
        let pattern = crate::dialogue::answer::question_pattern(&wanted);
        let supports = self.dialogue.beliefs.query(&pattern);
        let mut removed = Vec::new();
        for fact in supports.iter().chain(std::iter::once(&key.0)) {
            match self.dialogue.beliefs.retract(fact) {
                Ok(changes) => removed.extend(
                    changes
                        .into_iter()
                        .filter(|c| c.kind == ChangeKind::Removed)
                        .map(|c| c.fact),
                ),
                // An engine limit rolled the retraction back: the belief
                // stays, and the trace says why.
                Err(e) => self.trace("beliefs", format!("could not take back {fact}: {e}")),
            }
        }
        if removed.is_empty() {
            return;
        }
        self.trace("goals", format!("fulfilled {}", key.0));
        self.goals.observe(&[], &removed);
        for d in self.consult(crate::goals::GoalManager::decide) {
            self.apply(d, spoken);
        }
        self.ledger.announced.remove(key);
    }
}

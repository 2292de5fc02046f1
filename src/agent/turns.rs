//! When the robot hears the humans: scripted `at` turns by the clock,
//! `after` turns when the robot says the words they wait for, and turns
//! typed in live (`cindy chat`).

use super::scenario::{HumanTurn, Trigger};
use crate::world::Time;

/// The human turns still to come.
#[derive(Clone, Debug, Default)]
pub(super) struct TurnQueue {
    /// `after "…"` turns in file order (index in the scenario, turn).
    waiting_after: Vec<(usize, HumanTurn)>,
    /// `at` turns by time, then file order.
    timed: Vec<(usize, HumanTurn)>,
    /// Turns to hear now, in order.
    due: Vec<HumanTurn>,
}

/// When a turn is due: its time, or at once for `after` turns.
pub(super) fn turn_time(t: &HumanTurn) -> Time {
    match t.trigger {
        Trigger::At { at } => at,
        Trigger::After { .. } => Time(0),
    }
}

/// Whether `needle` is in `text`, ignoring case.
pub(super) fn contains(text: &str, needle: &str) -> bool {
    text.to_lowercase().contains(&needle.to_lowercase())
}

impl TurnQueue {
    /// Adds scripted turns.
    pub(super) fn script(&mut self, turns: &[HumanTurn]) {
        for (k, t) in turns.iter().enumerate() {
            match t.trigger {
                Trigger::At { .. } => self.timed.push((k, t.clone())),
                Trigger::After { .. } => self.waiting_after.push((k, t.clone())),
            }
        }
        self.timed
            .sort_by(|a, b| turn_time(&a.1).cmp(&turn_time(&b.1)).then(a.0.cmp(&b.0)));
    }

    /// The next turn to hear at `now`, if any.
    pub(super) fn next_due(&mut self, now: Time) -> Option<HumanTurn> {
        if !self.due.is_empty() {
            return Some(self.due.remove(0));
        }
        if self.timed.first().is_some_and(|(_, t)| turn_time(t) <= now) {
            return Some(self.timed.remove(0).1);
        }
        None
    }

    /// When the next timed turn is due.
    pub(super) fn next_time(&self) -> Option<Time> {
        self.timed.first().map(|(_, t)| turn_time(t))
    }

    /// The robot said `text`: the first waiting `after` turn, if it waits
    /// for these words, falls due. Only the first waiting one listens, so
    /// two turns waiting for the same words take turns.
    pub(super) fn robot_said(&mut self, text: &str) {
        let mut woken = Vec::new();
        let mut first = true;
        self.waiting_after.retain(|(_, t)| match &t.trigger {
            _ if !std::mem::replace(&mut first, false) => true,
            Trigger::After { said } if woken.is_empty() && contains(text, said) => {
                woken.push(t.clone());
                false
            }
            _ => true,
        });
        self.due.extend(woken);
    }

    /// The words the first waiting `after` turn waits for: saying them
    /// stops the executive so the turn is heard.
    pub(super) fn wake_words(&self) -> Vec<String> {
        self.waiting_after
            .iter()
            .take(1)
            .filter_map(|(_, t)| match &t.trigger {
                Trigger::After { said } => Some(said.clone()),
                Trigger::At { .. } => None,
            })
            .collect()
    }
}

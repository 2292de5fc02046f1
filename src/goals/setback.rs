//! What the goal manager says and does when a goal it submitted cannot go
//! on (paper, section 6: failures are said, and help is asked for).
//!
//! The agent tells it a [`Setback`] (typed, from the executive's records
//! and the world's failures); the manager words it as a term,
//! `setback(G, Why)`, that the KB's `say` templates put in words, and
//! decides what comes next: after a hint proved wrong, by the mappings'
//! `hint_failed` policy, it asks whether to look elsewhere or widens the
//! search and says so; after a person was not where it was told, it asks
//! where they are and forgets the wrong place.

use super::key::BeliefKey;
use super::mapping::HintPolicy;
use super::{Context, Decision, GoalManager, GoalState};
use crate::nl::pattern::instantiate;
use crate::nl::sem::Sem;

/// Why a submitted goal cannot go on.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Setback {
    /// The robot sensed everywhere it was to look and found nothing.
    NothingFound,
    /// The way there is blocked.
    Blocked {
        /// From.
        from: String,
        /// To.
        to: String,
    },
    /// Someone or something was not where the robot was told.
    NotThere {
        /// Who or what.
        what: String,
        /// Where the robot looked for them.
        place: String,
    },
    /// The place a hint named was sensed for and does not exist (no room
    /// at the end of the hallway).
    NoReferent,
    /// No plan reaches it.
    Unreachable,
    /// Its deadline cannot be met.
    Deadline,
    /// The planner found no plan for it within its limits.
    NoPlan,
    /// Reaching it would cost more than it is worth.
    Unprofitable,
}

impl GoalManager {
    /// A submitted belief goal `key` met `why`: what to say and do. Each
    /// setback of a goal is handled once.
    pub fn setback(&mut self, key: &Sem, why: &Setback, ctx: &Context<'_>) -> Vec<Decision> {
        let slot = BeliefKey::from(key);
        if !self.set_back.insert((slot.clone(), why.clone())) {
            return Vec::new();
        }
        let Some(("goal", [_, wanted, urgency])) = key.functor() else {
            return Vec::new();
        };
        let (sought, question) = {
            let applied = self.applying(wanted, urgency, ctx);
            let sought = applied
                .as_ref()
                .and_then(|a| Some((a.mapping.open.as_ref()?, &a.bindings)))
                .and_then(|(open, b)| instantiate(&open.of, b))
                .unwrap_or_else(|| wanted.clone());
            // The mapping's question, when it asks about whoever was not there.
            let question = match why {
                Setback::NotThere { what, .. } => applied
                    .as_ref()
                    .and_then(|a| Some((a.mapping.ask.as_ref()?, &a.bindings)))
                    .and_then(|(q, b)| instantiate(q, b))
                    .filter(|q| mentions(q, what)),
                _ => None,
            };
            (sought, question)
        };
        let said = |why: Sem| Decision::Say(Sem::app("setback", vec![key.clone(), why]));
        let mut out = Vec::new();
        match why {
            Setback::NothingFound => match self.hinted.remove(&slot) {
                Some(place) => {
                    // The place as the hint named it: generation says it
                    // in the teammate's words.
                    out.push(said(Sem::app("hint_wrong", vec![sought.clone(), place])));
                    self.after_wrong_hint(key, &slot, wanted, urgency, &sought, ctx, &mut out);
                }
                None => out.push(said(Sem::app("nothing_found", vec![sought]))),
            },
            Setback::NoReferent => {
                let place = self
                    .hinted
                    .remove(&slot)
                    .unwrap_or_else(|| Sem::sym("unknown"));
                out.push(said(Sem::app("no_referent", vec![sought.clone(), place])));
                self.after_wrong_hint(key, &slot, wanted, urgency, &sought, ctx, &mut out);
            }
            Setback::Blocked { from, to } => out.push(said(Sem::app(
                "blocked",
                vec![self.place_words(ctx, from), self.place_words(ctx, to)],
            ))),
            Setback::NotThere { what, place } => {
                // Where the teammate said they were, as they said it.
                out.push(said(Sem::app(
                    "not_there",
                    vec![Sem::sym(what), Sem::sym(place)],
                )));
                // The wrong place stays learned, so the belief it came from
                // is not taken up again; a new answer names a new place.
                if let Some(q) = question {
                    let question = Sem::app("itk", vec![Sem::sym("self"), q]);
                    self.asked.insert(BeliefKey::from(&question));
                    out.push(Decision::AskAgain(question));
                }
            }
            Setback::Unreachable => out.push(said(Sem::sym("unreachable"))),
            Setback::Deadline => out.push(said(Sem::sym("too_late"))),
            Setback::NoPlan => out.push(said(Sem::sym("no_plan"))),
            Setback::Unprofitable => out.push(said(Sem::sym("not_worth"))),
        }
        out
    }

    /// Whether a setback of the belief goal `key` was said.
    pub fn was_set_back(&self, key: &Sem) -> bool {
        let slot = BeliefKey::from(key);
        self.set_back.iter().any(|(k, _)| *k == slot)
    }

    /// A hint proved wrong: ask whether to look elsewhere, or widen the
    /// search and say so, as the mappings' `hint_failed` entry says.
    #[allow(clippy::too_many_arguments)]
    fn after_wrong_hint(
        &mut self,
        key: &Sem,
        slot: &BeliefKey,
        wanted: &Sem,
        urgency: &Sem,
        sought: &Sem,
        ctx: &Context<'_>,
        out: &mut Vec<Decision>,
    ) {
        match self.mappings.hint_failed {
            HintPolicy::Ask => {
                let elsewhere = Sem::app(
                    "goal",
                    vec![
                        Sem::sym("self"),
                        Sem::app(ELSEWHERE, vec![wanted.clone()]),
                        urgency.clone(),
                    ],
                );
                let question = Sem::app("itk", vec![Sem::sym("self"), elsewhere]);
                self.asked.insert(BeliefKey::from(&question));
                out.push(Decision::Ask(question.clone()));
                self.goals
                    .insert(slot.clone(), (key.clone(), GoalState::Waiting(question)));
            }
            HintPolicy::Widen => {
                out.push(Decision::Say(Sem::app(
                    "setback",
                    vec![key.clone(), Sem::app("widened", vec![sought.clone()])],
                )));
                self.widen(key, slot, ctx, out);
            }
        }
    }

    /// Searches for the goal without its hint: a new submission, which the
    /// agent makes in place of the old one (skipping where it looked).
    pub(super) fn widen(
        &mut self,
        key: &Sem,
        slot: &BeliefKey,
        ctx: &Context<'_>,
        out: &mut Vec<Decision>,
    ) {
        self.unhinted.insert(slot.clone());
        // The wider search may find nothing too: that is said again.
        self.set_back.remove(&(slot.clone(), Setback::NothingFound));
        let mut notes = Vec::new();
        if let Ok(submission) = self.compile(key, ctx, &mut notes) {
            out.push(Decision::Submit {
                key: key.clone(),
                submission,
            });
            self.goals
                .insert(slot.clone(), (key.clone(), GoalState::Submitted));
        }
    }

    /// "Yes." to "Should I look elsewhere?" believes
    /// `goal(self, elsewhere(W), U)`: the goal over `W` waiting for that
    /// answer is searched for without its hint.
    pub(super) fn look_elsewhere(&mut self, ctx: &Context<'_>, out: &mut Vec<Decision>) {
        let agreed = self.answered_elsewhere(|b| match b.functor() {
            Some(("goal", [me, inner, _])) if me.as_sym() == Some("self") => Some(inner),
            _ => None,
        });
        for wanted in agreed {
            for (slot, key) in self.waiting_for_elsewhere(&wanted) {
                let sought = self.sought(&key, &wanted, ctx);
                out.push(Decision::Say(Sem::app(
                    "setback",
                    vec![key.clone(), Sem::app("widened", vec![sought])],
                )));
                self.widen(&key, &slot, ctx, out);
            }
        }
    }

    /// "No." to "Should I look elsewhere?" (the KB believes
    /// `turned_down(goal(self, elsewhere(W), U))`): the goal over `W`
    /// waiting for that answer is given up, and that is said.
    pub(super) fn elsewhere_turned_down(&mut self, ctx: &Context<'_>, out: &mut Vec<Decision>) {
        let declined = self.answered_elsewhere(|b| match b.functor() {
            Some((TURNED_DOWN, [goal])) => match goal.functor() {
                Some(("goal", [me, inner, _])) if me.as_sym() == Some("self") => Some(inner),
                _ => None,
            },
            _ => None,
        });
        for wanted in declined {
            for (slot, key) in self.waiting_for_elsewhere(&wanted) {
                let sought = self.sought(&key, &wanted, ctx);
                let given_up = Sem::app(
                    "setback",
                    vec![key.clone(), Sem::app("not_widened", vec![sought])],
                );
                out.push(Decision::Say(given_up.clone()));
                self.goals.insert(slot, (key, GoalState::Refused(given_up)));
            }
        }
    }

    /// The `W` of every belief `inner_of` reads an `elsewhere(W)` goal from.
    fn answered_elsewhere<'b>(&'b self, inner_of: impl Fn(&'b Sem) -> Option<&'b Sem>) -> Vec<Sem> {
        self.beliefs
            .values()
            .filter_map(|b| match inner_of(b)?.functor() {
                Some((f, [w])) if f == ELSEWHERE => Some(w.clone()),
                _ => None,
            })
            .collect()
    }

    /// The goals over `wanted` that wait for "Should I look elsewhere?".
    fn waiting_for_elsewhere(&self, wanted: &Sem) -> Vec<(BeliefKey, Sem)> {
        self.goals
            .iter()
            .filter(|(_, (k, st))| {
                matches!(st, GoalState::Waiting(q) if asks_elsewhere(q))
                    && matches!(k.functor(), Some(("goal", [_, w, _])) if w == wanted)
                    && !self.unhinted.contains(&BeliefKey::from(k))
            })
            .map(|(slot, (k, _))| (slot.clone(), k.clone()))
            .collect()
    }

    /// What a goal looks for (its OWQG's type under the goal's bindings),
    /// for saying so; the goal form itself when it has no OWQG.
    fn sought(&self, key: &Sem, wanted: &Sem, ctx: &Context<'_>) -> Sem {
        match key.functor() {
            Some(("goal", [_, w, u])) => self
                .applying(w, u, ctx)
                .and_then(|a| Some((a.mapping.open.as_ref()?.of.clone(), a.bindings)))
                .and_then(|(of, b)| instantiate(&of, &b))
                .unwrap_or_else(|| wanted.clone()),
            _ => wanted.clone(),
        }
    }

    /// A known location as words can name it: by its door's colour when
    /// that tells it from every other room the robot knows, else by name.
    fn place_words(&self, ctx: &Context<'_>, name: &str) -> Sem {
        self.view(ctx).words_for(name)
    }
}

/// Whether `term` has the constant `name` among its parts.
fn mentions(term: &Sem, name: &str) -> bool {
    match term {
        Sem::Sym(s) => s == name,
        Sem::App(_, args) | Sem::Set(args) => args.iter().any(|a| mentions(a, name)),
        _ => false,
    }
}

/// Whether `question` is "Should I look elsewhere?"
/// (`itk(self, goal(self, elsewhere(G), U))`).
pub(super) fn asks_elsewhere(question: &Sem) -> bool {
    matches!(question.functor(), Some(("itk", [_, g]))
        if matches!(g.functor(), Some(("goal", [_, inner, _]))
            if matches!(inner.functor(), Some((f, [_])) if f == ELSEWHERE)))
}

/// The goal form "Yes." to "Should I look elsewhere?" believes.
const ELSEWHERE: &str = "elsewhere";

/// What the KB believes of a goal the robot asked about and was told
/// "No." (`turned_down(G)`).
const TURNED_DOWN: &str = "turned_down";

/// Whether the goal manager takes a robot goal of this form itself, without
/// a goal mapping (the answer to its own question after a setback).
pub fn is_manager_form(functor: &str, arity: usize) -> bool {
    functor == ELSEWHERE && arity == 1
}

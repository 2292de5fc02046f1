//! Background beliefs a sentence brings beside what its rules conclude:
//! what kind of place a resolved place is, and the gender a pronoun about
//! a named person teaches. Like a guess, they are not changes the speaker
//! asked for.

use super::Dialogue;
use super::beliefs::Beliefs;
use super::pragmatics::Update;
use crate::nl::Utterance;
use crate::nl::sem::Sem;

impl<B: Beliefs> Dialogue<'_, B> {
    /// A description the robot's map resolved to one of its places
    /// ("the room at the end of the hallway" → `room4`, "the lab" → `lab`)
    /// says what kind of place that is (`room(room4)`), as the description
    /// would have, and what the map says it is: the belief rules about
    /// located things need it. Background, like a guess: not a change the
    /// speaker made.
    pub(super) fn places_named(&self, u: &Utterance) -> Vec<Update> {
        let kinds = self.kb.lexicon.place_kinds();
        let mut kinds_of = Vec::new();
        for r in &u.resolutions {
            let (Sem::App(the, inner), Sem::Sym(place)) = (&r.from, &r.to) else {
                continue;
            };
            if the != "the" || inner.len() != 1 {
                continue;
            }
            let described = crate::nl::discourse::place_description(&inner[0], kinds);
            let kind_words = described.map(|d| d.kind).into_iter();
            for kind in kind_words.chain(self.places.kind_of(place)) {
                let fact = Sem::app(&kind, vec![r.to.clone()]);
                if !kinds_of.contains(&fact) {
                    kinds_of.push(fact);
                }
            }
        }
        kinds_of
            .into_iter()
            .map(|fact| Update {
                rule: "place".into(),
                assert: true,
                fact,
            })
            .collect()
    }

    /// "She is in the kitchen." about Ann: the pronoun says Ann's gender
    /// (by the KB's `pronouns` entries), believed from now on so the robot
    /// speaks of her as the human did. Background, like a guess; a gender
    /// already believed is kept.
    pub(super) fn genders_taught(&self, u: &Utterance) -> Vec<Update> {
        u.resolutions
            .iter()
            .filter_map(|r| {
                let Some(("pro", [Sem::Sym(word)])) = r.from.functor() else {
                    return None;
                };
                let Sem::Sym(who) = &r.to else {
                    return None;
                };
                if self.state.genders.contains_key(who) {
                    return None;
                }
                let gender = self.kb.generator.gender_of_pronoun(word)?;
                Some(Update {
                    rule: "pronoun".into(),
                    assert: true,
                    fact: Sem::app("gender", vec![r.to.clone(), Sem::sym(gender)]),
                })
            })
            .collect()
    }
}

//! Where a goal's places come from: the robot's view of its map, the
//! mapping's `place(P)` variables, the hint's place, places learned from
//! what the robot is told, and a hinted place it cannot yet identify,
//! which becomes a runtime object to sense for (`referent` entries).

use super::mapping::{Mapping, parts, var_name};
use super::places::{PlaceView, Placed};
use super::terms::{atom_of, match_fact, template};
use super::{BeliefKey, Context, Decision, GoalManager};
use crate::nl::pattern::{Bindings, match_term};
use crate::nl::sem::Sem;
use crate::owq::{GoalTemplate, Owqg, Quantifier};
use crate::syntax::kb::ast::{Term, TermKind};
use crate::world::Atom;
use std::collections::BTreeMap;

/// Where an OWQG's search goes.
pub(super) enum SearchPlace {
    /// The one known place the hint names.
    At(String),
    /// Every place of the search's type.
    Everywhere,
    /// A place the robot must first find: `find` senses for it, and the
    /// search covers the objects of `type_name`.
    Referent {
        /// The OWQG that senses for the place.
        find: Box<Owqg>,
        /// The place's type.
        type_name: String,
        /// The referent's goal fact, for when the type alone does not
        /// tell the place from the others: the search then covers only the
        /// places the fact holds of.
        fact: Box<ReferentFact>,
    },
}

/// A referent's goal fact (`doorcolor(D, C)` with `C` = `red`).
pub(super) struct ReferentFact {
    /// The variable that stands for the place (`D`).
    pub(super) var: String,
    /// The fact.
    pub(super) goal: Term,
    /// The description's bindings of its other variables.
    pub(super) bindings: Bindings,
}

impl GoalManager {
    /// What the robot believes about places becomes problem facts by the
    /// mappings' `learn` entries (`bel(self, at(H, Place))` → `(at H room)`).
    pub(super) fn learn_places(&mut self, ctx: &Context<'_>, out: &mut Vec<Decision>) {
        let mut learned = Vec::new();
        for b in self.beliefs.values() {
            let Some(("bel", [me, inner])) = b.functor() else {
                continue;
            };
            if me.as_sym() != Some("self") {
                continue;
            }
            for l in &self.mappings.learn {
                let mut bindings = Bindings::new();
                if !match_term(&l.belief, inner, &mut bindings)
                    || !self.condition(&l.condition, &bindings, ctx)
                {
                    continue;
                }
                let Some(place) = bindings.get(&l.place) else {
                    continue;
                };
                let Placed::At(rooms) = self.locate(place, ctx) else {
                    continue;
                };
                let [room] = rooms.as_slice() else {
                    continue;
                };
                bindings.insert(l.place.clone(), Sem::sym(room));
                let Some(fact) = atom_of(&l.fact, &bindings, ctx.robot) else {
                    continue;
                };
                bindings.remove(&l.place);
                let replaces: Vec<Atom> = ctx
                    .problem
                    .facts
                    .iter()
                    .filter(|f| {
                        **f != fact && match_fact(&l.fact, f, &mut bindings.clone(), ctx.robot)
                    })
                    .cloned()
                    .collect();
                learned.push((fact, replaces));
            }
        }
        for (fact, replaces) in learned {
            if self.learned.insert(fact.clone()) {
                out.push(Decision::Learn { fact, replaces });
            }
        }
    }

    /// The robot's view of the map from where it believes it is.
    pub(super) fn view<'c>(&'c self, ctx: &Context<'c>) -> PlaceView<'c> {
        let here = self.mappings.robot_at.as_ref().and_then(|pattern| {
            ctx.problem.facts.iter().find_map(|fact| {
                let mut b = Bindings::new();
                if !match_fact(pattern, fact, &mut b, ctx.robot) {
                    return None;
                }
                let var = parts(pattern)?.1.iter().find_map(var_name)?;
                let place = b.get(var)?.as_sym()?;
                fact.args.iter().find(|a| *a == place).map(String::as_str)
            })
        });
        PlaceView {
            map: ctx.map,
            here,
            words: &self.mappings.places,
            types: &ctx.problem.types,
        }
    }

    /// Binds each `place(P)` variable of `m` to the one known location its
    /// term resolves to in the robot's map; the place term it could not
    /// resolve, if any.
    pub(super) fn resolve_places(
        &self,
        m: &Mapping,
        b: &mut Bindings,
        ctx: &Context<'_>,
    ) -> Result<(), Sem> {
        for p in &m.places {
            let Some(term) = b.get(p).cloned() else {
                continue;
            };
            match self.locate(&term, ctx) {
                Placed::At(rooms) if rooms.len() == 1 => {
                    b.insert(p.clone(), Sem::sym(&rooms[0]));
                }
                _ => return Err(term),
            }
        }
        Ok(())
    }

    /// The place a goal's hint names, when the robot's map resolves it or
    /// a `referent` entry makes a runtime place of it (the search starts
    /// there).
    pub(super) fn hinted_place(&self, key: &Sem, ctx: &Context<'_>) -> Option<Sem> {
        let Some(("goal", [_, wanted, urgency])) = key.functor() else {
            return None;
        };
        let applied = self.applying(wanted, urgency, ctx)?;
        let (r, belief) = applied.mapping.hint.as_ref()?;
        let place = self.hint(key, r, belief, &applied.bindings)?;
        match self.locate(&place, ctx) {
            Placed::At(_) => Some(place),
            Placed::Unknown => self.referent_bindings(&place, ctx).map(|_| place),
            Placed::Nothing => None,
        }
    }

    /// Where the goal's hint says to look: the `owqg_openvar` belief of the
    /// goal's OWQG, or the belief the mapping names (`bel(_, at(X, R))`);
    /// nothing once the hint proved wrong.
    pub(super) fn hint(&self, key: &Sem, place: &str, belief: &Term, b: &Bindings) -> Option<Sem> {
        if self.unhinted.contains(&BeliefKey::from(key)) {
            return None;
        }
        let owqg = Sem::app(
            "owqg",
            key.functor().map(|(_, a)| a.to_vec()).unwrap_or_default(),
        );
        self.beliefs
            .values()
            .find_map(|x| match x.functor() {
                Some(("owqg_openvar", [o, p])) if *o == owqg => Some(p.clone()),
                _ => None,
            })
            .or_else(|| {
                self.beliefs.values().find_map(|x| {
                    let mut found = b.clone();
                    match_term(belief, x, &mut found)
                        .then(|| found.get(place).cloned())
                        .flatten()
                })
            })
    }

    /// Where a mapping's search goes: the hinted place when the robot's
    /// map resolves it to one, the runtime place a `referent` entry makes
    /// of a description it cannot resolve, else everywhere (said first).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn search_place(
        &self,
        key: &Sem,
        m: &Mapping,
        b: &Bindings,
        thing: &str,
        reward: f64,
        ctx: &Context<'_>,
        notes: &mut Vec<Decision>,
    ) -> SearchPlace {
        let Some(place) = m
            .hint
            .as_ref()
            .and_then(|(r, belief)| self.hint(key, r, belief, b))
        else {
            return SearchPlace::Everywhere;
        };
        match self.locate(&place, ctx) {
            Placed::At(rooms) => match rooms.as_slice() {
                [room] => SearchPlace::At(room.clone()),
                _ => SearchPlace::Everywhere,
            },
            Placed::Unknown => match self.referent(&place, reward, ctx, notes) {
                Some((find, type_name, fact)) => SearchPlace::Referent {
                    find: Box::new(find),
                    type_name,
                    fact,
                },
                // The robot cannot tell which place is meant: it says so
                // before the search covers every place.
                None => {
                    notes.push(Decision::Say(Sem::app(
                        "unresolved",
                        vec![Sem::sym(thing), place],
                    )));
                    SearchPlace::Everywhere
                }
            },
            Placed::Nothing => {
                notes.push(Decision::Say(Sem::app(
                    "unplaced",
                    vec![Sem::sym(thing), place],
                )));
                SearchPlace::Everywhere
            }
        }
    }

    /// A place term resolved in the robot's map, or, for a description the
    /// map cannot resolve, the object the robot has sensed it to be (a
    /// referent's goal fact in the problem: `(endof room4 hall)`).
    pub(super) fn locate(&self, place: &Sem, ctx: &Context<'_>) -> Placed {
        let view = self.view(ctx);
        match view.place(place) {
            Placed::Unknown => self.sensed_referent(place, ctx).unwrap_or(Placed::Unknown),
            placed => placed,
        }
    }

    /// The `referent` entry a description's constraint matches, with its
    /// other variables bound to the known places they name.
    fn referent_bindings(
        &self,
        place: &Sem,
        ctx: &Context<'_>,
    ) -> Option<(&super::mapping::Referent, Bindings)> {
        let Some(("described", [_, constraint])) = place.functor() else {
            return None;
        };
        let view = self.view(ctx);
        self.mappings.referents.iter().find_map(|r| {
            let mut b = Bindings::new();
            if !match_term(&r.constraint, constraint, &mut b) {
                return None;
            }
            for (var, word) in b.clone() {
                // A word that names no place (a colour) stays a word.
                if r.words.iter().any(|(v, _)| *v == var) {
                    continue;
                }
                let named = match word.as_sym() {
                    Some(w) if view.words.kind(w).is_some() => {
                        view.place(&Sem::app("described", vec![word.clone()]))
                    }
                    _ => view.place(&word),
                };
                let Placed::At(names) = named else {
                    return None;
                };
                b.insert(var, Sem::sym(names.first()?));
            }
            Some((r, b))
        })
    }

    /// The runtime place a description becomes: an OWQG that senses for
    /// one object of the referent's type (from each object of its `over`
    /// types), with its goal; the words it names that the problem lacks
    /// become objects (`notes`).
    fn referent(
        &self,
        place: &Sem,
        reward: f64,
        ctx: &Context<'_>,
        notes: &mut Vec<Decision>,
    ) -> Option<(Owqg, String, Box<ReferentFact>)> {
        let (r, b) = self.referent_bindings(place, ctx)?;
        let TermKind::Symbol(type_name) = &r.type_name.kind else {
            return None;
        };
        let symbol = |t: &Term| match &t.kind {
            TermKind::Symbol(s) if ctx.problem.types.contains_key(s) => Some(s.clone()),
            _ => None,
        };
        if !ctx.problem.types.contains_key(type_name) {
            return None;
        }
        let var = r.var.to_lowercase();
        let mut vars = BTreeMap::from([(r.var.clone(), var.clone())]);
        let mut over = Vec::new();
        for (v, t) in &r.over {
            vars.insert(v.clone(), v.to_lowercase());
            over.push((v.to_lowercase(), symbol(t)?));
        }
        let mut objects = Vec::new();
        for (v, t) in &r.words {
            let word = b.get(v)?.as_sym()?.to_string();
            if !ctx.problem.objects.contains_key(&word) {
                objects.push(Decision::Object {
                    name: word,
                    type_name: symbol(t)?,
                });
            }
        }
        let closure = template(&r.closure, &b, &vars, ctx.robot)?;
        let goal = template(&r.goal, &b, &vars, ctx.robot)?;
        notes.extend(objects);
        let find = Owqg {
            quantifier: Quantifier::Exists,
            over,
            sense: (var, type_name.clone()),
            closure,
            within: Vec::new(),
            facts: Vec::new(),
            goals: vec![GoalTemplate {
                template: goal,
                reward: Some(reward),
                deadline: None,
            }],
        };
        let fact = Box::new(ReferentFact {
            var: r.var.clone(),
            goal: r.goal.clone(),
            bindings: b,
        });
        Some((find, type_name.clone(), fact))
    }

    /// The known object a referent's goal fact says the description is,
    /// once the robot has sensed it.
    fn sensed_referent(&self, place: &Sem, ctx: &Context<'_>) -> Option<Placed> {
        let (r, b) = self.referent_bindings(place, ctx)?;
        let found: Vec<String> = ctx
            .problem
            .facts
            .iter()
            .filter_map(|fact| {
                let mut found = b.clone();
                if !match_fact(&r.goal, fact, &mut found, ctx.robot) {
                    return None;
                }
                let name = found.get(&r.var)?.as_sym()?.to_string();
                ctx.problem
                    .objects
                    .get(&name)
                    .is_some_and(|o| !matches!(o.origin, crate::owq::Origin::Runtime { .. }))
                    .then_some(name)
            })
            .collect();
        (!found.is_empty()).then_some(Placed::At(found))
    }
}

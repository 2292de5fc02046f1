//! The goal manager (paper, section 5.2.1).
//!
//! It watches the belief changes the dialogue reports. A supported
//! `goal(self, G, U)` whose form a goal mapping of the KB covers
//! (`section goals`, [`mapping`]) is picked up; the mapping says what the
//! planner is to achieve, and before the goal is submitted the manager
//! checks that it has what the planner needs:
//!
//! - the mapping's conditions (a known object of a type, a type of the
//!   domain, a belief such as `transportable(X)`); when they fail, the
//!   mapping's refusal is said in words (`refused(G, Why)`);
//! - an open-world quantified goal needs a visual descriptor of the sensed
//!   type (`appearance(T, …)`); without one the manager asks the mapping's
//!   question (`itk(self, looks(T))`, "What does it look like?") and waits;
//! - the hinted place (`owqg_openvar(…)`, or a belief the mapping names) is
//!   resolved against the robot's own map ([`places`]); a place it cannot
//!   tell is searched everywhere, and a place that matches nothing known is
//!   said to be unknown before the search widens.
//!
//! Urgency becomes reward by the mapping's `reward` entries, so when goals
//! compete the planner's net benefit prefers the urgent one. A goal whose
//! support goes is withdrawn ("Forget the medkit."). The manager never
//! touches the planner or the words: it returns [`Decision`]s, which the
//! agent applies; what the robot says is a term (`withdrawn(G)`,
//! `refused(G, Why)`, `report(found(T))`) that the KB's `say` templates put
//! in words, so the robot announces a goal only once the manager has
//! accepted it. It sees the world only as the robot knows it: the
//! [`KnownMap`] and the planning problem.

mod ability;
mod display;
mod key;
pub mod mapping;
pub mod places;
mod placing;
mod report;
mod setback;
mod terms;

pub use ability::Abilities;
pub use key::BeliefKey;
pub use mapping::GoalMappings;
pub use places::{PlaceView, Placed};
use placing::SearchPlace;
pub use report::{reports, without_count};
pub use setback::Setback;
pub use setback::is_manager_form;

use crate::nl::pattern::{Bindings, instantiate, match_term};
use crate::nl::sem::Sem;
use crate::owq::{GoalTemplate, OpenProblem, Owqg, Quantifier, Template};
use crate::syntax::kb::ast::{Term, TermKind};
use crate::world::Atom;
use crate::world::map::KnownMap;
use mapping::{Mapping, Quant, parts};
use std::collections::{BTreeMap, BTreeSet};
use terms::{any_fact, atom_of, match_fact, template};

/// What the planner is asked to achieve for one belief goal.
#[derive(Clone, Debug, PartialEq)]
pub enum Submission {
    /// A goal on known objects.
    Goal {
        /// What must hold.
        atom: Atom,
        /// Reward (soft goal).
        reward: f64,
        /// A goal this one supersedes (the fetch a handover completes).
        replaces: Option<Atom>,
    },
    /// An open world quantified goal.
    Owqg(Owqg),
    /// An OWQG over a place the robot cannot yet identify (the room at the
    /// end of the hallway): `find` senses for the place as a runtime object
    /// of its type, `then` searches the objects of that type once found.
    Referent {
        /// The search for the place.
        find: Box<Owqg>,
        /// The search hinted there.
        then: Box<Owqg>,
    },
}

/// What the goal manager wants done.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    /// Ask the human (through the dialogue) and wait for the answer.
    Ask(Sem),
    /// Ask a question again whose earlier answer proved wrong.
    AskAgain(Sem),
    /// Announce that the robot takes on this belief goal (said with the
    /// KB's `say` template for the goal, if it has one).
    Commit(Sem),
    /// Say this term (a refusal, a withdrawal, a report) with the KB's
    /// `say` templates.
    Say(Sem),
    /// Submit a goal to the planner; `key` names the belief goal.
    Submit {
        /// The belief goal (`goal(self, have(cmdrZ, medkit), high)`).
        key: Sem,
        /// What to plan for.
        submission: Submission,
    },
    /// The belief goal lost its support: drop what was submitted for it.
    Withdraw {
        /// The belief goal.
        key: Sem,
    },
    /// A fact about the world learned through dialogue (`(at cmdrZ room2)`),
    /// and the facts it replaces (where the person was thought to be).
    Learn {
        /// The new fact.
        fact: Atom,
        /// Problem facts it contradicts.
        replaces: Vec<Atom>,
    },
    /// Every goal now has this absolute deadline (seconds).
    Deadline(f64),
    /// A type the domain lacks, for a goal over it: a runtime subtype of
    /// the mappings' `new_types` supertype (Sapa Replan's runtime types).
    Declare {
        /// The new type (`radio`).
        name: String,
        /// Its supertype (`item`).
        parent: String,
    },
    /// An object the robot knows of from words before it has seen one (the
    /// colour in "the room with the red door"), for a goal that names it.
    Object {
        /// Its name (`red`).
        name: String,
        /// Its type (`color`).
        type_name: String,
    },
}

/// Where one belief goal stands.
#[derive(Clone, Debug, PartialEq)]
pub enum GoalState {
    /// Waiting for an answer to this question.
    Waiting(Sem),
    /// Submitted to the planner.
    Submitted,
    /// Not something the robot can plan for.
    Refused(Sem),
}

/// What the world looks like to the goal manager: only what the robot
/// knows.
pub struct Context<'a> {
    /// The building as the robot knows it, for resolving places.
    pub map: &'a KnownMap,
    /// The robot's own name in the planning problem (`self` in the KB).
    pub robot: &'a str,
    /// The planner's problem as it stands (types, objects, facts).
    pub problem: &'a OpenProblem,
    /// Current time, seconds.
    pub now: f64,
}

/// The goal manager.
#[derive(Clone, Debug, Default)]
pub struct GoalManager {
    mappings: GoalMappings,
    /// Supported beliefs.
    beliefs: BTreeMap<BeliefKey, Sem>,
    goals: BTreeMap<BeliefKey, (Sem, GoalState)>,
    learned: BTreeSet<Atom>,
    deadline: Option<BeliefKey>,
    /// Deadline beliefs in the order they arrived: the newest one still
    /// believed holds ("You have one minute." then "I need it within 30
    /// seconds.").
    deadlines: Vec<BeliefKey>,
    asked: BTreeSet<BeliefKey>,
    /// Places said to be unknown, so each is said once.
    unplaced: BTreeSet<BeliefKey>,
    /// Setbacks already handled, per goal.
    set_back: BTreeSet<(BeliefKey, Setback)>,
    /// Goals submitted to search first where a hint said, with the hint's
    /// place as it was said.
    hinted: BTreeMap<BeliefKey, Sem>,
    /// Goals whose hint proved wrong: searched for everywhere.
    unhinted: BTreeSet<BeliefKey>,
    /// What the domain's actions can sense and carry; without it every
    /// type is taken to be one they can.
    abilities: Option<Abilities>,
}

enum Blocked {
    Missing(Sem),
    /// Why, as a term (`not_fetchable(break)`).
    Refused(Sem),
    /// Another believed goal serves this one (`as(…)`).
    Served,
}

/// A mapping that applies to a goal, with the form's bindings.
struct Applied<'m> {
    mapping: &'m Mapping,
    bindings: Bindings,
    reward: f64,
}

impl GoalManager {
    /// A manager with no goals that plans by `mappings`.
    pub fn new(mappings: GoalMappings) -> GoalManager {
        GoalManager {
            mappings,
            ..GoalManager::default()
        }
    }

    /// The same manager, refusing goals over types the domain's actions
    /// cannot sense or carry (`abilities`).
    pub fn with_abilities(mut self, abilities: Abilities) -> GoalManager {
        self.abilities = Some(abilities);
        self
    }

    /// The belief goals it knows and where they stand.
    pub fn goals(&self) -> &BTreeMap<BeliefKey, (Sem, GoalState)> {
        &self.goals
    }

    /// The mappings it plans by.
    pub fn mappings(&self) -> &GoalMappings {
        &self.mappings
    }

    /// Takes in belief changes (added and removed facts).
    pub fn observe(&mut self, added: &[Sem], removed: &[Sem]) {
        for r in removed {
            self.beliefs.remove(&BeliefKey::from(r));
        }
        for a in added {
            let key = BeliefKey::from(a);
            if self.deadline_of(a).is_some() {
                self.deadlines.retain(|d| *d != key);
                self.deadlines.push(key.clone());
            }
            self.beliefs.insert(key, a.clone());
        }
    }

    /// Decides what to do now.
    pub fn decide(&mut self, ctx: &Context<'_>) -> Vec<Decision> {
        let mut out = Vec::new();
        let gone: Vec<BeliefKey> = self
            .goals
            .keys()
            .filter(|k| !self.beliefs.contains_key(*k))
            .cloned()
            .collect();
        for gone_key in gone {
            match self.goals.remove(&gone_key) {
                Some((key, GoalState::Submitted)) => {
                    out.push(Decision::Say(withdrawn(&key)));
                    out.push(Decision::Withdraw { key });
                }
                Some((key, GoalState::Waiting(_))) => out.push(Decision::Say(withdrawn(&key))),
                Some((_, GoalState::Refused(_))) | None => {}
            }
        }
        self.learn_places(ctx, &mut out);
        self.learn_deadline(ctx, &mut out);
        self.look_elsewhere(ctx, &mut out);
        self.elsewhere_turned_down(ctx, &mut out);
        let candidates: Vec<Sem> = self
            .beliefs
            .values()
            .filter(|b| self.is_own_goal(b))
            .cloned()
            .collect();
        for key in candidates {
            let slot = BeliefKey::from(&key);
            match self.goals.get(&slot) {
                Some((_, GoalState::Submitted | GoalState::Refused(_))) => continue,
                // After a wrong hint only the answer to "Should I look
                // elsewhere?" goes on ([`GoalManager::look_elsewhere`]):
                // compiled again, the goal would search where it looked.
                Some((_, GoalState::Waiting(q))) if setback::asks_elsewhere(q) => continue,
                _ => {}
            }
            let first = !self.goals.contains_key(&slot);
            let mut notes = Vec::new();
            let compiled = self.compile(&key, ctx, &mut notes);
            // A place that matches nothing the robot knows is said, once,
            // before the search covers every place.
            for note in notes {
                match &note {
                    Decision::Say(term) if !self.unplaced.insert(BeliefKey::from(term)) => {}
                    _ => out.push(note),
                }
            }
            let state = match compiled {
                Ok(submission) => {
                    if first {
                        out.push(Decision::Commit(key.clone()));
                    }
                    if let Some(place) = self.hinted_place(&key, ctx) {
                        self.hinted.insert(slot.clone(), place);
                    }
                    out.push(Decision::Submit {
                        key: key.clone(),
                        submission,
                    });
                    GoalState::Submitted
                }
                Err(Blocked::Missing(question)) => {
                    if first {
                        out.push(Decision::Commit(key.clone()));
                    }
                    if self.asked.insert(BeliefKey::from(&question)) {
                        out.push(Decision::Ask(question.clone()));
                    }
                    GoalState::Waiting(question)
                }
                Err(Blocked::Refused(why)) => {
                    let refusal = Sem::app("refused", vec![key.clone(), why]);
                    out.push(Decision::Say(refusal.clone()));
                    GoalState::Refused(refusal)
                }
                Err(Blocked::Served) => continue,
            };
            self.goals.insert(slot, (key, state));
        }
        out
    }

    /// After the executive stopped: a goal whose mapping plans a first
    /// stage (`meanwhile`, the fetch) until something is known
    /// (`provided`, where the recipient is) gets its final goal on the
    /// real object once the stage is reached and the fact is known, and
    /// asks the mapping's question when it is not.
    pub fn after_execution(&mut self, ctx: &Context<'_>) -> Vec<Decision> {
        let mut out = Vec::new();
        let submitted: Vec<Sem> = self
            .goals
            .values()
            .filter(|(_, st)| *st == GoalState::Submitted)
            .map(|(k, _)| k.clone())
            .collect();
        for key in submitted {
            let Some(("goal", [_, wanted, urgency])) = key.functor() else {
                continue;
            };
            let Some(applied) = self.applying(wanted, urgency, ctx) else {
                continue;
            };
            let m = applied.mapping;
            let (Some(open), Some(stage), Some(achieve)) = (&m.open, &m.meanwhile, &m.achieve)
            else {
                continue;
            };
            let Some(sensed) = instantiate(&open.of, &applied.bindings)
                .as_ref()
                .and_then(Sem::as_sym)
                .map(str::to_string)
            else {
                continue;
            };
            let reached = ctx.problem.facts.iter().find_map(|fact| {
                let mut b = applied.bindings.clone();
                if !match_fact(stage, fact, &mut b, ctx.robot) {
                    return None;
                }
                let object = b.get(&open.var)?.as_sym()?.to_string();
                ctx.problem
                    .objects
                    .get(&object)
                    .is_some_and(|o| ctx.problem.is_subtype(&o.type_name, &sensed))
                    .then_some((b, fact.clone()))
            });
            let Some((b, stage_fact)) = reached else {
                continue;
            };
            let Some(goal) = atom_of(achieve, &b, ctx.robot) else {
                continue;
            };
            if ctx
                .problem
                .goals
                .values()
                .any(|g| g.formula.as_atom().as_ref() == Some(&goal))
            {
                continue;
            }
            if m.provided.as_ref().is_none_or(|p| any_fact(p, &b, ctx)) {
                out.push(Decision::Submit {
                    key: key.clone(),
                    submission: Submission::Goal {
                        atom: goal,
                        reward: applied.reward,
                        replaces: Some(stage_fact),
                    },
                });
            } else if let Some(q) = m.ask.as_ref().and_then(|q| instantiate(q, &b)) {
                let question = Sem::app("itk", vec![Sem::sym("self"), q]);
                if self.asked.insert(BeliefKey::from(&question)) {
                    out.push(Decision::Ask(question));
                }
            }
        }
        out
    }

    /// `bel(self, deadline(5, minute))` → an absolute deadline, from the
    /// moment it was heard; a newer deadline replaces an older one.
    fn learn_deadline(&mut self, ctx: &Context<'_>, out: &mut Vec<Decision>) {
        let Some((key, seconds)) = self.deadlines.iter().rev().find_map(|d| {
            let belief = self.beliefs.get(d)?;
            Some((d.clone(), self.deadline_of(belief)?))
        }) else {
            return;
        };
        if self.deadline.as_ref() != Some(&key) {
            self.deadline = Some(key);
            out.push(Decision::Deadline(ctx.now + seconds));
        }
    }

    /// A deadline belief in seconds, by the mappings' `deadline` and
    /// `unit` entries (`bel(_, deadline(5, minute))` → 300).
    fn deadline_of(&self, belief: &Sem) -> Option<f64> {
        let (pattern, amount, unit) = self.mappings.deadline.as_ref()?;
        let mut b = Bindings::new();
        if !match_term(pattern, belief, &mut b) {
            return None;
        }
        let n = match b.get(amount)? {
            Sem::Int(i) => *i as f64,
            Sem::Num(x) => *x,
            _ => return None,
        };
        let unit = b.get(unit)?.as_sym()?;
        let scale = self.mappings.units.iter().find(|(u, _)| u == unit)?.1;
        Some(n * scale)
    }

    fn holds(&self, fact: &Sem) -> bool {
        self.beliefs.contains_key(&BeliefKey::from(fact))
    }

    /// Whether `belief` is a goal of the robot's that a mapping covers.
    fn is_own_goal(&self, belief: &Sem) -> bool {
        matches!(belief.functor(), Some(("goal", [me, wanted, _])) if me.as_sym() == Some("self")
            && wanted.functor().is_some_and(|(f, args)| self.mappings.covers(f, args.len())))
    }

    /// The reward of a priority.
    fn reward(&self, urgency: &Sem) -> f64 {
        self.mappings
            .rewards
            .iter()
            .find(|(p, _)| match_term(p, urgency, &mut Bindings::new()))
            .map_or(0.0, |(_, r)| *r)
    }

    /// The first mapping of `wanted`'s form whose conditions hold.
    fn applying(&self, wanted: &Sem, urgency: &Sem, ctx: &Context<'_>) -> Option<Applied<'_>> {
        self.mappings.maps.iter().find_map(|m| {
            let mut b = Bindings::new();
            (match_term(&m.form, wanted, &mut b)
                && self.resolve_places(m, &mut b, ctx).is_ok()
                && m.conditions.iter().all(|c| self.condition(c, &b, ctx)))
            .then(|| Applied {
                mapping: m,
                bindings: b,
                reward: self.reward(urgency),
            })
        })
    }

    /// The goal as a submission, or what blocks it.
    fn compile(
        &self,
        key: &Sem,
        ctx: &Context<'_>,
        notes: &mut Vec<Decision>,
    ) -> Result<Submission, Blocked> {
        let Some(("goal", [_, wanted, urgency])) = key.functor() else {
            return Err(Blocked::Refused(Sem::sym("not_a_goal")));
        };
        let mut wanted = wanted.clone();
        for m in &self.mappings.maps {
            let mut b = Bindings::new();
            if !match_term(&m.form, &wanted, &mut b) {
                continue;
            }
            let Some(other) = m.same_as.as_ref().and_then(|t| instantiate(t, &b)) else {
                continue;
            };
            let served = self.beliefs.values().any(|g| {
                matches!(g.functor(), Some(("goal", [me, w, _])) if me.as_sym() == Some("self") && *w == other)
            });
            if served {
                return Err(Blocked::Served);
            }
            wanted = other;
            break;
        }
        for m in &self.mappings.maps {
            let mut b = Bindings::new();
            if m.same_as.is_some() || !match_term(&m.form, &wanted, &mut b) {
                continue;
            }
            if let Err(place) = self.resolve_places(m, &mut b, ctx) {
                return Err(Blocked::Refused(Sem::app("unknown_place", vec![place])));
            }
            if !m.conditions.iter().all(|c| self.condition(c, &b, ctx)) {
                if let Some(why) = m.refuse.as_ref().and_then(|r| instantiate(r, &b)) {
                    return Err(Blocked::Refused(why));
                }
                continue;
            }
            let applied = Applied {
                mapping: m,
                bindings: b,
                reward: self.reward(urgency),
            };
            return self.submission(key, &applied, ctx, notes);
        }
        Err(Blocked::Refused(Sem::app("no_way", vec![wanted])))
    }

    fn submission(
        &self,
        key: &Sem,
        applied: &Applied<'_>,
        ctx: &Context<'_>,
        notes: &mut Vec<Decision>,
    ) -> Result<Submission, Blocked> {
        let m = applied.mapping;
        let b = &applied.bindings;
        let Some(achieve) = &m.achieve else {
            return Err(Blocked::Refused(Sem::sym("no_goal")));
        };
        let Some(open) = &m.open else {
            return atom_of(achieve, b, ctx.robot)
                .map(|atom| Submission::Goal {
                    atom,
                    reward: applied.reward,
                    replaces: None,
                })
                .ok_or_else(|| Blocked::Refused(Sem::sym("who_gets_what")));
        };
        let Some(sensed) = instantiate(&open.of, b) else {
            return Err(Blocked::Refused(Sem::sym("unknown_kind")));
        };
        let Some(thing) = sensed.as_sym().map(str::to_string) else {
            return Err(Blocked::Refused(Sem::app("unknown_kind", vec![sensed])));
        };
        let known = ctx.problem.types.contains_key(&thing);
        // A type the domain lacks becomes a runtime subtype of the
        // supertype the mappings declare, or, without one, is refused.
        let kind = match (&self.mappings.new_types, known) {
            (_, true) => thing.as_str(),
            (Some(parent), false) => parent.as_str(),
            (None, false) => {
                return Err(Blocked::Refused(Sem::app("cannot_sense", vec![sensed])));
            }
        };
        if let Some(why) = self
            .abilities
            .as_ref()
            .and_then(|a| a.refusal(m, &open.var, kind, &sensed, ctx.problem))
        {
            return Err(Blocked::Refused(why));
        }
        if !known {
            notes.push(Decision::Declare {
                name: thing.clone(),
                parent: kind.to_string(),
            });
        }
        let sense_var = open.var.to_lowercase();
        let mut vars = BTreeMap::from([(open.var.clone(), sense_var.clone())]);
        let facts = self.descriptor(m, b, &thing, &sense_var)?;
        let search = m
            .search
            .as_ref()
            .ok_or(Blocked::Refused(Sem::sym("no_search")))?;
        let mut bindings = b.clone();
        let over_type = match &search.over.kind {
            TermKind::Symbol(t) => t.clone(),
            _ => return Err(Blocked::Refused(Sem::sym("no_search"))),
        };
        let place_var = search.place.to_lowercase();
        // A hint whose place is not the search's (a room hinted, its
        // containers searched): the search covers the places `within`
        // relates to the hinted one.
        let apart = m
            .hint
            .as_ref()
            .map(|(h, _)| h.clone())
            .filter(|h| *h != search.place && !m.within.is_empty());
        let mut referent_within = None;
        let (over, referent, narrowed) =
            match self.search_place(key, m, b, &thing, applied.reward, ctx, notes) {
                SearchPlace::At(room) => match &apart {
                    Some(h) => {
                        bindings.insert(h.clone(), Sem::sym(&room));
                        vars.insert(search.place.clone(), place_var.clone());
                        (vec![(place_var, over_type)], None, true)
                    }
                    None => {
                        bindings.insert(search.place.clone(), Sem::sym(&room));
                        (Vec::new(), None, false)
                    }
                },
                SearchPlace::Everywhere => {
                    vars.insert(search.place.clone(), place_var.clone());
                    (vec![(place_var, over_type)], None, false)
                }
                SearchPlace::Referent {
                    find,
                    type_name,
                    fact,
                } => {
                    vars.insert(search.place.clone(), place_var.clone());
                    // A referent whose type does not narrow the search (a
                    // room known by its door) narrows it by its fact.
                    if apart.is_none() && ctx.problem.is_subtype(&over_type, &type_name) {
                        let at = BTreeMap::from([(fact.var.clone(), place_var.clone())]);
                        referent_within = Some(
                            template(&fact.goal, &fact.bindings, &at, ctx.robot)
                                .ok_or(Blocked::Refused(Sem::sym("no_search")))?,
                        );
                    }
                    match &apart {
                        Some(h) => {
                            vars.insert(h.clone(), h.to_lowercase());
                            let over = vec![(place_var, over_type), (h.to_lowercase(), type_name)];
                            (over, Some(find), true)
                        }
                        None => (vec![(place_var, type_name)], Some(find), false),
                    }
                }
            };
        let within = if narrowed {
            m.within
                .iter()
                .map(|w| template(w, &bindings, &vars, ctx.robot))
                .collect::<Option<Vec<_>>>()
                .ok_or(Blocked::Refused(Sem::sym("no_search")))?
        } else {
            referent_within.into_iter().collect()
        };
        let closure = template(&search.closure, &bindings, &vars, ctx.robot)
            .ok_or(Blocked::Refused(Sem::sym("no_search")))?;
        let located = m
            .provided
            .as_ref()
            .is_none_or(|p| any_fact(p, &bindings, ctx));
        let goal = match (&m.meanwhile, located) {
            (Some(stage), false) => stage,
            _ => achieve,
        };
        let goal = GoalTemplate {
            template: template(goal, &bindings, &vars, ctx.robot)
                .ok_or(Blocked::Refused(Sem::sym("who_gets_what")))?,
            reward: Some(applied.reward),
            deadline: None,
        };
        let owqg = Owqg {
            quantifier: match open.quantifier {
                Quant::All => Quantifier::Forall,
                Quant::One => Quantifier::Exists,
            },
            over,
            sense: (sense_var, thing),
            closure,
            within,
            facts,
            goals: vec![goal],
        };
        Ok(match referent {
            Some(find) => Submission::Referent {
                find,
                then: Box::new(owqg),
            },
            None => Submission::Owqg(owqg),
        })
    }

    /// The runtime objects' facts from `appearance(T, …)` beliefs, or the
    /// mapping's question when there are none.
    fn descriptor(
        &self,
        m: &Mapping,
        b: &Bindings,
        thing: &str,
        var: &str,
    ) -> Result<Vec<Template>, Blocked> {
        let Some((_, question)) = &m.describe else {
            return Ok(Vec::new());
        };
        let mut facts = Vec::new();
        for belief in self.beliefs.values() {
            let Some(("appearance", [t, feature])) = belief.functor() else {
                continue;
            };
            if t.as_sym() != Some(thing) {
                continue;
            }
            for a in &self.mappings.appearances {
                let mut b = Bindings::new();
                if !match_term(&a.feature, feature, &mut b) {
                    continue;
                }
                let vars = BTreeMap::from([(a.object.clone(), var.to_string())]);
                if let Some(t) = template(&a.fact, &b, &vars, "self") {
                    facts.push(t);
                    break;
                }
            }
        }
        if facts.is_empty() {
            let q = instantiate(question, b).unwrap_or_else(|| Sem::sym(thing));
            return Err(Blocked::Missing(Sem::app("itk", vec![Sem::sym("self"), q])));
        }
        Ok(facts)
    }

    /// Whether a mapping condition holds under `b`.
    fn condition(&self, c: &Term, b: &Bindings, ctx: &Context<'_>) -> bool {
        let sym = |t: &Term| instantiate(t, b).and_then(|s| s.as_sym().map(str::to_string));
        match parts(c) {
            Some(("object", [x, t])) => match (sym(x), sym(t)) {
                (Some(x), Some(t)) => ctx
                    .problem
                    .objects
                    .get(&x)
                    .is_some_and(|o| ctx.problem.is_subtype(&o.type_name, &t)),
                _ => false,
            },
            Some(("type", [x, t])) => match (sym(x), sym(t)) {
                (Some(x), Some(t)) => {
                    ctx.problem.types.contains_key(&x) && ctx.problem.is_subtype(&x, &t)
                }
                _ => false,
            },
            Some(("believed", [p])) => instantiate(p, b).is_some_and(|p| self.holds(&p)),
            Some(("fact", [a])) => any_fact(a, b, ctx),
            Some(("any", cs)) => cs.iter().any(|c| self.condition(c, b, ctx)),
            _ => false,
        }
    }
}

/// `withdrawn(G)`: what the robot says when it drops the belief goal `G`.
fn withdrawn(key: &Sem) -> Sem {
    Sem::app("withdrawn", vec![key.clone()])
}

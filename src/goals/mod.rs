//! The goal manager (paper, section 5.2.1).
//!
//! It watches the belief changes the dialogue reports. A supported
//! `goal(self, P, U)` is picked up; before it is submitted the manager
//! checks that it has what the planner needs:
//!
//! - the goal must name something the robot can plan for: `have(H, T)`
//!   with `T` a kind of item of the domain (or believed `transportable`),
//!   or `found_all(T)`; anything else (a break) is refused with a reason;
//! - an OWQG (when `owqg(…)` and `owqg_openvar(…)` are supported, or the
//!   goal names a type with no known object) needs a visual descriptor of
//!   the sensed type (`appearance(T, …)`); without one the manager asks
//!   `itk(self, looks(T))` ("What does it look like?") and waits;
//! - the open variable (`described(room, contains(self))`) is resolved
//!   against the robot's map; a place the map cannot resolve widens the
//!   OWQG to every room, existentially.
//!
//! Urgency becomes reward (`high` 200, `normal` 100), so when goals compete
//! for the robot's one hand the planner's net benefit prefers the urgent
//! one: conflicts are resolved by priority. A goal whose support goes is
//! withdrawn ("Forget the medkit."). The manager never touches the planner
//! or the words: it returns [`Decision`]s, which the agent applies; what
//! the robot says is a term (`withdrawn(G)`, `refused(G, Why)`,
//! `report(found(medkit))`) that the KB's `say` templates put in words, so
//! the robot announces a goal only once the manager has accepted it.

use crate::nl::sem::Sem;
use crate::owq::{GoalTemplate, OpenProblem, Owqg, Quantifier, Template};
use crate::sim::MapModel;
use crate::sim::describe::{Place, Resolution, resolve};
use crate::sim::export::Knowledge;
use crate::world::{Atom, Observation, Outcome as StepOutcome, Step};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// Reward of a goal of `high` urgency.
pub const HIGH_REWARD: f64 = 200.0;
/// Reward of a goal of `normal` urgency.
pub const NORMAL_REWARD: f64 = 100.0;

/// What the planner is asked to achieve for one belief goal.
#[derive(Clone, Debug, PartialEq)]
pub enum Submission {
    /// A goal on known objects.
    Goal {
        /// What must hold.
        atom: Atom,
        /// Reward (soft goal).
        reward: f64,
    },
    /// An open world quantified goal.
    Owqg(Owqg),
}

impl fmt::Display for Submission {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Submission::Goal { atom, reward } => write!(f, "goal {atom} [{reward}]"),
            Submission::Owqg(o) => {
                let q = match o.quantifier {
                    Quantifier::Forall => "forall",
                    Quantifier::Exists => "exists",
                };
                let over: Vec<String> = o.over.iter().map(|(v, t)| format!("?{v} - {t}")).collect();
                let facts: Vec<String> = o.facts.iter().map(ToString::to_string).collect();
                let goals: Vec<String> = o
                    .goals
                    .iter()
                    .map(|g| format!("{} [{}]", g.template, g.reward.unwrap_or(0.0)))
                    .collect();
                write!(
                    f,
                    "owqg {q} ({}) sense ?{} - {} closure {} facts ({}) goals ({})",
                    over.join(" "),
                    o.sense.0,
                    o.sense.1,
                    o.closure,
                    facts.join(" "),
                    goals.join(" ")
                )
            }
        }
    }
}

/// What the goal manager wants done.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    /// Ask the human (through the dialogue) and wait for the answer.
    Ask(Sem),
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
    /// A fact about the world learned through dialogue (`(at cmdrZ room2)`).
    Learn(Atom),
    /// Every goal now has this absolute deadline (seconds).
    Deadline(f64),
}

impl fmt::Display for Decision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Decision::Ask(q) => write!(f, "ask {q}"),
            Decision::Commit(g) => write!(f, "commit {g}"),
            Decision::Say(s) => write!(f, "say {s}"),
            Decision::Submit { key, submission } => write!(f, "submit {key}: {submission}"),
            Decision::Withdraw { key } => write!(f, "withdraw {key}"),
            Decision::Learn(a) => write!(f, "learn {a}"),
            Decision::Deadline(s) => write!(f, "deadline {s} s"),
        }
    }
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

/// What the world looks like to the goal manager.
pub struct Context<'a> {
    /// The map, for resolving descriptions of places.
    pub model: &'a MapModel,
    /// What the robot knows of the map.
    pub knowledge: &'a Knowledge,
    /// The planner's problem as it stands (types, objects, facts).
    pub problem: &'a OpenProblem,
    /// Current time, seconds.
    pub now: f64,
}

/// The goal manager.
#[derive(Clone, Debug, Default)]
pub struct GoalManager {
    /// Supported beliefs by their text (`Sem` has no order: it holds floats).
    beliefs: BTreeMap<String, Sem>,
    goals: BTreeMap<String, (Sem, GoalState)>,
    learned: BTreeSet<Atom>,
    deadline: Option<String>,
    /// Deadline beliefs by their text, in the order they arrived: the
    /// newest one still believed holds ("You have one minute." then "I
    /// need it within 30 seconds.").
    deadlines: Vec<String>,
    asked: BTreeSet<String>,
}

impl GoalManager {
    /// A manager with no goals.
    pub fn new() -> GoalManager {
        GoalManager::default()
    }

    /// The belief goals it knows and where they stand.
    pub fn goals(&self) -> &BTreeMap<String, (Sem, GoalState)> {
        &self.goals
    }

    /// Takes in belief changes (added and removed facts).
    pub fn observe(&mut self, added: &[Sem], removed: &[Sem]) {
        for r in removed {
            self.beliefs.remove(&r.to_string());
        }
        for a in added {
            if deadline_of(a).is_some() {
                self.deadlines.retain(|d| *d != a.to_string());
                self.deadlines.push(a.to_string());
            }
            self.beliefs.insert(a.to_string(), a.clone());
        }
    }

    /// Decides what to do now.
    pub fn decide(&mut self, ctx: &Context<'_>) -> Vec<Decision> {
        let mut out = Vec::new();
        let gone: Vec<String> = self
            .goals
            .keys()
            .filter(|k| !self.beliefs.contains_key(*k))
            .cloned()
            .collect();
        for text in gone {
            match self.goals.remove(&text) {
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
        let candidates: Vec<Sem> = self
            .beliefs
            .values()
            .filter(|b| is_own_goal(b))
            .cloned()
            .collect();
        for key in candidates {
            if let Some((_, GoalState::Submitted | GoalState::Refused(_))) =
                self.goals.get(&key.to_string())
            {
                continue;
            }
            let first = !self.goals.contains_key(&key.to_string());
            let state = match self.compile(&key, ctx) {
                Ok(submission) => {
                    if first {
                        out.push(Decision::Commit(key.clone()));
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
                    if self.asked.insert(question.to_string()) {
                        out.push(Decision::Ask(question.clone()));
                    }
                    GoalState::Waiting(question)
                }
                Err(Blocked::Refused(why)) => {
                    let refusal = Sem::app("refused", vec![key.clone(), why]);
                    out.push(Decision::Say(refusal.clone()));
                    GoalState::Refused(refusal)
                }
            };
            self.goals.insert(key.to_string(), (key, state));
        }
        out
    }

    /// After the executive stopped: a delivery whose item the robot holds
    /// but whose recipient's place is unknown asks where the recipient is;
    /// once it is known, the handover becomes a goal on the real item.
    pub fn after_execution(&mut self, ctx: &Context<'_>) -> Vec<Decision> {
        let mut out = Vec::new();
        let robot = ctx.model.robot.as_str();
        let held: Vec<&str> = ctx
            .problem
            .facts
            .iter()
            .filter(|a| {
                a.predicate == "holding" && a.args.first().map(String::as_str) == Some(robot)
            })
            .filter_map(|a| a.args.get(1).map(String::as_str))
            .collect();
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
            let Some(("have", [human, thing])) = wanted.functor() else {
                continue;
            };
            let (Some(human), Some(thing)) = (human.as_sym(), thing.as_sym()) else {
                continue;
            };
            let Some(item) = held.iter().find(|i| {
                ctx.problem
                    .objects
                    .get(**i)
                    .is_some_and(|o| ctx.problem.is_subtype(&o.type_name, thing))
            }) else {
                continue;
            };
            let has = Atom::new("has", &[human, item]);
            if ctx
                .problem
                .goals
                .values()
                .any(|g| g.formula.as_atom().as_ref() == Some(&has))
            {
                continue;
            }
            let located =
                ctx.problem.facts.iter().any(|a| {
                    a.predicate == "at" && a.args.first().map(String::as_str) == Some(human)
                });
            if located {
                let reward = if urgency.as_sym() == Some("high") {
                    HIGH_REWARD
                } else {
                    NORMAL_REWARD
                };
                out.push(Decision::Submit {
                    key: key.clone(),
                    submission: Submission::Goal { atom: has, reward },
                });
            } else {
                let question = Sem::app(
                    "itk",
                    vec![
                        Sem::sym("self"),
                        Sem::app("location", vec![Sem::sym(human)]),
                    ],
                );
                if self.asked.insert(question.to_string()) {
                    out.push(Decision::Ask(question));
                }
            }
        }
        out
    }

    /// `bel(self, at(H, Place))` → `(at H room)` when the map resolves it.
    fn learn_places(&mut self, ctx: &Context<'_>, out: &mut Vec<Decision>) {
        let places: Vec<(String, Sem)> = self
            .beliefs
            .values()
            .filter_map(|b| match b.functor() {
                Some(("bel", [me, inner])) if me.as_sym() == Some("self") => {
                    match inner.functor() {
                        Some(("at", [who, place])) => {
                            who.as_sym().map(|w| (w.to_string(), place.clone()))
                        }
                        _ => None,
                    }
                }
                _ => None,
            })
            .collect();
        for (who, place) in places {
            if !ctx
                .problem
                .objects
                .get(&who)
                .is_some_and(|o| ctx.problem.is_subtype(&o.type_name, "human"))
            {
                continue;
            }
            if let Some([room]) = resolve_place(&place, ctx).as_deref() {
                let atom = Atom::new("at", &[&who, room]);
                if self.learned.insert(atom.clone()) {
                    out.push(Decision::Learn(atom));
                }
            }
        }
    }

    /// `bel(self, deadline(5, minute))` → an absolute deadline, from the
    /// moment it was heard; a newer deadline replaces an older one.
    fn learn_deadline(&mut self, ctx: &Context<'_>, out: &mut Vec<Decision>) {
        let Some((text, seconds)) = self.deadlines.iter().rev().find_map(|d| {
            let belief = self.beliefs.get(d)?;
            Some((d.clone(), deadline_of(belief)?))
        }) else {
            return;
        };
        if self.deadline.as_ref() != Some(&text) {
            self.deadline = Some(text);
            out.push(Decision::Deadline(ctx.now + seconds));
        }
    }

    fn holds(&self, fact: &Sem) -> bool {
        self.beliefs.contains_key(&fact.to_string())
    }

    /// The goal as a submission, or what blocks it.
    fn compile(&self, key: &Sem, ctx: &Context<'_>) -> Result<Submission, Blocked> {
        let Some(("goal", [_, wanted, urgency])) = key.functor() else {
            return Err(Blocked::Refused(Sem::sym("not_a_goal")));
        };
        let reward = match urgency.as_sym() {
            Some("high") => HIGH_REWARD,
            _ => NORMAL_REWARD,
        };
        match wanted.functor() {
            Some(("have", [human, thing])) => self.delivery(key, human, thing, reward, ctx),
            Some(("found_all", [kind])) => self.find_all(kind, reward, ctx),
            _ => Err(Blocked::Refused(Sem::app("no_way", vec![wanted.clone()]))),
        }
    }

    fn delivery(
        &self,
        key: &Sem,
        human: &Sem,
        thing: &Sem,
        reward: f64,
        ctx: &Context<'_>,
    ) -> Result<Submission, Blocked> {
        let (Some(human), Some(thing)) = (human.as_sym(), thing.as_sym()) else {
            return Err(Blocked::Refused(Sem::sym("who_gets_what")));
        };
        if ctx
            .problem
            .objects
            .get(thing)
            .is_some_and(|o| ctx.problem.is_subtype(&o.type_name, "item"))
        {
            return Ok(Submission::Goal {
                atom: Atom::new("has", &[human, thing]),
                reward,
            });
        }
        let is_item_type =
            ctx.problem.types.contains_key(thing) && ctx.problem.is_subtype(thing, "item");
        if !is_item_type && !self.holds(&Sem::app("transportable", vec![Sem::sym(thing)])) {
            return Err(Blocked::Refused(Sem::app(
                "not_fetchable",
                vec![Sem::sym(thing)],
            )));
        }
        let facts = self.descriptor(thing)?;
        let owqg = Sem::app(
            "owqg",
            key.functor().map(|(_, a)| a.to_vec()).unwrap_or_default(),
        );
        let place = self
            .beliefs
            .values()
            .find_map(|b| match b.functor() {
                Some(("owqg_openvar", [o, place])) if *o == owqg => Some(place.clone()),
                _ => None,
            })
            .or_else(|| self.believed_location(thing));
        // Where the recipient is matters only once the robot holds the
        // item: until then, the OWQG fetches it (`holding`), and
        // [`GoalManager::after_execution`] asks and hands it over.
        let located = ctx
            .problem
            .facts
            .iter()
            .any(|a| a.predicate == "at" && a.args.first().map(String::as_str) == Some(human));
        let template = if located {
            Template::parse("has", &[human, "?mk"])
        } else {
            Template::parse("holding", &[&ctx.model.robot, "?mk"])
        };
        let goal = GoalTemplate {
            template,
            reward: Some(reward),
            deadline: None,
        };
        Ok(Submission::Owqg(open_goal(
            thing,
            place.as_ref(),
            facts,
            vec![goal],
            Quantifier::Exists,
            ctx,
        )))
    }

    fn find_all(&self, kind: &Sem, reward: f64, ctx: &Context<'_>) -> Result<Submission, Blocked> {
        let Some(thing) = kind.as_sym() else {
            return Err(Blocked::Refused(Sem::app(
                "unknown_kind",
                vec![kind.clone()],
            )));
        };
        let facts = self.descriptor(thing)?;
        let goal = GoalTemplate {
            template: Template::parse("found", &["?mk", "?r"]),
            reward: Some(reward),
            deadline: None,
        };
        let mut owqg = open_goal(thing, None, facts, vec![goal], Quantifier::Forall, ctx);
        owqg.quantifier = Quantifier::Forall;
        Ok(Submission::Owqg(owqg))
    }

    /// `bel(self, at(T, Place))`: "There is one in the room at the end of the hallway".
    fn believed_location(&self, thing: &str) -> Option<Sem> {
        self.beliefs.values().find_map(|b| match b.functor() {
            Some(("bel", [_, inner])) => match inner.functor() {
                Some(("at", [t, place])) if t.as_sym() == Some(thing) => Some(place.clone()),
                _ => None,
            },
            _ => None,
        })
    }

    /// The sense facts of `thing` from `appearance(T, …)` beliefs, or the
    /// question to ask when there are none.
    fn descriptor(&self, thing: &str) -> Result<Vec<Template>, Blocked> {
        let mut facts = Vec::new();
        for b in self.beliefs.values() {
            if let Some(("appearance", [t, feature])) = b.functor()
                && t.as_sym() == Some(thing)
                && let Some((name, [value])) = feature.functor()
                && let Some(value) = value.as_sym()
            {
                let predicate = match name {
                    "hascolor" => "hascolor",
                    "hassymbol" => "hassymbol",
                    "shape" | "hasshape" => "hasshape",
                    _ => continue,
                };
                facts.push(Template::parse(predicate, &["?mk", value]));
            }
        }
        if facts.is_empty() {
            return Err(Blocked::Missing(Sem::app(
                "itk",
                vec![Sem::sym("self"), Sem::app("looks", vec![Sem::sym(thing)])],
            )));
        }
        Ok(facts)
    }
}

enum Blocked {
    Missing(Sem),
    /// Why, as a term (`not_fetchable(break)`).
    Refused(Sem),
}

/// `withdrawn(G)`: what the robot says when it drops the belief goal `G`.
fn withdrawn(key: &Sem) -> Sem {
    Sem::app("withdrawn", vec![key.clone()])
}

/// `bel(_, deadline(N, Unit))` → N in seconds.
fn deadline_of(belief: &Sem) -> Option<f64> {
    let Some(("bel", [_, inner])) = belief.functor() else {
        return None;
    };
    let Some(("deadline", [amount, unit])) = inner.functor() else {
        return None;
    };
    let n = match amount {
        Sem::Int(i) => *i as f64,
        Sem::Num(x) => *x,
        _ => return None,
    };
    let scale = match unit.as_sym()? {
        "minute" | "minutes" => 60.0,
        "second" | "seconds" => 1.0,
        "hour" | "hours" => 3600.0,
        _ => return None,
    };
    Some(n * scale)
}

fn is_own_goal(b: &Sem) -> bool {
    matches!(b.functor(), Some(("goal", [me, wanted, _])) if me.as_sym() == Some("self")
        && matches!(wanted.functor(), Some(("have" | "found_all", _))))
}

/// An OWQG sensing for `thing` at `place` (or in every room).
fn open_goal(
    thing: &str,
    place: Option<&Sem>,
    facts: Vec<Template>,
    goals: Vec<GoalTemplate>,
    quantifier: Quantifier,
    ctx: &Context<'_>,
) -> Owqg {
    let rooms = place.and_then(|p| resolve_place(p, ctx));
    let (over, closure) = match rooms.as_deref() {
        Some([room]) => (Vec::new(), Template::parse("lookedfor", &["?mk", room])),
        _ => (
            vec![("r".to_string(), "room".to_string())],
            Template::parse("lookedfor", &["?mk", "?r"]),
        ),
    };
    Owqg {
        quantifier,
        over,
        sense: ("mk".into(), thing.to_string()),
        closure,
        facts,
        goals,
    }
}

/// The rooms a described place can be, by the robot's map; `None` when the
/// map cannot tell.
fn resolve_place(place: &Sem, ctx: &Context<'_>) -> Option<Vec<String>> {
    let robot_at = ctx.problem.facts.iter().find(|a| {
        a.predicate == "at" && a.args.first().map(String::as_str) == Some(ctx.model.robot.as_str())
    })?;
    let here = ctx.model.topology.find(robot_at.args.get(1)?)?;
    let description = match place.functor() {
        Some(("described", [_, what])) => what,
        _ => return place.as_sym().map(|s| vec![s.to_string()]),
    };
    let place = match description.functor() {
        Some(("contains", [who])) if who.as_sym() == Some("self") => Place::RobotIsIn,
        Some(("end_of", [_])) => Place::EndOfHallway { hallway: None },
        Some(("has", [door, colour])) if door.as_sym() == Some("door") => match colour.functor() {
            Some(("hascolor", [c])) => Place::WithDoor {
                colour: c.as_sym()?.to_string(),
            },
            _ => return None,
        },
        _ => return None,
    };
    match resolve(ctx.model, here, ctx.knowledge, &place) {
        Resolution::Unique(r) => Some(vec![r]),
        Resolution::Ambiguous(rs) => Some(rs),
        Resolution::Nothing | Resolution::Unknown => None,
    }
}

/// The progress reports one executed step gives (paper, section 6), as
/// terms for the KB's `say` templates: `report(found(medkit))` ("I found a
/// medkit."), `report(not_found(medkit))` ("There was no medkit in this
/// room."), `report(handed(medkit, cmdrZ))` ("Here is the medkit,
/// Commander Z."). `type_of` names the type of a world object.
pub fn reports(step: &Step, type_of: &dyn Fn(&str) -> Option<String>) -> Vec<Sem> {
    let mut out = Vec::new();
    if step.outcome != StepOutcome::Succeeded {
        return out;
    }
    let report = |what: &str, args: Vec<Sem>| Sem::app("report", vec![Sem::app(what, args)]);
    let args: Vec<&str> = step.command.args.iter().map(String::as_str).collect();
    match (step.command.name.as_str(), args.as_slice()) {
        ("lookfor", [_, item, _room]) => {
            let sought = item.split('!').next().unwrap_or(item);
            let found: Vec<&str> = step
                .observations
                .iter()
                .filter_map(|o| match o {
                    Observation::NewObject { type_name, .. } if type_name == sought => {
                        Some(type_name.as_str())
                    }
                    _ => None,
                })
                .collect();
            let seen_known = step.observations.iter().any(|o| {
                matches!(o, Observation::Holds { atom } if atom.predicate == "found"
                && atom.args.first().and_then(|x| type_of(x)).as_deref() == Some(sought))
            });
            if found.is_empty() && !seen_known {
                out.push(report("not_found", vec![Sem::sym(sought)]));
            }
            for t in found {
                out.push(report("found", vec![Sem::sym(t)]));
            }
        }
        ("handover", [_, item, human, _]) => {
            let t = type_of(item).unwrap_or_else(|| item.to_string());
            out.push(report("handed", vec![Sem::sym(&t), Sem::sym(human)]));
        }
        _ => {}
    }
    out
}

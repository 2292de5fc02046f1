//! The simulator: the hidden world on a discrete-event clock, executing any
//! domain's actions (from its PDDL, [`super::act`]) through the [`World`]
//! interface.
//!
//! Timing rules: scripted events (faults) at time `t` happen before an action
//! that starts or ends at `t`. An action's conditions are checked when it
//! starts (a failure then takes no time) and again when it ends, after the
//! events during it (a failure then takes the whole duration). A scripted
//! failure probability is rolled once per run of the action, from the
//! seeded [`Rng`], whether or not the action would otherwise succeed, so a
//! seed fixes the whole run. At the end, the conditions that held at the start
//! must still hold, then the end's; an action's start and end effects apply
//! together when it succeeds. The robot perceives the changes it made, its own
//! location (humans who are there when it arrives, humans who come or go
//! while it is there) and, when it senses, what is really there.

use super::act::{self, Bound, Eval, Unmet};
use super::model::{Fault, MapModel};
use super::rng::Rng;
use super::topology::LocId;
use super::trace::{EventKind, TraceEvent};
use super::truth::{PLACED, Truth};
use crate::pddl::{Condition, Effect, Task};
use crate::world::{Atom, Command, Failure, Observation, Outcome, Step, Time, World};
use std::collections::{BTreeMap, BTreeSet};

/// Run settings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SimConfig {
    /// Seed of the failure-probability generator.
    pub seed: u64,
}

/// Where an item really is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemPlace {
    /// Lying in a location.
    At(LocId),
    /// In the robot's hand.
    Held,
    /// Handed to a human (index into the model's humans).
    With(usize),
    /// Not in the world (an `absent` fault).
    Gone,
}

/// The mutable hidden world plus what the robot has perceived of it.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// The current time.
    pub now: Time,
    /// Where the robot is.
    pub robot_at: LocId,
    /// The item in the robot's hand.
    pub holding: Option<usize>,
    /// Where each item really is.
    pub items: Vec<ItemPlace>,
    /// Where each human really is.
    pub humans: Vec<LocId>,
    /// Blocked passages (lower location first).
    pub blocked: BTreeSet<(LocId, LocId)>,
    /// Items the robot has sensed, with where it last saw them.
    pub seen_items: BTreeMap<usize, LocId>,
    /// Where the robot believes each human is (from the start or from seeing).
    pub believed_humans: BTreeMap<usize, LocId>,
    /// The action running, if any (for renderings during an action).
    pub running: Option<Command>,
}

/// A scheduled change of the hidden world.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Event {
    Block((LocId, LocId)),
    Absent(usize),
    Relocate(usize, LocId),
    MoveHuman(usize, LocId),
}

/// The grid-world simulator.
#[derive(Clone, Debug)]
pub struct Simulator {
    model: MapModel,
    domain: Task,
    truth: Truth,
    /// Predicates whose truth the world decides (see [`act::decided_predicates`]).
    decided: BTreeSet<String>,
    /// What the robot knows: what it knew at the start, then what it saw.
    told: BTreeSet<Atom>,
    state: State,
    pending: BTreeMap<(Time, usize), Event>,
    fail: BTreeMap<String, f64>,
    rng: Rng,
    trace: Vec<TraceEvent>,
    history: Vec<State>,
}

impl Simulator {
    /// A simulator at time 0 with the model's hidden truth and faults,
    /// acting by `domain`'s action schemas (check the map against the domain
    /// first with [`super::domain_check::check`]).
    pub fn new(model: MapModel, domain: &Task, config: SimConfig) -> Simulator {
        let mut pending = BTreeMap::new();
        let mut fail = BTreeMap::new();
        for (seq, fault) in model.faults.iter().enumerate() {
            let (time, event) = match *fault {
                Fault::Block { joins, from } => (from, Event::Block(joins)),
                Fault::Absent { item, at } => (at, Event::Absent(item)),
                Fault::Relocate { item, to, at } => (at, Event::Relocate(item, to)),
                Fault::MoveHuman { human, to, at } => (at, Event::MoveHuman(human, to)),
                Fault::Fail {
                    ref action,
                    probability,
                } => {
                    fail.insert(action.text.clone(), probability);
                    continue;
                }
            };
            pending.insert((time, seq), event);
        }
        let believed_humans = model
            .humans
            .iter()
            .enumerate()
            .filter(|(_, (name, loc))| {
                !model.unknown.contains(name) && !model.unknown.contains(model.location_name(*loc))
            })
            .map(|(i, (_, loc))| (i, *loc))
            .collect();
        let state = State {
            now: Time(0),
            robot_at: model.robot_start,
            holding: None,
            items: model
                .items
                .iter()
                .map(|i| ItemPlace::At(i.location))
                .collect(),
            humans: model.humans.iter().map(|h| h.1).collect(),
            blocked: BTreeSet::new(),
            seen_items: BTreeMap::new(),
            believed_humans,
            running: None,
        };
        let truth = Truth::of_map(&model, domain);
        let decided = act::decided_predicates(domain, &truth);
        let knowledge = super::export::Knowledge::of_map(&model);
        let told = super::export::export(&model, &knowledge)
            .init
            .into_iter()
            .filter_map(|f| match f {
                super::export::InitFact::Atom(a) => Some(a),
                super::export::InitFact::Distance(..) => None,
            })
            .collect();
        let mut sim = Simulator {
            model,
            domain: domain.clone(),
            truth,
            decided,
            told,
            state,
            pending,
            fail,
            rng: Rng::new(config.seed),
            trace: Vec::new(),
            history: Vec::new(),
        };
        sim.snapshot(Time(0));
        let mut observations = Vec::new();
        sim.apply_events_until(Time(0), &mut observations);
        sim.record_observations(&observations);
        sim
    }

    /// The map being simulated.
    pub fn model(&self) -> &MapModel {
        &self.model
    }

    /// The current hidden state (for rendering and tests).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Every event so far.
    pub fn trace(&self) -> &[TraceEvent] {
        &self.trace
    }

    /// The hidden state at every moment it changed, in time order: at the
    /// start, after each scripted event, when an action starts (with
    /// `running` set) and when it ends. A view of the whole run (the HTML
    /// report) replays it; the robot never sees it.
    pub fn history(&self) -> &[State] {
        &self.history
    }

    fn snapshot(&mut self, now: Time) {
        let mut state = self.state.clone();
        state.now = now;
        self.history.push(state);
    }

    /// Applies every scheduled event up to and including `time`, in time
    /// order; collects what the robot perceives of them.
    fn apply_events_until(&mut self, time: Time, observations: &mut Vec<Observation>) {
        while let Some((&(at, seq), &event)) = self.pending.iter().next() {
            if at > time {
                break;
            }
            self.pending.remove(&(at, seq));
            let description = self.apply_event(event, observations);
            self.trace
                .push(TraceEvent::at(at, EventKind::Fault { description }));
            self.snapshot(at);
        }
    }

    fn apply_event(&mut self, event: Event, observations: &mut Vec<Observation>) -> String {
        let name = |s: &Simulator, l: LocId| s.model.location_name(l).to_string();
        let description = match event {
            Event::Block((a, b)) => {
                self.state.blocked.insert((a, b));
                let (na, nb) = (name(self, a), name(self, b));
                self.truth.facts.retain(|f| {
                    !(f.args == [na.clone(), nb.clone()] || f.args == [nb.clone(), na.clone()])
                        || f.predicate != super::truth::CONNECTED
                });
                format!("the passage between {na} and {nb} is blocked")
            }
            Event::Absent(i) => {
                let item = self.model.items[i].name.clone();
                if self.state.items[i] != ItemPlace::Held {
                    self.truth.facts.retain(|f| !f.args.contains(&item));
                }
                format!("{item} is gone")
            }
            Event::Relocate(i, to) => {
                let item = self.model.items[i].name.clone();
                if self.state.items[i] != ItemPlace::Held {
                    self.unplace(&item);
                    let place = Atom::new(PLACED, &[&item, &name(self, to)]);
                    self.truth.facts.insert(place);
                }
                format!("{item} is now in {}", name(self, to))
            }
            Event::MoveHuman(h, to) => {
                let from = self.state.humans[h];
                let human = self.model.humans[h].0.clone();
                let (nf, nt) = (name(self, from), name(self, to));
                self.truth.facts.remove(&Atom::new(PLACED, &[&human, &nf]));
                self.truth.facts.insert(Atom::new(PLACED, &[&human, &nt]));
                self.state.humans[h] = to;
                let here = self.state.robot_at;
                if from == here && to != here {
                    self.see(not_holds(PLACED, &[&human, &nf]), observations);
                }
                if to == here && from != here {
                    self.see(holds(PLACED, &[&human, &nt]), observations);
                }
                format!("{human} walks from {nf} to {nt}")
            }
        };
        self.refresh();
        description
    }

    /// Takes an item out of wherever it is: its place, and its relations to
    /// other objects of the world (in a cabinet, on a table).
    fn unplace(&mut self, item: &str) {
        let truth = &self.truth;
        let placed = |f: &Atom| {
            f.args.len() == 2
                && f.args[0] == item
                && (f.predicate == PLACED || truth.type_of(&f.args[1]).is_some())
                && self.decided.contains(&f.predicate)
        };
        let keep: BTreeSet<Atom> = truth.facts.iter().filter(|f| !placed(f)).cloned().collect();
        self.truth.facts = keep;
    }

    fn record_observations(&mut self, observations: &[Observation]) {
        let now = self.state.now;
        for o in observations {
            self.trace.push(TraceEvent::at(
                now,
                EventKind::Observe {
                    observation: o.clone(),
                },
            ));
        }
    }

    /// Recomputes the state's view (where the robot, humans and items are,
    /// what the robot believes) from the true facts and what it was told.
    fn refresh(&mut self) {
        let topology = &self.model.topology;
        let find = |t: &Truth, who: &str| t.place_of(who).and_then(|l| topology.find(l));
        if let Some(l) = find(&self.truth, &self.model.robot) {
            self.state.robot_at = l;
        }
        for (h, (human, _)) in self.model.humans.iter().enumerate() {
            if let Some(l) = find(&self.truth, human) {
                self.state.humans[h] = l;
            }
        }
        let robot = &self.model.robot;
        let mut holding = None;
        for (i, item) in self.model.items.iter().enumerate() {
            let with = |who: &str| {
                self.truth
                    .facts
                    .iter()
                    .any(|a| a.args.len() == 2 && a.args[0] == who && a.args[1] == item.name)
            };
            let place = if with(robot) {
                ItemPlace::Held
            } else if let Some(h) = self.model.humans.iter().position(|(h, _)| with(h)) {
                ItemPlace::With(h)
            } else if let Some(l) = find(&self.truth, &item.name) {
                ItemPlace::At(l)
            } else {
                ItemPlace::Gone
            };
            if place == ItemPlace::Held && holding.is_none() {
                holding = Some(i);
            }
            self.state.items[i] = place;
        }
        self.state.holding = holding;
        let told = |who: &str| {
            self.told
                .iter()
                .find(|a| a.predicate == PLACED && a.args.len() == 2 && a.args[0] == who)
                .and_then(|a| topology.find(&a.args[1]))
        };
        self.state.seen_items = (0..self.model.items.len())
            .filter_map(|i| told(&self.model.items[i].name).map(|l| (i, l)))
            .collect();
        self.state.believed_humans = (0..self.model.humans.len())
            .filter_map(|h| told(&self.model.humans[h].0).map(|l| (h, l)))
            .collect();
    }

    /// The robot perceives `o`: it goes into `out` and into what it knows.
    fn see(&mut self, o: Observation, out: &mut Vec<Observation>) {
        learn(&mut self.told, &o);
        out.push(o);
    }

    fn eval<'a>(&'a self, facts: &'a BTreeSet<Atom>) -> Eval<'a> {
        Eval {
            domain: &self.domain,
            truth: &self.truth,
            facts,
        }
    }

    fn duration(&self, bound: &Bound) -> Time {
        let action = &self.domain.actions[bound.action];
        let seconds = self
            .model
            .duration(&action.name)
            .unwrap_or_else(|| self.eval(&self.truth.facts).duration(bound));
        Time::from_seconds(seconds)
    }

    /// Checks `conditions` on `facts`: the first unmet literal becomes the
    /// failure, and what the robot learns by failing (the literal's truth; a
    /// blocked passage both ways).
    fn check(
        &self,
        conditions: &[&Condition],
        facts: &BTreeSet<Atom>,
        bound: &Bound,
    ) -> Result<(), (Failure, Vec<Observation>)> {
        let eval = self.eval(facts);
        let Some(unmet) = conditions.iter().find_map(|c| eval.unmet(c, bound)) else {
            return Ok(());
        };
        match unmet {
            Unmet::Literal(atom, false) => {
                if let Some((from, to)) = self.blocked_passage(&atom) {
                    let back = Atom {
                        predicate: atom.predicate.clone(),
                        args: vec![to.clone(), from.clone()],
                    };
                    let seen = vec![
                        Observation::NotHolds { atom },
                        Observation::NotHolds { atom: back },
                    ];
                    return Err((Failure::Blocked { from, to }, seen));
                }
                let seen = vec![Observation::NotHolds { atom: atom.clone() }];
                Err((Failure::Unmet { atom, holds: false }, seen))
            }
            Unmet::Literal(atom, true) => {
                let seen = vec![Observation::Holds { atom: atom.clone() }];
                Err((Failure::Unmet { atom, holds: true }, seen))
            }
            Unmet::Formula => Err((
                Failure::Condition {
                    action: self.domain.actions[bound.action].name.clone(),
                },
                Vec::new(),
            )),
        }
    }

    /// The two locations of a blocked passage an atom names, if it does.
    fn blocked_passage(&self, atom: &Atom) -> Option<(String, String)> {
        let [a, b] = atom.args.as_slice() else {
            return None;
        };
        let (la, lb) = (self.model.topology.find(a)?, self.model.topology.find(b)?);
        let joins = (la.min(lb), la.max(lb));
        self.state
            .blocked
            .contains(&joins)
            .then(|| (a.clone(), b.clone()))
    }

    /// Applies a successful action's effects to the truth; returns what the
    /// robot perceives: the changes (first what it did to other objects at
    /// its end, then the rest of the end, then the start), except its own
    /// place, which it perceives by arriving; for a sensing action then what
    /// it finds and the closure.
    fn apply(&mut self, bound: &Bound) -> Vec<Observation> {
        let action = &self.domain.actions[bound.action];
        let sensing = act::sensing(action);
        let (start, end) = act::effects(action);
        let all: Vec<Effect> = start.iter().chain(&end).map(|e| (*e).clone()).collect();
        let all: Vec<&Effect> = all.iter().collect();
        let starts = start.len();
        let skip = |i: usize| sensing.closures.contains(&i) || sensing.claims.contains(&i);
        let before = self.truth.facts.clone();
        let eval = self.eval(&before);
        let start_changes: Vec<(Atom, bool)> = (0..starts)
            .filter(|&i| !skip(i))
            .flat_map(|i| eval.changes(all[i], bound))
            .collect();
        let closures: Vec<Atom> = sensing
            .closures
            .iter()
            .flat_map(|&i| eval.changes(all[i], bound))
            .map(|(a, _)| a)
            .collect();
        let mut middle = before.clone();
        apply_changes(&mut middle, &start_changes);
        let eval = self.eval(&middle);
        let end_changes: Vec<(Atom, bool)> = (starts..all.len())
            .filter(|&i| !skip(i))
            .flat_map(|i| eval.changes(all[i], bound))
            .collect();
        let mut facts = middle;
        apply_changes(&mut facts, &end_changes);
        self.truth.facts = facts;
        let robot = self.model.robot.clone();
        let own_place = |a: &Atom| a.predicate == PLACED && a.args.first() == Some(&robot);
        let mut out = Vec::new();
        let (first, rest): (Vec<_>, Vec<_>) = end_changes
            .iter()
            .partition(|(a, add)| *add && a.args.iter().any(|x| *x != robot));
        let mut moved_to = None;
        for (atom, add) in first.into_iter().chain(rest).chain(&start_changes) {
            if own_place(atom) {
                if *add {
                    moved_to = self.model.topology.find(&atom.args[1]);
                }
                continue;
            }
            let o = if *add {
                Observation::Holds { atom: atom.clone() }
            } else {
                Observation::NotHolds { atom: atom.clone() }
            };
            self.see(o, &mut out);
        }
        if sensing.sought.is_some() {
            self.sense(bound, &all, &sensing, &mut out);
            for atom in closures {
                self.truth.facts.insert(atom.clone());
                self.see(Observation::Holds { atom }, &mut out);
            }
        }
        self.refresh();
        if let Some(to) = moved_to {
            out.extend(self.arrival_observations(to));
        }
        out
    }

    /// Sensing: every object of the sought parameter's type for which the
    /// world's decided claims hold is seen (new, its claims and what the map
    /// says of it); one believed so, or asked for by name, that does not is
    /// reported not so.
    fn sense(
        &mut self,
        bound: &Bound,
        all: &[&Effect],
        sensing: &act::Sensing,
        out: &mut Vec<Observation>,
    ) {
        let Some(sought) = sensing.sought else {
            return;
        };
        let action = &self.domain.actions[bound.action];
        let types = action.vars[sought.index()].types.clone();
        let asked = bound.names[sought.index()].clone();
        let candidates: Vec<String> = self
            .truth
            .objects
            .iter()
            .map(|(n, _)| n.clone())
            .filter(|n| self.truth.has_type(&self.domain, n, &types))
            .collect();
        for object in candidates {
            let facts = self.truth.facts.clone();
            let claims = act::claims_of(&self.eval(&facts), all, sensing, bound, &object);
            let (decided, open): (Vec<Atom>, Vec<Atom>) = claims
                .into_iter()
                .partition(|a| self.decided.contains(&a.predicate));
            let seen = !decided.is_empty() && decided.iter().all(|a| facts.contains(a));
            if seen {
                let known = self.told.iter().any(|a| {
                    a.predicate == PLACED && a.args.first().map(String::as_str) == Some(&object)
                });
                if !known {
                    let type_name = self
                        .model
                        .items
                        .iter()
                        .find(|i| i.name == object)
                        .map(|i| i.type_name.clone())
                        .or_else(|| self.truth.type_of(&object).map(str::to_string))
                        .unwrap_or_default();
                    out.push(Observation::NewObject {
                        name: object.clone(),
                        type_name,
                    });
                }
                let described: Vec<Atom> = self
                    .truth
                    .ordered
                    .iter()
                    .filter(|a| a.args.first() == Some(&object) && facts.contains(a))
                    .cloned()
                    .collect();
                let mut shown: BTreeSet<Atom> = BTreeSet::new();
                for atom in decided.into_iter().chain(described).chain(open) {
                    if shown.insert(atom.clone()) {
                        self.truth.facts.insert(atom.clone());
                        self.see(Observation::Holds { atom }, out);
                    }
                }
            } else if asked.as_ref() == Some(&object)
                || decided.iter().any(|a| self.told.contains(a))
            {
                for atom in decided.into_iter().filter(|a| !facts.contains(a)) {
                    self.see(Observation::NotHolds { atom }, out);
                }
            }
        }
    }

    fn arrival_observations(&mut self, to: LocId) -> Vec<Observation> {
        let here = self.model.location_name(to).to_string();
        let mut out = Vec::new();
        let humans = self.model.humans.clone();
        for (h, (human, _)) in humans.iter().enumerate() {
            let there = self.state.humans[h] == to;
            let believed = self.state.believed_humans.get(&h) == Some(&to);
            if there {
                self.see(holds(PLACED, &[human, &here]), &mut out);
            } else if believed {
                self.see(not_holds(PLACED, &[human, &here]), &mut out);
            }
        }
        self.refresh();
        out
    }

    fn failure_probability(&self, name: &str) -> f64 {
        self.fail.get(name).copied().unwrap_or(0.0)
    }

    fn finish(
        &mut self,
        command: &Command,
        start: Time,
        outcome: Outcome,
        observations: Vec<Observation>,
    ) -> Step {
        for o in &observations {
            learn(&mut self.told, o);
        }
        self.refresh();
        self.state.running = None;
        self.snapshot(self.state.now);
        self.trace.push(TraceEvent::at(
            self.state.now,
            EventKind::End {
                command: command.to_string(),
                outcome: outcome.clone(),
            },
        ));
        self.record_observations(&observations);
        Step {
            command: command.clone(),
            start,
            end: self.state.now,
            outcome,
            observations,
        }
    }
}

/// What the robot knows after perceiving `o`.
fn learn(told: &mut BTreeSet<Atom>, o: &Observation) {
    match o {
        Observation::Holds { atom } => {
            told.insert(atom.clone());
        }
        Observation::NotHolds { atom } => {
            told.remove(atom);
        }
        Observation::NewObject { .. } => {}
    }
}

fn apply_changes(facts: &mut BTreeSet<Atom>, changes: &[(Atom, bool)]) {
    for (atom, _) in changes.iter().filter(|(_, add)| !add) {
        facts.remove(atom);
    }
    for (atom, _) in changes.iter().filter(|(_, add)| *add) {
        facts.insert(atom.clone());
    }
}

fn holds(predicate: &str, args: &[&str]) -> Observation {
    Observation::Holds {
        atom: Atom::new(predicate, args),
    }
}

fn not_holds(predicate: &str, args: &[&str]) -> Observation {
    Observation::NotHolds {
        atom: Atom::new(predicate, args),
    }
}

impl World for Simulator {
    fn now(&self) -> Time {
        self.state.now
    }

    fn execute(&mut self, command: &Command) -> Step {
        let start = self.state.now;
        let bound = match act::bind(&self.domain, &self.truth, &command.name, &command.args) {
            Ok(bound) => bound,
            Err(rejection) => {
                let reason = rejection.reason;
                return self.finish(command, start, Outcome::Rejected { reason }, Vec::new());
            }
        };
        let mut seen = Vec::new();
        self.apply_events_until(start, &mut seen);
        let duration = self.duration(&bound);
        let probability = self.failure_probability(&command.name);
        let chance_failure = probability > 0.0 && self.rng.next_f64() < probability;
        let action = self.domain.actions[bound.action].clone();
        let at_start = act::start_conditions(&action);
        if let Err((failure, learned)) = self.check(&at_start, &self.truth.facts, &bound) {
            self.trace.push(TraceEvent::at(
                start,
                EventKind::Start {
                    command: command.to_string(),
                    duration: 0.0,
                },
            ));
            seen.extend(learned);
            return self.finish(command, start, Outcome::Failed { failure }, seen);
        }
        self.trace.push(TraceEvent::at(
            start,
            EventKind::Start {
                command: command.to_string(),
                duration: duration.seconds(),
            },
        ));
        self.state.running = Some(command.clone());
        self.snapshot(start);
        let end = start.after(duration);
        self.apply_events_until(end, &mut seen);
        self.state.now = end;
        // What held at the start must still hold (the world did not change
        // under the action), then what the end needs.
        let mut at_end = at_start;
        at_end.extend(act::end_conditions(&action));
        if let Err((failure, learned)) = self.check(&at_end, &self.truth.facts, &bound) {
            seen.extend(learned);
            return self.finish(command, start, Outcome::Failed { failure }, seen);
        }
        if chance_failure {
            return self.finish(
                command,
                start,
                Outcome::Failed {
                    failure: Failure::Chance,
                },
                seen,
            );
        }
        seen.extend(self.apply(&bound));
        self.finish(command, start, Outcome::Succeeded, seen)
    }

    fn wait_until(&mut self, time: Time) -> Vec<Observation> {
        if time <= self.state.now {
            return Vec::new();
        }
        let mut seen = Vec::new();
        self.apply_events_until(time, &mut seen);
        self.state.now = time;
        self.record_observations(&seen);
        seen
    }
}

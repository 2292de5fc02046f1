//! The simulator: the hidden world on a discrete-event clock, executing the
//! USAR actions through the [`World`] interface.
//!
//! Timing rules: scripted events (faults) at time `t` happen before an action
//! that starts or ends at `t`. An action's conditions are checked when it
//! starts (a failure then takes no time) and again when it ends, after the
//! events during it (a failure then takes the whole duration). A scripted
//! failure probability is rolled once per run of the action, from the
//! seeded [`Rng`], whether or not the action would otherwise succeed, so a
//! seed fixes the whole run. The robot perceives its own location: humans who
//! are there when it arrives, humans who come or go while it is there, and,
//! when it looks for something, every item really in the room.

use super::model::{Fault, MapModel};
use super::rng::Rng;
use super::topology::LocId;
use super::trace::{EventKind, TraceEvent};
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
    state: State,
    pending: BTreeMap<(Time, usize), Event>,
    fail: BTreeMap<String, f64>,
    rng: Rng,
    trace: Vec<TraceEvent>,
    history: Vec<State>,
}

impl Simulator {
    /// A simulator at time 0 with the model's hidden truth and faults.
    pub fn new(model: MapModel, config: SimConfig) -> Simulator {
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
                    fail.insert(action.clone(), probability);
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
        let mut sim = Simulator {
            model,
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
        let name = |l: LocId| self.model.location_name(l).to_string();
        match event {
            Event::Block((a, b)) => {
                self.state.blocked.insert((a, b));
                format!("the passage between {} and {} is blocked", name(a), name(b))
            }
            Event::Absent(i) => {
                if self.state.items[i] != ItemPlace::Held {
                    self.state.items[i] = ItemPlace::Gone;
                }
                format!("{} is gone", self.model.items[i].name)
            }
            Event::Relocate(i, to) => {
                if self.state.items[i] != ItemPlace::Held {
                    self.state.items[i] = ItemPlace::At(to);
                }
                format!("{} is now in {}", self.model.items[i].name, name(to))
            }
            Event::MoveHuman(h, to) => {
                let from = self.state.humans[h];
                self.state.humans[h] = to;
                let human = self.model.humans[h].0.clone();
                let here = self.state.robot_at;
                if from == here && to != here {
                    observations.push(not_holds("at", &[&human, &name(from)]));
                    self.state.believed_humans.remove(&h);
                }
                if to == here && from != here {
                    observations.push(holds("at", &[&human, &name(to)]));
                    self.state.believed_humans.insert(h, to);
                }
                format!("{human} walks from {} to {}", name(from), name(to))
            }
        }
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

    fn location(&self, name: &str) -> Option<LocId> {
        self.model.topology.find(name)
    }

    fn item(&self, name: &str) -> Option<usize> {
        self.model.items.iter().position(|i| i.name == name)
    }

    fn human(&self, name: &str) -> Option<usize> {
        self.model.humans.iter().position(|h| h.0 == name)
    }

    /// Checks names and arity; returns the action's duration.
    fn admit(&self, command: &Command) -> Result<Action, String> {
        let arity = match command.name.as_str() {
            "move" | "lookfor" | "pickup" => 3,
            "handover" => 4,
            other => return Err(format!("`{other}` is not an action of the USAR domain")),
        };
        if command.args.len() != arity {
            return Err(format!(
                "`{}` takes {arity} arguments, not {}",
                command.name,
                command.args.len()
            ));
        }
        if command.args[0] != self.model.robot {
            return Err(format!("`{}` is not the robot", command.args[0]));
        }
        let place = |i: usize| {
            self.location(&command.args[i])
                .ok_or_else(|| format!("`{}` is not a location of the map", command.args[i]))
        };
        match command.name.as_str() {
            "move" => Ok(Action::Move {
                from: place(1)?,
                to: place(2)?,
            }),
            "lookfor" => {
                let room = place(2)?;
                if !self.model.topology.locations[room].kind.is_room() {
                    return Err(format!("`{}` is not a room", command.args[2]));
                }
                Ok(Action::LookFor {
                    sought: command.args[1].clone(),
                    room,
                })
            }
            "pickup" => Ok(Action::Pickup {
                item: command.args[1].clone(),
                at: place(2)?,
            }),
            _ => Ok(Action::Handover {
                item: command.args[1].clone(),
                human: command.args[2].clone(),
                at: place(3)?,
            }),
        }
    }

    fn duration(&self, action: &Action) -> Time {
        let seconds = match action {
            Action::Move { from, to } => self
                .model
                .topology
                .passage_seconds(*from, *to)
                .unwrap_or(0.0),
            Action::LookFor { .. } => self.model.duration("lookfor"),
            Action::Pickup { .. } => self.model.duration("pickup"),
            Action::Handover { .. } => self.model.duration("handover"),
        };
        Time::from_seconds(seconds)
    }

    /// The conditions of `action` in the current hidden state.
    fn check(&self, action: &Action) -> Result<(), (Failure, Vec<Observation>)> {
        let name = |l: LocId| self.model.location_name(l).to_string();
        let at = |l: LocId| {
            if self.state.robot_at == l {
                Ok(())
            } else {
                Err((Failure::RobotNotAt { location: name(l) }, Vec::new()))
            }
        };
        match action {
            Action::Move { from, to } => {
                at(*from)?;
                let (a, b) = ((*from).min(*to), (*from).max(*to));
                let (f, t) = (name(*from), name(*to));
                if self.model.topology.passage(a, b).is_none() {
                    return Err((Failure::NotConnected { from: f, to: t }, Vec::new()));
                }
                if self.state.blocked.contains(&(a, b)) {
                    let seen = vec![
                        not_holds("connected", &[&f, &t]),
                        not_holds("connected", &[&t, &f]),
                    ];
                    return Err((Failure::Blocked { from: f, to: t }, seen));
                }
                Ok(())
            }
            Action::LookFor { room, .. } => at(*room),
            Action::Pickup { item, at: l } => {
                at(*l)?;
                if self.state.holding.is_some() {
                    return Err((Failure::HandFull, Vec::new()));
                }
                let here = self.item(item).map(|i| self.state.items[i]) == Some(ItemPlace::At(*l));
                if !here {
                    let seen = vec![not_holds("at", &[item, &name(*l)])];
                    let failure = Failure::NotThere {
                        what: item.clone(),
                        location: name(*l),
                    };
                    return Err((failure, seen));
                }
                Ok(())
            }
            Action::Handover { item, human, at: l } => {
                at(*l)?;
                if self.state.holding.is_none() || self.state.holding != self.item(item) {
                    return Err((Failure::NotHolding { item: item.clone() }, Vec::new()));
                }
                if self.human(human).map(|h| self.state.humans[h]) != Some(*l) {
                    let seen = vec![not_holds("at", &[human, &name(*l)])];
                    let failure = Failure::NotThere {
                        what: human.clone(),
                        location: name(*l),
                    };
                    return Err((failure, seen));
                }
                Ok(())
            }
        }
    }

    /// Applies the effects of a successful action; returns what the robot
    /// perceives.
    fn apply(&mut self, action: &Action) -> Vec<Observation> {
        let robot = self.model.robot.clone();
        let name = |s: &Simulator, l: LocId| s.model.location_name(l).to_string();
        match action {
            Action::Move { to, .. } => {
                self.state.robot_at = *to;
                self.arrival_observations(*to)
            }
            Action::LookFor { sought, room } => self.look(sought, *room),
            Action::Pickup { item, at } => {
                let i = self.item(item).unwrap_or(usize::MAX);
                if let Some(place) = self.state.items.get_mut(i) {
                    *place = ItemPlace::Held;
                    self.state.holding = Some(i);
                    self.state.seen_items.remove(&i);
                }
                vec![
                    holds("holding", &[&robot, item]),
                    not_holds("handempty", &[&robot]),
                    not_holds("at", &[item, &name(self, *at)]),
                ]
            }
            Action::Handover { item, human, .. } => {
                if let (Some(i), Some(h)) = (self.state.holding, self.human(human)) {
                    self.state.items[i] = ItemPlace::With(h);
                }
                self.state.holding = None;
                vec![
                    holds("has", &[human, item]),
                    not_holds("holding", &[&robot, item]),
                    holds("handempty", &[&robot]),
                ]
            }
        }
    }

    fn arrival_observations(&mut self, to: LocId) -> Vec<Observation> {
        let here = self.model.location_name(to).to_string();
        let mut out = Vec::new();
        for (h, (human, _)) in self.model.humans.iter().enumerate() {
            let there = self.state.humans[h] == to;
            let believed = self.state.believed_humans.get(&h) == Some(&to);
            if there {
                out.push(holds("at", &[human, &here]));
                self.state.believed_humans.insert(h, to);
            } else if believed {
                out.push(not_holds("at", &[human, &here]));
                self.state.believed_humans.remove(&h);
            }
        }
        out
    }

    /// Sensing: every item really in the room, facts about what was believed
    /// there and is not, and the closure fact `(lookedfor sought room)`.
    fn look(&mut self, sought: &str, room: LocId) -> Vec<Observation> {
        let here = self.model.location_name(room).to_string();
        let mut out = Vec::new();
        for (i, item) in self.model.items.iter().enumerate() {
            let there = self.state.items[i] == ItemPlace::At(room);
            if there {
                if !self.state.seen_items.contains_key(&i) {
                    out.push(Observation::NewObject {
                        name: item.name.clone(),
                        type_name: item.type_name.clone(),
                    });
                }
                out.push(holds("at", &[&item.name, &here]));
                for (predicate, value) in &item.attributes {
                    out.push(holds(predicate, &[&item.name, value]));
                }
                out.push(holds("found", &[&item.name, &here]));
                self.state.seen_items.insert(i, room);
            } else if self.state.seen_items.get(&i) == Some(&room) || item.name == sought {
                out.push(not_holds("at", &[&item.name, &here]));
                self.state.seen_items.remove(&i);
            }
        }
        out.push(holds("lookedfor", &[sought, &here]));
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

/// A command checked against the map.
#[derive(Clone, Debug, PartialEq)]
enum Action {
    Move {
        from: LocId,
        to: LocId,
    },
    LookFor {
        sought: String,
        room: LocId,
    },
    Pickup {
        item: String,
        at: LocId,
    },
    Handover {
        item: String,
        human: String,
        at: LocId,
    },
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
        let action = match self.admit(command) {
            Ok(action) => action,
            Err(reason) => {
                return self.finish(command, start, Outcome::Rejected { reason }, Vec::new());
            }
        };
        let mut seen = Vec::new();
        self.apply_events_until(start, &mut seen);
        let duration = self.duration(&action);
        let probability = self.failure_probability(&command.name);
        let chance_failure = probability > 0.0 && self.rng.next_f64() < probability;
        if let Err((failure, learned)) = self.check(&action) {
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
        if let Err((failure, learned)) = self.check(&action) {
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
        seen.extend(self.apply(&action));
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

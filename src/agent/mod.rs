//! The whole robot: the architecture loop of the paper on one clock, the
//! world's.
//!
//! ```text
//! human turn ─▶ dialogue (nl, pragmatics) ─▶ belief changes ─▶ goal manager
//!   ─▶ decisions (ask, say, submit, withdraw, learn, deadline)
//!   ─▶ open-world problem (owq) ─▶ executive: plan, act in the world,
//!      observe, update, replan ─▶ reports ─▶ transcript
//! ```
//!
//! A [`Session`] is the robot in a [`World`], knowing of it only what the
//! world told it at the start ([`RobotStart`]) and what it hears and
//! senses since: `cindy run` plays a scenario's turns through it,
//! `cindy chat` a person's ([`Session::hear_now`], [`Session::advance`]).
//! Which world (the simulator) and how a run is loaded and refereed is the
//! edge's business (`crate::play`); nothing here knows the simulator.
//!
//! In a turn the dialogue makes belief changes, the goal manager decides
//! on them, and only then does the robot answer, so it never promises a
//! goal the manager refuses ([`decide`]). Human turns arrive at scripted
//! times or right after the robot says something ([`turns`]). The
//! executive runs through an interrupting world that refuses the next
//! command once a human turn is due, so the robot hears it between two
//! actions (an action is never cut in half), then replans with whatever
//! the turn changed ([`act`]).

mod act;
mod control;
mod decide;
mod fate;
pub mod scenario;
mod situation;
pub mod transcript;
mod turns;

pub use scenario::{Expectation, HumanTurn, Scenario, Trigger, parse_scenario};
pub use transcript::{BeliefSign, Entry, EntryKind, Outcome, Transcript};

use crate::dialogue::beliefs::EngineBeliefs;
use crate::dialogue::{Dialogue, DialogueKb};
use crate::executive::{ExecConfig, GoalRecord};
use crate::goals::{Abilities, GoalManager, GoalMappings};
use crate::nl::discourse::PlaceMap;
use crate::owq::{Domain, Grounder, OpenProblem, problem_from_map};
use crate::source::{Sources, Span};
use crate::world::known::RobotStart;
use crate::world::map::KnownMap;
use crate::world::{Time, World};
use decide::Ledger;
use std::time::Duration;
use turns::TurnQueue;

/// How a run goes.
#[derive(Clone, Debug, PartialEq)]
pub struct RunConfig {
    /// Record every stage's output as trace entries.
    pub trace: bool,
    /// The executive's (and planner's) configuration.
    pub exec: ExecConfig,
    /// Conclusions below this confidence become questions.
    pub threshold: f64,
}

impl Default for RunConfig {
    fn default() -> RunConfig {
        RunConfig {
            trace: false,
            exec: ExecConfig::default(),
            threshold: 0.5,
        }
    }
}

/// Real time spent per stage of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Loading (KB, map) is measured by the caller; this is the dialogue.
    pub dialogue: Duration,
    /// The goal manager.
    pub goals: Duration,
    /// The executive (planning, acting, updating).
    pub executive: Duration,
    /// Number of planning rounds.
    pub rounds: usize,
}

/// Where the loop stands between two calls.
#[derive(Clone, Debug, Default)]
struct Progress {
    /// The problem changed since the executive last ran to its end.
    dirty: bool,
    /// The goal manager submitted something after the executive stopped:
    /// run it again.
    dirty_again: bool,
    /// The executive stops before a command that would start at or after
    /// this time (`cindy chat` lets time pass in steps).
    horizon: Option<Time>,
    /// Why the run stopped, in words.
    stop: String,
    /// The robot was told to wait: the executive is not entered until it
    /// is told to go on ([`control`]).
    paused: bool,
}

/// The knowledge base a session thinks with.
pub struct Mind<'k> {
    /// Lexicon, templates, pragmatic rules.
    pub kb: &'k DialogueKb,
    /// The belief engine with the KB's rules and facts.
    pub beliefs: EngineBeliefs,
    /// The planning domain.
    pub domain: Domain,
    /// How believed goals become planner goals (the KB's `section goals`).
    pub mappings: GoalMappings,
    /// The places the dialogue resolves descriptions in: the robot's own
    /// map ([`crate::goals::PlaceView`] over the start's [`KnownMap`], as the goal
    /// manager sees it).
    pub places: &'k dyn PlaceMap,
}

/// The whole robot in its world, on one clock: `cindy run` plays a
/// scenario's turns through it, `cindy chat` a person's.
pub struct Session<'k, W: World> {
    dialogue: Dialogue<'k, EngineBeliefs>,
    goals: GoalManager,
    problem: OpenProblem,
    grounder: Grounder,
    world: W,
    /// The building as the robot knows it: all cognition sees of the map.
    map: KnownMap,
    /// The robot's name in the planning problem.
    robot: String,
    transcript: Transcript,
    ledger: Ledger,
    turns: TurnQueue,
    sources: Sources,
    config: RunConfig,
    times: StageTimes,
    progress: Progress,
}

impl<'k, W: World> Session<'k, W> {
    /// The robot at the start of `scenario` in `world`, knowing what
    /// `start` says, with no human turns yet: add the scenario's with
    /// [`Session::script`], or speak with [`Session::hear_now`].
    pub fn new(
        scenario: &Scenario,
        mind: Mind<'k>,
        world: W,
        start: RobotStart,
        config: &RunConfig,
    ) -> Session<'k, W> {
        let problem = problem_from_map(&scenario.name, &mind.domain, &start.facts);
        let mut dialogue = Dialogue::new(mind.kb, mind.places, mind.beliefs);
        dialogue.defer_commitments = true;
        Session {
            dialogue,
            goals: GoalManager::new(mind.mappings).with_abilities(Abilities::of(&mind.domain)),
            problem,
            grounder: Grounder::new(mind.domain),
            world,
            map: start.map,
            robot: start.robot,
            transcript: Transcript {
                scenario: scenario.name.clone(),
                title: scenario.title.clone(),
                ..Transcript::default()
            },
            ledger: Ledger::default(),
            turns: TurnQueue::default(),
            sources: Sources::new(),
            config: config.clone(),
            times: StageTimes::default(),
            progress: Progress::default(),
        }
    }

    /// Adds scripted human turns (a scenario's `at` and `after` lines).
    pub fn script(&mut self, turns: &[HumanTurn]) {
        self.turns.script(turns);
    }

    /// The world's time.
    pub fn now(&self) -> Time {
        self.world.now()
    }

    /// The world the robot acts in.
    pub fn world(&self) -> &W {
        &self.world
    }

    /// The transcript so far.
    pub fn transcript(&self) -> &Transcript {
        &self.transcript
    }

    /// Real time spent per stage so far.
    pub fn times(&self) -> &StageTimes {
        &self.times
    }

    /// Whether the robot has something to do (a plan to run or make).
    pub fn busy(&self) -> bool {
        self.progress.dirty && !self.progress.paused
    }

    /// Each planner goal and its status, in goal order.
    pub fn goal_records(&self) -> impl Iterator<Item = &GoalRecord> {
        self.ledger.records.values()
    }

    /// Planner goals dropped because their human withdrew them (lines).
    pub fn withdrawn(&self) -> &[String] {
        &self.ledger.withdrawn
    }

    /// Why the run stopped, in words (empty while it goes on).
    pub fn stop(&self) -> &str {
        &self.progress.stop
    }

    /// The goals' statuses as the outcome lists them: records, then the
    /// withdrawn ones.
    pub fn goal_lines(&self) -> Vec<String> {
        self.goal_records()
            .map(ToString::to_string)
            .chain(self.ledger.withdrawn.iter().cloned())
            .collect()
    }

    /// Ends the run: the transcript gets its outcome.
    pub fn finish(&mut self, outcome: Outcome) {
        self.transcript.outcome = outcome;
    }

    /// The session's parts once a run is over.
    pub fn into_parts(self) -> Finished<W> {
        Finished {
            transcript: self.transcript,
            times: self.times,
            world: self.world,
            goals: self.ledger.records.into_values().collect(),
            withdrawn: self.ledger.withdrawn,
        }
    }

    /// A human turn now: the robot hears it between two actions (it is
    /// between actions whenever this can be called).
    pub fn hear_now(&mut self, speaker: &str, text: &str) {
        let source = self.sources.add("<chat>", text.to_string());
        let turn = HumanTurn {
            trigger: Trigger::At { at: self.now() },
            speaker: speaker.to_string(),
            text: text.to_string(),
            span: Span::new(source, 0, text.len()),
        };
        self.hear(&turn);
    }

    /// Lets time pass until `until`: the robot acts, hears scripted turns
    /// that fall due, and waits when it has nothing to do. An action under
    /// way at `until` runs to its end. Ends, since every round either acts
    /// (the executive's rounds are bounded) or moves the clock to the next
    /// turn or to `until`, in whole milliseconds.
    pub fn advance(&mut self, until: Time) {
        self.progress.horizon = Some(until);
        loop {
            if let Some(turn) = self.turns.next_due(self.now()) {
                self.hear(&turn);
                continue;
            }
            if self.progress.dirty && !self.progress.paused && self.now() < until {
                let before = (self.now(), self.transcript.entries.len());
                self.act();
                let moved = self.now() > before.0 || self.transcript.entries.len() > before.1;
                if moved {
                    continue;
                }
            }
            if self.now() >= until {
                break;
            }
            let next = self.turns.next_time().map_or(until, |t| t.min(until));
            let _ = self.world.wait_until(next);
        }
        self.progress.horizon = None;
    }

    /// Plays the scripted turns to the end, or to `limit`.
    pub fn run(&mut self, limit: Time) {
        loop {
            if self.now() > limit {
                self.progress.stop = format!("the time limit of {} s was reached", limit.seconds());
                return;
            }
            if let Some(turn) = self.turns.next_due(self.now()) {
                self.hear(&turn);
                continue;
            }
            if self.progress.dirty && !self.progress.paused {
                self.act();
                continue;
            }
            match self.turns.next_time() {
                Some(t) => {
                    let _ = self.world.wait_until(t.min(limit.after(Time(1))));
                }
                None if self.progress.paused => {
                    self.progress.stop = "waiting, as told, and nobody speaks".into();
                    return;
                }
                None => {
                    if self.progress.stop.is_empty() {
                        self.progress.stop = "nothing left to do and nobody speaks".into();
                    }
                    return;
                }
            }
        }
    }

    fn say(&mut self, text: String) {
        self.turns.robot_said(&text);
        let now = self.now().seconds();
        self.transcript.push(now, EntryKind::Robot { text });
    }

    fn say_at(&mut self, time: f64, text: String) {
        let before = self.transcript.entries.len();
        self.say(text);
        if let Some(e) = self.transcript.entries.get_mut(before) {
            e.time = time;
        }
    }

    fn trace(&mut self, stage: &str, text: String) {
        if self.config.trace {
            let now = self.now().seconds();
            self.transcript.push(
                now,
                EntryKind::Trace {
                    stage: stage.into(),
                    text,
                },
            );
        }
    }
}

/// What a finished session leaves.
pub struct Finished<W> {
    /// The transcript.
    pub transcript: Transcript,
    /// Real time per stage.
    pub times: StageTimes,
    /// The world, as the run left it.
    pub world: W,
    /// Each planner goal and its final status, in goal order.
    pub goals: Vec<GoalRecord>,
    /// Planner goals dropped because their human withdrew them (lines).
    pub withdrawn: Vec<String>,
}

//! The execution interface between an executive and a world.
//!
//! This is a contract: the simulator ([`crate::sim::Simulator`]) implements
//! [`World`], tests implement it with [`ScriptedWorld`], and the executive
//! drives either one without knowing which. Values are small and printable:
//! a [`Command`] is a ground action in the domain's vocabulary
//! (`(move cindy r1 h1)`), a [`Step`] says when it ran, how it ended
//! ([`Outcome`]) and what the robot perceived ([`Observation`]s, in PDDL
//! terms so they can update a planning problem directly).
//!
//! Rules every world follows:
//! - One command runs at a time, from [`World::now`] to its end; time never
//!   goes backwards.
//! - A command that is not an action of the domain, or has the wrong number
//!   of arguments, is `Rejected` and takes no time.
//! - A command whose conditions do not hold in the real world (at its start
//!   or at its end) `Failed`: the reason says why, and the observations
//!   carry the facts the robot learned by failing (a blocked door, an item
//!   that is not there).
//! - Sensing reports only what is really there, under the world's own names
//!   (`mk1`): matching a planner's runtime object (`medkit!1`) to a sensed
//!   object, by type and visual attributes, is the executive's job. The
//!   closure fact `(lookedfor medkit!1 r1)` names the object looked for.

pub mod known;
pub mod map;

use serde::Serialize;

/// Simulated time in milliseconds since the start of the run. Integer so that
/// runs are exactly reproducible.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct Time(pub u64);

/// A number of seconds that is no simulated time: not a number, negative,
/// or beyond [`Time::MAX`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeRangeError {
    /// The value given.
    pub seconds: f64,
}

impl std::fmt::Display for TimeRangeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} is not a simulated time: times are 0 to {} seconds, in whole milliseconds",
            self.seconds,
            Time::MAX.0 / 1000
        )
    }
}

impl Time {
    /// The latest simulated time, a billion seconds (about 31 years): far
    /// beyond any run, and exact in both `u64` milliseconds and `f64`
    /// seconds, so sums of times a run can reach never overflow or round.
    pub const MAX: Time = Time(1_000_000_000_000);

    /// The time `seconds` after the start (rounded to the millisecond;
    /// negative and non-finite values clamp to 0, values past [`Time::MAX`]
    /// to it). For times read from user input use [`Time::parse_seconds`],
    /// which refuses them instead.
    pub fn from_seconds(seconds: f64) -> Time {
        match Time::parse_seconds(seconds) {
            Ok(t) => t,
            Err(_) if seconds > 0.0 => Time::MAX,
            Err(_) => Time(0),
        }
    }

    /// The time `seconds` after the start, rounded to the millisecond; an
    /// error for NaN, infinities, negative values and values past
    /// [`Time::MAX`]. Where text becomes a time (a scenario's `at` and
    /// `limit`, `cindy chat`'s `:wait` and `--tick`) it goes through here
    /// once; everything after works in whole milliseconds.
    pub fn parse_seconds(seconds: f64) -> Result<Time, TimeRangeError> {
        let millis = (seconds * 1000.0).round();
        if seconds.is_finite() && seconds >= 0.0 && millis <= Time::MAX.0 as f64 {
            Ok(Time(millis as u64))
        } else {
            Err(TimeRangeError { seconds })
        }
    }

    /// The time `millis` milliseconds after the start.
    pub fn from_millis(millis: u64) -> Time {
        Time(millis)
    }

    /// Seconds since the start.
    pub fn seconds(self) -> f64 {
        self.0 as f64 / 1000.0
    }

    /// This time plus `d`, at most [`Time::MAX`].
    pub fn after(self, d: Time) -> Time {
        Time(self.0.saturating_add(d.0).min(Time::MAX.0.max(self.0)))
    }
}

impl std::fmt::Display for Time {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{:03}", self.0 / 1000, self.0 % 1000)
    }
}

/// A ground action to execute: `(name arg…)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct Command {
    /// The action's name in the domain.
    pub name: String,
    /// Its arguments in the domain's order.
    pub args: Vec<String>,
}

impl Command {
    /// A command from a name and arguments.
    pub fn new(name: &str, args: &[&str]) -> Command {
        Command {
            name: name.to_string(),
            args: args.iter().map(|a| a.to_string()).collect(),
        }
    }
}

impl std::fmt::Display for Command {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}", self.name)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        write!(f, ")")
    }
}

/// A ground atom in the domain's vocabulary: `(at mk1 r1)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct Atom {
    /// The predicate.
    pub predicate: String,
    /// Its arguments.
    pub args: Vec<String>,
}

impl Atom {
    /// An atom from a predicate and arguments.
    pub fn new(predicate: &str, args: &[&str]) -> Atom {
        Atom {
            predicate: predicate.to_string(),
            args: args.iter().map(|a| a.to_string()).collect(),
        }
    }
}

impl std::fmt::Display for Atom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}", self.predicate)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        write!(f, ")")
    }
}

/// Something the robot perceived.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Observation {
    /// An object the robot had not seen before, with its type (`medkit`).
    /// Its facts (location, visual attributes) follow as `Holds`.
    NewObject {
        /// The object's name in the world.
        name: String,
        /// Its type (a subtype of `item`).
        type_name: String,
    },
    /// A fact observed true (includes closure facts such as `lookedfor`).
    Holds {
        /// The fact.
        atom: Atom,
    },
    /// A fact observed false (an item is not where it was believed, a
    /// passage is blocked, a human has left).
    NotHolds {
        /// The fact.
        atom: Atom,
    },
}

impl std::fmt::Display for Observation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Observation::NewObject { name, type_name } => write!(f, "new {name} - {type_name}"),
            Observation::Holds { atom } => write!(f, "{atom}"),
            Observation::NotHolds { atom } => write!(f, "(not {atom})"),
        }
    }
}

/// Why an action failed in the world.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Failure {
    /// A condition of the action is a literal that is false in the world:
    /// `atom` does not hold (`holds` false) or holds but must not.
    Unmet {
        /// The condition's atom.
        atom: Atom,
        /// Whether it holds in the world.
        holds: bool,
    },
    /// A condition that is not a literal (a disjunction, a quantifier, a
    /// comparison) is false.
    Condition {
        /// The action.
        action: String,
    },
    /// The passage is blocked.
    Blocked {
        /// From.
        from: String,
        /// To.
        to: String,
    },
    /// The action failed by chance (a scripted failure probability).
    Chance,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Unmet { atom, holds: false } => write!(f, "{atom} does not hold"),
            Failure::Unmet { atom, holds: true } => write!(f, "{atom} holds"),
            Failure::Condition { action } => {
                write!(f, "a condition of {action} does not hold")
            }
            Failure::Blocked { from, to } => {
                write!(f, "the passage between {from} and {to} is blocked")
            }
            Failure::Chance => write!(f, "the action failed (scripted failure probability)"),
        }
    }
}

/// How a command ended.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum Outcome {
    /// It did what the domain says.
    Succeeded,
    /// The world did not allow it; no effect beyond what `Failure` says.
    Failed {
        /// Why.
        failure: Failure,
    },
    /// Not an action of the domain (or malformed); no time passed.
    Rejected {
        /// Why, in words.
        reason: String,
    },
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Succeeded => write!(f, "succeeded"),
            Outcome::Failed { failure } => write!(f, "failed: {failure}"),
            Outcome::Rejected { reason } => write!(f, "rejected: {reason}"),
        }
    }
}

/// One executed command.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Step {
    /// What was asked.
    pub command: Command,
    /// When it started.
    pub start: Time,
    /// When it ended (equal to `start` when rejected).
    pub end: Time,
    /// How it ended.
    pub outcome: Outcome,
    /// What the robot perceived while doing it, in order.
    pub observations: Vec<Observation>,
}

impl std::fmt::Display for Step {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{}..{} {} {}",
            self.start, self.end, self.command, self.outcome
        )?;
        for o in &self.observations {
            writeln!(f, "  {o}")?;
        }
        Ok(())
    }
}

/// A world an executive can act in.
pub trait World {
    /// The current simulated time.
    fn now(&self) -> Time;

    /// Runs `command` from now until it ends and reports what happened.
    fn execute(&mut self, command: &Command) -> Step;

    /// Lets time pass, the robot idle, until `time` (no-op if it is not in
    /// the future); returns what the robot perceived meanwhile.
    fn wait_until(&mut self, time: Time) -> Vec<Observation>;
}

/// One scripted answer of a [`ScriptedWorld`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScriptedStep {
    /// The command the script expects next.
    pub expect: Command,
    /// How long it takes.
    pub duration: Time,
    /// How it ends.
    pub outcome: Outcome,
    /// What the robot perceives.
    pub observations: Vec<Observation>,
}

/// A world that answers from a script, for testing executives: each command
/// must be the next one the script expects, otherwise it is rejected.
#[derive(Clone, Debug, Default)]
pub struct ScriptedWorld {
    script: std::collections::VecDeque<ScriptedStep>,
    now: Time,
}

impl ScriptedWorld {
    /// A world that will answer with `script`, in order.
    pub fn new(script: Vec<ScriptedStep>) -> ScriptedWorld {
        ScriptedWorld {
            script: script.into(),
            now: Time(0),
        }
    }

    /// How many scripted steps are left.
    pub fn remaining(&self) -> usize {
        self.script.len()
    }
}

impl World for ScriptedWorld {
    fn now(&self) -> Time {
        self.now
    }

    fn execute(&mut self, command: &Command) -> Step {
        let start = self.now;
        let reject = |reason: String| Step {
            command: command.clone(),
            start,
            end: start,
            outcome: Outcome::Rejected { reason },
            observations: Vec::new(),
        };
        match self.script.front() {
            None => reject("the script has no more steps".into()),
            Some(next) if next.expect != *command => {
                reject(format!("the script expected {}", next.expect))
            }
            Some(_) => {
                let Some(next) = self.script.pop_front() else {
                    return reject("the script has no more steps".into());
                };
                self.now = start.after(next.duration);
                Step {
                    command: next.expect,
                    start,
                    end: self.now,
                    outcome: next.outcome,
                    observations: next.observations,
                }
            }
        }
    }

    fn wait_until(&mut self, time: Time) -> Vec<Observation> {
        self.now = self.now.max(time);
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripted_world_answers_in_order_and_rejects_surprises() {
        let mv = Command::new("move", &["cindy", "r1", "h1"]);
        let mut world = ScriptedWorld::new(vec![ScriptedStep {
            expect: mv.clone(),
            duration: Time::from_seconds(4.0),
            outcome: Outcome::Succeeded,
            observations: vec![Observation::Holds {
                atom: Atom::new("at", &["cmdrZ", "h1"]),
            }],
        }]);
        let other = world.execute(&Command::new("lookfor", &["cindy", "mk", "r1"]));
        assert!(matches!(other.outcome, Outcome::Rejected { .. }));
        assert_eq!(world.now(), Time(0));
        let step = world.execute(&mv);
        assert_eq!(
            step.to_string(),
            "0.000..4.000 (move cindy r1 h1) succeeded\n  (at cmdrZ h1)\n"
        );
        assert_eq!(world.remaining(), 0);
        world.wait_until(Time(1000));
        assert_eq!(world.now(), Time(4000));
    }
}

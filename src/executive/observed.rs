//! A world scripted by an observation file (`cindy execute --observations`;
//! the format is documented in `docs/execute.md`).
//!
//! Every command succeeds and takes its planned duration unless a rule
//! says otherwise. A rule `on (lookfor cindy * room1)` matches a command
//! (`*` matches any one argument) the first time it is dispatched and
//! makes the world answer with the rule's observations, or fail. A rule
//! `at 30` delivers its observations once the clock passes 30 seconds.

use super::updates::{ProblemUpdate, TimedUpdate};
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use crate::world::{Atom, Command, Failure, Observation, Outcome, Step, Time, World};

/// Code: a malformed line in an observation file.
pub const E_OBSERVATION_SYNTAX: &str = "E0861";

/// Code: an observation file that is not UTF-8 text.
pub const E_NOT_UTF8: &str = "E0862";

/// When a rule fires.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    /// The first dispatch of a matching command.
    On(Vec<String>),
    /// The first moment the clock reaches this many seconds.
    At(f64),
}

/// One rule of an observation file.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// When.
    pub trigger: Trigger,
    /// Whether the command fails.
    pub fail: bool,
    /// What the robot perceives.
    pub observations: Vec<Observation>,
    fired: bool,
}

/// Parses an observation file's world rules (instruction lines are
/// parsed and checked, but only [`parse_script`] returns them).
pub fn parse_observations(text: &str, source: SourceId) -> (Vec<Rule>, Vec<Diagnostic>) {
    let (rules, _, diags) = parse_script(text, source);
    (rules, diags)
}

/// Parses an observation file: the world's rules, and the instructions
/// (`goal`, `drop`, `deadline`, `reward` lines under an `at T` rule) that
/// reach the executive as timed problem updates.
pub fn parse_script(
    text: &str,
    source: SourceId,
) -> (Vec<Rule>, Vec<TimedUpdate>, Vec<Diagnostic>) {
    let mut rules: Vec<Rule> = Vec::new();
    let mut updates = Vec::new();
    let mut diags = Vec::new();
    let mut offset = 0;
    for (n, raw) in text.split_inclusive('\n').enumerate() {
        let start = offset;
        offset += raw.len();
        let line = raw.split(';').next().unwrap_or("").trim_end();
        let trimmed = line.trim_start();
        if trimmed.is_empty() {
            continue;
        }
        let col = line.len() - trimmed.len();
        let span = Span::new(source, start + col, start + line.len());
        let err = |what: &str, help: &str| {
            Diagnostic::error(E_OBSERVATION_SYNTAX, format!("line {}: {what}", n + 1))
                .with_primary(span, what.to_string())
                .with_help(help.to_string())
        };
        let words: Vec<&str> = trimmed.split_whitespace().collect();
        match words[0] {
            "on" => {
                match parse_atom_words(&trimmed[2..]) {
                    Some((atom, rest)) => {
                        let fail = match rest.trim() {
                            "" => false,
                            "fail" => true,
                            _ => {
                                diags.push(err("expected `fail` or the end of the line after the command", "write `on (lookfor cindy * room1)` or `on (move cindy a b) fail`"));
                                continue;
                            }
                        };
                        let mut pattern = vec![atom.predicate];
                        pattern.extend(atom.args);
                        rules.push(Rule {
                            trigger: Trigger::On(pattern),
                            fail,
                            observations: Vec::new(),
                            fired: false,
                        });
                    }
                    None => diags.push(err(
                        "expected a command pattern in parentheses",
                        "write `on (lookfor cindy * room1)`",
                    )),
                }
            }
            "at" => match words
                .get(1)
                .and_then(|w| w.parse::<f64>().ok())
                // A time the simulated clock can reach (0 to 1e9 s).
                .filter(|t| Time::parse_seconds(*t).is_ok())
            {
                Some(t) if words.len() == 2 => rules.push(Rule {
                    trigger: Trigger::At(t),
                    fail: false,
                    observations: Vec::new(),
                    fired: false,
                }),
                _ => diags.push(err("expected a time in seconds", "write `at 30`")),
            },
            kind @ ("new" | "holds" | "not") => {
                let Some(rule) = rules.last_mut() else {
                    diags.push(err(
                        "an observation before any `on` or `at` rule",
                        "start a rule with `on (…)` or `at T`",
                    ));
                    continue;
                };
                let rest = trimmed[kind.len()..].trim();
                let obs = match kind {
                    "new" => match words.as_slice() {
                        [_, name, type_name] => Some(Observation::NewObject {
                            name: name.to_string(),
                            type_name: type_name.to_string(),
                        }),
                        _ => None,
                    },
                    _ => parse_atom_words(rest)
                        .filter(|(_, r)| r.trim().is_empty())
                        .map(|(atom, _)| {
                            if kind == "holds" {
                                Observation::Holds { atom }
                            } else {
                                Observation::NotHolds { atom }
                            }
                        }),
                };
                match obs {
                    Some(o) => rule.observations.push(o),
                    None => diags.push(err(
                        "malformed observation",
                        "write `new mk1 medkit`, `holds (at mk1 room1)` or `not (at cmdrZ room2)`",
                    )),
                }
            }
            kind @ ("goal" | "drop" | "deadline" | "reward") => {
                let at = match rules.last().map(|r| &r.trigger) {
                    Some(Trigger::At(t)) => *t,
                    _ => {
                        diags.push(err(
                            "an instruction outside an `at T` rule",
                            "instructions arrive at a time: put them under `at T`",
                        ));
                        continue;
                    }
                };
                match parse_instruction(kind, trimmed[kind.len()..].trim()) {
                    Ok(update) => updates.push(TimedUpdate {
                        at: Time::from_seconds(at),
                        update,
                    }),
                    Err(help) => diags.push(err("malformed instruction", help)),
                }
            }
            _ => diags.push(err(
                "expected `on`, `at`, `new`, `holds`, `not`, `goal`, `drop`, `deadline` or `reward`",
                "see docs/execute.md",
            )),
        }
    }
    (rules, updates, diags)
}

/// `goal (a …) [R] [by D]`, `drop (a …)`, `deadline (a …) D|none`,
/// `reward (a …) R|hard`; the error is the hint.
fn parse_instruction(kind: &str, rest: &str) -> Result<ProblemUpdate, &'static str> {
    let hint = match kind {
        "goal" => "write `goal (has commander mk1) [50] by 120` (no reward: a hard goal)",
        "drop" => "write `drop (has commander mk1)`",
        "deadline" => "write `deadline (has commander mk1) 90` or `deadline (…) none`",
        _ => "write `reward (has commander mk1) 20` or `reward (…) hard`",
    };
    let (atom, tail) = parse_atom_words(rest).ok_or(hint)?;
    let words: Vec<&str> = tail.split_whitespace().collect();
    let number = |w: &str| {
        w.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or(hint)
    };
    match (kind, words.as_slice()) {
        ("drop", []) => Ok(ProblemUpdate::DropGoal(atom)),
        ("deadline", ["none"]) => Ok(ProblemUpdate::SetDeadline(atom, None)),
        ("deadline", [d]) => Ok(ProblemUpdate::SetDeadline(atom, Some(number(d)?))),
        ("reward", ["hard"]) => Ok(ProblemUpdate::SetReward(atom, None)),
        ("reward", [r]) => Ok(ProblemUpdate::SetReward(atom, Some(number(r)?))),
        ("goal", rest) => {
            let mut reward = None;
            let mut deadline = None;
            let mut i = 0;
            while i < rest.len() {
                match rest[i] {
                    w if w.starts_with('[') && w.ends_with(']') => {
                        reward = Some(number(&w[1..w.len() - 1])?);
                    }
                    "by" if i + 1 < rest.len() => {
                        deadline = Some(number(rest[i + 1])?);
                        i += 1;
                    }
                    _ => return Err(hint),
                }
                i += 1;
            }
            Ok(ProblemUpdate::AddGoal {
                atom,
                reward,
                deadline,
            })
        }
        _ => Err(hint),
    }
}

/// `(p a b) rest` → the atom and the rest.
fn parse_atom_words(text: &str) -> Option<(Atom, &str)> {
    let t = text.trim_start();
    let inner_end = t.find(')')?;
    let inner = t.strip_prefix('(')?.get(..inner_end - 1)?;
    let mut words = inner.split_whitespace();
    let predicate = words.next()?.to_string();
    let args = words.map(str::to_string).collect();
    Some((Atom { predicate, args }, &t[inner_end + 1..]))
}

/// The world an observation file describes.
pub struct ObservedWorld {
    rules: Vec<Rule>,
    now: Time,
    duration: Box<dyn Fn(&Command) -> f64>,
}

impl ObservedWorld {
    /// A world with `rules`; commands take `duration(command)` seconds.
    pub fn new(rules: Vec<Rule>, duration: Box<dyn Fn(&Command) -> f64>) -> ObservedWorld {
        ObservedWorld {
            rules,
            now: Time(0),
            duration,
        }
    }

    fn due(&mut self, until: Time) -> Vec<Observation> {
        let mut out = Vec::new();
        for r in &mut self.rules {
            if let Trigger::At(t) = r.trigger
                && !r.fired
                && Time::from_seconds(t) <= until
            {
                r.fired = true;
                out.extend(r.observations.iter().cloned());
            }
        }
        out
    }
}

fn matches(pattern: &[String], command: &Command) -> bool {
    pattern.len() == command.args.len() + 1
        && pattern[0] == command.name
        && pattern[1..]
            .iter()
            .zip(&command.args)
            .all(|(p, a)| p == "*" || p == a)
}

impl World for ObservedWorld {
    fn now(&self) -> Time {
        self.now
    }

    fn execute(&mut self, command: &Command) -> Step {
        let start = self.now;
        let end = start.after(Time::from_seconds((self.duration)(command)));
        let mut outcome = Outcome::Succeeded;
        let mut observations = Vec::new();
        if let Some(r) = self
            .rules
            .iter_mut()
            .find(|r| !r.fired && matches!(&r.trigger, Trigger::On(p) if matches(p, command)))
        {
            r.fired = true;
            if r.fail {
                outcome = Outcome::Failed {
                    failure: Failure::Chance,
                };
            }
            observations.extend(r.observations.iter().cloned());
        }
        self.now = end;
        observations.extend(self.due(end));
        Step {
            command: command.clone(),
            start,
            end,
            outcome,
            observations,
        }
    }

    fn wait_until(&mut self, time: Time) -> Vec<Observation> {
        self.now = self.now.max(time);
        self.due(self.now)
    }
}

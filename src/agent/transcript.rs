//! The transcript of a run: what was said, planned and done, on the
//! simulated clock, and how it ended. `Display` is the human-readable
//! form `cindy run` prints (stable: tests snapshot it); serde gives the
//! JSON of `--format json`.

use serde::Serialize;
use std::fmt;

/// One line of the transcript.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Entry {
    /// Simulated time in seconds.
    pub time: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EntryKind,
}

/// What happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EntryKind {
    /// A human spoke.
    Human {
        /// Who.
        speaker: String,
        /// What.
        text: String,
    },
    /// The robot spoke.
    Robot {
        /// What.
        text: String,
    },
    /// The goal manager decided something (submit, withdraw, learn).
    Goal {
        /// The decision.
        text: String,
    },
    /// The planner made a plan.
    Plan {
        /// Why it planned.
        reason: String,
        /// The steps to execute (IPC lines).
        steps: Vec<String>,
        /// Soft goals it skips.
        skipped: Vec<String>,
        /// When the steps' times start, if later than the entry's time
        /// (planned while an action ran: from that action's end).
        #[serde(skip_serializing_if = "Option::is_none")]
        from: Option<f64>,
    },
    /// An action ran in the world.
    Action {
        /// The command.
        command: String,
        /// How it ended.
        outcome: String,
        /// What the robot perceived.
        observations: Vec<String>,
    },
    /// A belief the dialogue added, removed or re-weighed (only with
    /// `--trace`; printed as a `[belief]` trace line).
    Belief {
        /// How it changed.
        change: BeliefSign,
        /// The fact.
        fact: String,
        /// Its confidence as the engine prints it (`[0.7]`).
        confidence: String,
    },
    /// A trace line of a stage (only with `--trace`).
    Trace {
        /// The stage.
        stage: String,
        /// The line.
        text: String,
    },
}

/// How a belief changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BeliefSign {
    /// Newly supported.
    Added,
    /// Lost all support.
    Removed,
    /// Its confidence changed.
    Changed,
}

impl BeliefSign {
    /// `+`, `-` or `~`, as trace lines print it.
    pub fn sign(self) -> char {
        match self {
            BeliefSign::Added => '+',
            BeliefSign::Removed => '-',
            BeliefSign::Changed => '~',
        }
    }
}

/// The final state of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Outcome {
    /// Each planner goal with its final status.
    pub goals: Vec<String>,
    /// Who holds what at the end (`cmdrZ has mk1`, `cindy holds mk1`).
    pub holdings: Vec<String>,
    /// Where the robot ended.
    pub robot_at: String,
    /// Simulated time at the end, seconds.
    pub end: f64,
    /// Why the run ended.
    pub stop: String,
    /// Expectations of the scenario that failed.
    pub failed_expectations: Vec<String>,
    /// Submitted goals that ended neither reached nor said to have failed
    /// ([`super::Session::unreported`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unreported: Vec<String>,
}

/// A whole run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Transcript {
    /// The scenario's name.
    pub scenario: String,
    /// Its title.
    pub title: String,
    /// Entries in order.
    pub entries: Vec<Entry>,
    /// How it ended.
    pub outcome: Outcome,
}

impl Transcript {
    /// Adds an entry.
    pub fn push(&mut self, time: f64, kind: EntryKind) {
        self.entries.push(Entry { time, kind });
    }

    /// Everything the robot said, in order.
    pub fn robot_lines(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().filter_map(|e| match &e.kind {
            EntryKind::Robot { text } => Some(text.as_str()),
            _ => None,
        })
    }

    /// The transcript without trace lines.
    pub fn without_trace(&self) -> Transcript {
        let mut t = self.clone();
        t.entries
            .retain(|e| !matches!(e.kind, EntryKind::Trace { .. } | EntryKind::Belief { .. }));
        t
    }
}

/// `  12.0 s` — right-aligned so columns line up.
fn stamp(seconds: f64) -> String {
    format!("{seconds:7.1} s")
}

fn speaker_name(id: &str) -> String {
    match id.strip_prefix("cmdr") {
        Some(rest) if !rest.is_empty() => format!("Commander {rest}"),
        _ => id.to_string(),
    }
}

impl fmt::Display for Entry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = stamp(self.time);
        match &self.kind {
            EntryKind::Human { speaker, text } => {
                writeln!(f, "{t}  {}: {text}", speaker_name(speaker))
            }
            EntryKind::Robot { text } => writeln!(f, "{t}  Cindy: {text}"),
            EntryKind::Goal { text } => writeln!(f, "{t}    [goals] {text}"),
            EntryKind::Plan {
                reason,
                steps,
                skipped,
                ..
            } => {
                if steps.is_empty() && skipped.is_empty() {
                    return writeln!(f, "{t}    [plan] {reason}: nothing left to do");
                }
                writeln!(f, "{t}    [plan] {reason}: {} step(s)", steps.len())?;
                for s in steps {
                    writeln!(f, "               {s}")?;
                }
                for s in skipped {
                    writeln!(f, "               skips {s}")?;
                }
                Ok(())
            }
            EntryKind::Action {
                command,
                outcome,
                observations,
            } => {
                writeln!(f, "{t}    [act] {command} {outcome}")?;
                for o in observations {
                    writeln!(f, "               sees {o}")?;
                }
                Ok(())
            }
            EntryKind::Belief {
                change,
                fact,
                confidence,
            } => writeln!(f, "{t}      [belief] {} {fact} {confidence}", change.sign()),
            EntryKind::Trace { stage, text } => writeln!(f, "{t}      [{stage}] {text}"),
        }
    }
}

impl fmt::Display for Transcript {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "scenario {}: {}", self.scenario, self.title)?;
        writeln!(f)?;
        for e in &self.entries {
            write!(f, "{e}")?;
        }
        writeln!(f)?;
        write!(f, "{}", self.outcome)
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "outcome after {:.1} s of simulated time ({}):",
            self.end, self.stop
        )?;
        writeln!(f, "  robot at {}", self.robot_at)?;
        if self.holdings.is_empty() {
            writeln!(f, "  nobody holds anything")?;
        }
        for h in &self.holdings {
            writeln!(f, "  {h}")?;
        }
        for g in &self.goals {
            writeln!(f, "  goal {g}")?;
        }
        for g in &self.unreported {
            writeln!(f, "  UNREPORTED: {g} ended without a word")?;
        }
        for e in &self.failed_expectations {
            writeln!(f, "  EXPECTATION FAILED: {e}")?;
        }
        Ok(())
    }
}

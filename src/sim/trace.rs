//! The event trace of a run: one JSON object per line (serde), and a stable
//! text form for snapshots.

use crate::world::{Observation, Outcome, Time};
use serde::Serialize;

/// One event of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TraceEvent {
    /// Seconds since the start.
    pub time: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// What happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum EventKind {
    /// An action started.
    Start {
        /// The ground action.
        command: String,
        /// Its duration in seconds, as the world will run it.
        duration: f64,
    },
    /// An action ended (or was rejected).
    End {
        /// The ground action.
        command: String,
        /// How it ended.
        outcome: Outcome,
    },
    /// The robot perceived something.
    Observe {
        /// What.
        observation: Observation,
    },
    /// A scripted fault changed the hidden world.
    Fault {
        /// What changed, in words.
        description: String,
    },
}

impl TraceEvent {
    /// An event at `time`.
    pub fn at(time: Time, kind: EventKind) -> TraceEvent {
        TraceEvent {
            time: time.seconds(),
            kind,
        }
    }

    /// The event as one line of JSON.
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}

impl std::fmt::Display for TraceEvent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:>9.3} ", self.time)?;
        match &self.kind {
            EventKind::Start { command, duration } => write!(f, "start {command} [{duration:.3}]"),
            EventKind::End { command, outcome } => write!(f, "end   {command} {outcome}"),
            EventKind::Observe { observation } => write!(f, "  see {observation}"),
            EventKind::Fault { description } => write!(f, "fault {description}"),
        }
    }
}

/// Prints a trace as text, one event per line.
pub fn to_text(events: &[TraceEvent]) -> String {
    events.iter().map(|e| format!("{e}\n")).collect()
}

/// Prints a trace as JSON lines.
pub fn to_json_lines(events: &[TraceEvent]) -> String {
    events.iter().map(|e| e.to_json_line() + "\n").collect()
}

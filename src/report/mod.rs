//! A run a person can look at: one self-contained HTML page (inline SVG,
//! CSS and a small script; nothing fetched) of a scenario run, an
//! executive run or a temporal plan.
//!
//! The page is a view of one serde value, [`Report`], built here from data
//! the program already has (the transcript, the simulator's history, the
//! executive's events, a plan) and embedded in the page as JSON; the
//! script in `page.js` draws the map, the time slider, the chat, the Gantt
//! chart and the goal outcomes from it. Nothing here formats HTML beyond
//! filling the template (`page`).
//!
//! What the robot knew (beliefs, sensing, problem updates, goal decisions)
//! and the simulator's hidden truth (where the items really are, faults)
//! are separate parts of the value, and the page keeps them apart: the
//! truth is a layer switched off by default.

mod build;
mod map;
mod page;

pub use build::{from_execution, from_plan, from_run};
pub use map::{Cell, DoorView, HallwayEndView, ItemTrack, LocationView, MapView, Track};
pub use page::{DATA_ID, data_of, html};

use crate::agent::BeliefSign;
use serde::Serialize;

/// Which command the report is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReportKind {
    /// `cindy run`: a scenario with dialogue and a map.
    Run,
    /// `cindy execute`: the executive against an observation file.
    Execute,
    /// `cindy plan`: one temporal plan.
    Plan,
}

/// Everything the page shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Which command.
    pub kind: ReportKind,
    /// The heading (scenario name and title, or the problem's files).
    pub title: String,
    /// The last moment of the time line, seconds.
    pub end: f64,
    /// The map with the robot's and humans' paths and the hidden items
    /// (`cindy run` only).
    pub map: Option<MapView>,
    /// What was said, in order.
    pub chat: Vec<ChatLine>,
    /// The actions the robot ran, in order.
    pub actions: Vec<ActionBar>,
    /// Each planning round (a single one for `cindy plan`).
    pub plans: Vec<PlanRound>,
    /// What the robot came to know, in order.
    pub knowledge: Vec<KnowledgeEvent>,
    /// Changes of the hidden world (the simulator's scripted faults).
    pub faults: Vec<Marker>,
    /// Each goal's outcome.
    pub goals: Vec<GoalView>,
    /// Why the run ended (or how the planner stopped).
    pub stop: String,
    /// The plan's makespan (`cindy plan` only).
    pub makespan: Option<f64>,
    /// Most actions running at one moment in [`Report::plans`]' plans.
    pub concurrency: usize,
}

/// One line of the dialogue.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChatLine {
    /// Seconds.
    pub time: f64,
    /// Who spoke (the robot's name for its own lines).
    pub speaker: String,
    /// Whether the robot said it.
    pub robot: bool,
    /// What was said.
    pub text: String,
}

/// An executed action.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActionBar {
    /// When it started, seconds.
    pub start: f64,
    /// When it ended.
    pub end: f64,
    /// The command (`(move cindy room1 hall)`).
    pub command: String,
    /// How it ended, in words.
    pub outcome: String,
    /// Whether it succeeded.
    pub ok: bool,
    /// What the robot perceived at its end.
    pub observations: Vec<String>,
}

/// A planning round and the steps it meant to run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanRound {
    /// When it was made.
    pub time: f64,
    /// Round number from 1.
    pub round: usize,
    /// Why it was made.
    pub reason: String,
    /// Its steps on the run's clock.
    pub steps: Vec<PlanBar>,
    /// Soft goals it skips, with the planner's reason.
    pub skipped: Vec<String>,
}

/// One planned step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanBar {
    /// Start, seconds on the run's clock.
    pub start: f64,
    /// Duration.
    pub duration: f64,
    /// The action (`move cindy room1 hall`).
    pub action: String,
    /// The row it is drawn in: steps that overlap in time get different
    /// lanes, so concurrency is visible.
    pub lane: usize,
}

/// Where a piece of the robot's knowledge came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum KnowledgeSource {
    /// A belief of the dialogue's belief engine.
    Belief,
    /// A fact an action's sensing returned.
    Sensed,
    /// A change of the planning problem (runtime objects closed, facts
    /// learned, goals changed).
    Update,
    /// A decision of the goal manager.
    Goal,
}

/// One change of what the robot knew.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KnowledgeEvent {
    /// Seconds.
    pub time: f64,
    /// Where it came from.
    pub source: KnowledgeSource,
    /// For beliefs: added, removed or re-weighed.
    pub change: Option<BeliefSign>,
    /// The fact or change.
    pub text: String,
    /// For beliefs: the confidence as the engine prints it.
    pub confidence: Option<String>,
}

/// A moment with a label (a fault).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Marker {
    /// Seconds.
    pub time: f64,
    /// What happened.
    pub text: String,
}

/// A goal's final status, in a few words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StatusKind {
    /// It holds.
    Achieved,
    /// A plan still pursued it when the run ended.
    Pursuing,
    /// The planner chose not to pursue it.
    Skipped,
    /// It can no longer be reached.
    Failed,
    /// An instruction dropped it.
    Dropped,
    /// Replaced by goals on a sensed object.
    Replaced,
    /// The human withdrew it.
    Withdrawn,
}

/// A goal and how it ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GoalView {
    /// The goal (PDDL).
    pub goal: String,
    /// Its reward (`None`: hard).
    pub reward: Option<f64>,
    /// How it ended.
    pub status: StatusKind,
    /// When it was achieved or dropped.
    pub at: Option<f64>,
    /// Why it was skipped, failed or replaced.
    pub reason: Option<String>,
}

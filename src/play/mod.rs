//! A scenario played in the simulator: the one place where a simulated
//! world is wired into the robot's loop.
//!
//! Cognition ([`crate::agent::Session`], the goal manager, owq) knows the
//! world only through [`crate::world::World`] and what the world told the
//! robot at the start ([`RobotStart`]). This module is the edge that has
//! the simulator's whole truth: it loads the scenario ([`prepare`]), builds
//! the robot's start from what the map lets it know (`sim::export`), runs
//! the session in a [`Simulator`], and referees the outcome against the
//! hidden state (who really holds what).

mod prepare;

pub use prepare::{Prepared, prepare};

use crate::agent::{
    Expectation, Mind, Outcome, RunConfig, Scenario, Session, StageTimes, Transcript,
};
use crate::executive::GoalRecord;
use crate::goals::PlaceView;
use crate::sim::engine::ItemPlace;
use crate::sim::export::{Knowledge, export, known_map};
use crate::sim::{MapModel, SimConfig, Simulator};
use crate::world::World;
use crate::world::known::RobotStart;

/// What the robot knows of `model` when a run starts: the map's own
/// `unknown` lines say what it does not.
pub fn robot_start(model: &MapModel) -> RobotStart {
    let knowledge = Knowledge::of_map(model);
    RobotStart {
        robot: model.robot.clone(),
        map: known_map(model, &knowledge),
        facts: export(model, &knowledge),
    }
}

/// The simulator of a scenario's world (its map, faults and seed), acting
/// by the planning domain's actions.
pub fn simulator(scenario: &Scenario, model: &MapModel, domain: &crate::pddl::Task) -> Simulator {
    Simulator::new(
        model.clone(),
        domain,
        SimConfig {
            seed: scenario.seed,
        },
    )
}

/// Runs a prepared scenario; returns the transcript and the real time per
/// stage.
pub fn run(prepared: Prepared, config: &RunConfig) -> (Transcript, StageTimes) {
    let played = play(prepared, config);
    (played.transcript, played.times)
}

/// A finished run with what a view of it needs beyond the transcript: the
/// map, the simulator's hidden history, and each goal's typed record.
pub struct Played {
    /// The transcript.
    pub transcript: Transcript,
    /// Real time per stage.
    pub times: StageTimes,
    /// The map with the scenario's faults.
    pub model: MapModel,
    /// The simulator's events (actions, observations, faults).
    pub trace: Vec<crate::sim::trace::TraceEvent>,
    /// The simulator's hidden state at every change.
    pub history: Vec<crate::sim::engine::State>,
    /// Each planner goal and its final status, in goal order.
    pub goals: Vec<GoalRecord>,
    /// Planner goals dropped because their human withdrew them (lines).
    pub withdrawn: Vec<String>,
}

/// A session in the simulator of `prepared`'s world, with the robot
/// knowing what the map lets it know (its own copy of the beliefs); the
/// dialogue resolves places in `view`, which the caller makes over
/// [`robot_start`]'s map.
pub fn session<'k>(
    prepared: &'k Prepared,
    view: &'k PlaceView<'k>,
    config: &RunConfig,
) -> Session<'k, Simulator> {
    let mind = Mind {
        kb: &prepared.kb,
        beliefs: prepared.beliefs.clone(),
        domain: prepared.domain.clone(),
        mappings: prepared.mappings.clone(),
        places: view,
    };
    Session::new(
        &prepared.scenario,
        mind,
        simulator(&prepared.scenario, &prepared.model, prepared.domain.task()),
        robot_start(&prepared.model),
        config,
    )
}

/// The domain's types as the dialogue's [`PlaceView`] reads them (type →
/// parent).
pub fn domain_types(domain: &crate::owq::Domain) -> std::collections::BTreeMap<String, String> {
    domain.types.iter().cloned().collect()
}

/// Runs a prepared scenario like [`run`] and keeps the world's history.
pub fn play(prepared: Prepared, config: &RunConfig) -> Played {
    let Prepared {
        scenario,
        model,
        kb,
        beliefs,
        domain,
        mappings,
    } = prepared;
    let start = robot_start(&model);
    let known = start.map.clone();
    let words = mappings.places.clone();
    let types = domain_types(&domain);
    let view = PlaceView {
        map: &known,
        here: None,
        words: &words,
        types: &types,
    };
    let world = simulator(&scenario, &model, domain.task());
    let mind = Mind {
        kb: &kb,
        beliefs,
        domain,
        mappings,
        places: &view,
    };
    let mut session = Session::new(&scenario, mind, world, start, config);
    session.script(&scenario.turns);
    session.run(scenario.limit);
    let outcome = outcome(&session, &scenario.expect);
    session.finish(outcome);
    let finished = session.into_parts();
    Played {
        transcript: finished.transcript,
        times: finished.times,
        trace: finished.world.trace().to_vec(),
        history: finished.world.history().to_vec(),
        model,
        goals: finished.goals,
        withdrawn: finished.withdrawn,
    }
}

/// The world as it stands, refereed by the simulator's truth: where the
/// robot is, who has what, each planner goal's status, and which of
/// `expect` fail.
pub fn outcome(session: &Session<'_, Simulator>, expect: &[Expectation]) -> Outcome {
    let sim = session.world();
    let state = sim.state();
    let model = sim.model();
    let mut holdings = Vec::new();
    for (k, place) in state.items.iter().enumerate() {
        let name = &model.items[k].name;
        match place {
            ItemPlace::With(h) => holdings.push(format!("{} has {name}", model.humans[*h].0)),
            ItemPlace::Held => holdings.push(format!("{} holds {name}", model.robot)),
            ItemPlace::At(_) | ItemPlace::Gone => {}
        }
    }
    let said: Vec<&str> = session.transcript().robot_lines().collect();
    let contains = |text: &str, needle: &str| text.to_lowercase().contains(&needle.to_lowercase());
    let mut failed = Vec::new();
    for e in expect {
        let ok = match e {
            Expectation::Has { human, item } => holdings.contains(&format!("{human} has {item}")),
            Expectation::NobodyHas { item } => !holdings
                .iter()
                .any(|h| h.ends_with(&format!(" has {item}"))),
            Expectation::Said { text } => said.iter().any(|s| contains(s, text)),
            Expectation::NotSaid { text } => !said.iter().any(|s| contains(s, text)),
        };
        if !ok {
            failed.push(e.to_string());
        }
    }
    Outcome {
        goals: session.goal_lines(),
        holdings,
        robot_at: model.location_name(state.robot_at).to_string(),
        end: sim.now().seconds(),
        stop: session.stop().to_string(),
        failed_expectations: failed,
        unreported: session.unreported(),
    }
}

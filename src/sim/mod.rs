//! The grid-world simulator: map, topology, hidden truth, robot, faults,
//! traces and rendering.
//!
//! The pipeline is `map` (text → [`map::MapFile`]) → `topology` (grid →
//! locations, doors, distances) → `model` (checked names, hidden truth,
//! faults) → [`Simulator`] (a [`crate::world::World`] on a discrete-event
//! clock) → `trace` and `render`. `export` turns a model into PDDL facts, and
//! `describe` resolves the dialogue's descriptions of places.

pub mod describe;
pub mod engine;
pub mod export;
pub mod map;
pub mod model;
pub mod render;
pub mod rng;
pub mod run;
pub mod topology;
pub mod trace;

pub use engine::{SimConfig, Simulator};
pub use model::{MapModel, load_map};

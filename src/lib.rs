//! cindy: a toolchain for robots that take instructions from human teammates
//! in open worlds.
//!
//! The crate reproduces the DIARC architecture with the Sapa Replan planner
//! (Talamadupula, Briggs, Scheutz, Kambhampati): an utterance becomes surface
//! semantics, pragmatic rules turn it into beliefs, belief rules into goals,
//! goals into open-world temporal plans, and plans run in a grid-world
//! simulator whose observations flow back. See `ARCHITECTURE.md` for the map.
//!
//! Every stage is a module; stages exchange small typed values and never
//! reach into each other's internals. Only [`cli`] touches files and the
//! terminal.

#![warn(missing_docs)]

pub mod agent;
pub mod cli;
pub mod codes;
pub mod diag;
pub mod dialogue;
pub mod executive;
pub mod goals;
pub mod ground;
pub mod lint;
pub mod logic;
pub mod lsp;
pub mod nl;
pub mod owq;
pub mod pddl;
pub mod planner;
pub mod play;
pub mod report;
pub mod sim;
pub mod source;
pub mod syntax;
mod threads;
pub mod world;

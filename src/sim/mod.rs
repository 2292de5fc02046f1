//! The grid-world simulator: map, topology, hidden truth, robot, faults,
//! traces and rendering.
//!
//! The pipeline is `map` (text → [`map::MapFile`]) → `topology` (grid →
//! locations, doors, distances) → `model` (checked names, hidden truth,
//! faults) → `domain_check` (the map against a PDDL domain) → `truth` (the
//! world as ground facts of the domain) → [`Simulator`] (a
//! [`crate::world::World`] on a discrete-event clock, running the domain's
//! action schemas through `act`) → `trace` and `render`. `export` turns a model into PDDL facts, and
//! `describe` resolves the dialogue's descriptions of places.
//!
//! ```
//! use cindy::sim::{SimConfig, Simulator, load_map};
//! use cindy::source::SourceId;
//! use cindy::world::{Command, Outcome, World};
//! let text = "grid\n#####\n#aa##\n##w##\n#...#\n#####\nend\n\
//!             hallway h1 '.'\nroom r1 'a'\ndoor 'w' white\nrobot cindy in h1\n\
//!             fact handempty cindy\nitem mk1 medkit in r1 color white\n";
//! let (model, diagnostics) = load_map(text, SourceId(0));
//! assert!(diagnostics.is_empty());
//! let pddl = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/usar/domain.pddl");
//! let text = std::fs::read_to_string(pddl).unwrap();
//! let domain = cindy::pddl::load_domain(&text, SourceId(1)).0.unwrap();
//! let mut world = Simulator::new(model.unwrap(), &domain, SimConfig { seed: 1 });
//! let step = world.execute(&Command::new("move", &["cindy", "h1", "r1"]));
//! assert_eq!(step.outcome, Outcome::Succeeded);
//! let seen = world.execute(&Command::new("lookfor", &["cindy", "medkit!1", "r1"]));
//! assert_eq!(seen.observations.last().unwrap().to_string(), "(lookedfor medkit!1 r1)");
//! ```

pub mod act;
pub mod describe;
pub mod domain_check;
pub mod engine;
pub mod export;
pub mod map;
pub mod model;
pub mod render;
pub mod rng;
pub mod run;
pub mod topology;
pub mod trace;
pub mod truth;

pub use engine::{SimConfig, Simulator};
pub use model::{MapModel, load_map};

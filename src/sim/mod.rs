//! The grid-world simulator: map, topology, hidden truth, robot, faults,
//! traces and rendering.

//! Grounding a typed planning task by relaxed reachability.

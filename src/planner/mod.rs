//! The grounded temporal planner: search, heuristics, partial satisfaction,
//! open-world goals, replanning and plan validation.

//! Search limits and the reasons a search stops.

use std::time::Duration;

/// What the planner may spend. Every limit is optional; the CLI sets time
/// and memory from `--timeout` and `--memory`.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Wall-clock budget for the whole call.
    pub time: Option<Duration>,
    /// Approximate memory budget for stored search states, in bytes.
    pub memory_bytes: Option<usize>,
    /// Budget of expanded search nodes (summed over all searches).
    pub nodes: Option<u64>,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            time: Some(Duration::from_secs(60)),
            memory_bytes: Some(4 << 30),
            nodes: None,
        }
    }
}

/// Why the planner stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// A plan was found and no improvement was asked for (or the plan is
    /// provably optimal for the search's bound).
    Solved,
    /// The search space was exhausted: no (better) plan exists within the
    /// search's semantics.
    Exhausted,
    /// Relaxed reachability proved that the hard goals cannot be reached.
    Unsolvable,
    /// The time limit was hit.
    TimeLimit,
    /// The memory limit was hit.
    MemoryLimit,
    /// The node limit was hit.
    NodeLimit,
}

impl StopReason {
    /// Whether a limit (rather than the search itself) ended the run.
    pub fn is_limit(self) -> bool {
        matches!(
            self,
            StopReason::TimeLimit | StopReason::MemoryLimit | StopReason::NodeLimit
        )
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Solved => "solved",
            StopReason::Exhausted => "search space exhausted",
            StopReason::Unsolvable => "unsolvable",
            StopReason::TimeLimit => "time limit",
            StopReason::MemoryLimit => "memory limit",
            StopReason::NodeLimit => "node limit",
        })
    }
}

//! Search limits and the reasons a search stops.

use std::time::Duration;

/// What the planner may spend. Every limit is optional; the CLI sets time
/// and memory from `--timeout` and `--memory`.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Wall-clock budget for the whole call.
    pub time: Option<Duration>,
    /// Memory budget, in bytes: of the whole process as `memory_probe`
    /// measures it, or, without a probe, of the search's stored states by
    /// an estimate per node.
    pub memory_bytes: Option<usize>,
    /// Measures the memory in use, for `memory_bytes`. The library does no
    /// I/O, so the caller supplies it (the CLI reads the process's resident
    /// set size).
    pub memory_probe: Option<MemoryProbe>,
    /// Budget of expanded search nodes (summed over all searches).
    pub nodes: Option<u64>,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            time: Some(Duration::from_secs(60)),
            memory_bytes: Some(4 << 30),
            memory_probe: None,
            nodes: None,
        }
    }
}

/// A function that returns the bytes of memory in use now, or `None` when
/// it cannot tell (the search then falls back to its per-node estimate).
/// The search calls it every 64 expansions, so it should cost about a
/// system call.
#[derive(Clone, Copy)]
pub struct MemoryProbe(pub fn() -> Option<usize>);

impl MemoryProbe {
    /// The bytes in use now, if the probe can tell.
    pub fn bytes(self) -> Option<usize> {
        (self.0)()
    }
}

impl std::fmt::Debug for MemoryProbe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("MemoryProbe")
    }
}

impl PartialEq for MemoryProbe {
    fn eq(&self, other: &MemoryProbe) -> bool {
        std::ptr::fn_addr_eq(self.0, other.0)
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

//! Greedy best-first search with lazy evaluation and preferred operators
//! (the configuration of Fast Downward's `lazy_greedy` with FF helpful
//! actions, over temporal states).
//!
//! Successors are queued under their parent's heuristic value and evaluated
//! only when popped (lazy evaluation pays because most generated states are
//! never expanded). Successors reached by a helpful action also go into a
//! preferred queue, which is taken from more often, and gets a boost each
//! time the search makes progress. An optional makespan bound prunes states
//! that cannot beat a plan already found (anytime improvement).

use super::heuristic::{CostModel, Estimate, Relaxed};
use super::landmarks::{Accepted, LandmarkGraph};
use super::limits::StopReason;
use super::state::{Dynamics, EPSILON, State, Step};
use crate::ground::{ActionId, Condition, FactId, GroundTask};
pub use cache::EvalCache;
use closed::{Closed, Keyer};
use std::cell::RefCell;
use std::time::Instant;

mod cache;
mod closed;
mod eager;
mod lazy;
mod open;

/// Counters of one or more searches.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct SearchStats {
    /// States popped and evaluated.
    pub expanded: u64,
    /// Successors queued.
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// States found to be dead ends (relaxed-unreachable goals).
    pub dead_ends: u64,
    /// Searches run (one per goal set or makespan bound).
    pub searches: u64,
}

impl SearchStats {
    /// Adds another search's counters.
    pub fn absorb(&mut self, o: &SearchStats) {
        self.expanded += o.expanded;
        self.generated += o.generated;
        self.evaluated += o.evaluated;
        self.dead_ends += o.dead_ends;
        self.searches += o.searches;
    }
}

/// How states are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Evaluation {
    /// Successors are queued under the parent's value and evaluated when
    /// popped (fast when most successors are never expanded).
    #[default]
    Lazy,
    /// Every successor is evaluated when generated (better ordering among
    /// siblings, more evaluations).
    Eager,
}

/// What orders states with equally long relaxed plans.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Guidance {
    /// A temporal relaxed estimate of the makespan (see
    /// [`Relaxed::makespan_left`]): plans that start actions in parallel
    /// rather than chaining them come first. With a makespan bound, it also
    /// prunes states whose estimate reaches the bound.
    #[default]
    Makespan,
    /// Insertion order only (relaxed-plan length alone guides).
    Length,
}

/// What one search is asked to do.
pub struct Query<'a> {
    /// Lazy or eager evaluation.
    pub evaluation: Evaluation,
    /// Whether actions may start while others run (else plans are
    /// sequential and complete only without required concurrency).
    pub concurrent: bool,
    /// The goal (hard goals plus the soft goals chosen for this search).
    pub goal: &'a Condition,
    /// Only plans with a makespan below this are wanted.
    pub makespan_bound: Option<f64>,
    /// When to stop.
    pub deadline: Option<Instant>,
    /// Byte budget (see [`super::Limits::memory_bytes`]).
    pub memory_bytes: Option<usize>,
    /// Measures memory for `memory_bytes`; without it, stored states are
    /// estimated.
    pub memory_probe: Option<super::limits::MemoryProbe>,
    /// Node budget for this search.
    pub nodes: Option<u64>,
    /// Tie-breaking (and pruning under a bound) among equal relaxed-plan
    /// lengths.
    pub guidance: Guidance,
    /// Landmarks for a landmark-count heuristic alongside the relaxed
    /// plan (lazy search only): LAMA's alternation of four open lists
    /// (relaxed-plan length and landmark count, each with a preferred
    /// list; successors reached by a helpful or a landmark-preferred action
    /// go into both preferred lists) instead of the type-based queue.
    pub landmarks: Option<&'a LandmarkGraph>,
    /// Evaluations shared with the other searches of an improvement loop
    /// (see [`EvalCache`]); its bytes count against `memory_bytes`.
    pub cache: Option<&'a RefCell<EvalCache>>,
}

/// The result of one search.
pub struct Found {
    /// The steps of the plan, in order.
    pub steps: Vec<Step>,
    /// The final state.
    pub last: State,
}

struct Node {
    state: State,
    parent: u32,
    step: Step,
    depth: u32,
    /// Landmarks accepted on the path here (searches with landmarks).
    accepted: Option<Accepted>,
}

/// Appends a node to the search's arena and returns its id, the index
/// its children's `parent` and plan extraction follow.
fn push_node(
    nodes: &mut Vec<Node>,
    state: State,
    parent: u32,
    step: Step,
    depth: u32,
    accepted: Option<Accepted>,
) -> u32 {
    let id = nodes.len() as u32;
    nodes.push(Node {
        state,
        parent,
        step,
        depth,
        accepted,
    });
    id
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Op {
    Start(ActionId),
    Advance,
}

/// Fixed-point key of a time or heuristic value (1/1000 resolution).
fn key_of(x: f64) -> u64 {
    (x * 1000.0).round().max(0.0) as u64
}

/// When `state` would end if no further action started: the later of the
/// last happening so far and the end of the last running action.
fn eventual_end(state: &State) -> f64 {
    state
        .running
        .last()
        .map_or(state.makespan, |r| r.end().max(state.makespan))
}

/// The estimated makespan of the best plan through `state` (whose relaxed
/// plan is `est`), when the query asks for makespan guidance; `Err(())`
/// when the state is a dead end or cannot beat the makespan bound.
///
/// Without a bound (a first plan is wanted) it is the relaxed plan's own
/// schedule ([`Estimate::time_left`]): no second propagation, and it only
/// breaks ties. Under a bound (the search for a shorter plan) it is
/// [`bounded_estimate`], computed before the relaxed plan.
fn makespan_estimate(
    query: &Query<'_>,
    relaxed: &Relaxed,
    dynamics: &Dynamics<'_>,
    state: &State,
    goal_facts: &[FactId],
    est: &Estimate,
) -> Result<Option<f64>, ()> {
    match bounded_estimate(query, relaxed, dynamics, state, goal_facts)? {
        Some(t) => Ok(Some(t)),
        None => Ok(unbounded_estimate(query, dynamics, state, est)),
    }
}

/// [`makespan_estimate`] without a makespan bound: the relaxed plan's
/// schedule, when the query asks for makespan guidance.
fn unbounded_estimate(
    query: &Query<'_>,
    dynamics: &Dynamics<'_>,
    state: &State,
    est: &Estimate,
) -> Option<f64> {
    let wanted = query.guidance == Guidance::Makespan && dynamics.task.is_temporal();
    wanted.then(|| eventual_end(state).max(state.now + est.time_left))
}

/// [`makespan_estimate`] under a makespan bound: the earliest-achiever
/// estimate [`Relaxed::makespan_left`], which never exceeds the relaxed
/// plan's schedule, so pruning by it loses no state that could beat the
/// bound in the relaxation, and it orders states near the bound finely.
/// `Ok(None)` without a bound or makespan guidance. It needs no relaxed
/// plan, so a state it prunes is never given one (its propagation also
/// stops at the bound: [`Relaxed::makespan_left_before`]). A state is a
/// dead end when either estimate fails, so the order changes no result.
fn bounded_estimate(
    query: &Query<'_>,
    relaxed: &Relaxed,
    dynamics: &Dynamics<'_>,
    state: &State,
    goal_facts: &[FactId],
) -> Result<Option<f64>, ()> {
    if query.guidance != Guidance::Makespan || !dynamics.task.is_temporal() {
        return Ok(None);
    }
    let Some(bound) = query.makespan_bound else {
        return Ok(None);
    };
    let limit = bound - EPSILON / 2.0;
    let end = eventual_end(state);
    if end >= limit {
        return Err(());
    }
    let left = match query.cache {
        Some(cache) => cache.borrow_mut().makespan_left_before(
            relaxed,
            dynamics.task,
            state,
            goal_facts,
            limit,
        ),
        None => relaxed.makespan_left_before(dynamics.task, state, goal_facts, limit),
    }
    .ok_or(())?;
    Ok(Some(end.max(state.now + left)))
}

/// What the search loops of one query share: the task's successor
/// function and heuristic, the query, its goal facts and duplicate
/// detection.
struct Context<'a, 't> {
    dynamics: &'a Dynamics<'t>,
    relaxed: &'a Relaxed,
    query: &'a Query<'a>,
    /// The goal's facts and the deadline goals' facts, sorted.
    goal_facts: Vec<FactId>,
    keyer: Keyer,
    closed: Closed,
}

impl Context<'_, '_> {
    fn task(&self) -> &GroundTask {
        self.dynamics.task
    }

    /// The relaxed plan from `state` (`None`: a dead end).
    fn evaluate(&self, state: &State) -> Option<Estimate> {
        match self.query.cache {
            Some(cache) => {
                cache
                    .borrow_mut()
                    .evaluate(self.relaxed, self.task(), state, &self.goal_facts)
            }
            None => self
                .relaxed
                .evaluate(self.task(), state, &self.goal_facts, CostModel::Unit),
        }
    }

    /// The relaxed plan of a successor and its makespan estimate, counted
    /// as an evaluation; `None` (counted as a dead end) when the relaxed
    /// plan fails or the estimate reaches the makespan bound. Under a
    /// bound the estimate comes first: a state it prunes needs no relaxed
    /// plan.
    fn score(&self, state: &State, stats: &mut SearchStats) -> Option<(Estimate, Option<f64>)> {
        stats.evaluated += 1;
        let (cx, goal) = (self, &self.goal_facts);
        let scored = bounded_estimate(cx.query, cx.relaxed, cx.dynamics, state, goal)
            .ok()
            .and_then(|bounded| {
                let est = self.evaluate(state)?;
                let t = bounded.or_else(|| unbounded_estimate(cx.query, cx.dynamics, state, &est));
                Some((est, t))
            });
        if scored.is_none() {
            stats.dead_ends += 1;
        }
        scored
    }

    /// Whether `state` is new (or, under a makespan bound, reached earlier
    /// than before); records it.
    fn admit(&mut self, state: &State) -> bool {
        self.closed.admit(self.keyer.key(state), state)
    }
}

/// The initial state with its evaluation.
struct Root {
    state: State,
    h: Estimate,
    time: Option<f64>,
}

/// Runs one greedy best-first search (lazy or eager, as the query says).
pub fn search(
    dynamics: &Dynamics<'_>,
    relaxed: &Relaxed,
    query: &Query<'_>,
    stats: &mut SearchStats,
) -> (Option<Found>, StopReason) {
    let task = dynamics.task;
    stats.searches += 1;
    let mut goal_facts: Vec<FactId> = query.goal.pos.clone();
    goal_facts.extend(task.goal_deadlines.iter().map(|d| d.fact));
    goal_facts.sort();
    goal_facts.dedup();
    let root = dynamics.initial();
    let Some(h0) = relaxed.evaluate(task, &root, &goal_facts, CostModel::Unit) else {
        return (None, StopReason::Exhausted);
    };
    stats.evaluated += 1;
    if dynamics.is_goal(&root, query.goal) {
        return (
            Some(Found {
                steps: Vec::new(),
                last: root,
            }),
            StopReason::Solved,
        );
    }
    let Ok(t0) = makespan_estimate(query, relaxed, dynamics, &root, &goal_facts, &h0) else {
        return (None, StopReason::Exhausted);
    };
    let mut cx = Context {
        dynamics,
        relaxed,
        query,
        goal_facts,
        keyer: Keyer::new(dynamics),
        closed: Closed::new(query.makespan_bound.is_some()),
    };
    cx.admit(&root);
    let root = Root {
        state: root,
        h: h0,
        time: t0,
    };
    match query.evaluation {
        Evaluation::Eager => eager::run(cx, root, stats),
        Evaluation::Lazy => lazy::run(cx, root, stats),
    }
}

/// Whether `state` already ends at or after the query's makespan bound.
fn over_bound(query: &Query<'_>, state: &State) -> bool {
    query
        .makespan_bound
        .is_some_and(|bound| eventual_end(state) >= bound - EPSILON / 2.0)
}

fn extract(nodes: Vec<Node>, mut id: u32) -> Found {
    let mut steps = Vec::new();
    let mut last = None;
    let mut nodes: Vec<Option<Node>> = nodes.into_iter().map(Some).collect();
    while id != u32::MAX {
        let Some(node) = nodes[id as usize].take() else {
            break;
        };
        if last.is_none() {
            last = Some(node.state.clone());
        }
        if node.parent != u32::MAX {
            steps.push(node.step);
        }
        id = node.parent;
    }
    steps.reverse();
    Found {
        steps,
        last: last.unwrap_or_else(unreachable_state),
    }
}

fn unreachable_state() -> State {
    State {
        facts: super::facts::FactSet::new(0),
        values: Vec::new(),
        now: 0.0,
        running: Vec::new(),
        next_literal: 0,
        makespan: 0.0,
        lost_soft: Vec::new(),
    }
}

/// Rough bytes one stored node costs: the node, its fact bit sets (state
/// and a copy in the closed list) and numeric values.
fn estimated_node_bytes(first: &Node) -> usize {
    std::mem::size_of::<Node>() + first.state.facts.bytes() * 2 + first.state.values.len() * 8 + 64
}

/// The limit a search loop has hit, if any. The clock and memory are looked
/// at on the first turn and every 64th (they cost a system call); the node
/// count at every turn, so node-limited runs are deterministic. Without a
/// probe, memory is the search's estimate `used_bytes` plus the shared
/// evaluation cache's bytes.
fn limit_hit(
    query: &Query,
    turn: u64,
    used_bytes: usize,
    stats: &SearchStats,
) -> Option<StopReason> {
    if turn == 1 || turn.is_multiple_of(64) {
        if query.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(StopReason::TimeLimit);
        }
        let used = query
            .memory_probe
            .and_then(|p| p.bytes())
            .unwrap_or_else(|| used_bytes + query.cache.map_or(0, |c| c.borrow().bytes()));
        if query.memory_bytes.is_some_and(|m| used > m) {
            return Some(StopReason::MemoryLimit);
        }
    }
    if query.nodes.is_some_and(|n| stats.expanded >= n) {
        return Some(StopReason::NodeLimit);
    }
    None
}

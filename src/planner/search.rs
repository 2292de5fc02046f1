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

use super::heuristic::{CostModel, Relaxed};
use super::landmarks::{Accepted, LandmarkCount, LandmarkGraph};
use super::limits::StopReason;
use super::state::{Dynamics, EPSILON, State, Step};
use crate::ground::{ActionId, Condition, FactId};
use rustc_hash::FxHashMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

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

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Op {
    Start(ActionId),
    Advance,
}

/// Open-list order, smallest first: four ranks (see [`Order`]) and the
/// insertion counter (FIFO among equals).
type Prio = [u64; 5];

/// Lazy open-list entries: order, parent node, operator.
type Queue = BinaryHeap<Reverse<(Prio, u32, Op)>>;

/// How one search orders its open lists.
#[derive(Clone, Copy, Debug, Default)]
struct Order {
    /// Novelty before the relaxed-plan length (else no novelty at all).
    novelty_first: bool,
}

impl Order {
    /// Concurrent searches order by relaxed-plan length, then the makespan
    /// tie (the plans they find first are the ones worth scheduling).
    /// Sequential searches are the fallback when that failed, mostly on
    /// plateaus: there novel states come first (best-first width search's
    /// order), then length, which leaves plateaus that the length order
    /// alone circles on.
    fn of(query: &Query<'_>) -> Order {
        Order {
            novelty_first: !query.concurrent,
        }
    }

    /// The order of an entry with heuristic key `h`, novelty rank `nov`
    /// (0 novel) and makespan tie `tie`.
    fn rank(&self, h: u64, nov: u64, tie: u64, counter: u64) -> Prio {
        if self.novelty_first {
            [nov, h, tie, 0, counter]
        } else {
            [h, tie, 0, 0, counter]
        }
    }
}

/// Expansions without a better relaxed-plan length after which a search
/// counts as stalled on a plateau and starts taking every third entry from
/// its type-based queue. Below it the ordered lists alone decide, so the
/// plans of searches that progress steadily do not change; above it a
/// plateau is left through exploration instead of through the heuristic's
/// ties. `benches/README.md` gives the measurements behind the value.
const STALL_EXPANSIONS: u64 = 2000;

/// Novelty of evaluated states within their heuristic value (the
/// partitioned width-1 novelty of best-first width search): a state is
/// novel when some fact of it was never seen in an evaluated state with an
/// equal or lower heuristic value. On plateaus (sokoban) novel states
/// first spreads the search over new situations instead of permutations
/// of known ones.
struct Novelty {
    lowest_h: Vec<u64>,
}

impl Novelty {
    fn new(n_facts: usize) -> Novelty {
        Novelty {
            lowest_h: vec![u64::MAX; n_facts],
        }
    }

    /// 0 when `state` (with heuristic key `h`) is novel, else 1; records it.
    fn rank(&mut self, state: &State, h: u64) -> u64 {
        let mut novel = false;
        for f in state.facts.iter() {
            if let Some(slot) = self.lowest_h.get_mut(f.0 as usize)
                && h < *slot
            {
                *slot = h;
                novel = true;
            }
        }
        u64::from(!novel)
    }
}

/// Type-based exploration (Xie, Müller and Holte 2014): entries bucketed by
/// their (heuristic, depth) type; a pop takes a random entry of a random
/// bucket, so the search keeps sampling every plateau level instead of
/// only the best one. Seeded, so runs are deterministic.
struct TypeQueue<E> {
    buckets: Vec<Vec<E>>,
    index: FxHashMap<(u64, u32), usize>,
    live: Vec<usize>,
    rng: u64,
    len: usize,
}

impl<E> TypeQueue<E> {
    fn new() -> TypeQueue<E> {
        TypeQueue {
            buckets: Vec::new(),
            index: FxHashMap::default(),
            live: Vec::new(),
            rng: 0x9E37_79B9_7F4A_7C15,
            len: 0,
        }
    }

    fn next_random(&mut self) -> u64 {
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        self.rng
    }

    fn push(&mut self, kind: (u64, u32), e: E) {
        let next = self.buckets.len();
        let b = *self.index.entry(kind).or_insert(next);
        if b == next {
            self.buckets.push(Vec::new());
        }
        if self.buckets[b].is_empty() {
            self.live.push(b);
        }
        self.buckets[b].push(e);
        self.len += 1;
    }

    fn pop(&mut self) -> Option<E> {
        if self.live.is_empty() {
            return None;
        }
        let li = (self.next_random() % self.live.len() as u64) as usize;
        let b = self.live[li];
        let n = self.buckets[b].len() as u64;
        let i = (self.next_random() % n) as usize;
        let e = self.buckets[b].swap_remove(i);
        if self.buckets[b].is_empty() {
            self.live.swap_remove(li);
        }
        self.len -= 1;
        Some(e)
    }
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

/// The estimated makespan of the best plan through `state`, when the query
/// asks for makespan guidance; `Err(())` when the state is a dead end or
/// cannot beat the makespan bound.
fn makespan_estimate(
    query: &Query<'_>,
    relaxed: &Relaxed,
    dynamics: &Dynamics<'_>,
    state: &State,
    goal_facts: &[FactId],
) -> Result<Option<f64>, ()> {
    if query.guidance != Guidance::Makespan || !dynamics.task.is_temporal() {
        return Ok(None);
    }
    let left = relaxed
        .makespan_left(dynamics.task, state, goal_facts)
        .ok_or(())?;
    let estimate = eventual_end(state).max(state.now + left);
    if query
        .makespan_bound
        .is_some_and(|b| estimate >= b - EPSILON / 2.0)
    {
        return Err(());
    }
    Ok(Some(estimate))
}

/// Runs one lazy greedy best-first search.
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
    let Ok(t0) = makespan_estimate(query, relaxed, dynamics, &root, &goal_facts) else {
        return (None, StopReason::Exhausted);
    };
    let keyer = Keyer::new(dynamics);
    let mut closed = Closed {
        seen: FxHashMap::default(),
        by_time: query.makespan_bound.is_some(),
    };
    closed.admit(keyer.key(&root), &root);
    if query.evaluation == Evaluation::Eager {
        return eager(
            dynamics,
            relaxed,
            query,
            stats,
            &goal_facts,
            root,
            h0,
            t0,
            keyer,
            closed,
        );
    }
    let order = Order::of(query);
    let mut novelty = Novelty::new(task.facts.len());
    let count = query.landmarks.map(LandmarkCount::new);
    // With landmarks the four alternating lists do the exploring: the
    // type-based queue on top of them (taken every third turn once
    // stalled) would dilute the landmark count's progress.
    let types_on = count.is_none();
    let accepted0 = count.as_ref().map(|c| c.initial(&root));
    let mut nodes = vec![Node {
        state: root,
        parent: u32::MAX,
        step: Step::Advance,
        depth: 0,
        accepted: None,
    }];
    let mut open = LazyOpen::new(count.is_some());
    let mut best_h = h0.value;
    let mut progress_at = 0u64;
    let mut boost = 1000i64;
    let nov0 = novelty.rank(&nodes[0].state, key_of(h0.value));
    let mut starts = Vec::new();
    fill_startable(dynamics, &nodes[0].state, &mut starts);
    let lm0 = count
        .as_ref()
        .zip(accepted0.as_ref())
        .map(|(c, acc)| c.evaluate(&nodes[0].state, acc, starts.iter().copied()));
    let mut best_lm = lm0.as_ref().map_or(0, |e| e.value);
    push_successors(
        dynamics,
        &order,
        (0, 0),
        &nodes[0].state,
        &starts,
        (h0.value, nov0, t0),
        lm0.as_ref().map(|e| (e.value, e.preferred.as_slice())),
        &h0.helpful,
        h0.needs_pending_end,
        &mut open,
        stats,
    );
    nodes[0].accepted = accepted0;
    let node_bytes = estimated_node_bytes(&nodes[0])
        + nodes[0].accepted.as_ref().map_or(0, |a| 16 + 8 * a.len());
    let mut turn = 0u64;
    loop {
        turn += 1;
        let used = nodes.len() * node_bytes + open.len() * 48;
        if let Some(stop) = limit_hit(query, turn, used, stats) {
            return (None, stop);
        }
        let stalled = types_on && stats.expanded - progress_at >= STALL_EXPANSIONS;
        let entry = open.pop(&mut boost, turn, stalled);
        let Some((parent, op)) = entry else {
            return (None, StopReason::Exhausted);
        };
        let parent_node = &nodes[parent as usize];
        let depth = parent_node.depth + 1;
        let child = match op {
            Op::Start(a) => dynamics.start(&parent_node.state, a, query.concurrent),
            Op::Advance => dynamics.advance(&parent_node.state),
        };
        let Some((state, step)) = child else {
            continue;
        };
        if over_bound(query, &state) {
            continue;
        }
        if !closed.admit(keyer.key(&state), &state) {
            continue;
        }
        stats.expanded += 1;
        let id = nodes.len() as u32;
        if dynamics.is_goal(&state, query.goal) {
            nodes.push(Node {
                state,
                parent,
                step,
                depth,
                accepted: None,
            });
            return (Some(extract(nodes, id)), StopReason::Solved);
        }
        stats.evaluated += 1;
        let Some(est) = relaxed.evaluate(task, &state, &goal_facts, CostModel::Unit) else {
            stats.dead_ends += 1;
            continue;
        };
        let Ok(t) = makespan_estimate(query, relaxed, dynamics, &state, &goal_facts) else {
            stats.dead_ends += 1;
            continue;
        };
        fill_startable(dynamics, &state, &mut starts);
        let accepted = count
            .as_ref()
            .zip(parent_node.accepted.as_ref())
            .map(|(c, acc)| c.progress(acc, &state));
        let lm = count
            .as_ref()
            .zip(accepted.as_ref())
            .map(|(c, acc)| c.evaluate(&state, acc, starts.iter().copied()));
        if est.value < best_h {
            best_h = est.value;
            boost += 1000;
            progress_at = stats.expanded;
            open.boost_preferred();
        }
        if let Some(e) = &lm
            && e.value < best_lm
        {
            best_lm = e.value;
            progress_at = stats.expanded;
            open.boost_preferred();
        }
        let nov = if order.novelty_first {
            novelty.rank(&state, key_of(est.value))
        } else {
            0
        };
        push_successors(
            dynamics,
            &order,
            (id, depth),
            &state,
            &starts,
            (est.value, nov, t),
            lm.as_ref().map(|e| (e.value, e.preferred.as_slice())),
            &est.helpful,
            est.needs_pending_end,
            &mut open,
            stats,
        );
        nodes.push(Node {
            state,
            parent,
            step,
            depth,
            accepted,
        });
    }
}

/// The actions that may start in `state` as far as facts go.
/// (Into a buffer kept between expansions.)
fn fill_startable(dynamics: &Dynamics<'_>, state: &State, out: &mut Vec<ActionId>) {
    out.clear();
    for i in 0..dynamics.task.actions.len() {
        let a = ActionId(i as u32);
        if dynamics.may_start(state, a) {
            out.push(a);
        }
    }
}

/// The open lists of the lazy search: regular, preferred (helpful
/// actions), and type-based exploration (used only while stalled); with
/// landmarks also a regular and a preferred list ordered by the landmark
/// count.
struct LazyOpen {
    regular: Queue,
    preferred: Queue,
    lm_regular: Queue,
    lm_preferred: Queue,
    types: TypeQueue<(u32, Op)>,
    counter: u64,
    /// With landmarks: Fast Downward's alternation priorities of regular,
    /// preferred, landmark regular and landmark preferred (the lowest
    /// non-empty list is taken and pays 1; progress lowers the preferred
    /// lists' priorities by 1,000).
    priority: Option<[i64; 4]>,
}

impl LazyOpen {
    fn new(landmarks: bool) -> LazyOpen {
        LazyOpen {
            regular: BinaryHeap::new(),
            preferred: BinaryHeap::new(),
            lm_regular: BinaryHeap::new(),
            lm_preferred: BinaryHeap::new(),
            types: TypeQueue::new(),
            counter: 0,
            priority: landmarks.then_some([0; 4]),
        }
    }

    fn len(&self) -> usize {
        self.regular.len()
            + self.preferred.len()
            + self.lm_regular.len()
            + self.lm_preferred.len()
            + self.types.len
    }

    /// After progress (a better value of either heuristic): the preferred
    /// lists come first for a while (with landmarks; without, the caller's
    /// boost counter does it).
    fn boost_preferred(&mut self) {
        if let Some(p) = &mut self.priority {
            p[1] -= 1000;
            p[3] -= 1000;
        }
    }

    /// While `stalled`, every third turn from the type-based queue; else
    /// with landmarks by the alternation priorities, without as
    /// [`pop_alternating`].
    fn pop(&mut self, boost: &mut i64, turn: u64, stalled: bool) -> Option<(u32, Op)> {
        if stalled
            && turn % 3 == 2
            && let Some(e) = self.types.pop()
        {
            return Some(e);
        }
        let Some(priority) = &mut self.priority else {
            return pop_alternating(&mut self.preferred, &mut self.regular, boost, turn)
                .map(|Reverse((_, p, op))| (p, op));
        };
        let queues = [
            &mut self.regular,
            &mut self.preferred,
            &mut self.lm_regular,
            &mut self.lm_preferred,
        ];
        let pick = (0..4)
            .filter(|&i| !queues[i].is_empty())
            .min_by_key(|&i| priority[i])?;
        priority[pick] += 1;
        queues[pick].pop().map(|Reverse((_, p, op))| (p, op))
    }

    fn push(
        &mut self,
        order: (Prio, Option<Prio>),
        kind: (u64, u32),
        parent: u32,
        op: Op,
        preferred: bool,
    ) {
        let (ff, lm) = order;
        let entry = Reverse((ff, parent, op));
        if preferred {
            self.preferred.push(entry);
        }
        self.regular.push(entry);
        if let Some(lm) = lm {
            let entry = Reverse((lm, parent, op));
            if preferred {
                self.lm_preferred.push(entry);
            }
            self.lm_regular.push(entry);
        }
        self.types.push(kind, (parent, op));
    }
}

fn over_bound(query: &Query<'_>, state: &State) -> bool {
    query
        .makespan_bound
        .is_some_and(|bound| eventual_end(state) >= bound - EPSILON / 2.0)
}

/// Takes the next entry of the two open lists: the preferred list every
/// other turn, on every turn while a boost lasts (each use spends one), and
/// whenever the regular list is empty.
fn pop_alternating<T: Ord>(
    preferred: &mut BinaryHeap<T>,
    regular: &mut BinaryHeap<T>,
    boost: &mut i64,
    turn: u64,
) -> Option<T> {
    let use_pref =
        !preferred.is_empty() && (*boost > 0 || turn.is_multiple_of(2) || regular.is_empty());
    if use_pref {
        *boost -= 1;
        preferred.pop()
    } else {
        regular.pop()
    }
}

/// Eager greedy best-first search with preferred operators: each successor
/// is evaluated when generated.
#[allow(clippy::too_many_arguments)]
fn eager(
    dynamics: &Dynamics<'_>,
    relaxed: &Relaxed,
    query: &Query<'_>,
    stats: &mut SearchStats,
    goal_facts: &[FactId],
    root: State,
    h0: super::heuristic::Estimate,
    t0: Option<f64>,
    keyer: Keyer,
    mut closed: Closed,
) -> (Option<Found>, StopReason) {
    let task = dynamics.task;
    let order = Order::of(query);
    let mut novelty = Novelty::new(task.facts.len());
    let mut nodes = vec![Node {
        state: root,
        parent: u32::MAX,
        step: Step::Advance,
        depth: 0,
        accepted: None,
    }];
    let mut helpful_of = vec![(h0.helpful, h0.needs_pending_end)];
    type Q = BinaryHeap<Reverse<(Prio, u32)>>;
    let (mut regular, mut preferred): (Q, Q) = (BinaryHeap::new(), BinaryHeap::new());
    let mut types: TypeQueue<u32> = TypeQueue::new();
    regular.push(Reverse((order.rank(0, 0, t0.map_or(0, key_of), 0), 0)));
    let mut counter = 0u64;
    let mut best_h = h0.value;
    let mut progress_at = 0u64;
    let mut boost = 0i64;
    let node_bytes = estimated_node_bytes(&nodes[0]);
    let mut turn = 0u64;
    loop {
        turn += 1;
        let used = nodes.len() * node_bytes;
        if let Some(stop) = limit_hit(query, turn, used, stats) {
            return (None, stop);
        }
        let stalled = stats.expanded - progress_at >= STALL_EXPANSIONS;
        let from_types = if stalled && turn % 3 == 2 {
            types.pop()
        } else {
            None
        };
        let entry = from_types.or_else(|| {
            pop_alternating(&mut preferred, &mut regular, &mut boost, turn)
                .map(|Reverse((_, id))| id)
        });
        let Some(id) = entry else {
            return (None, StopReason::Exhausted);
        };
        // An entry may sit in several queues: expand it once.
        if nodes[id as usize].depth == u32::MAX {
            continue;
        }
        let (helpful, needs_end) = std::mem::take(&mut helpful_of[id as usize]);
        stats.expanded += 1;
        let parent = nodes[id as usize].state.clone();
        let depth = nodes[id as usize].depth + 1;
        // Mark expanded (an entry may sit in several queues).
        nodes[id as usize].depth = u32::MAX;
        let mut ops: Vec<Op> = (0..task.actions.len())
            .map(|i| ActionId(i as u32))
            .filter(|&a| dynamics.may_start(&parent, a))
            .map(Op::Start)
            .collect();
        ops.push(Op::Advance);
        for op in ops {
            let child = match op {
                Op::Start(a) => dynamics.start(&parent, a, query.concurrent),
                Op::Advance => dynamics.advance(&parent),
            };
            let Some((state, step)) = child else { continue };
            stats.generated += 1;
            if over_bound(query, &state) || !closed.admit(keyer.key(&state), &state) {
                continue;
            }
            let child_id = nodes.len() as u32;
            if dynamics.is_goal(&state, query.goal) {
                nodes.push(Node {
                    state,
                    parent: id,
                    step,
                    depth,
                    accepted: None,
                });
                return (Some(extract(nodes, child_id)), StopReason::Solved);
            }
            stats.evaluated += 1;
            let Some(est) = relaxed.evaluate(task, &state, goal_facts, CostModel::Unit) else {
                stats.dead_ends += 1;
                continue;
            };
            let Ok(t) = makespan_estimate(query, relaxed, dynamics, &state, goal_facts) else {
                stats.dead_ends += 1;
                continue;
            };
            if est.value < best_h {
                best_h = est.value;
                boost += 1000;
                progress_at = stats.expanded;
            }
            counter += 1;
            let key = key_of(est.value);
            let nov = if order.novelty_first {
                novelty.rank(&state, key)
            } else {
                0
            };
            let prio = order.rank(key, nov, t.map_or(0, key_of), counter);
            let is_pref = match op {
                Op::Start(a) => helpful.binary_search(&a).is_ok(),
                Op::Advance => needs_end || helpful.is_empty(),
            };
            if is_pref {
                preferred.push(Reverse((prio, child_id)));
            }
            regular.push(Reverse((prio, child_id)));
            types.push((key, depth), child_id);
            nodes.push(Node {
                state,
                parent: id,
                step,
                depth,
                accepted: None,
            });
            helpful_of.push((est.helpful, est.needs_pending_end));
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn push_successors(
    dynamics: &Dynamics<'_>,
    order: &Order,
    (id, depth): (u32, u32),
    state: &State,
    startable: &[ActionId],
    (h, nov, time): (f64, u64, Option<f64>),
    landmarks: Option<(u64, &[ActionId])>,
    helpful: &[ActionId],
    needs_end: bool,
    open: &mut LazyOpen,
    stats: &mut SearchStats,
) {
    let key = key_of(h);
    let task = dynamics.task;
    // A start that ends after the state's makespan estimate pushes it out:
    // among equal relaxed-plan lengths, starts that fit come first.
    let tie = |a: ActionId| {
        time.map_or(0, |t| {
            let d = task
                .action(a)
                .duration
                .as_ref()
                .and_then(|b| b.choose(&state.values))
                .unwrap_or(0.0);
            key_of(t.max(state.now + d))
        })
    };
    let kind = (key, depth + 1);
    let lm_key = landmarks.map(|(v, _)| v * 1000);
    let lm_preferred = |a: ActionId| landmarks.is_some_and(|(_, p)| p.binary_search(&a).is_ok());
    for &aid in startable {
        open.counter += 1;
        stats.generated += 1;
        let tie = tie(aid);
        let prio = order.rank(key, nov, tie, open.counter);
        let lm_prio = lm_key.map(|k| order.rank(k, nov, tie, open.counter));
        let pref = helpful.binary_search(&aid).is_ok() || lm_preferred(aid);
        open.push((prio, lm_prio), kind, id, Op::Start(aid), pref);
    }
    if dynamics.next_event(state).is_some() {
        open.counter += 1;
        stats.generated += 1;
        let tie = time.map_or(0, key_of);
        let prio = order.rank(key, nov, tie, open.counter);
        let lm_prio = lm_key.map(|k| order.rank(k, nov, tie, open.counter));
        open.push(
            (prio, lm_prio),
            kind,
            id,
            Op::Advance,
            needs_end || helpful.is_empty(),
        );
    }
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

/// Duplicate detection. Keys leave absolute time out (see [`Keyer`]), so
/// a search for any plan keeps the first arrival at a situation. A search
/// under a makespan bound wants the earliest arrival instead: there a state
/// is admitted again when it is reached earlier than before (reopening, as
/// in A*), else the later, first-found path would hide a shorter plan.
struct Closed {
    seen: FxHashMap<Box<[u64]>, f64>,
    by_time: bool,
}

impl Closed {
    /// Records `state` under `key`; whether it is new (or, by time, earlier).
    fn admit(&mut self, key: Box<[u64]>, state: &State) -> bool {
        let now = state.now;
        match self.seen.entry(key) {
            std::collections::hash_map::Entry::Vacant(v) => {
                v.insert(now);
                true
            }
            std::collections::hash_map::Entry::Occupied(mut o) => {
                if self.by_time && now < *o.get() - EPSILON / 2.0 {
                    o.insert(now);
                    true
                } else {
                    false
                }
            }
        }
    }
}

/// Builds duplicate-detection keys: facts, the values of fluents that
/// conditions read (pure cost counters are left out, so cheaper and dearer
/// ways to the same situation are one state), running actions with their
/// remaining times, and absolute time only when timed literals or
/// deadlines make it matter.
struct Keyer {
    key_fluents: Vec<usize>,
    absolute_time: bool,
}

impl Keyer {
    fn new(dynamics: &Dynamics<'_>) -> Keyer {
        let task = dynamics.task;
        let mut read = vec![false; task.fluents.len()];
        let mut mark = |e: &crate::ground::NumExpr| {
            e.for_each_fluent(&mut |f| {
                if let Some(r) = read.get_mut(f.0 as usize) {
                    *r = true;
                }
            })
        };
        let mut conds: Vec<&Condition> = vec![&task.goal];
        for a in &task.actions {
            conds.extend([&a.start.pre, &a.over_all, &a.end.pre]);
            for ce in a.start.cond_eff.iter().chain(&a.end.cond_eff) {
                conds.push(&ce.when);
            }
            if let Some(d) = &a.duration {
                d.min.iter().chain(&d.max).for_each(&mut mark);
            }
        }
        conds.extend(task.soft_goals.iter().map(|g| &g.condition));
        for c in conds {
            for n in &c.num {
                mark(&n.lhs);
                mark(&n.rhs);
            }
        }
        // A fluent whose updates read a condition-relevant fluent is itself
        // relevant only if read; updates reading fluents make those fluents
        // relevant too (they decide future values of read fluents).
        for a in &task.actions {
            for e in a.start.eff.num.iter().chain(&a.end.eff.num) {
                if read[e.fluent.0 as usize] {
                    let mut extra = Vec::new();
                    e.expr.for_each_fluent(&mut |f| extra.push(f));
                    for f in extra {
                        read[f.0 as usize] = true;
                    }
                }
            }
        }
        Keyer {
            key_fluents: (0..read.len()).filter(|&i| read[i]).collect(),
            absolute_time: !task.timed_literals.is_empty()
                || !task.goal_deadlines.is_empty()
                || task.soft_goals.iter().any(|g| g.deadline.is_some()),
        }
    }

    fn key(&self, s: &State) -> Box<[u64]> {
        let mut k: Vec<u64> = Vec::with_capacity(s.facts.words().len() + 4);
        k.extend_from_slice(s.facts.words());
        for &f in &self.key_fluents {
            k.push(s.values[f].to_bits());
        }
        // Running actions as a set with remaining times rounded to 0.01:
        // starting A then B or B then A (ε apart) is one state.
        let mut running: Vec<(u64, u64)> = s
            .running
            .iter()
            .map(|r| {
                (
                    r.action.0 as u64,
                    ((r.end() - s.now) * 100.0).round() as i64 as u64,
                )
            })
            .collect();
        running.sort_unstable();
        k.push(running.len() as u64);
        for (a, t) in running {
            k.push(a);
            k.push(t);
        }
        k.push(s.next_literal as u64);
        if self.absolute_time {
            k.push((s.now * 1e6).round() as i64 as u64);
        }
        for (i, l) in s.lost_soft.iter().enumerate() {
            if *l {
                k.push(1 << 40 | i as u64);
            }
        }
        k.into_boxed_slice()
    }
}

/// Rough bytes one stored node costs: the node, its fact bit sets (state
/// and a copy in the closed list) and numeric values.
fn estimated_node_bytes(first: &Node) -> usize {
    std::mem::size_of::<Node>() + first.state.facts.bytes() * 2 + first.state.values.len() * 8 + 64
}

/// The limit a search loop has hit, if any. The clock and memory are looked
/// at on the first turn and every 64th (they cost a system call); the node
/// count at every turn, so node-limited runs are deterministic.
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
            .unwrap_or(used_bytes);
        if query.memory_bytes.is_some_and(|m| used > m) {
            return Some(StopReason::MemoryLimit);
        }
    }
    if query.nodes.is_some_and(|n| stats.expanded >= n) {
        return Some(StopReason::NodeLimit);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state_with(facts: &[u32]) -> State {
        let mut s = unreachable_state();
        let ids: Vec<FactId> = facts.iter().map(|&f| FactId(f)).collect();
        s.facts = super::super::facts::FactSet::from_facts(8, &ids);
        s
    }

    #[test]
    fn a_state_is_novel_only_with_a_fact_unseen_at_its_value_or_lower() {
        let mut n = Novelty::new(8);
        assert_eq!(n.rank(&state_with(&[1, 2]), 5), 0, "first state");
        assert_eq!(n.rank(&state_with(&[1, 2]), 5), 1, "same facts, same h");
        assert_eq!(n.rank(&state_with(&[2]), 7), 1, "seen at a lower h");
        assert_eq!(n.rank(&state_with(&[2, 3]), 7), 0, "fact 3 is new");
        assert_eq!(n.rank(&state_with(&[1]), 4), 0, "fact 1 at a lower h");
    }

    #[test]
    fn the_type_queue_returns_every_entry_once_in_a_seeded_order() {
        let run = || {
            let mut q = TypeQueue::new();
            for i in 0..100u32 {
                q.push((u64::from(i % 7), i % 3), i);
            }
            let mut out = Vec::new();
            while let Some(e) = q.pop() {
                out.push(e);
            }
            assert_eq!(q.len, 0);
            out
        };
        let first = run();
        let mut sorted = first.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..100).collect::<Vec<_>>());
        assert_ne!(first, sorted, "random, not insertion order");
        assert_eq!(first, run(), "deterministic");
    }

    #[test]
    fn the_type_queue_samples_buckets_not_entries() {
        // One bucket of 99 entries and one of 1: the single entry comes out
        // early because a bucket is drawn first, then an entry in it.
        let mut q = TypeQueue::new();
        for i in 0..99u32 {
            q.push((1, 1), i);
        }
        q.push((2, 1), 999);
        let position = (0..100).position(|_| q.pop() == Some(999));
        assert!(position.is_some_and(|p| p < 20), "{position:?}");
    }
}

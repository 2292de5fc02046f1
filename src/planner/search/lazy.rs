//! The lazy search loop: successors are queued under their parent's
//! values and evaluated when popped; with landmarks, LAMA's four
//! alternating lists (see [`super::Query::landmarks`]).

use super::open::{LazyOpen, Novelty, Order, STALL_EXPANSIONS};
use super::{
    Context, Found, Node, Op, Root, SearchStats, estimated_node_bytes, extract, key_of, limit_hit,
    over_bound, push_node,
};
use crate::ground::ActionId;
use crate::planner::landmarks::{CountEstimate, LandmarkCount};
use crate::planner::limits::StopReason;
use crate::planner::state::{Dynamics, State, Step};

/// An evaluated state whose successors are to be queued: where it sits in
/// the search tree, what may start in it, and its heuristic values.
struct Expanded<'a> {
    id: u32,
    depth: u32,
    state: &'a State,
    startable: &'a [ActionId],
    /// Relaxed-plan length, novelty rank and makespan estimate.
    h: f64,
    novelty: u64,
    time: Option<f64>,
    /// The landmark count and its preferred actions, with landmarks.
    landmarks: Option<&'a CountEstimate>,
    /// The relaxed plan's helpful actions, and whether it waits for a
    /// running action's end.
    helpful: &'a [ActionId],
    needs_end: bool,
}

/// Progress of one lazy search: the best values seen and when.
struct Progress {
    best_h: f64,
    best_lm: u64,
    at: u64,
    boost: i64,
}

/// Runs the lazy search from `root`.
pub(super) fn run(
    mut cx: Context<'_, '_>,
    root: Root,
    stats: &mut SearchStats,
) -> (Option<Found>, StopReason) {
    let (dynamics, query) = (cx.dynamics, cx.query);
    let order = Order::of(query);
    let mut novelty = Novelty::new(cx.task().facts.len());
    let count = query.landmarks.map(LandmarkCount::new);
    // With landmarks the four alternating lists do the exploring: the
    // type-based queue on top of them (taken every third turn once
    // stalled) would dilute the landmark count's progress.
    let types_on = count.is_none();
    let accepted0 = count.as_ref().map(|c| c.initial(&root.state));
    let mut open = LazyOpen::new(count.is_some());
    let nov0 = novelty.rank(&root.state, key_of(root.h.value));
    let mut starts = Vec::new();
    dynamics.startable(&root.state, &mut starts);
    let lm0 = count
        .as_ref()
        .zip(accepted0.as_ref())
        .map(|(c, acc)| c.evaluate(&root.state, acc, starts.iter().copied()));
    let mut progress = Progress {
        best_h: root.h.value,
        best_lm: lm0.as_ref().map_or(0, |e| e.value),
        at: 0,
        boost: 1000,
    };
    let expanded = Expanded {
        id: 0,
        depth: 0,
        state: &root.state,
        startable: &starts,
        h: root.h.value,
        novelty: nov0,
        time: root.time,
        landmarks: lm0.as_ref(),
        helpful: &root.h.helpful,
        needs_end: root.h.needs_pending_end,
    };
    push_successors(dynamics, &order, &expanded, &mut open, stats);
    let mut nodes = vec![Node {
        state: root.state,
        parent: u32::MAX,
        step: Step::Advance,
        depth: 0,
        accepted: accepted0,
    }];
    let node_bytes = estimated_node_bytes(&nodes[0])
        + nodes[0].accepted.as_ref().map_or(0, |a| 16 + 8 * a.len());
    let mut turn = 0u64;
    loop {
        turn += 1;
        let used = nodes.len() * node_bytes + open.len() * 48;
        if let Some(stop) = limit_hit(query, turn, used, stats) {
            return (None, stop);
        }
        let stalled = types_on && stats.expanded - progress.at >= STALL_EXPANSIONS;
        let Some((parent, op)) = open.pop(&mut progress.boost, turn, stalled) else {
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
        if over_bound(query, &state) || !cx.admit(&state) {
            continue;
        }
        stats.expanded += 1;
        let id = nodes.len() as u32;
        if dynamics.is_goal(&state, query.goal) {
            push_node(&mut nodes, state, parent, step, depth, None);
            return (Some(extract(nodes, id)), StopReason::Solved);
        }
        let Some((est, t)) = cx.score(&state, stats) else {
            continue;
        };
        dynamics.startable(&state, &mut starts);
        let accepted = count
            .as_ref()
            .zip(parent_node.accepted.as_ref())
            .map(|(c, acc)| c.progress(acc, &state));
        let lm = count
            .as_ref()
            .zip(accepted.as_ref())
            .map(|(c, acc)| c.evaluate(&state, acc, starts.iter().copied()));
        if est.value < progress.best_h {
            progress.best_h = est.value;
            progress.boost += 1000;
            progress.at = stats.expanded;
            open.boost_preferred();
        }
        if let Some(e) = &lm
            && e.value < progress.best_lm
        {
            progress.best_lm = e.value;
            progress.at = stats.expanded;
            open.boost_preferred();
        }
        let nov = if order.novelty_first {
            novelty.rank(&state, key_of(est.value))
        } else {
            0
        };
        let expanded = Expanded {
            id,
            depth,
            state: &state,
            startable: &starts,
            h: est.value,
            novelty: nov,
            time: t,
            landmarks: lm.as_ref(),
            helpful: &est.helpful,
            needs_end: est.needs_pending_end,
        };
        push_successors(dynamics, &order, &expanded, &mut open, stats);
        push_node(&mut nodes, state, parent, step, depth, accepted);
    }
}

/// Queues the successors of `e` (one per startable action, and advancing
/// time when an event is pending) under `e`'s values.
fn push_successors(
    dynamics: &Dynamics<'_>,
    order: &Order,
    e: &Expanded<'_>,
    open: &mut LazyOpen,
    stats: &mut SearchStats,
) {
    let key = key_of(e.h);
    let task = dynamics.task;
    let state = e.state;
    // A start that ends after the state's makespan estimate pushes it out:
    // among equal relaxed-plan lengths, starts that fit come first.
    let tie = |a: ActionId| {
        e.time.map_or(0, |t| {
            let d = task
                .action(a)
                .duration
                .as_ref()
                .and_then(|b| b.choose(&state.values))
                .unwrap_or(0.0);
            key_of(t.max(state.now + d))
        })
    };
    let kind = (key, e.depth + 1);
    let lm_key = e.landmarks.map(|l| l.value * 1000);
    let lm_preferred = |a: ActionId| {
        e.landmarks
            .is_some_and(|l| l.preferred.binary_search(&a).is_ok())
    };
    for &aid in e.startable {
        open.counter += 1;
        stats.generated += 1;
        let tie = tie(aid);
        let prio = order.rank(key, e.novelty, tie, open.counter);
        let lm_prio = lm_key.map(|k| order.rank(k, e.novelty, tie, open.counter));
        let pref = e.helpful.binary_search(&aid).is_ok() || lm_preferred(aid);
        open.push((prio, lm_prio), kind, e.id, Op::Start(aid), pref);
    }
    if dynamics.next_event(state).is_some() {
        open.counter += 1;
        stats.generated += 1;
        let tie = e.time.map_or(0, key_of);
        let prio = order.rank(key, e.novelty, tie, open.counter);
        let lm_prio = lm_key.map(|k| order.rank(k, e.novelty, tie, open.counter));
        let pref = e.needs_end || e.helpful.is_empty();
        open.push((prio, lm_prio), kind, e.id, Op::Advance, pref);
    }
}

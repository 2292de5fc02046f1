//! The eager search loop: every successor is evaluated when generated.

use super::open::{Novelty, Order, Prio, STALL_EXPANSIONS, TypeQueue, pop_alternating};
use super::{
    Context, Found, Node, Op, Root, SearchStats, estimated_node_bytes, extract, key_of, limit_hit,
    over_bound, push_node,
};
use crate::planner::limits::StopReason;
use crate::planner::state::Step;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Eager greedy best-first search with preferred operators from `root`.
pub(super) fn run(
    mut cx: Context<'_, '_>,
    root: Root,
    stats: &mut SearchStats,
) -> (Option<Found>, StopReason) {
    let (dynamics, query) = (cx.dynamics, cx.query);
    let task = dynamics.task;
    let order = Order::of(query);
    let mut novelty = Novelty::new(task.facts.len());
    let mut nodes = vec![Node {
        state: root.state,
        parent: u32::MAX,
        step: Step::Advance,
        depth: 0,
        accepted: None,
    }];
    let mut helpful_of = vec![(root.h.helpful, root.h.needs_pending_end)];
    type Q = BinaryHeap<Reverse<(Prio, u32)>>;
    let (mut regular, mut preferred): (Q, Q) = (BinaryHeap::new(), BinaryHeap::new());
    let mut types: TypeQueue<u32> = TypeQueue::new();
    regular.push(Reverse((
        order.rank(0, 0, root.time.map_or(0, key_of), 0),
        0,
    )));
    let mut counter = 0u64;
    let mut best_h = root.h.value;
    let mut progress_at = 0u64;
    let mut boost = 0i64;
    let node_bytes = estimated_node_bytes(&nodes[0]);
    let mut turn = 0u64;
    let mut starts = Vec::new();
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
        dynamics.startable(&parent, &mut starts);
        let mut ops: Vec<Op> = starts.iter().copied().map(Op::Start).collect();
        ops.push(Op::Advance);
        for op in ops {
            let child = match op {
                Op::Start(a) => dynamics.start(&parent, a, query.concurrent),
                Op::Advance => dynamics.advance(&parent),
            };
            let Some((state, step)) = child else { continue };
            stats.generated += 1;
            if over_bound(query, &state) || !cx.admit(&state) {
                continue;
            }
            if dynamics.is_goal(&state, query.goal) {
                let goal_id = push_node(&mut nodes, state, id, step, depth, None);
                return (Some(extract(nodes, goal_id)), StopReason::Solved);
            }
            let Some((est, t)) = cx.score(&state, stats) else {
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
            let child_id = push_node(&mut nodes, state, id, step, depth, None);
            if is_pref {
                preferred.push(Reverse((prio, child_id)));
            }
            regular.push(Reverse((prio, child_id)));
            types.push((key, depth), child_id);
            helpful_of.push((est.helpful, est.needs_pending_end));
        }
    }
}

//! Evaluations kept across the searches of one planning call.
//!
//! The bounded searches after a first plan (the polish, `--anytime`) all
//! start from the initial state with the same goal as the first search
//! and differ only in their makespan bound and their order, so each meets
//! many states the first search or an earlier bounded one evaluated. What a state's evaluation computes — its relaxed
//! plan ([`Estimate`]) and its earliest-achiever makespan estimate
//! ([`Relaxed::makespan_left_before`]) — depends on the state alone, not on
//! the bound: the cache answers it again without a propagation. Answers are
//! exactly those the propagations would give (the key is the whole state
//! the heuristics read), so searches expand the same states in the same
//! order with or without it.

use crate::ground::{FactId, GroundTask};
use crate::planner::heuristic::{CostModel, Estimate, Relaxed};
use crate::planner::state::State;
use rustc_hash::FxHashMap;

/// What is known of one state.
#[derive(Default)]
struct Entry {
    /// The relaxed plan: `None` not computed yet, `Some(None)` a dead end.
    estimate: Option<Option<Estimate>>,
    /// The full makespan estimate, once a bounded propagation reached it.
    left: Option<f64>,
    /// The highest limit under which the bounded propagation gave up
    /// (the estimate reaches it, or a goal is unreachable).
    none_at: f64,
}

/// Evaluations of the states met so far, up to a byte budget (past it,
/// new states are evaluated but not kept).
pub struct EvalCache {
    /// The goal the evaluations are for (a query for another one empties
    /// the cache first).
    goal: Vec<FactId>,
    map: FxHashMap<Box<[u64]>, Entry>,
    bytes: usize,
    max_bytes: usize,
}

/// Bytes of one entry besides its key and its relaxed plan's helpful
/// actions: the entry, the boxed key's pointer and length, and the hash
/// table's control byte and slack.
const ENTRY_OVERHEAD: usize = std::mem::size_of::<Entry>() + 16 + 16;

impl EvalCache {
    /// An empty cache that keeps at most about `max_bytes`.
    pub fn new(max_bytes: usize) -> EvalCache {
        EvalCache {
            goal: Vec::new(),
            map: FxHashMap::default(),
            bytes: 0,
            max_bytes,
        }
    }

    /// Bytes the cache holds (counted against the search's memory budget).
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// The relaxed plan of `state` towards `goal` ([`Relaxed::evaluate`]
    /// with unit costs), from the cache when it is there.
    pub fn evaluate(
        &mut self,
        relaxed: &Relaxed,
        task: &GroundTask,
        state: &State,
        goal: &[FactId],
    ) -> Option<Estimate> {
        self.aim_at(goal);
        let key = key_of(state);
        if let Some(Some(est)) = self.map.get(&key).map(|e| &e.estimate) {
            return est.clone();
        }
        let est = relaxed.evaluate(task, state, goal, CostModel::Unit);
        let extra = est.as_ref().map_or(0, |e| e.helpful.len() * 4);
        if let Some(entry) = self.entry(key, extra) {
            entry.estimate = Some(est.clone());
        }
        est
    }

    /// [`Relaxed::makespan_left_before`] of `state` under `limit`, from the
    /// cache when what it knows decides it: a full estimate answers every
    /// limit, a propagation that gave up under a limit answers every lower
    /// one. `goal` must not be empty (an empty goal's answer depends on the
    /// limit beyond the estimate).
    pub fn makespan_left_before(
        &mut self,
        relaxed: &Relaxed,
        task: &GroundTask,
        state: &State,
        goal: &[FactId],
        limit: f64,
    ) -> Option<f64> {
        if goal.is_empty() {
            return relaxed.makespan_left_before(task, state, goal, limit);
        }
        self.aim_at(goal);
        let key = key_of(state);
        if let Some(e) = self.map.get(&key) {
            if let Some(v) = e.left {
                return (state.now + v < limit).then_some(v);
            }
            if e.none_at >= limit {
                return None;
            }
        }
        let left = relaxed.makespan_left_before(task, state, goal, limit);
        if let Some(entry) = self.entry(key, 0) {
            match left {
                Some(v) => entry.left = Some(v),
                None => entry.none_at = entry.none_at.max(limit),
            }
        }
        left
    }

    /// Empties the cache when `goal` is not the one its evaluations are for.
    fn aim_at(&mut self, goal: &[FactId]) {
        if self.goal != goal {
            self.goal = goal.to_vec();
            self.map.clear();
            self.bytes = 0;
        }
    }

    /// The entry of `key`, made when missing and the budget allows
    /// (`extra`: the bytes the caller adds to it).
    fn entry(&mut self, key: Box<[u64]>, extra: usize) -> Option<&mut Entry> {
        let size = key.len() * 8 + ENTRY_OVERHEAD + extra;
        if !self.map.contains_key(&key) {
            if self.bytes + size > self.max_bytes {
                return None;
            }
            self.bytes += size;
        } else {
            self.bytes += extra;
        }
        Some(self.map.entry(key).or_insert_with(|| Entry {
            none_at: f64::NEG_INFINITY,
            ..Entry::default()
        }))
    }
}

/// The whole state the heuristics read: facts, every fluent value, the
/// clock, each running action's start and duration, the next timed
/// literal and the soft goals lost (everything but the makespan so far).
fn key_of(s: &State) -> Box<[u64]> {
    let words = s.facts.words();
    let mut k = Vec::with_capacity(words.len() + s.values.len() + 3 * s.running.len() + 4);
    k.extend_from_slice(words);
    k.extend(s.values.iter().map(|v| v.to_bits()));
    k.push(s.now.to_bits());
    k.push(s.running.len() as u64);
    for r in &s.running {
        k.extend([r.action.0 as u64, r.start.to_bits(), r.duration.to_bits()]);
    }
    k.push(s.next_literal as u64);
    k.extend(
        s.lost_soft
            .iter()
            .enumerate()
            .filter(|(_, l)| **l)
            .map(|(i, _)| 1 << 40 | i as u64),
    );
    k.into_boxed_slice()
}

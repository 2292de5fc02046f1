//! Duplicate detection: the keys states are told apart by, and the closed
//! list.

use crate::ground::Condition;
use crate::planner::state::{Dynamics, EPSILON, State};
use rustc_hash::FxHashMap;

/// Duplicate detection. Keys leave absolute time out (see [`Keyer`]), so
/// a search for any plan keeps the first arrival at a situation. A search
/// under a makespan bound wants the earliest arrival instead: there a state
/// is admitted again when it is reached earlier than before (reopening, as
/// in A*), else the later, first-found path would hide a shorter plan.
pub(super) struct Closed {
    seen: FxHashMap<Box<[u64]>, f64>,
    by_time: bool,
}

impl Closed {
    /// An empty closed list; `by_time` as under a makespan bound.
    pub(super) fn new(by_time: bool) -> Closed {
        Closed {
            seen: FxHashMap::default(),
            by_time,
        }
    }

    /// Records `state` under `key`; whether it is new (or, by time, earlier).
    pub(super) fn admit(&mut self, key: Box<[u64]>, state: &State) -> bool {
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
pub(super) struct Keyer {
    key_fluents: Vec<usize>,
    absolute_time: bool,
}

impl Keyer {
    pub(super) fn new(dynamics: &Dynamics<'_>) -> Keyer {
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

    pub(super) fn key(&self, s: &State) -> Box<[u64]> {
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

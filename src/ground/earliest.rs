//! Earliest achievement times by temporal relaxed reachability, shared by
//! the planner (a hard goal that cannot hold by its deadline makes the task
//! unsolvable; a soft goal that cannot is skipped) and the open-world
//! planner (goals whose deadline cannot be met are left out).
//!
//! Deletes, negative and numeric conditions are ignored and each action
//! may start as soon as its at-start and over-all conditions can hold; its
//! start effects happen then, its end effects its shortest duration later,
//! once its at-end conditions can hold. A generalised Dijkstra over facts
//! gives, for every fact, a time no valid plan can beat.
//!
//! Facts that no action adds change only by timed initial literals, so
//! they hold only inside fixed windows of time (from the initial state or
//! a literal that adds them to the next literal that deletes them). An
//! action that needs such a fact must start (at-start and over-all), end
//! (at-end) or run entirely (over-all) inside one of its windows; that is
//! how a goal whose only achievers close at a timed literal is found to be
//! unreachable by its deadline, or at all.

use super::{FactId, GroundAction, GroundTask};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A time or cost with a total order (`f64::total_cmp`), so that it can
/// key a binary heap: the Dijkstra here and the relaxed-plan heuristic of
/// the planner use it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ordered(pub f64);
impl Eq for Ordered {}
impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// One way an action makes facts true: what it needs before it starts,
/// throughout and before it ends, and what it adds at start and at end. An
/// action gives one event for its unconditional effects and one per
/// conditional effect (whose condition joins the needs of its side).
struct Event {
    start_needs: Vec<FactId>,
    over_all: Vec<FactId>,
    end_needs: Vec<FactId>,
    start_adds: Vec<FactId>,
    end_adds: Vec<FactId>,
    duration: f64,
}

/// For every fact, the earliest time (relative to the task's start) any
/// plan can make it true; infinite when no plan can.
pub fn earliest_times(task: &GroundTask) -> Vec<f64> {
    let n = task.facts.len();
    let windows = Windows::of(task);
    let durations = min_durations(task);
    let mut all = Vec::new();
    for (a, &d) in task.actions.iter().zip(&durations) {
        events(a, d, &mut all);
    }
    let mut reach = Reach {
        time: vec![f64::INFINITY; n],
        heap: BinaryHeap::new(),
        windows,
    };
    for &f in &task.init {
        reach.push(f, 0.0);
    }
    for l in task.timed_literals.iter().filter(|l| l.value) {
        reach.push(l.fact, l.time);
    }
    // Each event waits for every fact it needs.
    let mut missing = vec![0usize; all.len()];
    let mut waiting: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut ready = Vec::new();
    for (i, e) in all.iter().enumerate() {
        let mut needs: Vec<FactId> = e.start_needs.iter().chain(&e.end_needs).copied().collect();
        needs.sort();
        needs.dedup();
        missing[i] = needs.len();
        for f in needs {
            if let Some(w) = waiting.get_mut(f.0 as usize) {
                w.push(i);
            }
        }
        if missing[i] == 0 {
            ready.push(i);
        }
    }
    for i in ready {
        reach.fire(&all[i]);
    }
    let mut done = vec![false; n];
    while let Some(Reverse((Ordered(t), f))) = reach.heap.pop() {
        let k = f as usize;
        if done[k] || t > reach.time[k] {
            continue;
        }
        done[k] = true;
        for i in std::mem::take(&mut waiting[k]) {
            missing[i] -= 1;
            if missing[i] == 0 {
                reach.fire(&all[i]);
            }
        }
    }
    reach.time
}

fn events(a: &GroundAction, duration: f64, out: &mut Vec<Event>) {
    let own = &a.start.eff.add;
    let over_all: Vec<FactId> = a
        .over_all
        .pos
        .iter()
        .filter(|f| !own.contains(f))
        .copied()
        .collect();
    let mut start: Vec<FactId> = a.start.pre.pos.clone();
    start.extend(&over_all);
    let end: Vec<FactId> = a
        .end
        .pre
        .pos
        .iter()
        .filter(|f| !own.contains(f))
        .copied()
        .collect();
    let event = |more_start: &[FactId], more_end: &[FactId], sa: &[FactId], ea: &[FactId]| Event {
        start_needs: start.iter().chain(more_start).copied().collect(),
        over_all: over_all.clone(),
        end_needs: end.iter().chain(more_end).copied().collect(),
        start_adds: sa.to_vec(),
        end_adds: ea.to_vec(),
        duration,
    };
    out.push(event(&[], &[], &a.start.eff.add, &a.end.eff.add));
    for c in &a.start.cond_eff {
        out.push(event(&c.when.pos, &[], &c.effect.add, &[]));
    }
    for c in &a.end.cond_eff {
        out.push(event(&[], &c.when.pos, &[], &c.effect.add));
    }
}

/// The shortest duration of each action: its lower bound evaluated in the
/// initial values when it reads no fluent that some action changes, else 0
/// (a bound over changing fluents could shrink), so the result stays a
/// lower bound.
fn min_durations(task: &GroundTask) -> Vec<f64> {
    let mut written = vec![false; task.fluents.len()];
    for a in &task.actions {
        for snap in [&a.start, &a.end] {
            let effects = std::iter::once(&snap.eff).chain(snap.cond_eff.iter().map(|c| &c.effect));
            for n in effects.flat_map(|e| &e.num) {
                if let Some(w) = written.get_mut(n.fluent.0 as usize) {
                    *w = true;
                }
            }
        }
    }
    task.actions
        .iter()
        .map(|a| {
            let Some(expr) = a.duration.as_ref().and_then(|d| d.min.as_ref()) else {
                return 0.0;
            };
            let mut changes = false;
            expr.for_each_fluent(&mut |f| {
                changes |= written.get(f.0 as usize).copied().unwrap_or(true)
            });
            let v = if changes {
                0.0
            } else {
                expr.eval(&task.init_values, 0.0)
            };
            if v.is_finite() { v.max(0.0) } else { 0.0 }
        })
        .collect()
}

/// The windows of time in which facts that only timed literals change can
/// hold (closed intervals, sorted); `None` for every other fact.
struct Windows(Vec<Option<Vec<(f64, f64)>>>);

impl Windows {
    fn of(task: &GroundTask) -> Windows {
        let mut added = vec![false; task.facts.len()];
        for a in &task.actions {
            for snap in [&a.start, &a.end] {
                let effects =
                    std::iter::once(&snap.eff).chain(snap.cond_eff.iter().map(|c| &c.effect));
                for f in effects.flat_map(|e| &e.add) {
                    added[f.0 as usize] = true;
                }
            }
        }
        let mut out: Vec<Option<Vec<(f64, f64)>>> = vec![None; task.facts.len()];
        let timed: Vec<FactId> = task.timed_literals.iter().map(|l| l.fact).collect();
        for f in timed {
            let k = f.0 as usize;
            if added[k] || out[k].is_some() {
                continue;
            }
            out[k] = Some(windows_of(task, f));
        }
        Windows(out)
    }

    /// The earliest time at or after `t` when every fact of `facts` can
    /// hold (infinite when none).
    fn earliest_at(&self, mut t: f64, facts: &[FactId]) -> f64 {
        'again: loop {
            if !t.is_finite() {
                return f64::INFINITY;
            }
            for f in facts {
                let Some(Some(ws)) = self.0.get(f.0 as usize) else {
                    continue;
                };
                let next = ws
                    .iter()
                    .find(|&&(_, hi)| hi >= t)
                    .map_or(f64::INFINITY, |&(lo, _)| lo.max(t));
                if next > t {
                    t = next;
                    continue 'again;
                }
            }
            return t;
        }
    }

    /// For an action running over `[start, end]` that needs `facts`
    /// throughout: the start of a later window of a fact whose window at
    /// `start` closes before `end`, or `None` when all stay open.
    fn broken_over(&self, start: f64, end: f64, facts: &[FactId]) -> Option<f64> {
        for f in facts {
            let Some(Some(ws)) = self.0.get(f.0 as usize) else {
                continue;
            };
            let open = ws.iter().find(|&&(lo, hi)| lo <= start && start <= hi);
            if open.is_some_and(|&(_, hi)| hi < end) {
                let later = ws.iter().find(|&&(lo, _)| lo > start);
                return Some(later.map_or(f64::INFINITY, |&(lo, _)| lo));
            }
        }
        None
    }
}

/// The windows of a fact that only timed literals change.
fn windows_of(task: &GroundTask, f: FactId) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut open = task.init.contains(&f).then_some(0.0);
    let mut literals: Vec<_> = task.timed_literals.iter().filter(|l| l.fact == f).collect();
    literals.sort_by(|a, b| a.time.total_cmp(&b.time));
    for l in literals {
        match (l.value, open) {
            (true, None) => open = Some(l.time),
            (false, Some(lo)) => {
                out.push((lo, l.time));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(lo) = open {
        out.push((lo, f64::INFINITY));
    }
    out
}

struct Reach {
    time: Vec<f64>,
    heap: BinaryHeap<Reverse<(Ordered, u32)>>,
    windows: Windows,
}

impl Reach {
    fn push(&mut self, f: FactId, t: f64) {
        if let Some(slot) = self.time.get_mut(f.0 as usize)
            && t < *slot
        {
            *slot = t;
            self.heap.push(Reverse((Ordered(t), f.0)));
        }
    }

    fn latest(&self, fs: &[FactId]) -> f64 {
        fs.iter()
            .map(|f| {
                self.time
                    .get(f.0 as usize)
                    .copied()
                    .unwrap_or(f64::INFINITY)
            })
            .fold(0.0_f64, f64::max)
    }

    /// Schedules an event whose needs are all reached: it starts when its
    /// start needs can hold (inside their windows) and ends its duration
    /// later, or when its end needs can hold if that is later; an over-all
    /// need whose window closes before the end moves the start to its next
    /// window.
    fn fire(&mut self, e: &Event) {
        let mut start = self.latest(&e.start_needs);
        let end = loop {
            start = self.windows.earliest_at(start, &e.start_needs);
            if !start.is_finite() {
                return;
            }
            let end = (start + e.duration).max(self.latest(&e.end_needs));
            let end = self.windows.earliest_at(end, &e.end_needs);
            if !end.is_finite() {
                return;
            }
            match self.windows.broken_over(start, end, &e.over_all) {
                Some(next) => start = next,
                None => break end,
            }
        };
        for &f in &e.start_adds {
            self.push(f, start);
        }
        for &f in &e.end_adds {
            self.push(f, end);
        }
    }
}

/// Times closer than this are the same (the planner's `SAME_TIME`).
const SAME_TIME: f64 = 1e-7;

/// A hard goal fact that temporal relaxed reachability proves cannot hold
/// in time: not by its deadline, or (timed literals closing the windows its
/// achievers need) never.
#[derive(Clone, Debug, PartialEq)]
pub struct LateGoal {
    /// The goal fact.
    pub fact: FactId,
    /// Its deadline, if it has one.
    pub deadline: Option<f64>,
    /// The earliest time it can hold (infinite: never).
    pub earliest: f64,
}

impl LateGoal {
    /// The reason, for a report of unsolvability.
    pub fn describe(&self, task: &GroundTask) -> String {
        let name = task.fact_name(self.fact);
        let fmt = crate::ground::expr::fmt_num;
        match (self.deadline, self.earliest.is_finite()) {
            (Some(d), true) => format!(
                "goal {name} must hold by its deadline {} but cannot hold before {}: even \
                 ignoring deletes, the actions that reach it take that long",
                fmt(d),
                fmt(self.earliest)
            ),
            (Some(d), false) => format!(
                "goal {name} (deadline {}) can never hold: the timed initial literals close \
                 the windows in which the actions that reach it could run",
                fmt(d)
            ),
            (None, _) => format!(
                "goal {name} can never hold: the timed initial literals close the windows in \
                 which the actions that reach it could run"
            ),
        }
    }
}

/// The hard goal facts (of the goal and of goal deadlines) that cannot
/// hold in time, by [`earliest_times`]; empty when the task has neither
/// deadlines nor timed literals (plain relaxed reachability decides then).
pub fn late_goals(task: &GroundTask) -> Vec<LateGoal> {
    if task.goal_deadlines.is_empty() && task.timed_literals.is_empty() {
        return Vec::new();
    }
    let times = earliest_times(task);
    let at = |f: FactId| times.get(f.0 as usize).copied().unwrap_or(f64::INFINITY);
    let mut late = Vec::new();
    for d in &task.goal_deadlines {
        if at(d.fact) > d.deadline + SAME_TIME {
            late.push(LateGoal {
                fact: d.fact,
                deadline: Some(d.deadline),
                earliest: at(d.fact),
            });
        }
    }
    for &f in &task.goal.pos {
        if !at(f).is_finite() && !late.iter().any(|l| l.fact == f) {
            late.push(LateGoal {
                fact: f,
                deadline: None,
                earliest: f64::INFINITY,
            });
        }
    }
    late
}

//! The temporal relaxed-planning-graph heuristic (FF-style relaxed plans).
//!
//! Each durative action is compressed into one relaxed operator that needs
//! its at-start, over-all and at-end conditions (except those its own start
//! achieves) and achieves both its start and end effects; deletes and
//! numeric conditions are ignored. Pending ends of running actions are free
//! achievers, so a state that is halfway through a required-concurrency
//! pattern sees the effects it is waiting for. Costs are unit (for search)
//! or action costs (for choosing soft goals); the relaxed plan is extracted
//! from best supporters of an additive cost propagation, and its first
//! layer gives the helpful actions (preferred operators).

use super::lists::Lists;
use super::state::State;
use crate::ground::{ActionId, FactId, GroundTask};
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A relaxed operator: a durative action compressed (its start, over-all
/// and end conditions needed at once, less what its own start adds; all its
/// adds at once), or one conditional effect of it.
#[derive(Clone, Debug)]
pub(super) struct RelaxedOp {
    pub(super) pre: Vec<u32>,
    pub(super) add: Vec<u32>,
    pub(super) action: ActionId,
}

/// The compressed delete relaxation of `task`'s actions, which the relaxed
/// plan and landmark generation ([`super::landmarks`]) both explore: one
/// operator per action, then one per conditional effect (the action's
/// conditions and the effect's).
pub(super) fn compressed_ops(task: &GroundTask) -> Vec<RelaxedOp> {
    let mut ops = Vec::new();
    for (i, a) in task.actions.iter().enumerate() {
        let own = &a.start.eff.add;
        let mut pre: Vec<u32> = a.start.pre.pos.iter().map(|f| f.0).collect();
        pre.extend(
            a.over_all
                .pos
                .iter()
                .chain(&a.end.pre.pos)
                .filter(|f| !own.contains(f))
                .map(|f| f.0),
        );
        pre.sort_unstable();
        pre.dedup();
        let mut add: Vec<u32> = own.iter().chain(&a.end.eff.add).map(|f| f.0).collect();
        add.sort_unstable();
        add.dedup();
        let action = ActionId(i as u32);
        let conditional = a.start.cond_eff.iter().chain(&a.end.cond_eff);
        let conditional: Vec<RelaxedOp> = conditional
            .map(|ce| {
                let mut p = pre.clone();
                p.extend(ce.when.pos.iter().map(|f| f.0));
                p.sort_unstable();
                p.dedup();
                RelaxedOp {
                    pre: p,
                    add: ce.effect.add.iter().map(|f| f.0).collect(),
                    action,
                }
            })
            .collect();
        ops.push(RelaxedOp { pre, add, action });
        ops.extend(conditional);
    }
    ops
}

/// The relaxed task, built once per ground task.
pub struct Relaxed {
    ops: Vec<RelaxedOp>,
    /// Each fact's operators (those with it among their conditions) and
    /// each operator's adds, back to back: the propagation's two walks.
    by_pre: Lists,
    adds: Lists,
    /// The operators without conditions (they fire first in every state).
    unconditional: Vec<u32>,
    /// Each operator's count before a propagation: no cost yet, all its
    /// conditions unsatisfied.
    fresh: Vec<OpCount>,
    /// Each operator's cost under [`CostModel::Unit`] and
    /// [`CostModel::Metric`] (0 for artificial actions).
    unit_cost: Vec<f64>,
    metric_cost: Vec<f64>,
    /// Buffers of the cost propagation and relaxed-plan extraction, kept
    /// between calls (they run once per evaluated state).
    work: RefCell<Work>,
    /// Facts each action's end adds (pending-end achievers).
    end_adds: Vec<Vec<u32>>,
    /// The same actions split at their start and end, for the makespan
    /// estimates: `timed[o]` is `ops[o]` split.
    timed: Vec<TimedOp>,
    timed_by_pre: Lists,
    /// The timed operators without conditions.
    timed_unconditional: Vec<u32>,
    /// Each timed operator's count before a propagation.
    timed_fresh: Vec<OpCount>,
    /// Each action's duration when no numeric effect can change it (0 for
    /// instantaneous actions); `None` when it must be read in the state.
    fixed_duration: Vec<Option<f64>>,
    /// Buffers of the makespan estimate, kept between calls (it runs once
    /// per evaluated state).
    scratch: RefCell<Scratch>,
    n_facts: usize,
}

/// What a propagation knows of one operator: the sum (h_add) or the
/// maximum (the makespan estimate) of its satisfied conditions' values,
/// and how many of its conditions are not yet settled; side by side, so
/// that settling a fact touches one place per operator.
#[derive(Clone, Copy, Debug, Default)]
struct OpCount {
    value: f64,
    unsat: u32,
}

/// Reused buffers of [`Relaxed::makespan_left`].
#[derive(Default)]
struct Scratch {
    time: Vec<f64>,
    counts: Vec<OpCount>,
    done: Vec<bool>,
    is_goal: Vec<bool>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

/// Reused buffers of [`Relaxed::propagate`] and [`Relaxed::extract`]: a
/// call resets them instead of allocating, so an evaluation allocates
/// nothing but its result.
#[derive(Default)]
struct Work {
    cost: Vec<f64>,
    support: Vec<u32>,
    counts: Vec<OpCount>,
    done: Vec<bool>,
    is_goal: Vec<bool>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    marked_op: Vec<bool>,
    seen: Vec<bool>,
    counted: Vec<bool>,
    stack: Vec<u32>,
    /// When each operator fired in the last propagation (a sequence
    /// number; read only for operators of the relaxed plan, which all
    /// fired in it, so it is never reset).
    fired: Vec<u32>,
    /// The relaxed plan's operators, in the order they were marked.
    plan_ops: Vec<u32>,
    /// The relaxed schedule's time of each fact its plan achieves
    /// (written before it is read, never reset).
    fact_time: Vec<f64>,
}

/// `x` as an integer that orders like [`f64::total_cmp`] (the heaps
/// compare integers instead of floats); [`from_key`] inverts it exactly.
fn to_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | 1 << 63 }
}

/// The inverse of [`to_key`].
fn from_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// A relaxed action for the makespan estimate: it may start once its
/// at-start and over-all conditions hold (the part its own start does not
/// establish); its start effects hold at once, its end effects after its
/// duration.
#[derive(Clone, Debug)]
struct TimedOp {
    pre: Vec<u32>,
    start_add: Vec<u32>,
    end_add: Vec<u32>,
    action: ActionId,
}

/// Per-operator costs for [`Relaxed::evaluate`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CostModel {
    /// Every real action costs 1 (search guidance).
    Unit,
    /// Actions cost their metric cost (goal selection).
    Metric,
}

/// The result of one evaluation.
#[derive(Clone, Debug, Default)]
pub struct Estimate {
    /// Number of real actions in the relaxed plan (or their summed metric
    /// cost under [`CostModel::Metric`]).
    pub value: f64,
    /// Actions of the relaxed plan applicable in the state.
    pub helpful: Vec<ActionId>,
    /// Whether the relaxed plan relies on an end of a running action.
    pub needs_pending_end: bool,
    /// How long after the state's `now` the relaxed plan's last goal
    /// holds when each of its actions starts as soon as its plan
    /// supporters give its start conditions (see
    /// [`Relaxed::schedule_plan`]): never below
    /// [`Relaxed::makespan_left`], which takes the earliest achiever of
    /// each fact instead of the plan's.
    pub time_left: f64,
}

const NO_SUPPORT: u32 = u32::MAX;
const PENDING: u32 = u32::MAX - 1;

impl Relaxed {
    /// Builds the relaxed operators of `task`.
    pub fn new(task: &GroundTask) -> Relaxed {
        let n_facts = task.facts.len();
        let ops = compressed_ops(task);
        let end_adds = task
            .actions
            .iter()
            .map(|a| {
                let mut ea: Vec<u32> = a.end.eff.add.iter().map(|f| f.0).collect();
                for ce in &a.end.cond_eff {
                    ea.extend(ce.effect.add.iter().map(|f| f.0));
                }
                ea
            })
            .collect();
        let by_pre = Lists::inverse(n_facts, ops.len(), |o| &ops[o].pre);
        let timed = timed_ops(task);
        debug_assert!(timed.iter().zip(&ops).all(|(t, o)| t.action == o.action));
        debug_assert_eq!(timed.len(), ops.len());
        let timed_by_pre = Lists::inverse(n_facts, timed.len(), |o| &timed[o].pre);
        let fresh = |pre: &[u32]| OpCount {
            value: 0.0,
            unsat: pre.len() as u32,
        };
        let unconditional = |pres: &mut dyn Iterator<Item = &[u32]>| -> Vec<u32> {
            let ids = pres.enumerate().filter(|(_, p)| p.is_empty());
            ids.map(|(o, _)| o as u32).collect()
        };
        let cost_of = |op: &RelaxedOp, model: CostModel| {
            let a = task.action(op.action);
            match model {
                _ if a.artificial => 0.0,
                CostModel::Unit => 1.0,
                CostModel::Metric => a.cost.max(0.0) + 1e-3,
            }
        };
        Relaxed {
            unit_cost: ops.iter().map(|o| cost_of(o, CostModel::Unit)).collect(),
            metric_cost: ops.iter().map(|o| cost_of(o, CostModel::Metric)).collect(),
            work: RefCell::new(Work::default()),
            adds: Lists::new(ops.iter().map(|o| o.add.as_slice())),
            unconditional: unconditional(&mut ops.iter().map(|o| o.pre.as_slice())),
            fresh: ops.iter().map(|o| fresh(&o.pre)).collect(),
            ops,
            by_pre,
            end_adds,
            timed_unconditional: unconditional(&mut timed.iter().map(|o| o.pre.as_slice())),
            timed_fresh: timed.iter().map(|o| fresh(&o.pre)).collect(),
            timed,
            timed_by_pre,
            fixed_duration: fixed_durations(task),
            scratch: RefCell::new(Scratch::default()),
            n_facts,
        }
    }

    /// The duration of action `a` in state `s` (0 when undefined).
    fn duration_in(&self, task: &GroundTask, a: ActionId, s: &State) -> f64 {
        self.fixed_duration[a.0 as usize].unwrap_or_else(|| {
            task.action(a)
                .duration
                .as_ref()
                .and_then(|b| b.choose(&s.values))
                .unwrap_or(0.0)
        })
    }

    /// A temporal relaxed estimate of how long after `s.now` the last goal
    /// of `goal` can hold at the earliest (h_max over time: each fact's
    /// earliest time is the earliest end of an achiever whose conditions
    /// hold by its start; pending ends of running actions arrive when they
    /// end). Durations are those chosen in `s`, so it is a lower bound only
    /// where durations do not shrink later; deletes, mutexes and numeric
    /// conditions are ignored. `goal` must be sorted. `None` when a goal is
    /// relaxed-unreachable.
    pub fn makespan_left(&self, task: &GroundTask, s: &State, goal: &[FactId]) -> Option<f64> {
        self.makespan_left_before(task, s, goal, f64::INFINITY)
    }

    /// [`Relaxed::makespan_left`] when the last goal can hold before the
    /// absolute time `limit` (`s.now` plus the estimate below it), else
    /// `None`. Facts settle in the order of their times, so the
    /// propagation gives up at the first fact settled at or after `limit`:
    /// a state that cannot beat a makespan bound costs only the part of
    /// the propagation below the bound, and the answer is the same as
    /// comparing the full estimate with `limit`.
    pub fn makespan_left_before(
        &self,
        task: &GroundTask,
        s: &State,
        goal: &[FactId],
        limit: f64,
    ) -> Option<f64> {
        let mut scratch = self.scratch.borrow_mut();
        let Scratch {
            time,
            counts,
            done,
            is_goal,
            heap,
        } = &mut *scratch;
        time.clear();
        time.resize(self.n_facts, f64::INFINITY);
        done.clear();
        done.resize(self.n_facts, false);
        is_goal.clear();
        is_goal.resize(self.n_facts, false);
        counts.clear();
        counts.extend_from_slice(&self.timed_fresh);
        heap.clear();
        let reach = |f: u32, t: f64, time: &mut Vec<f64>, heap: &mut BinaryHeap<_>| {
            if t < time[f as usize] {
                time[f as usize] = t;
                heap.push(Reverse((to_key(t), f)));
            }
        };
        let fire = |o: usize, at: f64, time: &mut Vec<f64>, heap: &mut BinaryHeap<_>| {
            let op = &self.timed[o];
            let d = self.duration_in(task, op.action, s);
            for &f in &op.start_add {
                reach(f, at, time, heap);
            }
            for &f in &op.end_add {
                reach(f, at + d, time, heap);
            }
        };
        let mut goals_left = goal.len();
        for g in goal {
            is_goal[g.0 as usize] = true;
        }
        let mut latest = 0.0f64;
        // The state's facts hold at time 0, before anything the heap can
        // hold: they are settled without going through it (the times, a
        // unique fixpoint, are the same).
        for f in s.facts.iter() {
            time[f.0 as usize] = 0.0;
        }
        for r in &s.running {
            let left = (r.end() - s.now).max(0.0);
            for &f in &self.end_adds[r.action.0 as usize] {
                reach(f, left, time, heap);
            }
        }
        for &o in &self.timed_unconditional {
            fire(o as usize, 0.0, time, heap);
        }
        let settled = s.facts.iter().map(|f| (0.0, f.0));
        let mut settled = settled.peekable();
        loop {
            let (t, f) = if let Some(next) = settled.next() {
                next
            } else {
                match heap.pop() {
                    Some(Reverse((t, f))) => (from_key(t), f),
                    None => break,
                }
            };
            let fi = f as usize;
            if done[fi] || t > time[fi] {
                continue;
            }
            if s.now + t >= limit {
                return None;
            }
            done[fi] = true;
            if is_goal[fi] {
                latest = latest.max(t);
                goals_left -= 1;
                if goals_left == 0 {
                    return Some(latest);
                }
            }
            for &o in self.timed_by_pre.get(fi) {
                let count = &mut counts[o as usize];
                count.value = count.value.max(t);
                count.unsat -= 1;
                if count.unsat == 0 {
                    let ready = count.value;
                    fire(o as usize, ready, time, heap);
                }
            }
        }
        (goals_left == 0 && s.now + latest < limit).then_some(latest)
    }

    /// [`Relaxed::makespan_left`] from `s` when it is a lower bound on the
    /// makespan of every plan from `s`: when no action's duration can
    /// change (they are fixed by the task, see [`fixed_durations`]).
    pub fn makespan_lower_bound(
        &self,
        task: &GroundTask,
        s: &State,
        goal: &[FactId],
    ) -> Option<f64> {
        if self.fixed_duration.iter().any(Option::is_none) {
            return None;
        }
        self.makespan_left(task, s, goal)
    }

    /// The relaxed plan estimate for reaching `goal` from `s`, or `None`
    /// when some goal fact is relaxed-unreachable (a dead end).
    pub fn evaluate(
        &self,
        task: &GroundTask,
        s: &State,
        goal: &[FactId],
        model: CostModel,
    ) -> Option<Estimate> {
        let mut work = self.work.borrow_mut();
        self.propagate(&mut work, s, model, Some(goal));
        if goal.iter().any(|g| !work.cost[g.0 as usize].is_finite()) {
            return None;
        }
        Some(self.extract(&mut work, task, s, goal, model))
    }

    /// Goal facts that are unreachable from `s` even ignoring deletes.
    pub fn unreachable(&self, s: &State, goal: &[FactId]) -> Vec<FactId> {
        let mut work = self.work.borrow_mut();
        self.propagate(&mut work, s, CostModel::Unit, None);
        goal.iter()
            .copied()
            .filter(|g| !work.cost[g.0 as usize].is_finite())
            .collect()
    }

    /// Which facts are relaxed-reachable from `s`.
    pub fn reachable(&self, s: &State) -> Vec<bool> {
        let mut work = self.work.borrow_mut();
        self.propagate(&mut work, s, CostModel::Unit, None);
        work.cost.iter().map(|c| c.is_finite()).collect()
    }

    /// Additive cost propagation (h_add) from `s` into `work.cost` and
    /// `work.support`, best first; with `goal`, it stops once every goal
    /// fact is settled. Equal costs settle in fact order, so ties between
    /// supporters go to the first one fired.
    fn propagate(&self, work: &mut Work, s: &State, model: CostModel, goal: Option<&[FactId]>) {
        let op_cost_of = match model {
            CostModel::Unit => &self.unit_cost,
            CostModel::Metric => &self.metric_cost,
        };
        let Work {
            cost,
            support,
            counts,
            done,
            is_goal,
            heap,
            fired,
            ..
        } = work;
        fired.resize(self.ops.len(), 0);
        let mut sequence = 0u32;
        cost.clear();
        cost.resize(self.n_facts, f64::INFINITY);
        support.clear();
        support.resize(self.n_facts, NO_SUPPORT);
        counts.clear();
        counts.extend_from_slice(&self.fresh);
        done.clear();
        done.resize(self.n_facts, false);
        heap.clear();
        for f in s.facts.iter() {
            cost[f.0 as usize] = 0.0;
        }
        for r in &s.running {
            for &f in &self.end_adds[r.action.0 as usize] {
                if cost[f as usize] > 0.0 {
                    cost[f as usize] = 0.0;
                    support[f as usize] = PENDING;
                    heap.push(Reverse((to_key(0.0), f)));
                }
            }
        }
        let fire = |o: usize,
                    c: f64,
                    cost: &mut Vec<f64>,
                    support: &mut Vec<u32>,
                    heap: &mut BinaryHeap<_>| {
            let total = c + op_cost_of[o];
            for &f in self.adds.get(o) {
                if total < cost[f as usize] {
                    cost[f as usize] = total;
                    support[f as usize] = o as u32;
                    heap.push(Reverse((to_key(total), f)));
                }
            }
        };
        for &o in &self.unconditional {
            fired[o as usize] = sequence;
            sequence += 1;
            fire(o as usize, 0.0, cost, support, heap);
        }
        is_goal.clear();
        is_goal.resize(self.n_facts, false);
        let mut goals_left = goal.map(|g| g.iter().filter(|f| cost[f.0 as usize] != 0.0).count());
        for g in goal.unwrap_or_default() {
            is_goal[g.0 as usize] = true;
        }
        // The state's facts cost 0: they are taken in order between the
        // heap's entries of cost 0 without going through it (the order is
        // the heap's: by cost, then by fact).
        let zero = to_key(0.0);
        let mut in_state = s.facts.iter().map(|f| f.0).peekable();
        loop {
            let from_state = match (in_state.peek(), heap.peek()) {
                (Some(&f), Some(&Reverse(top))) => (zero, f) < top,
                (Some(_), None) => true,
                (None, _) => false,
            };
            let (key, f) = if from_state {
                (zero, in_state.next().unwrap_or_default())
            } else {
                match heap.pop() {
                    Some(Reverse(entry)) => entry,
                    None => break,
                }
            };
            let c = from_key(key);
            let fi = f as usize;
            if done[fi] || c > cost[fi] {
                continue;
            }
            done[fi] = true;
            if let Some(left) = goals_left.as_mut()
                && c > 0.0
                && is_goal[fi]
            {
                *left -= 1;
                if *left == 0 {
                    break;
                }
            }
            for &o in self.by_pre.get(fi) {
                let count = &mut counts[o as usize];
                count.value += c;
                count.unsat -= 1;
                if count.unsat == 0 {
                    let base = count.value;
                    fired[o as usize] = sequence;
                    sequence += 1;
                    fire(o as usize, base, cost, support, heap);
                }
            }
        }
    }

    /// The relaxed plan of the best supporters in `work` (after
    /// [`Relaxed::propagate`]): its actions counted once each, and those
    /// applicable in `s` as helpful actions.
    fn extract(
        &self,
        work: &mut Work,
        task: &GroundTask,
        s: &State,
        goal: &[FactId],
        model: CostModel,
    ) -> Estimate {
        let Work {
            support,
            marked_op,
            seen,
            counted,
            stack,
            plan_ops,
            ..
        } = work;
        plan_ops.clear();
        marked_op.clear();
        marked_op.resize(self.ops.len(), false);
        seen.clear();
        seen.resize(self.n_facts, false);
        counted.clear();
        counted.resize(task.actions.len(), false);
        stack.clear();
        stack.extend(goal.iter().map(|g| g.0));
        let mut est = Estimate::default();
        while let Some(f) = stack.pop() {
            let fi = f as usize;
            if seen[fi] || s.facts.contains(FactId(f)) {
                continue;
            }
            seen[fi] = true;
            match support[fi] {
                NO_SUPPORT => {}
                PENDING => est.needs_pending_end = true,
                o => {
                    let o = o as usize;
                    if marked_op[o] {
                        continue;
                    }
                    marked_op[o] = true;
                    plan_ops.push(o as u32);
                    let op = &self.ops[o];
                    let action = &mut counted[op.action.0 as usize];
                    if !*action {
                        *action = true;
                        est.value += match model {
                            CostModel::Unit => self.unit_cost[o],
                            CostModel::Metric => task.action(op.action).cost.max(0.0),
                        };
                    }
                    if op.pre.iter().all(|p| s.facts.contains(FactId(*p))) {
                        est.helpful.push(op.action);
                    }
                    stack.extend(&op.pre);
                }
            }
        }
        est.helpful.sort();
        est.helpful.dedup();
        if task.is_temporal() {
            est.time_left = self.schedule_plan(work, task, s, goal);
        }
        est
    }

    /// The relaxed plan in `work` (after [`Relaxed::extract`]) scheduled
    /// as early as its own supports allow: each operator starts once the
    /// facts of its split form ([`TimedOp`]: at-start and over-all
    /// conditions) hold, its start effects hold then and its end effects
    /// after its duration in `s`; state facts hold at once, pending ends
    /// when their action ends. Returns when the last of `goal` holds. A
    /// critical path over the plan, linear in its size: operators are
    /// taken in the order they fired, after each of their supporters.
    fn schedule_plan(&self, work: &mut Work, task: &GroundTask, s: &State, goal: &[FactId]) -> f64 {
        let Work {
            support,
            fired,
            plan_ops,
            fact_time,
            ..
        } = work;
        plan_ops.sort_unstable_by_key(|&o| fired[o as usize]);
        fact_time.resize(self.n_facts, 0.0);
        let time_of = |f: u32, fact_time: &[f64]| match support[f as usize] {
            NO_SUPPORT => 0.0,
            PENDING => self.pending_end(s, f),
            _ => fact_time[f as usize],
        };
        for &o in plan_ops.iter() {
            let op = &self.timed[o as usize];
            let start = op
                .pre
                .iter()
                .map(|&p| time_of(p, fact_time))
                .fold(0.0, f64::max);
            let end = start + self.duration_in(task, op.action, s);
            // Start effects last: a fact both ends add holds from the start.
            for (adds, at) in [(&op.end_add, end), (&op.start_add, start)] {
                for &f in adds {
                    if support[f as usize] == o {
                        fact_time[f as usize] = at;
                    }
                }
            }
        }
        goal.iter()
            .map(|g| time_of(g.0, fact_time))
            .fold(0.0, f64::max)
    }

    /// How long after `s.now` the first running action whose end adds
    /// `f` ends.
    fn pending_end(&self, s: &State, f: u32) -> f64 {
        s.running
            .iter()
            .filter(|r| self.end_adds[r.action.0 as usize].contains(&f))
            .map(|r| (r.end() - s.now).max(0.0))
            .fold(f64::INFINITY, f64::min)
    }
}
/// Each action's duration when its bounds read no fluent that a numeric
/// effect changes (then it is the same in every state), else `None`.
fn fixed_durations(task: &GroundTask) -> Vec<Option<f64>> {
    let mut changed = vec![false; task.fluents.len()];
    for a in &task.actions {
        for snap in [&a.start, &a.end] {
            let effects = std::iter::once(&snap.eff).chain(snap.cond_eff.iter().map(|c| &c.effect));
            for e in effects {
                for n in &e.num {
                    if let Some(c) = changed.get_mut(n.fluent.0 as usize) {
                        *c = true;
                    }
                }
            }
        }
    }
    task.actions
        .iter()
        .map(|a| {
            let Some(bounds) = &a.duration else {
                return Some(0.0);
            };
            let mut reads_changed = false;
            for e in bounds.min.iter().chain(&bounds.max) {
                e.for_each_fluent(&mut |f| {
                    reads_changed |= changed.get(f.0 as usize).is_none_or(|c| *c);
                });
            }
            (!reads_changed).then(|| bounds.choose(&task.init_values).unwrap_or(0.0))
        })
        .collect()
}

/// Splits each action (and each of its conditional effects) into a
/// [`TimedOp`].
fn timed_ops(task: &GroundTask) -> Vec<TimedOp> {
    let ids = |fs: &[FactId]| -> Vec<u32> { fs.iter().map(|f| f.0).collect() };
    let mut out = Vec::new();
    for (i, a) in task.actions.iter().enumerate() {
        let own = &a.start.eff.add;
        let mut pre = ids(&a.start.pre.pos);
        pre.extend(
            a.over_all
                .pos
                .iter()
                .filter(|f| !own.contains(f))
                .map(|f| f.0),
        );
        pre.sort_unstable();
        pre.dedup();
        let action = ActionId(i as u32);
        out.push(TimedOp {
            pre: pre.clone(),
            start_add: ids(own),
            end_add: ids(&a.end.eff.add),
            action,
        });
        for (ce, at_end) in a
            .start
            .cond_eff
            .iter()
            .map(|c| (c, false))
            .chain(a.end.cond_eff.iter().map(|c| (c, true)))
        {
            let mut p = pre.clone();
            p.extend(ce.when.pos.iter().map(|f| f.0));
            p.sort_unstable();
            p.dedup();
            let add = ids(&ce.effect.add);
            let (start_add, end_add) = if at_end {
                (Vec::new(), add)
            } else {
                (add, Vec::new())
            };
            out.push(TimedOp {
                pre: p,
                start_add,
                end_add,
                action,
            });
        }
    }
    out
}

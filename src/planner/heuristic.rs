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

use super::state::State;
use crate::ground::{ActionId, FactId, GroundTask};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Clone, Debug)]
struct RelaxedOp {
    pre: Vec<u32>,
    add: Vec<u32>,
    action: ActionId,
}

/// The relaxed task, built once per ground task.
pub struct Relaxed {
    ops: Vec<RelaxedOp>,
    by_pre: Vec<Vec<u32>>,
    /// Facts each action's end adds (pending-end achievers).
    end_adds: Vec<Vec<u32>>,
    n_facts: usize,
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
}

#[derive(Clone, Copy, PartialEq)]
struct Cost(f64);
impl Eq for Cost {}
impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

const NO_SUPPORT: u32 = u32::MAX;
const PENDING: u32 = u32::MAX - 1;

impl Relaxed {
    /// Builds the relaxed operators of `task`.
    pub fn new(task: &GroundTask) -> Relaxed {
        let n_facts = task.facts.len();
        let mut ops = Vec::new();
        let mut end_adds = Vec::new();
        for (i, a) in task.actions.iter().enumerate() {
            let own: Vec<FactId> = a.start.eff.add.clone();
            let mut pre: Vec<u32> = a.start.pre.pos.iter().map(|f| f.0).collect();
            for f in a.over_all.pos.iter().chain(&a.end.pre.pos) {
                if !own.contains(f) {
                    pre.push(f.0);
                }
            }
            pre.sort_unstable();
            pre.dedup();
            let mut add: Vec<u32> = a
                .start
                .eff
                .add
                .iter()
                .chain(&a.end.eff.add)
                .map(|f| f.0)
                .collect();
            add.sort_unstable();
            add.dedup();
            ops.push(RelaxedOp {
                pre: pre.clone(),
                add,
                action: ActionId(i as u32),
            });
            for ce in a.start.cond_eff.iter().chain(&a.end.cond_eff) {
                let mut p = pre.clone();
                p.extend(ce.when.pos.iter().map(|f| f.0));
                p.sort_unstable();
                p.dedup();
                ops.push(RelaxedOp {
                    pre: p,
                    add: ce.effect.add.iter().map(|f| f.0).collect(),
                    action: ActionId(i as u32),
                });
            }
            let mut ea: Vec<u32> = a.end.eff.add.iter().map(|f| f.0).collect();
            for ce in &a.end.cond_eff {
                ea.extend(ce.effect.add.iter().map(|f| f.0));
            }
            end_adds.push(ea);
        }
        let mut by_pre = vec![Vec::new(); n_facts];
        for (o, op) in ops.iter().enumerate() {
            for &p in &op.pre {
                by_pre[p as usize].push(o as u32);
            }
        }
        Relaxed {
            ops,
            by_pre,
            end_adds,
            n_facts,
        }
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
        let (cost, support) = self.propagate(task, s, model, Some(goal));
        if goal.iter().any(|g| !cost[g.0 as usize].is_finite()) {
            return None;
        }
        Some(self.extract(task, s, goal, &support, model))
    }

    /// Goal facts that are unreachable from `s` even ignoring deletes.
    pub fn unreachable(&self, task: &GroundTask, s: &State, goal: &[FactId]) -> Vec<FactId> {
        let (cost, _) = self.propagate(task, s, CostModel::Unit, None);
        goal.iter()
            .copied()
            .filter(|g| !cost[g.0 as usize].is_finite())
            .collect()
    }

    /// Which facts are relaxed-reachable from `s`.
    pub fn reachable(&self, task: &GroundTask, s: &State) -> Vec<bool> {
        let (cost, _) = self.propagate(task, s, CostModel::Unit, None);
        cost.iter().map(|c| c.is_finite()).collect()
    }

    fn op_cost(&self, task: &GroundTask, o: usize, model: CostModel) -> f64 {
        let a = task.action(self.ops[o].action);
        if a.artificial {
            return 0.0;
        }
        match model {
            CostModel::Unit => 1.0,
            CostModel::Metric => a.cost.max(0.0) + 1e-3,
        }
    }

    fn propagate(
        &self,
        task: &GroundTask,
        s: &State,
        model: CostModel,
        goal: Option<&[FactId]>,
    ) -> (Vec<f64>, Vec<u32>) {
        let mut cost = vec![f64::INFINITY; self.n_facts];
        let mut support = vec![NO_SUPPORT; self.n_facts];
        let mut unsat: Vec<u32> = self.ops.iter().map(|o| o.pre.len() as u32).collect();
        let mut op_cost = vec![0.0f64; self.ops.len()];
        let mut heap = BinaryHeap::new();
        for f in s.facts.iter() {
            cost[f.0 as usize] = 0.0;
            heap.push(Reverse((Cost(0.0), f.0)));
        }
        for r in &s.running {
            for &f in &self.end_adds[r.action.0 as usize] {
                if cost[f as usize] > 0.0 {
                    cost[f as usize] = 0.0;
                    support[f as usize] = PENDING;
                    heap.push(Reverse((Cost(0.0), f)));
                }
            }
        }
        let fire = |o: usize,
                    c: f64,
                    cost: &mut Vec<f64>,
                    support: &mut Vec<u32>,
                    heap: &mut BinaryHeap<_>| {
            let total = c + self.op_cost(task, o, model);
            for &f in &self.ops[o].add {
                if total < cost[f as usize] {
                    cost[f as usize] = total;
                    support[f as usize] = o as u32;
                    heap.push(Reverse((Cost(total), f)));
                }
            }
        };
        for o in 0..self.ops.len() {
            if self.ops[o].pre.is_empty() {
                fire(o, 0.0, &mut cost, &mut support, &mut heap);
            }
        }
        let mut goals_left = goal.map(|g| g.iter().filter(|f| cost[f.0 as usize] != 0.0).count());
        let mut done = vec![false; self.n_facts];
        while let Some(Reverse((Cost(c), f))) = heap.pop() {
            let fi = f as usize;
            if done[fi] || c > cost[fi] {
                continue;
            }
            done[fi] = true;
            if let (Some(left), Some(g)) = (goals_left.as_mut(), goal)
                && c > 0.0
                && g.contains(&FactId(f))
            {
                *left -= 1;
                if *left == 0 {
                    break;
                }
            }
            for &o in &self.by_pre[fi] {
                let o = o as usize;
                op_cost[o] += c;
                unsat[o] -= 1;
                if unsat[o] == 0 {
                    let base = op_cost[o];
                    fire(o, base, &mut cost, &mut support, &mut heap);
                }
            }
        }
        (cost, support)
    }

    fn extract(
        &self,
        task: &GroundTask,
        s: &State,
        goal: &[FactId],
        support: &[u32],
        model: CostModel,
    ) -> Estimate {
        let mut marked_op = vec![false; self.ops.len()];
        let mut seen = vec![false; self.n_facts];
        let mut stack: Vec<u32> = goal.iter().map(|g| g.0).collect();
        let mut est = Estimate::default();
        let mut counted_action = std::collections::HashSet::new();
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
                    let op = &self.ops[o];
                    if counted_action.insert(op.action) {
                        est.value += match model {
                            CostModel::Unit => {
                                if task.action(op.action).artificial {
                                    0.0
                                } else {
                                    1.0
                                }
                            }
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
        est
    }
}

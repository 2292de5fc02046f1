//! Landmarks of the ground task and the landmark-count heuristic (LAMA's:
//! Richter, Helmert and Westphal 2008; Richter and Westphal 2010).
//!
//! A landmark is a fact (or a small set of facts, a disjunctive landmark)
//! that every plan makes true at some point. Generation backchains from the
//! goals over the delete relaxation with durative actions compressed (as in
//! [`super::heuristic`]): the *possible first achievers* of a landmark are
//! its achievers that are relaxed-reachable without making the landmark
//! true first; a fact every one of them needs is a landmark, ordered
//! greedy-necessarily before it (it holds whenever the landmark is first
//! achieved); preconditions of one predicate that each first achiever has
//! one of form a disjunctive landmark when the set is small. Generation
//! has a budget (landmarks and relaxed-exploration work); when it runs out
//! the landmarks found so far are still landmarks.
//!
//! The count ([`LandmarkCount`]) is path-dependent: each search node
//! carries the set of landmarks accepted on the way to it ([`Accepted`]); a
//! state's value is the number of landmarks not yet accepted plus those
//! accepted but required again (goals that no longer hold, and landmarks
//! that must hold when a not-yet-accepted landmark they are ordered before
//! is first achieved).

use super::heuristic::{RelaxedOp, compressed_ops};
use crate::ground::{FactId, GroundTask};
use crate::pddl::PredicateId;
use rustc_hash::FxHashMap;
use std::time::Instant;

mod count;

pub use count::{Accepted, CountEstimate, LandmarkCount};

/// Generation budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandmarkLimits {
    /// At most this many landmarks.
    pub max_landmarks: usize,
    /// Disjunctive landmarks with more facts are not kept (LAMA's 4).
    pub max_disjunction: usize,
    /// Operator visits of the relaxed explorations, summed (a budget
    /// that does not depend on the machine's speed).
    pub max_work: u64,
    /// Generation stops at this instant (the planner's own deadline).
    pub deadline: Option<Instant>,
}

impl Default for LandmarkLimits {
    fn default() -> LandmarkLimits {
        LandmarkLimits {
            max_landmarks: 500,
            max_disjunction: 4,
            max_work: 20_000_000,
            deadline: None,
        }
    }
}

/// One landmark: one fact, or a disjunction of a few (sorted).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Landmark {
    /// The facts; at least one of them becomes true in every plan.
    pub facts: Vec<FactId>,
    /// A hard goal (required at the end).
    pub goal: bool,
    /// Holds in the initial state (accepted from the start).
    pub initial: bool,
}

impl Landmark {
    /// Whether a state with facts `holds` satisfies the landmark.
    fn holds(&self, holds: &impl Fn(FactId) -> bool) -> bool {
        self.facts.iter().any(|&f| holds(f))
    }
}

/// What generation found and what it spent.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct GenerationReport {
    /// Landmarks found.
    pub landmarks: usize,
    /// Landmarks of more than one fact.
    pub disjunctive: usize,
    /// Greedy-necessary orderings.
    pub orderings: usize,
    /// Relaxed-exploration work spent (operator visits).
    pub work: u64,
    /// Whether a budget stopped generation early.
    pub truncated: bool,
    /// Time generation took.
    pub seconds: f64,
}

/// Landmarks and their greedy-necessary orderings.
#[derive(Clone, Debug)]
pub struct LandmarkGraph {
    /// The landmarks; index = landmark id.
    pub landmarks: Vec<Landmark>,
    /// For each landmark, those ordered greedy-necessarily before it.
    pub before: Vec<Vec<u32>>,
    /// For each landmark, those it is ordered greedy-necessarily before.
    pub after: Vec<Vec<u32>>,
    /// What generation found and spent.
    pub report: GenerationReport,
    /// For each fact, the landmarks containing it.
    by_fact: Vec<Vec<u32>>,
    /// Facts each action adds at its start or end (for preferred actions
    /// and pending ends).
    adds_of: Vec<Vec<FactId>>,
}

/// The delete-relaxed, compressed task generation explores.
struct RelaxedTask {
    ops: Vec<RelaxedOp>,
    by_pre: Vec<Vec<u32>>,
    achievers: Vec<Vec<u32>>,
    init: Vec<u32>,
    n_facts: usize,
}

impl RelaxedTask {
    fn new(task: &GroundTask) -> RelaxedTask {
        let n_facts = task.facts.len();
        // The order of the operators does not matter here: generation
        // works on sets of them (sorted ids, fixpoints).
        let ops = compressed_ops(task);
        let mut by_pre = vec![Vec::new(); n_facts];
        let mut achievers = vec![Vec::new(); n_facts];
        for (o, op) in ops.iter().enumerate() {
            for &p in &op.pre {
                by_pre[p as usize].push(o as u32);
            }
            for &f in &op.add {
                achievers[f as usize].push(o as u32);
            }
        }
        // Timed literals that add a fact make it available without any
        // action: for the relaxation they are part of the initial state.
        let mut init: Vec<u32> = task.init.iter().map(|f| f.0).collect();
        init.extend(
            task.timed_literals
                .iter()
                .filter(|t| t.value)
                .map(|t| t.fact.0),
        );
        init.sort_unstable();
        init.dedup();
        RelaxedTask {
            ops,
            by_pre,
            achievers,
            init,
            n_facts,
        }
    }

    /// Facts reachable from the initial state with the operators that add
    /// a fact of `excluded` left out; adds the operator visits to `work`.
    fn reachable_without(&self, excluded: &[FactId], work: &mut u64) -> Vec<bool> {
        let mut reached = vec![false; self.n_facts];
        let mut banned = vec![false; self.ops.len()];
        for f in excluded {
            for &o in &self.achievers[f.0 as usize] {
                banned[o as usize] = true;
            }
        }
        let mut unsat: Vec<u32> = self.ops.iter().map(|o| o.pre.len() as u32).collect();
        let mut stack: Vec<u32> = Vec::new();
        let fire = |o: usize, reached: &mut Vec<bool>, stack: &mut Vec<u32>| {
            for &f in &self.ops[o].add {
                if !reached[f as usize] {
                    reached[f as usize] = true;
                    stack.push(f);
                }
            }
        };
        for &f in &self.init {
            if !reached[f as usize] {
                reached[f as usize] = true;
                stack.push(f);
            }
        }
        for o in 0..self.ops.len() {
            if unsat[o] == 0 && !banned[o] {
                fire(o, &mut reached, &mut stack);
            }
        }
        while let Some(f) = stack.pop() {
            for &o in &self.by_pre[f as usize] {
                *work += 1;
                let o = o as usize;
                unsat[o] -= 1;
                if unsat[o] == 0 && !banned[o] {
                    fire(o, &mut reached, &mut stack);
                }
            }
        }
        reached
    }
}

/// Grows the graph: landmarks by fact set, orderings without repeats.
struct Builder<'t> {
    task: &'t GroundTask,
    landmarks: Vec<Landmark>,
    index: FxHashMap<Vec<FactId>, u32>,
    orderings: Vec<(u32, u32)>,
    is_fact_landmark: Vec<bool>,
    queue: std::collections::VecDeque<u32>,
    init: Vec<bool>,
}

impl Builder<'_> {
    /// The id of the landmark `facts` (added and queued when new); `None`
    /// when a disjunction is implied by a fact landmark it contains.
    fn intern(&mut self, facts: Vec<FactId>, goal: bool) -> Option<u32> {
        if let Some(&id) = self.index.get(&facts) {
            self.landmarks[id as usize].goal |= goal;
            return Some(id);
        }
        if facts.len() > 1 && facts.iter().any(|f| self.is_fact_landmark[f.0 as usize]) {
            return None;
        }
        if facts.len() == 1 {
            self.is_fact_landmark[facts[0].0 as usize] = true;
        }
        let id = self.landmarks.len() as u32;
        let initial = facts.iter().any(|f| self.init[f.0 as usize]);
        self.index.insert(facts.clone(), id);
        self.landmarks.push(Landmark {
            facts,
            goal,
            initial,
        });
        self.queue.push_back(id);
        Some(id)
    }

    fn order(&mut self, before: u32, after: u32) {
        if before != after && !self.orderings.contains(&(before, after)) {
            self.orderings.push((before, after));
        }
    }

    /// The predicate of a fact, from its typed atom; a fact without one
    /// (an artificial fact) is a predicate of its own.
    fn predicate(&self, f: u32) -> Result<PredicateId, u32> {
        self.task.atom(FactId(f)).map(|a| a.predicate).ok_or(f)
    }
}

/// Finds the landmarks of `task`'s hard goals (see the module docs).
pub fn generate(task: &GroundTask, limits: &LandmarkLimits) -> LandmarkGraph {
    let started = Instant::now();
    let relaxed = RelaxedTask::new(task);
    let mut init = vec![false; relaxed.n_facts];
    for &f in &relaxed.init {
        init[f as usize] = true;
    }
    let mut b = Builder {
        task,
        landmarks: Vec::new(),
        index: FxHashMap::default(),
        orderings: Vec::new(),
        is_fact_landmark: vec![false; relaxed.n_facts],
        queue: Default::default(),
        init,
    };
    let mut goals: Vec<FactId> = task.goal.pos.clone();
    goals.extend(task.goal_deadlines.iter().map(|d| d.fact));
    goals.sort();
    goals.dedup();
    for g in goals {
        b.intern(vec![g], true);
    }
    let mut report = GenerationReport::default();
    while let Some(id) = b.queue.pop_front() {
        if b.landmarks[id as usize].initial {
            continue;
        }
        if b.landmarks.len() >= limits.max_landmarks
            || report.work >= limits.max_work
            || limits.deadline.is_some_and(|d| Instant::now() >= d)
        {
            report.truncated = true;
            break;
        }
        let facts = b.landmarks[id as usize].facts.clone();
        let reached = relaxed.reachable_without(&facts, &mut report.work);
        let mut first: Vec<u32> = facts
            .iter()
            .flat_map(|f| relaxed.achievers[f.0 as usize].iter().copied())
            .filter(|&o| {
                relaxed.ops[o as usize]
                    .pre
                    .iter()
                    .all(|&p| reached[p as usize])
            })
            .collect();
        first.sort_unstable();
        first.dedup();
        if first.is_empty() {
            continue;
        }
        let pres = |o: u32| relaxed.ops[o as usize].pre.as_slice();
        // Facts every first achiever needs.
        let shared: Vec<u32> = pres(first[0])
            .iter()
            .copied()
            .filter(|p| first[1..].iter().all(|&o| pres(o).binary_search(p).is_ok()))
            .filter(|p| !facts.contains(&FactId(*p)))
            .collect();
        for p in &shared {
            if let Some(pid) = b.intern(vec![FactId(*p)], false) {
                b.order(pid, id);
            }
        }
        // Disjunctions: per predicate, the facts of it the first achievers
        // need, when every achiever needs one (and none holds initially).
        let mut by_pred: FxHashMap<Result<PredicateId, u32>, (Vec<FactId>, usize)> =
            FxHashMap::default();
        for &o in &first {
            let mut seen: Vec<Result<PredicateId, u32>> = Vec::new();
            for &p in pres(o) {
                if shared.contains(&p) {
                    continue;
                }
                let pred = b.predicate(p);
                let entry = by_pred.entry(pred).or_default();
                entry.0.push(FactId(p));
                if !seen.contains(&pred) {
                    seen.push(pred);
                    entry.1 += 1;
                }
            }
        }
        let mut candidates: Vec<Vec<FactId>> = by_pred
            .into_values()
            .filter(|(_, n)| *n == first.len())
            .map(|(mut fs, _)| {
                fs.sort();
                fs.dedup();
                fs
            })
            .filter(|fs| {
                fs.len() > 1
                    && fs.len() <= limits.max_disjunction
                    && !fs.iter().any(|f| b.init[f.0 as usize] || facts.contains(f))
            })
            .collect();
        candidates.sort();
        for fs in candidates {
            if let Some(did) = b.intern(fs, false) {
                b.order(did, id);
            }
        }
    }
    report.seconds = started.elapsed().as_secs_f64();
    finish(task, b, report)
}

/// Indexes the builder's landmarks into a graph. A disjunction found
/// before a fact landmark it contains is implied by it and dropped (with
/// its orderings), so that the count does not count one achievement twice.
fn finish(task: &GroundTask, mut b: Builder<'_>, mut report: GenerationReport) -> LandmarkGraph {
    let keep: Vec<bool> = b
        .landmarks
        .iter()
        .map(|l| l.facts.len() == 1 || !l.facts.iter().any(|f| b.is_fact_landmark[f.0 as usize]))
        .collect();
    let mut new_id = vec![u32::MAX; keep.len()];
    let mut next = 0u32;
    for (i, &k) in keep.iter().enumerate() {
        if k {
            new_id[i] = next;
            next += 1;
        }
    }
    let mut i = 0;
    b.landmarks.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    let orderings: Vec<(u32, u32)> = b
        .orderings
        .iter()
        .map(|&(x, y)| (new_id[x as usize], new_id[y as usize]))
        .filter(|&(x, y)| x != u32::MAX && y != u32::MAX)
        .collect();
    let n = b.landmarks.len();
    let mut before = vec![Vec::new(); n];
    let mut after = vec![Vec::new(); n];
    for &(x, y) in &orderings {
        before[y as usize].push(x);
        after[x as usize].push(y);
    }
    let mut by_fact = vec![Vec::new(); task.facts.len()];
    for (i, l) in b.landmarks.iter().enumerate() {
        for f in &l.facts {
            by_fact[f.0 as usize].push(i as u32);
        }
    }
    report.landmarks = b.landmarks.len();
    report.disjunctive = b.landmarks.iter().filter(|l| l.facts.len() > 1).count();
    report.orderings = orderings.len();
    let adds_of = task
        .actions
        .iter()
        .map(|a| {
            let mut v: Vec<FactId> = a
                .start
                .eff
                .add
                .iter()
                .chain(&a.end.eff.add)
                .copied()
                .collect();
            for ce in a.start.cond_eff.iter().chain(&a.end.cond_eff) {
                v.extend(&ce.effect.add);
            }
            v.sort();
            v.dedup();
            v
        })
        .collect();
    LandmarkGraph {
        landmarks: b.landmarks,
        before,
        after,
        report,
        by_fact,
        adds_of,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::{ActionId, Condition, Effect, GroundAction, GroundFact, Snap};
    use crate::pddl::GroundAtom;

    fn act(name: &str, pre: &[u32], add: &[u32], del: &[u32]) -> GroundAction {
        let ids = |v: &[u32]| v.iter().map(|&f| FactId(f)).collect::<Vec<_>>();
        GroundAction {
            name: name.to_string(),
            call: None,
            duration: None,
            start: Snap {
                pre: Condition {
                    pos: ids(pre),
                    ..Default::default()
                },
                eff: Effect {
                    add: ids(add),
                    del: ids(del),
                    ..Default::default()
                },
                cond_eff: Vec::new(),
            },
            over_all: Condition::default(),
            end: Snap::default(),
            cost: 1.0,
            artificial: false,
        }
    }

    /// Facts `(pred arg …)` with typed atoms, as a grounder gives them:
    /// one predicate id per predicate name (arguments are not needed).
    fn typed_facts(names: &[&str]) -> Vec<GroundFact> {
        let mut predicates: Vec<&str> = Vec::new();
        names
            .iter()
            .map(|&name| {
                let p = name.trim_start_matches('(');
                let p = p.split([' ', ')']).next().unwrap_or(p);
                let id = predicates.iter().position(|q| *q == p).unwrap_or_else(|| {
                    predicates.push(p);
                    predicates.len() - 1
                });
                GroundFact {
                    atom: Some(GroundAtom {
                        predicate: PredicateId(id as u32),
                        args: Vec::new(),
                    }),
                    name: name.to_string(),
                }
            })
            .collect()
    }

    fn task(facts: &[&str], init: &[u32], goal: &[u32], actions: Vec<GroundAction>) -> GroundTask {
        GroundTask {
            facts: typed_facts(facts),
            init: init.iter().map(|&f| FactId(f)).collect(),
            goal: Condition {
                pos: goal.iter().map(|&f| FactId(f)).collect(),
                ..Default::default()
            },
            actions,
            ..Default::default()
        }
    }

    /// Every plan of `t` (sequences of at most `depth` actions, by brute
    /// force) passes through every landmark, and through a landmark ordered
    /// greedy-necessarily before another at that one's first achievement.
    fn check_against_every_plan(t: &GroundTask, g: &LandmarkGraph, depth: usize) -> usize {
        let mut plans = 0;
        let mut stack: Vec<(Vec<FactId>, Vec<Vec<FactId>>)> =
            vec![(t.init.clone(), vec![t.init.clone()])];
        while let Some((s, trace)) = stack.pop() {
            if t.goal.pos.iter().all(|f| s.contains(f)) {
                plans += 1;
                for (i, l) in g.landmarks.iter().enumerate() {
                    let first = trace
                        .iter()
                        .position(|st| l.facts.iter().any(|f| st.contains(f)));
                    let Some(first) = first else {
                        panic!("landmark {:?} missed by a plan", l.facts);
                    };
                    for &p in &g.before[i] {
                        let pl = &g.landmarks[p as usize];
                        // Greedy-necessary: holds in the state before the
                        // first achievement (or at it, when initial).
                        let at = first.saturating_sub(1);
                        assert!(
                            pl.facts.iter().any(|f| trace[at].contains(f)),
                            "{:?} not before {:?}",
                            pl.facts,
                            l.facts
                        );
                    }
                }
                continue;
            }
            if trace.len() > depth {
                continue;
            }
            for a in &t.actions {
                if a.start.pre.pos.iter().all(|f| s.contains(f)) {
                    let mut n: Vec<FactId> = s
                        .iter()
                        .filter(|f| !a.start.eff.del.contains(f))
                        .copied()
                        .collect();
                    n.extend(&a.start.eff.add);
                    n.sort();
                    n.dedup();
                    let mut tr = trace.clone();
                    tr.push(n.clone());
                    stack.push((n, tr));
                }
            }
        }
        plans
    }

    /// A corridor a - b - c with a key at b that opens the door to c, and a
    /// detour a - d - c: `at b` or `at d` is a disjunctive landmark of
    /// `at c`, `key` a fact landmark of opening the door.
    fn corridor() -> GroundTask {
        let facts = [
            "(at a)", "(at b)", "(at c)", "(at d)", "(key)", "(open)", "(done)",
        ];
        task(
            &facts,
            &[0],
            &[6],
            vec![
                act("(move a b)", &[0], &[1], &[0]),
                act("(move b a)", &[1], &[0], &[1]),
                act("(move a d)", &[0], &[3], &[0]),
                act("(move d a)", &[3], &[0], &[3]),
                act("(take b)", &[1], &[4], &[]),
                act("(unlock)", &[4], &[5], &[]),
                act("(move b c)", &[1, 5], &[2], &[1]),
                act("(move d c)", &[3, 5], &[2], &[3]),
                act("(finish)", &[2], &[6], &[]),
            ],
        )
    }

    #[test]
    fn corridor_landmarks_are_real_and_an_implied_disjunction_is_dropped() {
        let t = corridor();
        let g = generate(&t, &LandmarkLimits::default());
        let names: Vec<Vec<&str>> = g
            .landmarks
            .iter()
            .map(|l| l.facts.iter().map(|f| t.fact_name(*f)).collect())
            .collect();
        for want in [
            vec!["(done)"],
            vec!["(at c)"],
            vec!["(open)"],
            vec!["(key)"],
            vec!["(at b)"],
            vec!["(at a)"],
        ] {
            assert!(names.contains(&want), "{want:?} in {names:?}");
        }
        // `at b` is a fact landmark (the key is there), so the disjunction
        // {at b, at d} it implies is not kept.
        assert!(!names.contains(&vec!["(at b)", "(at d)"]), "{names:?}");
        assert!(!g.report.truncated);
        assert!(check_against_every_plan(&t, &g, 7) > 0);
    }

    #[test]
    fn a_disjunctive_landmark_is_found_when_no_single_fact_is_needed() {
        // Two ways to the goal through b or d, nothing else shared.
        let facts = ["(at a)", "(at b)", "(at c)", "(at d)"];
        let t = task(
            &facts,
            &[0],
            &[2],
            vec![
                act("(move a b)", &[0], &[1], &[0]),
                act("(move a d)", &[0], &[3], &[0]),
                act("(move b c)", &[1], &[2], &[1]),
                act("(move d c)", &[3], &[2], &[3]),
            ],
        );
        let g = generate(&t, &LandmarkLimits::default());
        let disj: Vec<&Landmark> = g.landmarks.iter().filter(|l| l.facts.len() > 1).collect();
        assert_eq!(disj.len(), 1, "{:?}", g.landmarks);
        assert_eq!(disj[0].facts, vec![FactId(1), FactId(3)]);
        assert_eq!(g.report.disjunctive, 1);
        assert!(g.report.orderings >= 1);
        assert!(check_against_every_plan(&t, &g, 4) >= 2);
    }

    #[test]
    fn first_achievers_exclude_those_that_need_the_landmark_first() {
        // `(goal)` is added by `(via-goal)`, which needs `(goal)` itself
        // (never a first achiever), and by `(direct)`, which needs `(p)`:
        // `(p)` is a landmark although not every achiever needs it.
        let facts = ["(s)", "(p)", "(goal)", "(q)"];
        let t = task(
            &facts,
            &[0],
            &[2],
            vec![
                act("(make-p)", &[0], &[1], &[]),
                act("(direct)", &[1], &[2], &[]),
                act("(via-goal)", &[2, 0], &[2, 3], &[]),
            ],
        );
        let g = generate(&t, &LandmarkLimits::default());
        assert!(g.landmarks.iter().any(|l| l.facts == vec![FactId(1)]));
        assert!(check_against_every_plan(&t, &g, 3) > 0);
    }

    #[test]
    fn the_budget_stops_generation_and_says_so() {
        let t = corridor();
        let g = generate(
            &t,
            &LandmarkLimits {
                max_landmarks: 2,
                ..LandmarkLimits::default()
            },
        );
        assert!(g.report.truncated);
        assert!(check_against_every_plan(&t, &g, 7) > 0, "still landmarks");
    }

    #[test]
    fn the_count_accepts_in_order_and_requires_goals_again() {
        let t = corridor();
        let g = generate(&t, &LandmarkLimits::default());
        let lc = LandmarkCount::new(&g);
        let d = super::super::state::Dynamics::new(&t);
        let s0 = d.initial();
        let acc0 = lc.initial(&s0);
        let all: Vec<ActionId> = (0..t.actions.len()).map(|i| ActionId(i as u32)).collect();
        let e0 = lc.evaluate(&s0, &acc0, all.iter().copied());
        // Everything but `at a` is still to come.
        assert_eq!(e0.value as usize, g.landmarks.len() - 1);
        // Only the move to b achieves a landmark whose predecessors are in.
        let pref: Vec<&str> = e0
            .preferred
            .iter()
            .map(|a| t.actions[a.0 as usize].name.as_str())
            .collect();
        assert_eq!(pref, vec!["(move a b)"]);
        // Moving to d achieves nothing and leaves `at a`, which must hold
        // again when `at b` is first achieved: required again, one more.
        let mut sd = s0.clone();
        sd.facts.remove(FactId(0));
        sd.facts.insert(FactId(3));
        let accd = lc.progress(&acc0, &sd);
        assert_eq!(
            lc.evaluate(&sd, &accd, std::iter::empty()).value,
            e0.value + 1
        );
        let mut sb = s0.clone();
        sb.facts.remove(FactId(0));
        sb.facts.insert(FactId(1));
        let accb = lc.progress(&acc0, &sb);
        assert_eq!(
            lc.evaluate(&sb, &accb, std::iter::empty()).value,
            e0.value - 1
        );
        // `(open)` before `(key)` is not accepted: its predecessor is not.
        let mut so = sb.clone();
        so.facts.insert(FactId(5));
        let acco = lc.progress(&accb, &so);
        assert_eq!(
            lc.evaluate(&so, &acco, std::iter::empty()).value,
            e0.value - 1
        );
    }
}

//! Temporal search states and their successors (decision epochs).
//!
//! A state is a snapshot at the moment after a happening: which facts hold,
//! the fluent values, the actions still running (each with its pending end
//! and its over-all invariant), and the earliest time the next happening may
//! take. Two successor kinds exist, as in Sapa and Temporal Fast Downward:
//! start an applicable action now, or advance time to the next pending event
//! (an action end or a timed initial literal) and apply it. Every happening
//! is ε-separated from the one before; only simultaneous action ends that
//! are not mutex share a time point. Invariants of running actions are
//! checked in every state they span, so required concurrency (an action
//! that must run while another one holds a condition) is found by search,
//! not assumed away.

use super::facts::FactSet;
use super::mutex::{Touch, mutex};
use crate::ground::{ActionId, Condition, ConditionalEffect, Effect, FactId, GroundTask, Snap};

/// The separation between happenings that interfere (PDDL 2.1 ε).
pub const EPSILON: f64 = 0.001;
/// Times closer than this are the same time point.
pub const SAME_TIME: f64 = 1e-7;

/// An action that has started and not yet ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Running {
    /// Which action.
    pub action: ActionId,
    /// When it started.
    pub start: f64,
    /// Its chosen duration.
    pub duration: f64,
}

impl Running {
    /// When it ends.
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }
}

/// A search state.
#[derive(Clone, Debug)]
pub struct State {
    /// Facts that hold.
    pub facts: FactSet,
    /// Fluent values.
    pub values: Vec<f64>,
    /// The earliest time of the next happening.
    pub now: f64,
    /// Actions running, sorted by end time.
    pub running: Vec<Running>,
    /// Index of the next timed literal not yet applied.
    pub next_literal: usize,
    /// End of the last action happening so far (the makespan if the plan
    /// stopped here).
    pub makespan: f64,
    /// Soft goals whose deadline passed while they did not hold.
    pub lost_soft: Vec<bool>,
}

/// One step from a state: what the plan records.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Start (or, if instantaneous, apply) an action at a time with a
    /// duration.
    Start {
        /// Which action.
        action: ActionId,
        /// When.
        time: f64,
        /// Chosen duration (0 for instantaneous actions).
        duration: f64,
    },
    /// Advance to the next events and apply them.
    Advance,
}

fn ever_added(task: &GroundTask) -> Vec<bool> {
    let mut added = vec![false; task.facts.len()];
    for a in &task.actions {
        for snap in [&a.start, &a.end] {
            let effects = std::iter::once(&snap.eff).chain(snap.cond_eff.iter().map(|c| &c.effect));
            for e in effects {
                for f in &e.add {
                    added[f.0 as usize] = true;
                }
            }
        }
    }
    for t in &task.timed_literals {
        if t.value {
            added[t.fact.0 as usize] = true;
        }
    }
    added
}

fn achievers(task: &GroundTask) -> Vec<Vec<ActionId>> {
    let mut by_fact = vec![Vec::new(); task.facts.len()];
    for (i, a) in task.actions.iter().enumerate() {
        for snap in [&a.start, &a.end] {
            let effects = std::iter::once(&snap.eff).chain(snap.cond_eff.iter().map(|c| &c.effect));
            for e in effects {
                for f in &e.add {
                    by_fact[f.0 as usize].push(ActionId(i as u32));
                }
            }
        }
    }
    for v in &mut by_fact {
        v.sort();
        v.dedup();
    }
    by_fact
}

/// Each action listed under one of its positive start needs, the one the
/// fewest actions need (see [`Dynamics::startable`]); actions without one
/// apart.
fn watch_lists(
    n_facts: usize,
    start_needs: &[(Vec<FactId>, Vec<FactId>)],
) -> (Vec<Vec<ActionId>>, Vec<ActionId>) {
    let mut needed_by = vec![0u32; n_facts];
    for (pos, _) in start_needs {
        for f in pos {
            needed_by[f.0 as usize] += 1;
        }
    }
    let mut watchers = vec![Vec::new(); n_facts];
    let mut unwatched = Vec::new();
    for (i, (pos, _)) in start_needs.iter().enumerate() {
        let a = ActionId(i as u32);
        match pos.iter().min_by_key(|f| needed_by[f.0 as usize]) {
            Some(f) => watchers[f.0 as usize].push(a),
            None => unwatched.push(a),
        }
    }
    (watchers, unwatched)
}

/// The precomputed facts about a task the successor function needs.
pub struct Dynamics<'t> {
    /// The task.
    pub task: &'t GroundTask,
    end_touch: Vec<Touch>,
    literal_touch: Vec<Touch>,
    /// Whether some action or timed literal can add each fact (facts never
    /// added, once false, stay false).
    ever_added: Vec<bool>,
    /// Actions adding each fact (at start or end, conditionally or not).
    achievers: Vec<Vec<ActionId>>,
    /// Per action, the facts that must hold (and must not hold) for it to
    /// start now: its at-start condition plus the part of its invariant its
    /// own start does not establish.
    start_needs: Vec<(Vec<FactId>, Vec<FactId>)>,
    /// Per fact, the actions that watch it: each action with a positive
    /// start need is listed under the one of its needs that the fewest
    /// actions need, so [`Dynamics::startable`] looks only at actions
    /// whose watched fact holds.
    watchers: Vec<Vec<ActionId>>,
    /// Actions with no positive start need (looked at in every state).
    unwatched: Vec<ActionId>,
    /// Whether sequential (classical) steps are 1 time unit apart.
    pub sequential: bool,
}

impl<'t> Dynamics<'t> {
    /// Precomputes touch sets for `task`.
    pub fn new(task: &'t GroundTask) -> Dynamics<'t> {
        let n = task.actions.len();
        let start_needs: Vec<(Vec<FactId>, Vec<FactId>)> = task
            .actions
            .iter()
            .map(|a| {
                let mut pos = a.start.pre.pos.clone();
                pos.extend(
                    a.over_all
                        .pos
                        .iter()
                        .filter(|f| !a.start.eff.add.contains(f)),
                );
                let mut neg = a.start.pre.neg.clone();
                neg.extend(
                    a.over_all
                        .neg
                        .iter()
                        .filter(|f| !a.start.eff.del.contains(f)),
                );
                (pos, neg)
            })
            .collect();
        let (watchers, unwatched) = watch_lists(task.facts.len(), &start_needs);
        Dynamics {
            task,
            end_touch: (0..n).map(|a| Touch::of_end(task, a)).collect(),
            literal_touch: task
                .timed_literals
                .iter()
                .map(|t| Touch::of_literal(t.fact, t.value))
                .collect(),
            sequential: !task.is_temporal(),
            ever_added: ever_added(task),
            achievers: achievers(task),
            start_needs,
            watchers,
            unwatched,
        }
    }

    /// The actions that may start in `s` as far as facts go
    /// ([`Dynamics::may_start`]), in id order, into `out`: only actions
    /// whose watched fact holds are tested, so the cost follows the
    /// state's facts, not the number of actions.
    pub fn startable(&self, s: &State, out: &mut Vec<ActionId>) {
        out.clear();
        let watched = s.facts.iter().flat_map(|f| &self.watchers[f.0 as usize]);
        for &a in self.unwatched.iter().chain(watched) {
            if self.may_start(s, a) {
                out.push(a);
            }
        }
        out.sort_unstable();
    }

    /// Whether `a` may start in `s` as far as facts go (a cheap filter
    /// before [`Dynamics::start`]).
    pub fn may_start(&self, s: &State, a: ActionId) -> bool {
        let (pos, neg) = &self.start_needs[a.0 as usize];
        pos.iter().all(|f| s.facts.contains(*f)) && !neg.iter().any(|f| s.facts.contains(*f))
    }

    /// Whether `f`, false (or about to be deleted), could be made true again
    /// by some action that is not provably dead in `s` (an action is dead
    /// when it needs a fact that is false and that nothing ever adds).
    fn re_addable(&self, s: &State, f: FactId) -> bool {
        self.achievers[f.0 as usize].iter().any(|&a| {
            let act = self.task.action(a);
            act.start
                .pre
                .pos
                .iter()
                .all(|p| s.facts.contains(*p) || self.ever_added[p.0 as usize])
        }) || self.task.timed_literals[s.next_literal..]
            .iter()
            .any(|t| t.value && t.fact == f)
    }

    /// Whether an action starting now and ending at `end` is doomed: a
    /// pending event before its end deletes a fact its invariant or end
    /// condition needs, or its own end deletes a fact a running action's
    /// invariant needs before that action ends, and nothing could re-add
    /// the fact.
    fn doomed(&self, s: &State, a: ActionId, end: f64) -> bool {
        let act = self.task.action(a);
        let needs = |f: &FactId| act.over_all.pos.contains(f) || act.end.pre.pos.contains(f);
        for r in &s.running {
            let other = self.task.action(r.action);
            if r.end() < end - SAME_TIME {
                if other
                    .end
                    .eff
                    .del
                    .iter()
                    .any(|f| needs(f) && !self.re_addable(s, *f))
                {
                    return true;
                }
            } else if r.end() > end + SAME_TIME
                && act
                    .end
                    .eff
                    .del
                    .iter()
                    .any(|f| other.over_all.pos.contains(f) && !self.re_addable(s, *f))
            {
                return true;
            }
        }
        self.task.timed_literals[s.next_literal..]
            .iter()
            .take_while(|t| t.time < end - SAME_TIME)
            .any(|t| !t.value && needs(&t.fact) && !self.re_addable(s, t.fact))
    }

    /// The initial state.
    pub fn initial(&self) -> State {
        let t = self.task;
        State {
            facts: FactSet::from_facts(t.facts.len(), &t.init),
            values: t.init_values.clone(),
            now: 0.0,
            running: Vec::new(),
            next_literal: 0,
            makespan: 0.0,
            lost_soft: vec![false; t.soft_goals.len()],
        }
    }

    fn holds(&self, s: &State, c: &Condition, duration: f64) -> bool {
        c.holds(|f| s.facts.contains(f), &s.values, duration)
    }

    /// Applies a snap's effects (conditional ones tested in the state before)
    /// to `s`, with `duration` for `?duration` in numeric effects.
    fn apply_snaps(&self, s: &mut State, snaps: &[(&Snap, f64)]) {
        let before_facts = s.facts.clone();
        let before_values = s.values.clone();
        let mut taken: Vec<(&Effect, f64)> = Vec::new();
        for (snap, d) in snaps {
            taken.push((&snap.eff, *d));
            for ConditionalEffect { when, effect } in &snap.cond_eff {
                if when.holds(|f| before_facts.contains(f), &before_values, *d) {
                    taken.push((effect, *d));
                }
            }
        }
        for (e, _) in &taken {
            for f in &e.del {
                s.facts.remove(*f);
            }
        }
        for (e, _) in &taken {
            for f in &e.add {
                s.facts.insert(*f);
            }
        }
        for (e, d) in &taken {
            for n in &e.num {
                n.apply_onto(&before_values, &mut s.values, *d);
            }
        }
    }

    fn invariants_hold(&self, s: &State) -> bool {
        s.running
            .iter()
            .all(|r| self.holds(s, &self.task.action(r.action).over_all, r.duration))
    }

    /// The time of the next pending event (action end or timed literal).
    pub fn next_event(&self, s: &State) -> Option<f64> {
        let end = s.running.first().map(Running::end);
        let til = self.task.timed_literals.get(s.next_literal).map(|t| t.time);
        match (end, til) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Whether hard deadlines still hold and soft ones are tracked, for a
    /// happening at time `h` with `s` the state holding until then.
    fn pass_deadlines(&self, s: &mut State, h: f64) -> bool {
        for d in &self.task.goal_deadlines {
            if h > d.deadline + SAME_TIME && !s.facts.contains(d.fact) {
                return false;
            }
        }
        for (i, g) in self.task.soft_goals.iter().enumerate() {
            if let Some(dl) = g.deadline
                && h > dl + SAME_TIME
                && !s.lost_soft[i]
                && !g.holds(|f| s.facts.contains(f), &s.values)
            {
                s.lost_soft[i] = true;
            }
        }
        true
    }

    /// Starts `a` in `s`, or `None` when it is not applicable now (its
    /// condition fails, its duration is undefined, it would break an
    /// invariant, or its end would collide with another event). Without
    /// `concurrent`, an action starts only when no other one runs (plans
    /// are sequences; the scheduler compresses them afterwards).
    pub fn start(&self, s: &State, a: ActionId, concurrent: bool) -> Option<(State, Step)> {
        let act = self.task.action(a);
        if !concurrent && !s.running.is_empty() && !act.artificial {
            return None;
        }
        let h = s.now;
        if let Some(next) = self.next_event(s)
            && next < h + EPSILON - SAME_TIME
        {
            // The next event must come first (ε before any other happening).
            return None;
        }
        let duration = match &act.duration {
            Some(b) => b.choose(&s.values)?,
            None => 0.0,
        };
        // A duration of 0 is valid PDDL 2.1 (VAL accepts it): the end then
        // happens at the start's time, applied by the next `advance`.
        if act.duration.is_some() && duration < 0.0 {
            return None;
        }
        if !self.holds(s, &act.start.pre, duration) {
            return None;
        }
        let mut next = s.clone();
        if !self.pass_deadlines(&mut next, h) {
            return None;
        }
        self.apply_snaps(&mut next, &[(&act.start, duration)]);
        if act.duration.is_some() {
            if !self.holds(&next, &act.over_all, duration) {
                return None;
            }
            let end = h + duration;
            if !self.end_fits(s, a, end) || self.doomed(s, a, end) {
                return None;
            }
            let r = Running {
                action: a,
                start: h,
                duration,
            };
            let pos = next.running.partition_point(|x| x.end() <= end);
            next.running.insert(pos, r);
        }
        if !self.invariants_hold(&next) {
            return None;
        }
        if act.duration.is_none() && !act.artificial {
            next.makespan = next.makespan.max(h);
        }
        next.now = if self.sequential && !act.artificial {
            h + 1.0
        } else if act.artificial {
            h
        } else {
            h + EPSILON
        };
        Some((
            next,
            Step::Start {
                action: a,
                time: h,
                duration,
            },
        ))
    }

    /// Whether an end at `end` of action `a` is ε-separated from every
    /// pending event, or simultaneous with ends it does not interfere with.
    fn end_fits(&self, s: &State, a: ActionId, end: f64) -> bool {
        let mine = &self.end_touch[a.0 as usize];
        for r in &s.running {
            let e = r.end();
            if (e - end).abs() < EPSILON - SAME_TIME
                && ((e - end).abs() > SAME_TIME
                    || mutex(mine, &self.end_touch[r.action.0 as usize]))
            {
                return false;
            }
        }
        for (i, t) in self.task.timed_literals[s.next_literal..]
            .iter()
            .enumerate()
        {
            if (t.time - end).abs() < EPSILON - SAME_TIME
                && ((t.time - end).abs() > SAME_TIME
                    || mutex(mine, &self.literal_touch[s.next_literal + i]))
            {
                return false;
            }
        }
        true
    }

    /// Advances to the next event time and applies every action end and
    /// timed literal there. `None` when there is no event, an at-end
    /// condition fails, or an invariant or deadline breaks.
    pub fn advance(&self, s: &State) -> Option<(State, Step)> {
        let h = self.next_event(s)?;
        let mut next = s.clone();
        if !self.pass_deadlines(&mut next, h) {
            return None;
        }
        let ending: Vec<Running> = s
            .running
            .iter()
            .take_while(|r| r.end() <= h + SAME_TIME)
            .cloned()
            .collect();
        for r in &ending {
            let act = self.task.action(r.action);
            if !self.holds(s, &act.end.pre, r.duration) {
                return None;
            }
        }
        next.running.drain(..ending.len());
        let snaps: Vec<(&Snap, f64)> = ending
            .iter()
            .map(|r| (&self.task.action(r.action).end, r.duration))
            .collect();
        self.apply_snaps(&mut next, &snaps);
        while let Some(t) = self.task.timed_literals.get(next.next_literal) {
            if t.time > h + SAME_TIME {
                break;
            }
            if t.value {
                next.facts.insert(t.fact);
            } else {
                next.facts.remove(t.fact);
            }
            next.next_literal += 1;
        }
        if !self.invariants_hold(&next) {
            return None;
        }
        if !ending.is_empty() {
            next.makespan = next.makespan.max(h);
        }
        next.now = h + EPSILON;
        Some((next, Step::Advance))
    }

    /// Whether `s` is a goal state for `goal` (all actions ended).
    pub fn is_goal(&self, s: &State, goal: &Condition) -> bool {
        s.running.is_empty() && self.holds(s, goal, 0.0) && self.final_deadlines_ok(s)
    }

    fn final_deadlines_ok(&self, s: &State) -> bool {
        self.task
            .goal_deadlines
            .iter()
            .all(|d| s.facts.contains(d.fact))
    }

    /// Which soft goals the plan ending in `s` violates.
    pub fn violated(&self, s: &State) -> Vec<bool> {
        self.task
            .soft_goals
            .iter()
            .enumerate()
            .map(|(i, g)| {
                s.lost_soft[i]
                    || !g.holds(|f| s.facts.contains(f), &s.values)
                    || g.deadline.is_some_and(|d| s.makespan > d + SAME_TIME)
            })
            .collect()
    }
}

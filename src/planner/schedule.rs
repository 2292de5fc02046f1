//! Plan compression: move each action of a valid plan to the earliest start
//! that keeps the whole plan valid.
//!
//! Actions are taken in plan order; for each, the candidate start times are
//! 0 and ε after every start and end of the actions before it, tried from
//! the earliest. A candidate is accepted when the validator accepts the
//! whole plan with the action moved there (the actions not yet moved keep
//! their later times), so the result is valid by construction. This turns
//! the sequential plans of the fallback search into concurrent ones and
//! tightens the ε-steps of the concurrent search.
//!
//! Most candidate times fail because the moved action's start condition
//! does not hold yet. Those are ruled out by a lookup in the facts the
//! current plan passes through (recorded by the validation that accepted
//! the last move), which the move cannot change before the candidate
//! time; only the rest are validated. The lookup only skips candidates
//! the validator would reject, so the plans are the same as validating
//! every candidate ([`compress_validating_all`]).

use super::mutex::{Touch, mutex};
use super::plan::{Plan, PlanStep};
use super::state::{EPSILON, SAME_TIME};
use super::validate::{StepStates, Valuation, validate, validate_recording};
use crate::ground::{Effect, FactId, GroundTask, Snap};
use std::time::Instant;

/// Above this many steps, compression is skipped (it validates the plan
/// once per candidate time).
const MAX_STEPS: usize = 400;

/// At most this many steps are validated in all while compressing one
/// plan (each candidate time validates the whole plan). A work budget, not
/// a clock, so that the same task always gives the same plan however busy
/// the machine is.
const MAX_VALIDATED_STEPS: usize = 4_000_000;

/// The compressed plan and its value, or `None` when the input is invalid
/// or too long. Stops moving actions when the work budget is spent, or at
/// `deadline` (a safety net for tight overall time limits); the plan stays
/// valid either way.
pub fn compress(
    task: &GroundTask,
    plan: &Plan,
    deadline: Option<Instant>,
) -> Option<(Plan, Valuation)> {
    compress_with(task, plan, deadline, Lookup::StartFacts)
}

/// [`compress`] validating every candidate time, without the lookup that
/// skips those whose start condition fails ([`start_may_hold`]): the
/// reference `compress` must agree with (tests) and its cost before the
/// lookup (benches).
pub fn compress_validating_all(
    task: &GroundTask,
    plan: &Plan,
    deadline: Option<Instant>,
) -> Option<(Plan, Valuation)> {
    compress_with(task, plan, deadline, Lookup::None)
}

/// Which candidate times compression rules out without validating.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Lookup {
    /// None: every candidate is validated.
    None,
    /// Those at which the moved action's start facts fail.
    StartFacts,
}

fn compress_with(
    task: &GroundTask,
    plan: &Plan,
    deadline: Option<Instant>,
    lookup: Lookup,
) -> Option<(Plan, Valuation)> {
    if plan.steps.len() > MAX_STEPS || !task.is_temporal() {
        return None;
    }
    let mut steps: Vec<PlanStep> = plan.steps.clone();
    // The facts the current plan passes through; recomputed after each
    // accepted move.
    let mut states = validate_recording(task, &sorted(&steps)).ok()?.1;
    let touches: Vec<Option<StepTouch>> = steps.iter().map(|s| StepTouch::of(task, s)).collect();
    let mut budget = MAX_VALIDATED_STEPS;
    for i in 0..steps.len() {
        let mut candidates: Vec<f64> = vec![0.0];
        for s in &steps[..i] {
            candidates.push(s.time + EPSILON);
            if let Some(d) = s.duration {
                candidates.push(s.time + d + EPSILON);
            }
        }
        candidates.retain(|t| *t < steps[i].time - 1e-9);
        candidates.sort_by(f64::total_cmp);
        candidates.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let original = steps[i].time;
        if deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        for t in candidates {
            if budget < steps.len() {
                break;
            }
            // Charged whether or not the plan is validated, so that the
            // budget runs out where it did before the lookup below existed
            // and the same task keeps giving the same plan.
            budget -= steps.len();
            if lookup == Lookup::StartFacts
                && (!start_may_hold(task, &states, &steps[i], t)
                    || interferes_nearby(&steps, &touches, i, t)
                    || invariant_fails_at_start(task, &states, &steps, i, t))
            {
                continue;
            }
            steps[i].time = t;
            if let Ok((_, moved)) = validate_recording(task, &sorted(&steps)) {
                states = moved;
                break;
            }
            steps[i].time = original;
        }
    }
    let steps = sorted(&steps);
    let value = validate(task, &steps).ok()?;
    Some((Plan { steps }, value))
}

/// Whether `step` may start at `time` in the plan `states` was recorded
/// from (where it starts later): its start condition's facts must hold in
/// the state before the step of happenings `time` joins, which the move
/// leaves unchanged ([`StepStates::before`]). `false` means validating the
/// moved plan would fail there, so compression skips the candidate; `true`
/// decides nothing (numeric conditions, mutexes, invariants and later
/// happenings are the validator's).
fn start_may_hold(task: &GroundTask, states: &StepStates, step: &PlanStep, time: f64) -> bool {
    // A step without a resolved action may pick among variants: the
    // validator's to decide.
    let Some(id) = step.action else {
        return true;
    };
    let pre = &task.action(id).start.pre;
    let facts = states.before(time);
    pre.pos.iter().all(|f| facts[f.0 as usize]) && pre.neg.iter().all(|f| !facts[f.0 as usize])
}

/// Whether step `i` started at `time` would find its over-all condition
/// false right after its start: a fact of it is false (or a negated one
/// true) in the state before the start's step of happenings
/// ([`StepStates::before`]) and nothing that could share that step adds
/// (deletes) it — neither the start itself nor another step's happening
/// within ε/2, a superset of the happenings the validator applies with
/// it. The validator checks every running action's invariant after each
/// step of happenings, so it would reject the move there.
fn invariant_fails_at_start(
    task: &GroundTask,
    states: &StepStates,
    steps: &[PlanStep],
    i: usize,
    time: f64,
) -> bool {
    let (Some(id), Some(d)) = (steps[i].action, steps[i].duration) else {
        return false;
    };
    let a = task.action(id);
    // The end must fall in a later step of happenings, and the move must
    // leave the start's step of happenings free of step `i`'s own.
    if a.duration.is_none() || d <= EPSILON || steps[i].time - time <= EPSILON {
        return false;
    }
    let near = |u: f64| (u - time).abs() <= EPSILON / 2.0;
    // A timed literal or an unresolved step (which may pick a variant)
    // nearby: the validator's to decide.
    if task.timed_literals.iter().any(|l| near(l.time))
        || steps.iter().any(|s| {
            s.action.is_none() && (near(s.time) || s.duration.is_some_and(|d| near(s.time + d)))
        })
    {
        return false;
    }
    let mut nearby: Vec<&Snap> = vec![&a.start];
    for (j, s) in steps.iter().enumerate() {
        let Some(other) = s.action.filter(|_| j != i).map(|id| task.action(id)) else {
            continue;
        };
        if near(s.time) {
            nearby.push(&other.start);
        }
        if s.duration.is_some_and(|d| near(s.time + d)) {
            nearby.push(&other.end);
        }
    }
    let may = |f: FactId, pick: fn(&Effect) -> &[FactId]| {
        nearby.iter().any(|snap| {
            pick(&snap.eff).contains(&f)
                || snap.cond_eff.iter().any(|c| pick(&c.effect).contains(&f))
        })
    };
    let facts = states.before(time);
    a.over_all
        .pos
        .iter()
        .any(|&f| !facts[f.0 as usize] && !may(f, |e| &e.add))
        || a.over_all
            .neg
            .iter()
            .any(|&f| facts[f.0 as usize] && !may(f, |e| &e.del))
}

/// What a plan step's start and end touch (`None` for a step the
/// validator resolves by name, which may pick among variants).
struct StepTouch {
    start: Touch,
    /// The end of a durative step.
    end: Option<Touch>,
}

impl StepTouch {
    fn of(task: &GroundTask, step: &PlanStep) -> Option<StepTouch> {
        let a = task.action(step.action?);
        Some(StepTouch {
            start: Touch::of_snap(&a.start),
            end: match (&a.duration, step.duration) {
                (Some(_), Some(_)) => Some(Touch::of_snap(&a.end)),
                _ => None,
            },
        })
    }

    /// The step's happenings at its start `time`: (time, touch).
    fn happenings(&self, step: &PlanStep, time: f64) -> impl Iterator<Item = (f64, &Touch)> {
        let end = self
            .end
            .as_ref()
            .map(|e| (time + step.duration.unwrap_or(0.0), e));
        std::iter::once((time, &self.start)).chain(end)
    }
}

/// Whether step `i` started at `time` would have a happening that
/// interferes with another step's happening less than ε away: the strict
/// validator rejects that (within one step of happenings as mutex, across
/// steps as too close), so compression skips the candidate. The margin
/// keeps the test on the safe side of the validator's own comparison.
fn interferes_nearby(
    steps: &[PlanStep],
    touches: &[Option<StepTouch>],
    i: usize,
    time: f64,
) -> bool {
    let Some(moved) = &touches[i] else {
        return false;
    };
    let near = EPSILON - SAME_TIME - 1e-9;
    moved.happenings(&steps[i], time).any(|(t, touch)| {
        steps
            .iter()
            .zip(touches)
            .enumerate()
            .any(|(j, (s, other))| {
                j != i
                    && other.as_ref().is_some_and(|o| {
                        o.happenings(s, s.time)
                            .any(|(u, u_touch)| (u - t).abs() < near && mutex(touch, u_touch))
                    })
            })
    })
}

fn sorted(steps: &[PlanStep]) -> Vec<PlanStep> {
    let mut v = steps.to_vec();
    v.sort_by(|a, b| a.time.total_cmp(&b.time));
    v
}

/// One time point of a plan being rescheduled: a step's start or end, or a
/// timed literal (fixed in time).
struct Point {
    /// The time in the plan as given.
    time: f64,
    /// What it reads and writes.
    touch: Touch,
    /// Timed literals keep their time.
    fixed: bool,
}

/// `t[to] >= t[from] + gap`.
struct Edge {
    from: usize,
    to: usize,
    gap: f64,
}

/// Deorders and reschedules a valid plan: keeps the relative order of every
/// pair of interfering happenings (so each condition sees the same values
/// of what it reads, and every effect lands in the same order), keeps each
/// action's duration and keeps every interfering happening outside the
/// over-all interval it was outside of, and moves every time point to the
/// earliest time consistent with those constraints (longest paths in the
/// simple temporal network they form). Unlike [`compress`], which moves one
/// action at a time, this moves chains together: an action that must
/// enclose another is started just early enough. The result is validated;
/// `None` when the input is invalid or the result is not shorter.
pub fn reschedule(task: &GroundTask, plan: &Plan) -> Option<(Plan, Valuation)> {
    if plan.steps.len() > MAX_RESCHEDULE_STEPS || !task.is_temporal() {
        return None;
    }
    let before = validate(task, &plan.steps).ok()?;
    let mut points = Vec::with_capacity(plan.steps.len() * 2);
    // Per step: its start point, its end point (durative steps) and its
    // invariant.
    let mut of_step: Vec<(usize, Option<usize>, Option<Touch>)> = Vec::new();
    for s in &plan.steps {
        let a = task.action(s.action?);
        let start = points.len();
        points.push(Point {
            time: s.time,
            touch: Touch::of_snap(&a.start),
            fixed: false,
        });
        match (s.duration, &a.duration) {
            (Some(d), Some(_)) => {
                points.push(Point {
                    time: s.time + d,
                    touch: Touch::of_snap(&a.end),
                    fixed: false,
                });
                of_step.push((
                    start,
                    Some(start + 1),
                    Some(Touch::of_condition(&a.over_all)),
                ));
            }
            _ => of_step.push((start, None, None)),
        }
    }
    for t in &task.timed_literals {
        points.push(Point {
            time: t.time,
            touch: Touch::of_literal(t.fact, t.value),
            fixed: true,
        });
    }
    let gap = |a: f64, b: f64| (b - a).clamp(0.0, EPSILON);
    let mut edges = Vec::new();
    for (k, s) in plan.steps.iter().enumerate() {
        if let (_, Some(end), _) = of_step[k] {
            let (start, d) = (of_step[k].0, s.duration.unwrap_or(0.0));
            edges.push(Edge {
                from: start,
                to: end,
                gap: d,
            });
            edges.push(Edge {
                from: end,
                to: start,
                gap: -d,
            });
        }
    }
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            let (a, b) = (&points[i], &points[j]);
            if (a.fixed && b.fixed) || !mutex(&a.touch, &b.touch) {
                continue;
            }
            let (from, to) = if a.time <= b.time { (i, j) } else { (j, i) };
            edges.push(Edge {
                from,
                to,
                gap: gap(points[from].time, points[to].time),
            });
        }
    }
    // Invariants: a happening that interferes with an action's over-all
    // condition stays before its start or after its end.
    for (start, end, inv) in &of_step {
        let (Some(end), Some(inv)) = (end, inv) else {
            continue;
        };
        for (p, point) in points.iter().enumerate() {
            if p == *start || p == *end || !mutex(inv, &point.touch) {
                continue;
            }
            if point.time <= points[*start].time {
                edges.push(Edge {
                    from: p,
                    to: *start,
                    gap: gap(point.time, points[*start].time),
                });
            } else {
                edges.push(Edge {
                    from: *end,
                    to: p,
                    gap: gap(points[*end].time, point.time),
                });
            }
        }
    }
    let times = earliest(&points, &mut edges)?;
    let mut steps: Vec<PlanStep> = plan
        .steps
        .iter()
        .zip(&of_step)
        .map(|(s, (start, _, _))| PlanStep {
            time: times[*start],
            ..s.clone()
        })
        .collect();
    steps.sort_by(|a, b| a.time.total_cmp(&b.time));
    let value = validate(task, &steps).ok()?;
    (value.makespan < before.makespan - 1e-9).then_some((Plan { steps }, value))
}

/// Above this many steps, rescheduling is skipped (its constraints are
/// quadratic in the plan length).
const MAX_RESCHEDULE_STEPS: usize = 600;

/// The least solution of the constraints: longest paths from time 0, by
/// Bellman-Ford passes over the edges in the plan's time order (forward
/// edges settle in one pass; each duration back edge may need another).
/// `None` if it does not settle (a positive cycle: cannot happen for
/// constraints a valid plan satisfies, but rounding is guarded against).
fn earliest(points: &[Point], edges: &mut [Edge]) -> Option<Vec<f64>> {
    let mut t: Vec<f64> = points
        .iter()
        .map(|p| if p.fixed { p.time } else { 0.0 })
        .collect();
    edges.sort_by(|a, b| points[a.from].time.total_cmp(&points[b.from].time));
    for _ in 0..points.len() + 2 {
        let mut changed = false;
        for e in edges.iter() {
            if points[e.to].fixed {
                continue;
            }
            let want = t[e.from] + e.gap;
            if want > t[e.to] + 1e-9 {
                t[e.to] = want;
                changed = true;
            }
        }
        if !changed {
            return Some(t);
        }
    }
    None
}

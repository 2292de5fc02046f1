//! The plan validator, with PDDL 2.1 semantics.
//!
//! A plan becomes a list of happenings (action starts and ends, instantaneous
//! actions, timed initial literals) sorted by time. Happenings at the same
//! time point form one step: none may be mutex with another, all conditions
//! are checked in the state before the step, and all effects are computed
//! from that state. Which happenings share a time point, and whether
//! interfering happenings at different times need a minimum separation,
//! is set by [`ValidateOptions`]: by default VAL's reading (happenings
//! within a tenth of the tolerance of a step's first happening join that
//! step; steps at different times apply in order, however close), or the
//! strict PDDL 2.1 reading (interfering happenings at least ε apart) that
//! the planner's own plans satisfy. Over-all conditions are checked in every state strictly inside
//! an action's interval, durations against their constraints in the state
//! where the action starts, deadlines against the states they span, and the
//! goal in the final state. The first failure is reported with the
//! happening, its time and the reason.
//!
//! The validator is written independently of the search's successor
//! function, so the two check each other.

use super::mutex::Touch;
use super::plan::{PlanStep, fmt_time};
use super::state::{EPSILON, SAME_TIME};
use crate::ground::{ActionId, Condition, GroundTask, Snap};
use std::fmt;
use steps::{
    Touches, apply_group, check_group, choose_variants, group_happenings, same_effects, step_groups,
};

mod steps;

/// The default tolerance, as the benchmarks run VAL (`Validate -t 0.001`):
/// durations may miss their constraint by this much, and (VAL semantics)
/// happenings within a tenth of it are simultaneous. VAL's own default is
/// 0.01, which rejects plans whose happenings are 0.001 apart.
pub const DEFAULT_TOLERANCE: f64 = 0.001;

/// How happenings close in time are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Separation {
    /// VAL's reading (KCL-Planning/VAL, `Plan::Plan` in
    /// `libraries/VAL/src/Plan.cpp` with `struct after` in
    /// `libraries/VAL/include/Plan.h`): the sorted happenings are cut into
    /// steps; a happening joins the current step when its time is at most
    /// `tolerance / 10` after the step's *first* happening (not chained),
    /// and the step takes that first time. Mutex is checked only inside a
    /// step (`Happening::applyTo`); steps at different times are applied
    /// one after the other however close they are.
    Val,
    /// The strict PDDL 2.1 reading: happenings at the same time (within
    /// 1e-7) form a step, and interfering happenings at different times
    /// must be at least ε = `tolerance` apart.
    Strict,
}

/// How the validator reads a plan's times.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ValidateOptions {
    /// Duration tolerance; with [`Separation::Val`] a tenth of it is the
    /// simultaneity window, with [`Separation::Strict`] it is ε.
    pub tolerance: f64,
    /// Which reading of close happenings.
    pub separation: Separation,
}

impl Default for ValidateOptions {
    /// VAL's semantics with the benchmarks' tolerance 0.001.
    fn default() -> Self {
        ValidateOptions {
            tolerance: DEFAULT_TOLERANCE,
            separation: Separation::Val,
        }
    }
}

impl ValidateOptions {
    /// The strict reading with ε = `tolerance`.
    pub fn strict(tolerance: f64) -> Self {
        ValidateOptions {
            tolerance,
            separation: Separation::Strict,
        }
    }

    /// How far after a step's first happening another one still joins it.
    fn window(&self) -> f64 {
        match self.separation {
            Separation::Val => self.tolerance / 10.0,
            Separation::Strict => SAME_TIME,
        }
    }
}

/// What a valid plan achieves.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Valuation {
    /// Time of the last action happening.
    pub makespan: f64,
    /// The cost part of the metric.
    pub cost: f64,
    /// Rewards of reached soft goals minus cost.
    pub net_benefit: f64,
    /// The metric value, when the problem has a metric.
    pub metric: Option<f64>,
    /// Soft goals not reached, by name.
    pub violated: Vec<String>,
}

/// Why a plan is invalid.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Invalid {
    /// The plan step concerned (0-based, in the plan's order), if any.
    pub step: Option<usize>,
    /// The time of the failing happening.
    pub time: f64,
    /// What happened there, e.g. `end of (move cindy r1 h1)`.
    pub happening: String,
    /// What is wrong.
    pub reason: String,
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "at time {}: {}: {}",
            fmt_time(self.time),
            self.happening,
            self.reason
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Start,
    End,
    Instant,
    Literal(usize),
}

#[derive(Clone, Debug)]
struct Happening {
    time: f64,
    kind: Kind,
    step: usize,
    action: Option<ActionId>,
    duration: f64,
}

struct Checker<'t> {
    task: &'t GroundTask,
    facts: Vec<bool>,
    values: Vec<f64>,
    /// Soft goals whose deadline passed while they did not hold.
    lost_soft: Vec<bool>,
    /// The states passed through, kept only when the task has trajectory
    /// constraints.
    trajectory: Option<Vec<crate::ground::StateAt>>,
    /// Each step's first time and the facts before it, kept only for
    /// [`validate_recording`] ([`StepStates::steps`]).
    before_steps: Option<Vec<(f64, Vec<bool>)>>,
}

/// The facts a valid plan passes through, step by step (a step being the
/// happenings the validator applies together), so that plan compression
/// can tell from a lookup that an action cannot start at a time
/// ([`StepStates::before`]).
#[derive(Clone, Debug, Default)]
pub(crate) struct StepStates {
    /// Each step's first time and the facts in the state before it.
    steps: Vec<(f64, Vec<bool>)>,
    /// The facts after the last step.
    last: Vec<bool>,
    /// How far after a step's first happening another one joins it.
    window: f64,
}

impl StepStates {
    /// The facts in the state before the step a new happening at `time`
    /// would join or open, for a plan that differs from the recorded one
    /// only in happenings at `time` or later: every step whose happenings
    /// all lie before `time - window` is applied unchanged before it, and
    /// the first other step is not (its happenings join `time`'s step or
    /// come after it).
    pub(crate) fn before(&self, time: f64) -> &[bool] {
        let k = self
            .steps
            .partition_point(|(first, _)| *first + self.window < time);
        self.steps.get(k).map_or(&self.last[..], |(_, f)| &f[..])
    }
}

impl<'t> Checker<'t> {
    fn describe(&self, h: &Happening, steps: &[PlanStep]) -> String {
        match h.kind {
            Kind::Start => format!("start of ({})", steps[h.step].name),
            Kind::End => format!("end of ({})", steps[h.step].name),
            Kind::Instant => format!("({})", steps[h.step].name),
            Kind::Literal(i) => {
                let t = &self.task.timed_literals[i];
                let fact = self.task.fact_name(t.fact);
                if t.value {
                    format!("timed literal {fact}")
                } else {
                    format!("timed literal (not {fact})")
                }
            }
        }
    }

    /// Why `c` fails in the current state, or `None` when it holds.
    fn failure(&self, c: &Condition, duration: f64) -> Option<String> {
        if let Some(f) = c.pos.iter().find(|f| !self.facts[f.0 as usize]) {
            return Some(format!("{} does not hold", self.task.fact_name(*f)));
        }
        if let Some(f) = c.neg.iter().find(|f| self.facts[f.0 as usize]) {
            return Some(format!("{} holds but must not", self.task.fact_name(*f)));
        }
        if let Some(n) = c.num.iter().find(|n| !n.holds(&self.values, duration)) {
            let text = crate::ground::expr::Named {
                value: n,
                fluents: &self.task.fluents,
            };
            return Some(format!(
                "{text} is false (left side {}, right side {})",
                crate::ground::expr::fmt_num(n.lhs.eval(&self.values, duration)),
                crate::ground::expr::fmt_num(n.rhs.eval(&self.values, duration))
            ));
        }
        None
    }

    fn snap_of(&self, h: &Happening) -> Option<&'t Snap> {
        let a = self.task.action(h.action?);
        match h.kind {
            Kind::Start | Kind::Instant => Some(&a.start),
            Kind::End => Some(&a.end),
            Kind::Literal(_) => None,
        }
    }

    fn touch_of(&self, h: &Happening) -> Touch {
        match h.kind {
            Kind::Literal(i) => {
                let t = &self.task.timed_literals[i];
                Touch::of_literal(t.fact, t.value)
            }
            _ => self.snap_of(h).map(Touch::of_snap).unwrap_or_default(),
        }
    }
}

/// Checks `steps` against `task` with the strict reading and the planner's
/// ε ([`EPSILON`]): the guarantee the planner gives its own plans (and what
/// it checks its rescheduled and compressed plans against), valid under
/// VAL's reading too. Plans from elsewhere are checked with
/// [`validate_with`] and [`ValidateOptions::default`] (VAL's reading).
pub fn validate(task: &GroundTask, steps: &[PlanStep]) -> Result<Valuation, Invalid> {
    validate_with(task, steps, &ValidateOptions::strict(EPSILON))
}

/// [`validate`], also returning the facts before each step of the plan
/// ([`StepStates`]).
pub(crate) fn validate_recording(
    task: &GroundTask,
    steps: &[PlanStep],
) -> Result<(Valuation, StepStates), Invalid> {
    let options = ValidateOptions::strict(EPSILON);
    let mut recorder = StepStates {
        window: options.window(),
        ..StepStates::default()
    };
    let value = check(task, steps, &options, Some(&mut recorder))?;
    Ok((value, recorder))
}

/// Checks `steps` against `task` under `options`. Step names are matched to
/// ground actions case-insensitively; a name that is not a ground action is
/// reported (the grounder keeps every action whose static conditions hold
/// and that is reachable, so such an action can never be applied).
pub fn validate_with(
    task: &GroundTask,
    steps: &[PlanStep],
    options: &ValidateOptions,
) -> Result<Valuation, Invalid> {
    check(task, steps, options, None)
}

/// [`validate_with`], recording the facts before each step into
/// `recorder` when given.
fn check(
    task: &GroundTask,
    steps: &[PlanStep],
    options: &ValidateOptions,
    recorder: Option<&mut StepStates>,
) -> Result<Valuation, Invalid> {
    // The name index is built only when some step is not already resolved
    // to a ground action (the planner's own plans are; compression
    // validates them thousands of times).
    let mut index = None;
    let mut happenings = Vec::new();
    let mut candidates = Vec::with_capacity(steps.len());
    for (i, s) in steps.iter().enumerate() {
        let found = match s.action {
            Some(id) => Some(vec![id]),
            None => index
                .get_or_insert_with(|| task.action_index())
                .get(&normalize_name(&s.name))
                .cloned(),
        };
        let Some(ids) = found else {
            return Err(Invalid {
                step: Some(i),
                time: s.time,
                happening: format!("({})", s.name),
                reason: "no such applicable ground action: the action is undefined, its static \
                         conditions are false, or it is unreachable from the initial state"
                    .into(),
            });
        };
        let id = ids[0];
        candidates.push(ids);
        let act = task.action(id);
        if !s.time.is_finite() || s.time < -SAME_TIME {
            return Err(Invalid {
                step: Some(i),
                time: s.time,
                happening: format!("({})", s.name),
                reason: "start times must be non-negative numbers".into(),
            });
        }
        match (&act.duration, s.duration) {
            (Some(_), Some(d)) => {
                happenings.push(Happening {
                    time: s.time,
                    kind: Kind::Start,
                    step: i,
                    action: Some(id),
                    duration: d,
                });
                happenings.push(Happening {
                    time: s.time + d,
                    kind: Kind::End,
                    step: i,
                    action: Some(id),
                    duration: d,
                });
            }
            (Some(_), None) => {
                return Err(Invalid {
                    step: Some(i),
                    time: s.time,
                    happening: format!("({})", s.name),
                    reason: "a durative action needs a duration `[d]`".into(),
                });
            }
            (None, _) => happenings.push(Happening {
                time: s.time,
                kind: Kind::Instant,
                step: i,
                action: Some(id),
                duration: 0.0,
            }),
        }
    }
    for (i, t) in task.timed_literals.iter().enumerate() {
        happenings.push(Happening {
            time: t.time,
            kind: Kind::Literal(i),
            step: usize::MAX,
            action: None,
            duration: 0.0,
        });
    }
    happenings.sort_by(|a, b| a.time.total_cmp(&b.time));
    let mut checker = Checker {
        task,
        facts: vec![false; task.facts.len()],
        values: task.init_values.clone(),
        lost_soft: vec![false; task.soft_goals.len()],
        trajectory: None,
        before_steps: recorder.is_some().then(Vec::new),
    };
    for f in &task.init {
        checker.facts[f.0 as usize] = true;
    }
    checker.record_state(0.0);
    run(&mut checker, &mut happenings, &candidates, steps, options)?;
    let value = finish(&checker, &happenings)?;
    if let (Some(recorder), Some(recorded)) = (recorder, checker.before_steps) {
        recorder.steps = recorded;
        recorder.last = checker.facts;
    }
    Ok(value)
}

fn normalize_name(name: &str) -> String {
    name.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase()
}

fn run(
    c: &mut Checker<'_>,
    hs: &mut [Happening],
    candidates: &[Vec<ActionId>],
    steps: &[PlanStep],
    options: &ValidateOptions,
) -> Result<(), Invalid> {
    let fail = |c: &Checker<'_>, h: &Happening, reason: String| Invalid {
        step: (h.step != usize::MAX).then_some(h.step),
        time: h.time,
        happening: c.describe(h, steps),
        reason,
    };
    let mut touches = Touches::new(hs);
    let groups = group_happenings(hs, options.window());
    let step_group = step_groups(hs, &groups, steps.len());
    let epsilon = options.tolerance;
    for (g, range) in groups.iter().enumerate() {
        let (i, j) = (range.start, range.end);
        let t = hs[i].time;
        if let Some(r) = &mut c.before_steps {
            r.push((t, c.facts.clone()));
        }
        // Strict reading: ε-separation from earlier happenings that interfere.
        for a in i..j {
            if options.separation == Separation::Val {
                break;
            }
            for b in (0..i).rev() {
                if t - hs[b].time >= epsilon - SAME_TIME {
                    break;
                }
                if touches.mutex(c, a, b) {
                    return Err(fail(
                        c,
                        &hs[a],
                        format!(
                            "it interferes with {} at {}, only {} earlier; mutex happenings must \
                             be at least ε = {} apart",
                            c.describe(&hs[b], steps),
                            fmt_time(hs[b].time),
                            fmt_time(t - hs[b].time),
                            fmt_time(epsilon)
                        ),
                    ));
                }
            }
        }
        for a in i..j {
            for b in i..a {
                if touches.mutex(c, a, b) {
                    return Err(fail(
                        c,
                        &hs[a],
                        format!(
                            "it is simultaneous with {} and they interfere (mutex)",
                            c.describe(&hs[b], steps)
                        ),
                    ));
                }
            }
        }
        // Deadlines on the state that held until now.
        for d in &c.task.goal_deadlines {
            if t > d.deadline + SAME_TIME && !c.facts[d.fact.0 as usize] {
                return Err(fail(
                    c,
                    &hs[i],
                    format!(
                        "goal {} has deadline {} and does not hold after it",
                        c.task.fact_name(d.fact),
                        fmt_time(d.deadline)
                    ),
                ));
            }
        }
        for (k, g) in c.task.soft_goals.iter().enumerate() {
            if g.deadline.is_some_and(|dl| t > dl + SAME_TIME)
                && !g.holds(|f| c.facts[f.0 as usize], &c.values)
            {
                c.lost_soft[k] = true;
            }
        }
        choose_variants(c, hs, i..j, candidates, options.tolerance);
        check_group(c, &hs[i..j], options.tolerance)
            .map_err(|(k, reason)| fail(c, &hs[i + k], reason))?;
        apply_group(c, &hs[i..j]);
        c.record_state(t);
        // Invariants of every action running across the state just reached:
        // started in this step or before, ending in a later one.
        for h in hs.iter().filter(|h| h.kind == Kind::Start) {
            let (started, ended) = step_group[h.step];
            if started <= g && ended > g {
                let chosen = h.action.unwrap_or(ActionId(0));
                let act = c.task.action(chosen);
                // A disjunctive invariant holds while any of its
                // alternatives does, not only the one that held first.
                let another_holds = || {
                    candidates[h.step].iter().any(|&id| {
                        same_effects(c.task.action(id), act)
                            && c.failure(&c.task.action(id).over_all, h.duration).is_none()
                    })
                };
                if let Some(why) = c.failure(&act.over_all, h.duration)
                    && !another_holds()
                {
                    let at = &hs[(i..j).last().unwrap_or(i)];
                    return Err(Invalid {
                        step: Some(h.step),
                        time: t,
                        happening: format!("over all of ({})", steps[h.step].name),
                        reason: format!(
                            "its invariant breaks after {}: {why}{}",
                            c.describe(at, steps),
                            if candidates[h.step].len() > 1 {
                                ", nor does any other alternative of its disjunction hold"
                            } else {
                                ""
                            }
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

fn finish(c: &Checker<'_>, hs: &[Happening]) -> Result<Valuation, Invalid> {
    let makespan = hs
        .iter()
        .filter(|h| h.action.is_some())
        .map(|h| h.time)
        .fold(0.0, f64::max);
    let mut goal = c.task.goal.clone();
    goal.pos.retain(|f| !c.task.artificial_facts.contains(f));
    if let Some(why) = c.failure(&goal, 0.0) {
        return Err(Invalid {
            step: None,
            time: makespan,
            happening: "the goal".into(),
            reason: format!("not reached at the end of the plan: {why}"),
        });
    }
    for alternatives in &c.task.goal_disjunctions {
        if let Ok(why) = alternatives
            .iter()
            .map(|a| c.failure(a, 0.0))
            .try_fold(String::new(), |_, w| w.ok_or(()))
        {
            return Err(Invalid {
                step: None,
                time: makespan,
                happening: "the goal".into(),
                reason: format!(
                    "no alternative of a disjunctive goal holds at the end of the plan (the \
                     last one fails: {why})"
                ),
            });
        }
    }
    for d in &c.task.goal_deadlines {
        if !c.facts[d.fact.0 as usize] {
            return Err(Invalid {
                step: None,
                time: makespan,
                happening: "the goal".into(),
                reason: format!("{} does not hold at the end", c.task.fact_name(d.fact)),
            });
        }
    }
    let broken_preferences = c.check_constraints(makespan)?;
    let values = &c.values[..];
    let violated: Vec<bool> = c
        .task
        .soft_goals
        .iter()
        .enumerate()
        .map(|(k, g)| {
            c.lost_soft[k]
                || !g.holds(|f| c.facts[f.0 as usize], &c.values)
                || g.deadline.is_some_and(|d| makespan > d + SAME_TIME)
        })
        .collect();
    Ok(Valuation {
        makespan,
        cost: c.task.cost(values, makespan),
        net_benefit: c.task.net_benefit(values, makespan, &violated),
        metric: c
            .task
            .metric
            .as_ref()
            .map(|m| m.expr.eval(values, makespan, &violated)),
        violated: c
            .task
            .soft_goals
            .iter()
            .zip(&violated)
            .filter(|(_, v)| **v)
            .map(|(g, _)| g.name.clone())
            .chain(broken_preferences)
            .collect(),
    })
}

// ----- PDDL3 trajectory constraints (the PDDL front end's evaluator) -----

impl Checker<'_> {
    /// Keeps the current state for the trajectory constraints.
    fn record_state(&mut self, time: f64) {
        if self.task.constraints.is_empty() {
            return;
        }
        let state = crate::ground::StateAt {
            time,
            facts: self.facts.clone(),
            values: self.values.clone(),
        };
        self.trajectory.get_or_insert_with(Vec::new).push(state);
    }

    /// Fails on the first broken hard constraint; returns the names of
    /// violated constraint preferences.
    fn check_constraints(&self, makespan: f64) -> Result<Vec<String>, Invalid> {
        let Some(trajectory) = &self.trajectory else {
            return Ok(Vec::new());
        };
        let outcome = crate::ground::evaluate(self.task, trajectory);
        if let Some(&i) = outcome.broken.first() {
            return Err(Invalid {
                step: None,
                time: makespan,
                happening: "the trajectory constraints".into(),
                reason: format!(
                    "the plan breaks {}",
                    self.task.constraints[i].describe(self.task)
                ),
            });
        }
        Ok(outcome
            .violated
            .iter()
            .filter_map(|&i| self.task.constraints[i].preference.clone())
            .collect())
    }
}

//! The grounded temporal planner: search, heuristics, partial satisfaction,
//! deadlines, anytime improvement and plan validation.
//!
//! Public API (what the CLI and the open-world replanner use):
//! - [`plan`]`(task, &PlanConfig) -> PlanOutcome`: plans with explicit
//!   [`Limits`]; the outcome carries the best plan (if any), every
//!   improvement found on the way, why the planner stopped
//!   ([`StopReason`]), the soft goals it skipped and why, the reasons a
//!   task is unsolvable, and [`SearchStats`].
//! - [`plan_with`]: the same, calling back on each improvement (the CLI
//!   prints them as they come).
//! - [`validate`]`(task, steps) -> Result<Valuation, Invalid>`: PDDL 2.1
//!   plan validation, naming the failing happening and the reason.
//!
//! How it plans: forward search over temporal states ([`state`]) with a
//! relaxed-plan heuristic ([`heuristic`]) in a lazy greedy best-first search
//! with preferred operators ([`search`]). Soft goals are chosen before
//! search by their reward against the relaxed cost of reaching them
//! ([`psp`]); the chosen ones become goals of the search, and anytime mode
//! then tries to add the skipped ones and to shorten the makespan under a
//! bound, keeping each better plan.

mod facts;
pub mod heuristic;
pub mod landmarks;
pub mod limits;
mod lists;
mod mutex;
pub mod plan;
mod polish;
pub mod postprocess;
pub mod psp;
pub mod schedule;
pub mod search;
pub mod state;
pub mod validate;
pub mod warm;

pub use limits::{Limits, MemoryProbe, StopReason};
pub use plan::{Plan, PlanStep};
pub use psp::{SkipReason, SkippedGoal};
pub use search::SearchStats;
pub use validate::{Invalid, Valuation, validate};
pub use warm::{WarmReport, WarmStart, plan_warm};

use crate::ground::{Condition, GroundTask};
use heuristic::Relaxed;
use polish::polish;
pub use polish::{PolishBudget, polish_budget};
use state::{Dynamics, Step};
use std::time::{Duration, Instant};

/// Expansions the first (concurrent) search gets before the sequential
/// fallback runs. A concurrent search that finds a plan mostly finds it
/// early; one that has not found it after this many is usually stuck on a
/// plateau that the sequential space, with rescheduling afterwards, leaves
/// faster.
const FIRST_PHASE_NODES: u64 = 10_000;

/// Expansions the sequential search without landmarks gets before the
/// one with landmarks runs. The plain search finds most sequential plans
/// quickly and its plans are shorter where both succeed; the landmark
/// search costs more per expansion and pays where the relaxed plan alone
/// misleads (puzzles whose goals must be reached in a certain order).
const PLAIN_SEQUENTIAL_NODES: u64 = 20_000;

/// How to plan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanConfig {
    /// Budgets.
    pub limits: Limits,
    /// Keep improving after the first plan until a limit is hit.
    pub anytime: bool,
    /// Without `anytime`: after the first plan, spend a few expansions
    /// ([`polish_budget`]) on searches for a shorter one (see [`polish`]).
    /// `cindy plan` turns it on unless `--no-polish`; off in `default()`,
    /// which the replanning loops (executive, owq) use, where every
    /// millisecond of a replan is a pause of the robot.
    pub polish: bool,
    /// Lazy or eager evaluation of successors.
    pub evaluation: search::Evaluation,
    /// Tie-breaking among states with equally long relaxed plans (the
    /// first search's; anytime improvement cycles through all of them).
    pub guidance: search::Guidance,
}

/// A plan with its value.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FoundPlan {
    /// The plan.
    pub plan: Plan,
    /// Makespan, cost, net benefit, metric, violated soft goals (computed by
    /// the validator).
    pub value: Valuation,
    /// Time from the start of planning.
    pub seconds: f64,
}

/// Everything a planning call produced.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PlanOutcome {
    /// The best plan found, if any.
    pub best: Option<FoundPlan>,
    /// Each improvement, in order (the last equals `best`).
    pub improvements: Vec<FoundPlan>,
    /// Why the planner stopped.
    pub stop: StopReason,
    /// Why the task is unsolvable, when relaxed reachability proves it
    /// (e.g. `goal (at p1 b) is unreachable`).
    pub unsolvable_reasons: Vec<String>,
    /// Soft goals the planner decided not to pursue, and why.
    pub skipped: Vec<SkippedGoal>,
    /// Search counters over all searches.
    pub stats: SearchStats,
    /// What landmark generation found, when a search used landmarks.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landmarks: Option<landmarks::GenerationReport>,
    /// Total time spent.
    pub seconds: f64,
}

/// Plans for `task` (see the module docs).
pub fn plan(task: &GroundTask, config: &PlanConfig) -> PlanOutcome {
    plan_with(task, config, &mut |_| {})
}

struct Driver<'t> {
    dynamics: Dynamics<'t>,
    relaxed: Relaxed,
    started: Instant,
    deadline: Option<Instant>,
    limits: Limits,
    evaluation: search::Evaluation,
    guidance: search::Guidance,
    /// Makespan in the search's own timeline (before rescheduling) of the
    /// plan found last, and of the best plan.
    last_raw: Option<f64>,
    best_raw: Option<f64>,
    /// Whether a search stopped because its share of the time ran out
    /// (reported as exhausted, but the space was not).
    share_ran_out: bool,
    /// Soft goals that elimination dropped from a plan because reaching
    /// them cost more than they are worth.
    unprofitable: Vec<String>,
    stats: SearchStats,
    best: Option<FoundPlan>,
    improvements: Vec<FoundPlan>,
    /// The task's landmarks, generated when a search first asks for them.
    landmarks: Option<std::rc::Rc<landmarks::LandmarkGraph>>,
    /// When every search stops, whatever its share of the time (the
    /// polish's time budget, [`polish_budget`]); the shares are still taken
    /// of the whole time left, so a node-bounded polish is not changed by
    /// it until it binds.
    stop_searches_at: Option<Instant>,
    /// Evaluations shared by the first search and the bounded searches
    /// after it ([`improve`]) when improvement follows, dropped when it
    /// ends; `None` when nothing would read them again.
    cache: Option<std::cell::RefCell<search::EvalCache>>,
}

/// The state space one search of the driver explores.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Space {
    /// Concurrent: actions may start while others run.
    Concurrent,
    /// Sequential: each action ends before the next starts (the scheduler
    /// compresses the plan).
    Sequential,
    /// Sequential, the landmark count alongside the relaxed plan (LAMA's
    /// alternation; hard goals only).
    SequentialLandmarks,
}

impl Driver<'_> {
    /// The landmarks for the searches that use them: only for hard goals
    /// (the graph is the task's hard goals'), generated once.
    fn landmarks_for(
        &mut self,
        goal: &Condition,
        space: Space,
    ) -> Option<std::rc::Rc<landmarks::LandmarkGraph>> {
        let task = self.dynamics.task;
        if space != Space::SequentialLandmarks || !task.soft_goals.is_empty() || goal != &task.goal
        {
            return None;
        }
        if self.landmarks.is_none() {
            let limits = landmarks::LandmarkLimits {
                deadline: self.deadline,
                ..landmarks::LandmarkLimits::default()
            };
            let graph = landmarks::generate(task, &limits);
            self.landmarks = Some(std::rc::Rc::new(graph));
        }
        self.landmarks.clone()
    }

    fn remaining(&self) -> Option<Duration> {
        self.deadline
            .map(|d| d.saturating_duration_since(Instant::now()))
    }

    /// Searches for `goal` with a share of the remaining time: a
    /// concurrent search first; if it finds nothing in 30% of the share
    /// (or [`FIRST_PHASE_NODES`]), a sequential one (much smaller space;
    /// its plan is compressed by the scheduler) for
    /// [`PLAIN_SEQUENTIAL_NODES`], then a sequential one with landmarks
    /// for half of what is left; then concurrent again, with the other
    /// evaluation (eager after lazy, lazy after eager). Bounded (anytime)
    /// searches are concurrent only.
    fn run(
        &mut self,
        goal: &Condition,
        bound: Option<f64>,
        share: f64,
        on_improve: &mut dyn FnMut(&FoundPlan),
    ) -> StopReason {
        let Some(left) = self.remaining() else {
            return self
                .run_one(goal, bound, None, Space::Concurrent, on_improve)
                .0;
        };
        let end = Instant::now() + left.mul_f64(share.clamp(0.0, 1.0));
        if bound.is_some() || !self.dynamics.task.is_temporal() {
            return self
                .run_one(goal, bound, Some(end), Space::Concurrent, on_improve)
                .0;
        }
        let part = |f: f64| {
            let now = Instant::now();
            now + end.saturating_duration_since(now).mul_f64(f)
        };
        let (stop, found) = self.run_one_capped(
            goal,
            Some(part(0.3)),
            FIRST_PHASE_NODES,
            Space::Concurrent,
            on_improve,
        );
        if found || stop.is_limit() && stop != StopReason::TimeLimit {
            return stop;
        }
        let (stop, found) = self.run_one_capped(
            goal,
            Some(part(0.2)),
            PLAIN_SEQUENTIAL_NODES,
            Space::Sequential,
            on_improve,
        );
        if found || stop.is_limit() && stop != StopReason::TimeLimit {
            return stop;
        }
        // Then the sequential search counts landmarks alongside the
        // relaxed plan (LAMA's alternation), for tasks whose goals must be
        // reached in an order the relaxed plan with novelty does not see.
        let space = Space::SequentialLandmarks;
        let (stop, found) = self.run_one(goal, None, Some(part(0.5)), space, on_improve);
        if found || stop.is_limit() && stop != StopReason::TimeLimit {
            return stop;
        }
        // The last phase searches with the other evaluation: the two
        // order successors differently, and where one is stuck on a plateau
        // (sokoban) the other often is not.
        let saved = self.evaluation;
        self.evaluation = match saved {
            search::Evaluation::Lazy => search::Evaluation::Eager,
            search::Evaluation::Eager => search::Evaluation::Lazy,
        };
        let stop = self
            .run_one(goal, None, Some(end), Space::Concurrent, on_improve)
            .0;
        self.evaluation = saved;
        stop
    }

    /// A search that also stops after `cap` expansions.
    fn run_one_capped(
        &mut self,
        goal: &Condition,
        deadline: Option<Instant>,
        cap: u64,
        space: Space,
        on_improve: &mut dyn FnMut(&FoundPlan),
    ) -> (StopReason, bool) {
        let saved = self.limits.nodes;
        let cap = self.stats.expanded.saturating_add(cap);
        self.limits.nodes = Some(saved.map_or(cap, |n| n.min(cap)));
        let (stop, found) = self.run_one(goal, None, deadline, space, on_improve);
        self.limits.nodes = saved;
        let own_cap =
            stop == StopReason::NodeLimit && saved.is_none_or(|n| self.stats.expanded < n);
        (if own_cap { StopReason::Exhausted } else { stop }, found)
    }

    /// Runs one search until `deadline`; returns why it stopped and whether
    /// it found a plan.
    fn run_one(
        &mut self,
        goal: &Condition,
        bound: Option<f64>,
        deadline: Option<Instant>,
        space: Space,
        on_improve: &mut dyn FnMut(&FoundPlan),
    ) -> (StopReason, bool) {
        let nodes = self
            .limits
            .nodes
            .map(|n| n.saturating_sub(self.stats.expanded));
        let evaluation = self.evaluation;
        let guidance = self.guidance;
        let memory_bytes = self.limits.memory_bytes;
        let landmarks = self.landmarks_for(goal, space);
        let query = search::Query {
            evaluation,
            concurrent: space == Space::Concurrent,
            goal,
            makespan_bound: bound,
            deadline,
            memory_bytes,
            memory_probe: self.limits.memory_probe,
            nodes,
            guidance,
            landmarks: landmarks.as_deref(),
            cache: self.cache.as_ref(),
        };
        let query = search::Query {
            deadline: match (query.deadline, self.stop_searches_at) {
                (Some(d), Some(s)) => Some(d.min(s)),
                (d, s) => d.or(s),
            },
            ..query
        };
        let mut stats = SearchStats::default();
        let (found, stop) = search::search(&self.dynamics, &self.relaxed, &query, &mut stats);
        self.stats.absorb(&stats);
        let got = found.is_some();
        if let Some(found) = found {
            let raw = found.last.makespan;
            self.last_raw = Some(raw);
            if self.offer(&found.steps, on_improve) {
                self.best_raw = Some(raw);
            }
        }
        if stop == StopReason::TimeLimit && self.remaining().is_some_and(|r| !r.is_zero()) {
            // Only this search's share ran out.
            self.share_ran_out = true;
            return (StopReason::Exhausted, got);
        }
        (stop, got)
    }

    /// Compression is bounded by work (see `schedule::compress`); the clock
    /// only stops it when a quarter of the time left has gone, so that a
    /// busy machine does not change the plan.
    fn compress_deadline(&self) -> Instant {
        let cap = Duration::from_secs(3600);
        let budget = self.remaining().map_or(cap, |r| r / 4);
        Instant::now() + budget
    }

    /// The shortest of the valid plan, its compression and the deordered
    /// and rescheduled versions of both (each re-validated; a version is
    /// taken only when shorter and not worse by the metric).
    fn shortest_schedule(&self, plan: Plan, value: Valuation) -> (Plan, Valuation) {
        let task = self.dynamics.task;
        let mut best = (plan, value);
        let consider = |best: &mut (Plan, Valuation), found: Option<(Plan, Valuation)>| {
            if let Some((p, v)) = found
                && v.makespan < best.1.makespan - 1e-9
                && !better(task, &best.1, &v)
            {
                *best = (p, v);
            }
        };
        let rescheduled = schedule::reschedule(task, &best.0);
        let compressed = schedule::compress(task, &best.0, Some(self.compress_deadline()));
        let compressed_rescheduled = compressed
            .as_ref()
            .and_then(|(p, _)| schedule::reschedule(task, p));
        consider(&mut best, rescheduled);
        consider(&mut best, compressed);
        consider(&mut best, compressed_rescheduled);
        best
    }

    /// The plan without the steps it does not need
    /// ([`postprocess::eliminate`]; never worse by [`better`]). Soft goals
    /// the plan reached only through steps that cost more than their reward
    /// are remembered as unprofitable.
    fn without_spare_steps(&mut self, plan: Plan, value: Valuation) -> (Plan, Valuation) {
        let Some(e) = postprocess::eliminate(self.dynamics.task, &plan) else {
            return (plan, value);
        };
        for name in &e.value.violated {
            if !value.violated.contains(name) && !self.unprofitable.contains(name) {
                self.unprofitable.push(name.clone());
            }
        }
        (e.plan, e.value)
    }

    /// Turns steps into a plan, validates it, and keeps it if better.
    fn offer(&mut self, steps: &[Step], on_improve: &mut dyn FnMut(&FoundPlan)) -> bool {
        let plan = to_plan(self.dynamics.task, steps);
        let Ok(value) = validate(self.dynamics.task, &plan.steps) else {
            return false;
        };
        let (plan, value) = self.without_spare_steps(plan, value);
        let (plan, value) = self.shortest_schedule(plan, value);
        let better = match &self.best {
            None => true,
            Some(b) => better(self.dynamics.task, &value, &b.value),
        };
        if better {
            let found = FoundPlan {
                plan,
                value,
                seconds: self.started.elapsed().as_secs_f64(),
            };
            on_improve(&found);
            self.improvements.push(found.clone());
            self.best = Some(found);
        }
        better
    }
}

/// Whether plan value `a` beats `b`: a higher net benefit when the problem
/// has soft goals, else a better metric, then a shorter makespan.
fn better(task: &GroundTask, a: &Valuation, b: &Valuation) -> bool {
    const TOL: f64 = 1e-6;
    // With soft goals, net benefit decides: it is the rewards reached minus
    // the metric's cost part, so it orders plans as a PDDL3 metric does and
    // also counts the rewards of `[r] - soft` goals, which no metric names.
    let primary = |v: &Valuation| match (&task.metric, v.metric) {
        _ if !task.soft_goals.is_empty() => Some(-v.net_benefit),
        (Some(m), Some(x)) if x.is_finite() => Some(if m.minimize { x } else { -x }),
        _ => None,
    };
    if let (Some(pa), Some(pb)) = (primary(a), primary(b)) {
        if pa < pb - TOL {
            return true;
        }
        if pa > pb + TOL {
            return false;
        }
    }
    a.makespan < b.makespan - TOL
}

/// Converts search steps into plan steps (artificial actions dropped).
fn to_plan(task: &GroundTask, steps: &[Step]) -> Plan {
    let mut out = Vec::new();
    for s in steps {
        if let Step::Start {
            action,
            time,
            duration,
        } = s
        {
            let a = task.action(*action);
            if a.artificial {
                continue;
            }
            out.push(PlanStep {
                time: *time,
                name: a.name.clone(),
                duration: a.duration.as_ref().map(|_| *duration),
                action: Some(*action),
            });
        }
    }
    Plan { steps: out }
}

/// Like [`plan`], calling `on_improve` with every better plan as soon as it
/// is found.
pub fn plan_with(
    task: &GroundTask,
    config: &PlanConfig,
    on_improve: &mut dyn FnMut(&FoundPlan),
) -> PlanOutcome {
    let started = Instant::now();
    let mut driver = Driver {
        dynamics: Dynamics::new(task),
        relaxed: Relaxed::new(task),
        started,
        // A time limit past the clock's range is no limit.
        deadline: config.limits.time.and_then(|t| started.checked_add(t)),
        limits: config.limits.clone(),
        evaluation: config.evaluation,
        guidance: config.guidance,
        last_raw: None,
        best_raw: None,
        share_ran_out: false,
        unprofitable: Vec::new(),
        stats: SearchStats::default(),
        best: None,
        improvements: Vec::new(),
        landmarks: None,
        stop_searches_at: None,
        cache: None,
    };
    let init = driver.dynamics.initial();
    let mut hard: Vec<_> = task.goal.pos.clone();
    hard.extend(task.goal_deadlines.iter().map(|d| d.fact));
    let unreachable = driver.relaxed.unreachable(&init, &hard);
    let outcome = |driver: Driver<'_>, stop, reasons, skipped| PlanOutcome {
        best: driver.best,
        improvements: driver.improvements,
        stop,
        unsolvable_reasons: reasons,
        skipped,
        stats: driver.stats,
        landmarks: driver.landmarks.as_ref().map(|g| g.report),
        seconds: started.elapsed().as_secs_f64(),
    };
    if !unreachable.is_empty() {
        let reasons = unreachable
            .iter()
            .map(|f| {
                format!(
                    "goal {} is unreachable: no sequence of actions can make it true, even \
                     ignoring deletes",
                    task.fact_name(*f)
                )
            })
            .collect();
        return outcome(driver, StopReason::Unsolvable, reasons, Vec::new());
    }
    // Deadlines (and timed literals) by temporal relaxed reachability.
    let late = crate::ground::earliest::late_goals(task);
    if !late.is_empty() {
        let reasons = late.iter().map(|l| l.describe(task)).collect();
        return outcome(driver, StopReason::Unsolvable, reasons, Vec::new());
    }
    let selection = psp::select(task, &driver.relaxed, &init);
    let stop = if task.soft_goals.is_empty() {
        plan_hard(&mut driver, config.anytime, config.polish, on_improve)
    } else {
        psp::plan_soft(&mut driver, &selection, config.anytime, on_improve)
    };
    let skipped = psp::skipped_in(task, &selection, driver.best.as_ref(), &driver.unprofitable);
    outcome(driver, stop, Vec::new(), skipped)
}

/// Plans for the hard goals; in anytime mode, then searches again under a
/// shrinking makespan bound (or, with `polish_first`, for a few
/// expansions: [`polish`]). When either follows, the first search keeps
/// its evaluations for them ([`search::EvalCache`]).
fn plan_hard(
    driver: &mut Driver<'_>,
    anytime: bool,
    polish_first: bool,
    on_improve: &mut dyn FnMut(&FoundPlan),
) -> StopReason {
    let goal = driver.dynamics.task.goal.clone();
    if (anytime || polish_first) && driver.dynamics.task.is_temporal() {
        driver.cache = Some(std::cell::RefCell::new(search::EvalCache::new(
            cache_budget(&driver.limits),
        )));
    }
    let first = driver.run(&goal, None, 1.0, on_improve);
    if driver.best.is_none() {
        return first;
    }
    if anytime {
        return improve_makespan(driver, &goal, on_improve);
    }
    if polish_first {
        polish(driver, &goal, on_improve);
    }
    first
}

/// The search configurations anytime improvement cycles through: one
/// search that fails under a bound (its share of the time runs out, or its
/// pruned space is exhausted) hands over to the next, since a different
/// ordering often reaches a shorter plan that the first one misses.
const IMPROVERS: [(search::Evaluation, search::Guidance); 4] = [
    (search::Evaluation::Lazy, search::Guidance::Makespan),
    (search::Evaluation::Eager, search::Guidance::Makespan),
    (search::Evaluation::Lazy, search::Guidance::Length),
    (search::Evaluation::Eager, search::Guidance::Length),
];

/// The share of the remaining time one bounded improvement search gets.
const IMPROVER_SHARE: f64 = 0.25;

/// How far below the incumbent's makespan a configuration first aims (a
/// fraction of it): a search that must beat the incumbent by a wide margin
/// prunes far more of the space by its makespan estimate, so it either
/// finds a much shorter plan quickly or exhausts quickly, where a search
/// just under the incumbent mostly finds plans a few ε shorter.
const FIRST_CUT: f64 = 0.25;

/// Below this fraction the aim is the incumbent itself.
const MIN_CUT: f64 = 0.02;

/// The share of the remaining time a search aiming below the incumbent
/// gets (it is speculative: the plan it wants may not exist).
const CUT_SHARE: f64 = 0.1;

/// Searches for plans shorter than the best one, cycling through
/// [`IMPROVERS`] under the best plan's makespan, until every configuration
/// in a row has exhausted its space without a shorter plan, or a limit is
/// hit (a search whose share of the time ran out is tried again on the
/// next cycle, with a share of what is left). Each configuration first
/// aims a quarter below the incumbent, and halves the cut after each
/// search that finds nothing (see [`FIRST_CUT`]), before it searches
/// under the incumbent itself.
fn improve_makespan(
    driver: &mut Driver<'_>,
    goal: &Condition,
    on_improve: &mut dyn FnMut(&FoundPlan),
) -> StopReason {
    improve(driver, goal, false, on_improve)
}

/// [`improve_makespan`]; with `first_miss_ends`, it also stops at the
/// first search that expands states without finding a shorter plan (the
/// polish: [`polish`]).
fn improve(
    driver: &mut Driver<'_>,
    goal: &Condition,
    first_miss_ends: bool,
    on_improve: &mut dyn FnMut(&FoundPlan),
) -> StopReason {
    if !driver.dynamics.task.is_temporal() {
        return StopReason::Solved;
    }
    let saved = (driver.evaluation, driver.guidance);
    let mut which = IMPROVERS
        .iter()
        .position(|&c| c == saved)
        .unwrap_or_default();
    let mut exhausted_in_a_row = 0;
    let mut cut = FIRST_CUT;
    // The bound is on the search's own timeline: the best plan was
    // rescheduled after it was found, so its raw makespan is the one a
    // search must beat; a raw-shorter plan may or may not reschedule to a
    // shorter one (`offer` decides), but the bound keeps falling.
    let mut bound = driver
        .best_raw
        .or(driver.best.as_ref().map(|b| b.value.makespan));
    if driver.cache.is_none() {
        driver.cache = Some(std::cell::RefCell::new(search::EvalCache::new(
            cache_budget(&driver.limits),
        )));
    }
    let stop = loop {
        let Some(b) = bound else {
            break StopReason::Exhausted;
        };
        (driver.evaluation, driver.guidance) = IMPROVERS[which];
        driver.last_raw = None;
        driver.share_ran_out = false;
        let (aim, share) = if cut >= MIN_CUT {
            (b * (1.0 - cut), CUT_SHARE)
        } else {
            (b, IMPROVER_SHARE)
        };
        let expanded = driver.stats.expanded;
        let stop = driver.run(goal, Some(aim), share, on_improve);
        if stop.is_limit() {
            break stop;
        }
        // The polish's own time is up: each later search would stop at
        // once as a share that ran out, and the loop would go on until the
        // whole run's limit.
        if driver.stop_searches_at.is_some_and(|t| Instant::now() >= t) {
            break StopReason::TimeLimit;
        }
        if let Some(raw) = driver.last_raw.filter(|&r| r < b) {
            bound = Some(raw);
            exhausted_in_a_row = 0;
            continue;
        }
        if first_miss_ends && driver.stats.expanded > expanded {
            break StopReason::Exhausted;
        }
        if cut >= MIN_CUT {
            cut /= 2.0;
            continue;
        }
        if driver.share_ran_out {
            exhausted_in_a_row = 0;
        } else {
            exhausted_in_a_row += 1;
        }
        if exhausted_in_a_row == IMPROVERS.len() {
            break StopReason::Exhausted;
        }
        which = (which + 1) % IMPROVERS.len();
        cut = FIRST_CUT;
    };
    (driver.evaluation, driver.guidance) = saved;
    driver.cache = None;
    stop
}

/// The most the bounded searches' evaluation cache keeps: a quarter of
/// the memory budget, at most [`CACHE_MAX_BYTES`].
fn cache_budget(limits: &Limits) -> usize {
    limits
        .memory_bytes
        .map_or(CACHE_MAX_BYTES, |m| (m / 4).min(CACHE_MAX_BYTES))
}

/// See [`cache_budget`].
const CACHE_MAX_BYTES: usize = 256 << 20;

//! The search, partial satisfaction, deadlines and the validator on small
//! hand-built ground tasks. Every plan the planner returns is validated.

use cindy::ground::*;
use cindy::planner::{self, PlanConfig, PlanStep, StopReason};

/// Builds ground tasks by name.
#[derive(Default)]
struct Builder {
    task: GroundTask,
}

impl Builder {
    fn fact(&mut self, name: &str) -> FactId {
        if let Some(i) = self.task.facts.iter().position(|f| f.name == name) {
            return FactId(i as u32);
        }
        self.task.facts.push(name.into());
        FactId(self.task.facts.len() as u32 - 1)
    }

    fn facts(&mut self, names: &[&str]) -> Vec<FactId> {
        names.iter().map(|n| self.fact(n)).collect()
    }

    fn init(&mut self, names: &[&str]) {
        let f = self.facts(names);
        self.task.init.extend(f);
    }

    fn goal(&mut self, names: &[&str]) {
        let f = self.facts(names);
        self.task.goal.pos.extend(f);
    }

    fn cond(&mut self, pos: &[&str], neg: &[&str]) -> Condition {
        Condition {
            pos: self.facts(pos),
            neg: self.facts(neg),
            num: Vec::new(),
        }
    }

    fn eff(&mut self, add: &[&str], del: &[&str]) -> Effect {
        Effect {
            add: self.facts(add),
            del: self.facts(del),
            num: Vec::new(),
        }
    }

    /// A durative action: (start pre, start add, start del), over all,
    /// (end pre, end add, end del).
    #[allow(clippy::too_many_arguments)]
    fn durative(
        &mut self,
        name: &str,
        d: f64,
        start_pre: &[&str],
        start_add: &[&str],
        start_del: &[&str],
        over_all: &[&str],
        end_add: &[&str],
        end_del: &[&str],
    ) {
        let start = Snap {
            pre: self.cond(start_pre, &[]),
            eff: self.eff(start_add, start_del),
            cond_eff: Vec::new(),
        };
        let over_all = self.cond(over_all, &[]);
        let end = Snap {
            pre: Condition::default(),
            eff: self.eff(end_add, end_del),
            cond_eff: Vec::new(),
        };
        self.task.actions.push(GroundAction {
            name: name.to_string(),
            call: None,
            duration: Some(DurationBounds::fixed(d)),
            start,
            over_all,
            end,
            cost: 0.0,
            artificial: false,
        });
    }

    fn instant(&mut self, name: &str, pre: &[&str], add: &[&str], del: &[&str], cost: f64) {
        let start = Snap {
            pre: self.cond(pre, &[]),
            eff: self.eff(add, del),
            cond_eff: Vec::new(),
        };
        self.task.actions.push(GroundAction {
            name: name.to_string(),
            call: None,
            duration: None,
            start,
            over_all: Condition::default(),
            end: Snap::default(),
            cost,
            artificial: false,
        });
    }

    fn soft(&mut self, name: &str, facts: &[&str], reward: f64) {
        let condition = self.cond(facts, &[]);
        self.task.soft_goals.push(SoftGoal {
            name: name.to_string(),
            condition,
            alternatives: Vec::new(),
            reward,
            deadline: None,
        });
    }
}

/// A corridor: r1 - h1 - r2, the robot in r1.
fn corridor() -> Builder {
    let mut b = Builder::default();
    b.task.domain = "corridor".into();
    b.task.problem = "p".into();
    b.init(&["(at cindy r1)"]);
    for (from, to, d) in [
        ("r1", "h1", 4.0),
        ("h1", "r1", 4.0),
        ("h1", "r2", 3.0),
        ("r2", "h1", 3.0),
    ] {
        let at_from = format!("(at cindy {from})");
        let at_to = format!("(at cindy {to})");
        b.durative(
            &format!("move cindy {from} {to}"),
            d,
            &[&at_from],
            &[],
            &[&at_from],
            &[],
            &[&at_to],
            &[],
        );
    }
    b
}

fn quick() -> PlanConfig {
    let mut c = PlanConfig::default();
    c.limits.time = Some(std::time::Duration::from_secs(10));
    c
}

/// Plans, checks the plan with the validator, and returns the plan text.
fn solve(task: &GroundTask, config: &PlanConfig) -> (String, planner::PlanOutcome) {
    let out = planner::plan(task, config);
    let best = out.best.as_ref().expect("a plan");
    let v = planner::validate(task, &best.plan.steps).expect("the plan validates");
    assert_eq!(v, best.value);
    (best.plan.to_string(), out)
}

#[test]
fn a_sequential_temporal_plan() {
    let mut b = corridor();
    b.goal(&["(at cindy r2)"]);
    let (plan, out) = solve(&b.task, &quick());
    assert_eq!(
        plan,
        "0.000: (move cindy r1 h1) [4.000]\n4.001: (move cindy h1 r2) [3.000]\n"
    );
    assert!((out.best.unwrap().value.makespan - 7.001).abs() < 1e-9);
}

#[test]
fn required_concurrency_is_found() {
    // Mending a fuse needs light over all; a match gives light only while it
    // burns (deleted at its end): the mend must run inside the match.
    let mut b = Builder::default();
    b.init(&["(unused match1)", "(handfree)"]);
    b.durative(
        "light match1",
        8.0,
        &["(unused match1)"],
        &["(light)"],
        &["(unused match1)"],
        &[],
        &[],
        &["(light)"],
    );
    b.durative(
        "mend fuse1",
        5.0,
        &["(handfree)"],
        &[],
        &["(handfree)"],
        &["(light)"],
        &["(mended fuse1)", "(handfree)"],
        &[],
    );
    b.goal(&["(mended fuse1)"]);
    let (plan, _) = solve(&b.task, &quick());
    assert_eq!(
        plan,
        "0.000: (light match1) [8.000]\n0.001: (mend fuse1) [5.000]\n"
    );
}

#[test]
fn unreachable_goals_are_reported() {
    let mut b = corridor();
    b.goal(&["(at cindy r9)"]);
    let out = planner::plan(&b.task, &quick());
    assert_eq!(out.stop, StopReason::Unsolvable);
    assert!(out.best.is_none());
    assert_eq!(
        out.unsolvable_reasons,
        vec!["goal (at cindy r9) is unreachable: no sequence of actions can make it true, even ignoring deletes".to_string()]
    );
}

#[test]
fn timed_literal_deadlines_constrain_the_plan() {
    // The door closes at time 5: only going through it early works.
    let mut b = Builder::default();
    b.init(&["(at cindy a)", "(open door)"]);
    b.durative(
        "pass cindy a b",
        2.0,
        &["(at cindy a)"],
        &[],
        &["(at cindy a)"],
        &["(open door)"],
        &["(at cindy b)"],
        &[],
    );
    b.durative(
        "wait cindy",
        4.0,
        &["(at cindy a)"],
        &[],
        &[],
        &[],
        &["(rested)"],
        &[],
    );
    let door = b.fact("(open door)");
    b.task.timed_literals.push(TimedLiteral {
        time: 5.0,
        fact: door,
        value: false,
    });
    b.goal(&["(at cindy b)", "(rested)"]);
    let (plan, _) = solve(&b.task, &quick());
    // Rest first (4 s) then pass (2 s) would need the door until 6.001.
    assert!(plan.contains("(pass cindy a b) [2.000]"));
    let pass_start: f64 = plan
        .lines()
        .find(|l| l.contains("pass"))
        .and_then(|l| l.split(':').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!(pass_start + 2.0 < 5.0);
}

#[test]
fn goal_deadlines_are_met_or_the_task_fails() {
    let mut b = corridor();
    let r2 = b.fact("(at cindy r2)");
    b.goal(&["(at cindy r2)"]);
    b.task.goal_deadlines.push(GoalDeadline {
        fact: r2,
        deadline: 6.0,
    });
    let out = planner::plan(&b.task, &quick());
    assert!(out.best.is_none(), "r2 cannot be reached by time 6");
    // Temporal relaxed reachability proves it before any search.
    assert_eq!(out.stop, StopReason::Unsolvable);
    assert_eq!(out.stats.expanded, 0);
    assert!(
        out.unsolvable_reasons[0].starts_with("goal (at cindy r2) must hold by its deadline 6"),
        "{:?}",
        out.unsolvable_reasons
    );
    b.task.goal_deadlines[0].deadline = 8.0;
    solve(&b.task, &quick());
}

#[test]
fn soft_goals_are_chosen_by_net_benefit() {
    let mut b = Builder::default();
    b.init(&["(at a)"]);
    b.instant("go a b", &["(at a)"], &["(at b)"], &["(at a)"], 1.0);
    b.instant("go b c", &["(at b)"], &["(at c)"], &["(at b)"], 50.0);
    b.instant("pick x", &["(at b)"], &["(has x)"], &[], 1.0);
    b.soft("have-x", &["(has x)"], 10.0);
    b.soft("at-c", &["(at c)"], 20.0);
    b.soft("have-y", &["(has y)"], 100.0);
    b.task.fluents.push("(total-cost)".into());
    b.task.init_values.push(0.0);
    for a in &mut b.task.actions {
        a.start.eff.num.push(NumEffect {
            fluent: FluentId(0),
            op: UpdateOp::Increase,
            expr: NumExpr::Const(a.cost),
        });
    }
    b.task.metric = Some(Metric {
        minimize: true,
        expr: MetricExpr::Add(
            Box::new(MetricExpr::Fluent(FluentId(0))),
            Box::new(MetricExpr::Add(
                Box::new(MetricExpr::Mul(
                    Box::new(MetricExpr::Const(10.0)),
                    Box::new(MetricExpr::Violated(0)),
                )),
                Box::new(MetricExpr::Add(
                    Box::new(MetricExpr::Mul(
                        Box::new(MetricExpr::Const(20.0)),
                        Box::new(MetricExpr::Violated(1)),
                    )),
                    Box::new(MetricExpr::Mul(
                        Box::new(MetricExpr::Const(100.0)),
                        Box::new(MetricExpr::Violated(2)),
                    )),
                )),
            )),
        ),
    });
    let mut config = quick();
    config.anytime = true;
    let (plan, out) = solve(&b.task, &config);
    assert_eq!(plan, "0.000: (go a b)\n1.000: (pick x)\n");
    let best = out.best.unwrap();
    assert_eq!(best.value.net_benefit, 8.0);
    assert_eq!(best.value.violated, vec!["at-c", "have-y"]);
    let reasons: Vec<_> = out
        .skipped
        .iter()
        .map(|s| format!("{} {}", s.name, s.reason))
        .collect();
    assert_eq!(reasons, vec!["at-c unprofitable", "have-y unreachable"]);
}

/// Two robots at `a`, each with a 5-second `move ri a b` that needs only
/// its own robot: independent actions a plan can run in parallel.
fn two_robots_moving_a_to_b() -> Builder {
    let mut b = Builder::default();
    b.init(&["(at r1 a)", "(at r2 a)"]);
    for r in ["r1", "r2"] {
        let from = format!("(at {r} a)");
        let to = format!("(at {r} b)");
        b.durative(
            &format!("move {r} a b"),
            5.0,
            &[&from],
            &[],
            &[&from],
            &[],
            &[&to],
            &[],
        );
    }
    b
}

#[test]
fn anytime_search_shortens_the_makespan() {
    // Two robots; the first plan may serialise, the anytime one must not
    // take longer than the parallel schedule.
    let mut b = two_robots_moving_a_to_b();
    b.goal(&["(at r1 b)", "(at r2 b)"]);
    let mut config = quick();
    config.anytime = true;
    let (_, out) = solve(&b.task, &config);
    assert!(out.best.unwrap().value.makespan <= 5.001 + 1e-9);
}

fn step(time: f64, name: &str, duration: Option<f64>) -> PlanStep {
    PlanStep {
        time,
        name: name.to_string(),
        duration,
        action: None,
    }
}

#[test]
fn the_validator_names_the_failing_happening() {
    let mut b = corridor();
    b.goal(&["(at cindy r2)"]);
    let t = &b.task;
    let cases: Vec<(Vec<PlanStep>, &str)> = vec![
        (
            vec![step(0.0, "move cindy h1 r2", Some(3.0))],
            "at time 0.000: start of (move cindy h1 r2): its condition fails: (at cindy h1) does not hold",
        ),
        (
            vec![
                step(0.0, "move cindy r1 h1", Some(4.0)),
                step(4.0, "move cindy h1 r2", Some(3.0)),
            ],
            "at time 4.000: start of (move cindy h1 r2): it is simultaneous with end of (move cindy r1 h1) and they interfere (mutex)",
        ),
        (
            vec![
                step(0.0, "move cindy r1 h1", Some(4.0)),
                step(4.0005, "move cindy h1 r2", Some(3.0)),
            ],
            "at time 4.0005: start of (move cindy h1 r2): it interferes with end of (move cindy r1 h1) at 4.000, only 0.0005 earlier; mutex happenings must be at least ε = 0.001 apart",
        ),
        (
            vec![step(0.0, "move cindy r1 h1", Some(2.0))],
            "at time 0.000: start of (move cindy r1 h1): duration 2.000 violates the action's duration constraint",
        ),
        (
            vec![step(0.0, "move cindy r1 h1", Some(4.0))],
            "at time 4.000: the goal: not reached at the end of the plan: (at cindy r2) does not hold",
        ),
        (
            vec![step(0.0, "fly cindy r1 r2", Some(1.0))],
            "at time 0.000: (fly cindy r1 r2): no such applicable ground action: the action is undefined, its static conditions are false, or it is unreachable from the initial state",
        ),
    ];
    for (steps, expected) in cases {
        let err = planner::validate(t, &steps).expect_err(expected);
        assert_eq!(err.to_string(), expected);
    }
    let ok = vec![
        step(0.0, "MOVE cindy r1 h1", Some(4.0)),
        step(4.001, "move cindy h1 r2", Some(3.0)),
    ];
    assert!(planner::validate(t, &ok).is_ok());
}

#[test]
fn the_validator_checks_invariants() {
    let mut b = Builder::default();
    b.init(&["(unused m)", "(handfree)"]);
    b.durative(
        "light m",
        3.0,
        &["(unused m)"],
        &["(light)"],
        &["(unused m)"],
        &[],
        &[],
        &["(light)"],
    );
    b.durative(
        "mend f",
        5.0,
        &["(handfree)"],
        &[],
        &[],
        &["(light)"],
        &["(mended f)"],
        &[],
    );
    b.goal(&["(mended f)"]);
    let steps = vec![
        step(0.0, "light m", Some(3.0)),
        step(0.5, "mend f", Some(5.0)),
    ];
    let err = planner::validate(&b.task, &steps).unwrap_err();
    assert_eq!(
        err.to_string(),
        "at time 3.000: over all of (mend f): its invariant breaks after end of (light m): (light) does not hold"
    );
}

#[test]
fn node_limits_are_reported() {
    let mut b = corridor();
    b.goal(&["(at cindy r2)"]);
    let mut config = quick();
    config.limits.nodes = Some(1);
    let out = planner::plan(&b.task, &config);
    assert_eq!(out.stop, StopReason::NodeLimit);
    assert!(out.best.is_none());
}

#[test]
fn the_makespan_estimate_runs_independent_actions_in_parallel() {
    use cindy::planner::heuristic::Relaxed;
    use cindy::planner::state::Dynamics;
    // Two robots moving at once finish at 5; one robot's two legs chain
    // (4 then 3); an unreachable goal has no estimate.
    let mut b = two_robots_moving_a_to_b();
    let mut goal = b.facts(&["(at r1 b)", "(at r2 b)"]);
    goal.sort();
    let relaxed = Relaxed::new(&b.task);
    let dynamics = Dynamics::new(&b.task);
    let init = dynamics.initial();
    assert_eq!(relaxed.makespan_left(&b.task, &init, &goal), Some(5.0));
    // Once r1 has started (the clock is ε later), r1's pending end arrives
    // in 5 - ε and r2 can still start now: 5 more.
    let (started, _) = dynamics
        .start(&init, ActionId(0), true)
        .expect("move r1 starts");
    assert_eq!(relaxed.makespan_left(&b.task, &started, &goal), Some(5.0));
    // Without r2's move only the pending end is left.
    let r1_goal = b.facts(&["(at r1 b)"]);
    let left = relaxed.makespan_left(&b.task, &started, &r1_goal);
    assert!(left.is_some_and(|l| (l - 4.999).abs() < 1e-9), "{left:?}");

    let mut c = corridor();
    let r2 = c.facts(&["(at cindy r2)"]);
    let nowhere = c.facts(&["(at cindy r9)"]);
    let relaxed = Relaxed::new(&c.task);
    let dynamics = Dynamics::new(&c.task);
    let init = dynamics.initial();
    assert_eq!(relaxed.makespan_left(&c.task, &init, &r2), Some(7.0));
    assert_eq!(relaxed.makespan_left(&c.task, &init, &nowhere), None);
}

/// The relaxed plan's own schedule (`Estimate::time_left`, the first
/// search's tie-breaker) runs the two robots' moves side by side, waits
/// for a pending end, and chains the corridor's legs.
#[test]
fn the_relaxed_plan_schedule_runs_independent_actions_in_parallel() {
    use cindy::planner::heuristic::{CostModel, Relaxed};
    use cindy::planner::state::Dynamics;
    let mut b = two_robots_moving_a_to_b();
    let mut goal = b.facts(&["(at r1 b)", "(at r2 b)"]);
    goal.sort();
    let r1_goal = b.facts(&["(at r1 b)"]);
    let relaxed = Relaxed::new(&b.task);
    let dynamics = Dynamics::new(&b.task);
    let init = dynamics.initial();
    let left = |s: &cindy::planner::state::State, goal: &[FactId]| {
        relaxed
            .evaluate(&b.task, s, goal, CostModel::Unit)
            .map(|e| e.time_left)
    };
    assert_eq!(left(&init, &goal), Some(5.0));
    let (started, _) = dynamics
        .start(&init, ActionId(0), true)
        .expect("move r1 starts");
    assert_eq!(left(&started, &goal), Some(5.0));
    let pending = left(&started, &r1_goal);
    assert!(
        pending.is_some_and(|l| (l - 4.999).abs() < 1e-9),
        "{pending:?}"
    );

    let mut c = corridor();
    let r2 = c.facts(&["(at cindy r2)"]);
    let relaxed = Relaxed::new(&c.task);
    let init = Dynamics::new(&c.task).initial();
    let est = relaxed.evaluate(&c.task, &init, &r2, CostModel::Unit);
    assert_eq!(est.map(|e| e.time_left), Some(7.0));
}

#[test]
fn both_guidances_find_the_parallel_plan_in_anytime_mode() {
    // One job per worker runs in parallel (makespan 5); chaining both jobs
    // on one worker takes 10. Whatever the first plan, anytime improvement
    // (which cycles through evaluations and guidances) reaches 5.
    let mut b = Builder::default();
    b.init(&["(free w1)", "(free w2)"]);
    for w in ["w1", "w2"] {
        for j in ["x", "y"] {
            let free = format!("(free {w})");
            let done = format!("(done {j})");
            b.durative(
                &format!("work {w} {j}"),
                5.0,
                &[&free],
                &[],
                &[&free],
                &[],
                &[&done, &free],
                &[],
            );
        }
    }
    b.goal(&["(done x)", "(done y)"]);
    for guidance in [
        planner::search::Guidance::Makespan,
        planner::search::Guidance::Length,
    ] {
        let mut config = quick();
        config.anytime = true;
        config.guidance = guidance;
        let (plan, out) = solve(&b.task, &config);
        let makespan = out.best.as_ref().map(|f| f.value.makespan);
        assert!(
            makespan.is_some_and(|m| m <= 5.001 + 1e-9),
            "{guidance:?}: {plan}"
        );
    }
}

//! Goals, trajectory constraints and the metric: hard goals (disjunctive
//! ones through artificial facts and actions), deadlines, reward goals and
//! PDDL3 preferences as soft goals, the metric over changing fluents, and
//! each action's cost by the metric's linear coefficients.

use super::{Binding, Grounder, Mode};
use crate::diag::Diagnostic;
use crate::ground::constraints::{Formula, GroundConstraint};
use crate::ground::expr::{NumExpr, UpdateOp};
use crate::ground::task::{
    Condition, FactId, FluentId, GoalDeadline, GroundAction, Metric, MetricExpr, SoftGoal,
    TimedLiteral,
};
use crate::pddl::{self, BinOp, Expr, TimedEvent};

impl Grounder<'_> {
    pub(super) fn init_and_goals(&mut self) -> Result<(), Diagnostic> {
        let task = self.task;
        let mut init = Vec::new();
        for f in &task.init.facts {
            if !self.statics.pred[f.predicate.index()] {
                init.push(self.fact(f.clone()));
            }
        }
        init.sort();
        self.out.init = init;
        for t in &task.init.timed {
            match &t.event {
                TimedEvent::Add(a) => {
                    let fact = self.fact(a.clone());
                    self.out.timed_literals.push(TimedLiteral {
                        time: t.time,
                        fact,
                        value: true,
                    });
                }
                TimedEvent::Delete(a) => {
                    let fact = self.fact(a.clone());
                    self.out.timed_literals.push(TimedLiteral {
                        time: t.time,
                        fact,
                        value: false,
                    });
                }
                TimedEvent::Assign(..) => self
                    .warn_once("numeric timed initial literals are not supported and were ignored"),
            }
        }
        self.out
            .timed_literals
            .sort_by(|a, b| a.time.total_cmp(&b.time));
        let vars = task.goals.vars.clone();
        let mut goal = Condition::default();
        for (k, item) in task.goals.items.iter().enumerate() {
            let mut b: Binding = vec![None; vars.len()];
            let g = self.cond(&item.condition, &vars, &mut b, Mode::Goal, true);
            let alts = self.dnf(g)?;
            match item.reward {
                None => {
                    if alts.len() == 1 {
                        if let Some(d) = item.deadline {
                            for f in &alts[0].pos {
                                self.out.goal_deadlines.push(GoalDeadline {
                                    fact: *f,
                                    deadline: d,
                                });
                            }
                        }
                        merge(&mut goal, &alts[0]);
                    } else {
                        let fact = self.disjunction(&format!("goal-{k}"), &alts);
                        goal.pos.push(fact);
                        self.out.goal_disjunctions.push(alts);
                    }
                }
                Some(reward) => {
                    let name = format!("goal-{k}");
                    self.soft(name, alts, reward, item.deadline);
                }
            }
        }
        for p in &task.goals.preferences {
            let reward = task.preference_costs.get(&p.name).copied().unwrap_or(0.0);
            let forall = p.forall.clone();
            let mut b: Binding = vec![None; vars.len()];
            let mut instances = Vec::new();
            self.for_each_binding(&forall, &vars, &mut b, &mut |g, b| {
                instances.push(g.cond(&p.condition, &vars, b, Mode::Goal, true));
            });
            for gf in instances {
                let alts = self.dnf(gf)?;
                self.soft(p.name.clone(), alts, reward, None);
            }
        }
        goal.normalize();
        self.out.goal = goal;
        self.out.init_values = self
            .fix
            .fluent_keys
            .iter()
            .map(|k| task.init.values.get(k).copied().unwrap_or(f64::NAN))
            .collect();
        Ok(())
    }

    /// Grounds the trajectory constraints: `forall` expanded, conjunctions
    /// split, conditions in DNF (every atom a fact, as in goals).
    pub(super) fn constraints(&mut self) -> Result<(), Diagnostic> {
        let vars = self.task.constraints.vars.clone();
        for c in &self.task.constraints.items {
            let mut b: Binding = vec![None; vars.len()];
            let mut out = Vec::new();
            self.ground_constraint(c, &vars, &mut b, None, &mut out)?;
            self.out.constraints.extend(out);
        }
        Ok(())
    }

    pub(super) fn ground_constraint(
        &mut self,
        c: &pddl::Constraint,
        vars: &[pddl::Variable],
        b: &mut Binding,
        preference: Option<&str>,
        out: &mut Vec<GroundConstraint>,
    ) -> Result<(), Diagnostic> {
        use pddl::Constraint as K;
        match c {
            K::And(parts) => {
                if let Some(name) = preference {
                    // One preference over all the parts together.
                    let mut inner = Vec::new();
                    for p in parts {
                        self.ground_constraint(p, vars, b, Some(name), &mut inner)?;
                    }
                    out.push(GroundConstraint {
                        preference: Some(name.to_string()),
                        parts: inner.into_iter().flat_map(|g| g.parts).collect(),
                    });
                    return Ok(());
                }
                for p in parts {
                    self.ground_constraint(p, vars, b, None, out)?;
                }
            }
            K::Forall(qs, body) => {
                let mut bindings = Vec::new();
                self.for_each_binding(qs, vars, b, &mut |_, b| bindings.push(b.clone()));
                let mut inner = Vec::new();
                for mut nb in bindings {
                    self.ground_constraint(body, vars, &mut nb, preference, &mut inner)?;
                }
                match preference {
                    // A preference over a `forall` is one preference.
                    Some(name) => out.push(GroundConstraint {
                        preference: Some(name.to_string()),
                        parts: inner.into_iter().flat_map(|g| g.parts).collect(),
                    }),
                    None => out.extend(inner),
                }
            }
            K::Preference(name, body) => {
                self.ground_constraint(body, vars, b, Some(name), out)?;
            }
            K::Modal(m) => {
                let mut formulas = Vec::new();
                for cond in m.conditions() {
                    let g = self.cond(cond, vars, b, Mode::Goal, true);
                    formulas.push(Formula {
                        alternatives: self.dnf(g)?,
                    });
                }
                let mut it = formulas.into_iter();
                if let Some(modal) = m.map(|_| it.next()) {
                    out.push(GroundConstraint {
                        preference: preference.map(str::to_string),
                        parts: vec![modal],
                    });
                }
            }
        }
        Ok(())
    }

    /// An artificial fact made true by one artificial action per
    /// alternative (how the search reaches a disjunctive goal).
    pub(super) fn disjunction(&mut self, name: &str, alts: &[Condition]) -> FactId {
        let fact = self.artificial_fact(format!("({name}-reached)"));
        self.out
            .actions
            .extend(GroundAction::reaching(name, fact, alts));
        fact
    }

    pub(super) fn soft(
        &mut self,
        name: String,
        alts: Vec<Condition>,
        reward: f64,
        deadline: Option<f64>,
    ) {
        let index = self.out.soft_goals.len();
        let (condition, alternatives) = match alts.len() {
            1 => (alts.into_iter().next().unwrap_or_default(), Vec::new()),
            0 => {
                let never = self.artificial_fact(format!("({name}-{index}-impossible)"));
                (
                    Condition {
                        pos: vec![never],
                        ..Condition::default()
                    },
                    Vec::new(),
                )
            }
            _ => {
                let fact = self.disjunction(&format!("{name}-{index}"), &alts);
                (
                    Condition {
                        pos: vec![fact],
                        ..Condition::default()
                    },
                    alts,
                )
            }
        };
        self.out.soft_goals.push(SoftGoal {
            name,
            condition,
            alternatives,
            reward,
            deadline,
        });
    }

    pub(super) fn metric(&mut self) {
        let Some(m) = &self.task.metric else { return };
        let expr = self.metric_expr(&m.expr);
        self.out.metric = Some(Metric {
            minimize: !m.maximize,
            expr,
        });
    }

    pub(super) fn metric_expr(&mut self, e: &Expr) -> MetricExpr {
        let bx = Box::new;
        match e {
            Expr::Number(n) => MetricExpr::Const(*n),
            Expr::TotalTime => MetricExpr::TotalTime,
            Expr::Duration => MetricExpr::Const(0.0),
            Expr::IsViolated(name) => {
                let ids: Vec<usize> = (0..self.out.soft_goals.len())
                    .filter(|&i| self.out.soft_goals[i].name.eq_ignore_ascii_case(name))
                    .collect();
                balanced_sum(ids.into_iter().map(MetricExpr::Violated).collect())
            }
            Expr::Fluent(_) => match self.expr(e, &Vec::new()) {
                NumExpr::Fluent(f) => MetricExpr::Fluent(f),
                NumExpr::Const(c) => MetricExpr::Const(if c.is_nan() { 0.0 } else { c }),
                _ => MetricExpr::Const(0.0),
            },
            Expr::Neg(x) => MetricExpr::Sub(bx(MetricExpr::Const(0.0)), bx(self.metric_expr(x))),
            Expr::Op(op, x, y) => {
                let (x, y) = (bx(self.metric_expr(x)), bx(self.metric_expr(y)));
                match op {
                    BinOp::Add => MetricExpr::Add(x, y),
                    BinOp::Sub => MetricExpr::Sub(x, y),
                    BinOp::Mul => MetricExpr::Mul(x, y),
                    BinOp::Div => MetricExpr::Div(x, y),
                }
            }
        }
    }

    /// Sets each action's cost: how much its constant fluent updates raise
    /// the metric (made "lower is better"), by the metric's linear
    /// coefficients.
    pub(super) fn set_costs(&mut self) {
        let Some(m) = &self.out.metric else { return };
        let sign = if m.minimize { 1.0 } else { -1.0 };
        let coeffs: Vec<f64> = (0..self.fix.fluent_keys.len())
            .map(|f| sign * linear_coefficient(&m.expr, FluentId(f as u32)))
            .collect();
        // A metric charging time charges each action its duration (an
        // overestimate for actions that run in parallel).
        let per_second = sign * time_coefficient(&m.expr);
        for a in &mut self.out.actions {
            let mut cost = match a
                .duration
                .as_ref()
                .and_then(|d| d.min.as_ref())
                .and_then(NumExpr::as_const)
            {
                Some(d) if per_second > 0.0 => per_second * d,
                _ => 0.0,
            };
            for e in a.start.eff.num.iter().chain(&a.end.eff.num) {
                let c = coeffs.get(e.fluent.0 as usize).copied().unwrap_or(0.0);
                if let Some(k) = e.expr.as_const() {
                    match e.op {
                        UpdateOp::Increase => cost += c * k,
                        UpdateOp::Decrease => cost -= c * k,
                        _ => {}
                    }
                }
            }
            a.cost = cost;
        }
    }
}

/// The sum of `terms` as a balanced tree: a preference under `forall` has
/// one soft goal per binding (thousands of them), and a chain that
/// long would overflow the stack of every recursive walk of the metric.
pub(super) fn balanced_sum(mut terms: Vec<MetricExpr>) -> MetricExpr {
    match terms.len() {
        0 => MetricExpr::Const(0.0),
        1 => terms.pop().unwrap_or(MetricExpr::Const(0.0)),
        n => {
            let right = terms.split_off(n / 2);
            MetricExpr::Add(Box::new(balanced_sum(terms)), Box::new(balanced_sum(right)))
        }
    }
}

pub(super) fn merge(into: &mut Condition, c: &Condition) {
    into.pos.extend(&c.pos);
    into.neg.extend(&c.neg);
    into.num.extend(c.num.iter().cloned());
}

pub(super) fn linear_coefficient(e: &MetricExpr, f: FluentId) -> f64 {
    match e {
        MetricExpr::Fluent(g) if *g == f => 1.0,
        MetricExpr::Add(a, b) => linear_coefficient(a, f) + linear_coefficient(b, f),
        MetricExpr::Sub(a, b) => linear_coefficient(a, f) - linear_coefficient(b, f),
        MetricExpr::Mul(a, b) => match (a.as_ref(), b.as_ref()) {
            (MetricExpr::Const(c), x) | (x, MetricExpr::Const(c)) => c * linear_coefficient(x, f),
            _ => 0.0,
        },
        MetricExpr::Div(a, b) => match b.as_ref() {
            MetricExpr::Const(c) if *c != 0.0 => linear_coefficient(a, f) / c,
            _ => 0.0,
        },
        _ => 0.0,
    }
}

pub(super) fn time_coefficient(e: &MetricExpr) -> f64 {
    match e {
        MetricExpr::TotalTime => 1.0,
        MetricExpr::Add(a, b) => time_coefficient(a) + time_coefficient(b),
        MetricExpr::Sub(a, b) => time_coefficient(a) - time_coefficient(b),
        MetricExpr::Mul(a, b) => match (a.as_ref(), b.as_ref()) {
            (MetricExpr::Const(c), x) | (x, MetricExpr::Const(c)) => c * time_coefficient(x),
            _ => 0.0,
        },
        MetricExpr::Div(a, b) => match b.as_ref() {
            MetricExpr::Const(c) if *c != 0.0 => time_coefficient(a) / c,
            _ => 0.0,
        },
        _ => 0.0,
    }
}

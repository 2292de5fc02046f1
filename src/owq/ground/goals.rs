//! The problem's goals on the ground task: each goal's ground formula as
//! its disjunctive normal form over the task's facts, hard and soft goals,
//! deadlines the temporal relaxation proves unmeetable left out.

use super::atoms::FactIds;
use super::{Excluded, Unsupported};
use crate::ground::earliest_times;
use crate::ground::{
    self, Condition, FactId, GoalDeadline, GroundLit, GroundOptions, GroundTask, Metric,
    MetricExpr, Nnf, Resolved, SoftGoal,
};
use crate::owq::problem::{Goal, GoalId, OpenProblem};
use crate::world::Atom;
use std::collections::BTreeMap;

/// Sets hard goals, deadlines, soft goals and the metric of `task` from
/// `goals`, leaving out (into `excluded`) those whose deadline the temporal
/// relaxation proves unmeetable. Returns the soft and hard goal ids in task
/// order.
///
/// Each goal's ground formula becomes its disjunctive normal form over the
/// task's facts: one alternative is a plain condition (merged into the
/// hard goal, or a soft goal's condition); several are reached through an
/// artificial fact `(gN-reached)` that one artificial action per
/// alternative adds, as the grounder does for disjunctive PDDL goals
/// (`goal_disjunctions` keeps the exact goal for the validator).
pub(super) fn set_goals(
    task: &mut GroundTask,
    facts: &FactIds,
    problem: &OpenProblem,
    goals: &[Candidate],
    limits: &GroundOptions,
    excluded: &mut BTreeMap<GoalId, Excluded>,
) -> (Vec<GoalId>, Vec<GoalId>) {
    task.goal = Condition::default();
    task.goal_deadlines.clear();
    task.goal_disjunctions.clear();
    task.soft_goals.clear();
    // The temporal relaxation only decides deadlines: skipped when no goal
    // has one.
    let earliest = if goals.iter().any(|c| c.goal.deadline.is_some()) {
        earliest_times(task)
    } else {
        Vec::new()
    };
    let (mut soft, mut hard) = (Vec::new(), Vec::new());
    let mut metric = MetricExpr::TotalTime;
    for c in goals {
        let (id, g) = (c.id, &c.goal);
        let alternatives = match c.alternatives(facts, problem, limits.max_alternatives) {
            Ok(alts) if alts.is_empty() => {
                excluded.insert(id, Excluded::StaticFalse);
                continue;
            }
            Ok(alts) => alts,
            Err(why) => {
                excluded.insert(id, Excluded::Unsupported { why });
                continue;
            }
        };
        let reached = alternatives
            .iter()
            .map(|alt| {
                alt.pos
                    .iter()
                    .map(|f| earliest.get(f.0 as usize).copied().unwrap_or(f64::INFINITY))
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        // An unreachable goal is the planner's to report (unreachable);
        // a reachable one that cannot be reached in time is a deadline's.
        if let Some(d) = g.deadline
            && reached.is_finite()
            && reached > d - problem.now + 1e-9
        {
            excluded.insert(
                id,
                Excluded::DeadlineUnmeetable {
                    earliest: reached + problem.now,
                    deadline: d,
                },
            );
            continue;
        }
        let relative = g.deadline.map(|d| d - problem.now);
        match g.reward {
            Some(reward) => {
                metric = MetricExpr::Add(
                    Box::new(metric),
                    Box::new(MetricExpr::Mul(
                        Box::new(MetricExpr::Const(reward)),
                        Box::new(MetricExpr::Violated(soft.len())),
                    )),
                );
                let name = format!("g{}", id.0);
                let (condition, alternatives) = match <[Condition; 1]>::try_from(alternatives) {
                    Ok([one]) => (one, Vec::new()),
                    Err(alts) => (reach_any(task, &name, &alts), alts),
                };
                task.soft_goals.push(SoftGoal {
                    name,
                    condition,
                    alternatives,
                    reward,
                    deadline: relative,
                });
                soft.push(id);
            }
            None => {
                match <[Condition; 1]>::try_from(alternatives) {
                    Ok([one]) => {
                        if let Some(deadline) = relative {
                            if !one.neg.is_empty() {
                                excluded.insert(
                                    id,
                                    Excluded::Unsupported {
                                        why: Unsupported::DeadlineOnNegation,
                                    },
                                );
                                continue;
                            }
                            task.goal_deadlines.extend(
                                one.pos.iter().map(|&fact| GoalDeadline { fact, deadline }),
                            );
                        }
                        task.goal.pos.extend(&one.pos);
                        task.goal.neg.extend(&one.neg);
                    }
                    Err(alts) => {
                        if relative.is_some() {
                            excluded.insert(
                                id,
                                Excluded::Unsupported {
                                    why: Unsupported::DeadlineOnAlternatives,
                                },
                            );
                            continue;
                        }
                        let reached = reach_any(task, &format!("g{}", id.0), &alts);
                        task.goal.pos.extend(&reached.pos);
                        task.goal_disjunctions.push(alts);
                    }
                }
                hard.push(id);
            }
        }
    }
    task.goal.normalize();
    task.metric = Some(Metric {
        minimize: true,
        expr: metric,
    });
    (soft, hard)
}

/// An artificial fact `(NAME-reached)` with one artificial action per
/// alternative that adds it: the condition the search pursues for a goal
/// with several alternatives.
fn reach_any(task: &mut GroundTask, name: &str, alternatives: &[Condition]) -> Condition {
    let fact = FactId(task.facts.len() as u32);
    task.facts
        .push(ground::GroundFact::named(format!("({name}-reached)")));
    task.artificial_facts.push(fact);
    task.actions
        .extend(ground::GroundAction::reaching(name, fact, alternatives));
    Condition {
        pos: vec![fact],
        ..Condition::default()
    }
}

/// A goal that may be planned for, expanded over the problem's objects
/// (quantifiers instantiated, static literals decided).
#[derive(Clone, Debug)]
pub(super) struct Candidate {
    pub(super) id: GoalId,
    pub(super) goal: Goal,
    pub(super) ground: Nnf<(Atom, bool)>,
}

impl Candidate {
    /// The goal's literals.
    pub(super) fn literals(&self) -> Vec<(Atom, bool)> {
        self.ground.literals().into_iter().cloned().collect()
    }

    /// The goal's alternatives over the task's facts: a literal without a
    /// fact is decided by the facts now (nothing in the task changes it).
    /// Contradictory alternatives are dropped; an error when there are too
    /// many.
    pub(super) fn alternatives(
        &self,
        facts: &FactIds,
        problem: &OpenProblem,
        limit: usize,
    ) -> Result<Vec<Condition>, Unsupported> {
        let resolved = self
            .ground
            .map(&mut |(a, positive)| match facts.get(a) {
                Some(f) => Resolved::Lit(GroundLit::Fact(f, *positive)),
                None => Resolved::Const(problem.facts.contains(a) == *positive),
            })
            .simplified();
        let alts = resolved
            .conditions(limit)
            .ok_or(Unsupported::TooManyAlternatives { limit })?;
        let mut out: Vec<Condition> = Vec::with_capacity(alts.len());
        for c in alts {
            if !out.contains(&c) {
                out.push(c);
            }
        }
        Ok(out)
    }
}

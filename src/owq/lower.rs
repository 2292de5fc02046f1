//! The typed task model ([`crate::pddl::model::Task`]) as an open-world
//! domain and problem: action schemas, objects, init, goals and `:open`
//! blocks.
//!
//! Actions keep their full PDDL formulas (disjunctions, quantifiers,
//! conditional effects, numeric durations): the domain is the typed task's
//! domain part and is grounded by [`crate::ground`]. Problem goals become
//! [`GoalFormula`]s (atoms, `and`, `or`, `not`, `imply`, `forall`,
//! `exists`, equality, comparisons of functions no action changes), hard or
//! soft with a reward and deadline; PDDL3 goal preferences become soft
//! goals worth their `is-violated` weight in the metric; timed initial
//! literals become [`OpenProblem::timed`]. The goals of `:open` blocks stay
//! atoms (each instance adds them over its variables). What cannot be
//! expressed is reported with code `E0860`, naming the construct: derived
//! predicates, numeric timed literals, numeric goals over changing
//! functions, preferences under `forall` or nested in a formula, time
//! specifiers in goals, deadlines on hard goals with alternatives or
//! negations, and compound `:open` goals.

use super::domain::Domain;
use super::formula::{GoalExpr, GoalFormula};
use super::problem::{
    Goal, GoalSource, GoalTemplate, OpenProblem, Origin, Owqg, Quantifier, Template, Term,
};
use crate::diag::Diagnostic;
use crate::pddl::model as m;
use crate::world::Atom;
use std::collections::BTreeSet;

/// Code for a construct outside the open-world fragment.
pub const E_UNSUPPORTED: &str = "E0860";

fn unsupported(what: &str) -> Diagnostic {
    unsupported_with(
        what,
        "state the goal with predicates (and, or, not, imply, forall, exists over known objects), each hard or soft with a reward; compile derived predicates into actions",
    )
}

/// Why `:open` goals stay atoms, and what to write instead.
const OPEN_GOALS_HELP: &str = "each instance of an `:open` block adds its goals as atoms over the block's variables (`(:goal (has cmdrZ ?mk) [100] - soft)`); state compound goals in the problem's `:goal`";

fn unsupported_with(what: &str, help: &str) -> Diagnostic {
    Diagnostic::error(
        E_UNSUPPORTED,
        format!("the open-world planner does not support {what}"),
    )
    .with_help(help)
}

/// A goal literal: an atom over the scope's variables, or its negation.
struct Lit {
    template: Template,
    positive: bool,
}

struct Names<'t> {
    task: &'t m::Task,
    vars: &'t [m::Variable],
}

impl Names<'_> {
    fn term(&self, t: &m::Term) -> Term {
        match t {
            m::Term::Object(o) => Term::Const(self.task.objects[o.index()].name.clone()),
            m::Term::Var(v) => Term::Var(
                self.vars[v.index()]
                    .name
                    .trim_start_matches('?')
                    .to_string(),
            ),
        }
    }

    fn atom(&self, a: &m::Atom) -> Template {
        Template {
            predicate: self.task.predicates[a.predicate.index()].name.clone(),
            args: a.args.iter().map(|t| self.term(t)).collect(),
        }
    }

    fn var(&self, v: m::VarId) -> (String, String) {
        let var = &self.vars[v.index()];
        let type_name = var.types.first().map_or("object".to_string(), |t| {
            self.task.types[t.index()].name.clone()
        });
        (var.name.trim_start_matches('?').to_string(), type_name)
    }

    /// A conjunction of literals, with `Timed` wrappers split by time.
    fn literals(
        &self,
        c: &m::Condition,
        out: &mut Vec<(Option<m::TimeSpec>, Lit)>,
        at: Option<m::TimeSpec>,
    ) -> Result<(), Diagnostic> {
        match c {
            m::Condition::True => Ok(()),
            m::Condition::Atom(a) => {
                out.push((
                    at,
                    Lit {
                        template: self.atom(a),
                        positive: true,
                    },
                ));
                Ok(())
            }
            m::Condition::Not(inner) => match inner.as_ref() {
                m::Condition::Atom(a) => {
                    out.push((
                        at,
                        Lit {
                            template: self.atom(a),
                            positive: false,
                        },
                    ));
                    Ok(())
                }
                _ => Err(unsupported_with(
                    "a negated compound goal in an `:open` block",
                    OPEN_GOALS_HELP,
                )),
            },
            m::Condition::And(cs) => cs.iter().try_for_each(|c| self.literals(c, out, at)),
            m::Condition::Timed(t, inner) => self.literals(inner, out, Some(*t)),
            _ => Err(unsupported_with(
                "disjunctive, quantified or numeric goals in an `:open` block",
                OPEN_GOALS_HELP,
            )),
        }
    }
}

impl Names<'_> {
    /// A problem goal as a [`GoalFormula`]; what it cannot express is
    /// E0860, naming the construct.
    fn formula(
        &self,
        c: &m::Condition,
        changing: &BTreeSet<usize>,
    ) -> Result<GoalFormula, Diagnostic> {
        let sub = |c: &m::Condition| self.formula(c, changing).map(Box::new);
        let all = |cs: &[m::Condition]| {
            cs.iter()
                .map(|c| self.formula(c, changing))
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(match c {
            m::Condition::True => GoalFormula::And(Vec::new()),
            m::Condition::Atom(a) => GoalFormula::Atom(self.atom(a)),
            m::Condition::Equal(x, y) => GoalFormula::Equal(self.term(x), self.term(y)),
            m::Condition::Not(g) => GoalFormula::Not(sub(g)?),
            m::Condition::And(cs) => GoalFormula::And(all(cs)?),
            m::Condition::Or(cs) => GoalFormula::Or(all(cs)?),
            m::Condition::Imply(x, y) => GoalFormula::Imply(sub(x)?, sub(y)?),
            m::Condition::Forall(vs, g) => {
                GoalFormula::Forall(vs.iter().map(|v| self.var(*v)).collect(), sub(g)?)
            }
            m::Condition::Exists(vs, g) => {
                GoalFormula::Exists(vs.iter().map(|v| self.var(*v)).collect(), sub(g)?)
            }
            m::Condition::Compare(op, x, y) => {
                GoalFormula::Compare(*op, self.expr(x, changing)?, self.expr(y, changing)?)
            }
            m::Condition::Preference(..) => {
                return Err(unsupported_with(
                    "a `preference` nested inside a goal formula",
                    "put the preference at the top of the goal, `(:goal (and (preference p …) …))`, or make the goal soft with `[reward] - soft`",
                ));
            }
            m::Condition::Timed(..) => {
                return Err(unsupported_with(
                    "a time specifier (`at end`, `over all`) in a problem goal",
                    "a problem goal holds at the end of the plan; give it a deadline with `(within T …)` instead",
                ));
            }
        })
    }

    fn expr(&self, e: &m::Expr, changing: &BTreeSet<usize>) -> Result<GoalExpr, Diagnostic> {
        Ok(match e {
            m::Expr::Number(n) => GoalExpr::Number(*n),
            m::Expr::Fluent(r) => {
                let name = &self.task.functions[r.function.index()].name;
                if changing.contains(&r.function.index()) {
                    return Err(unsupported_with(
                        &format!("a numeric goal over `{name}`, which actions change"),
                        "the executive does not track numeric effects between rounds; compare only functions no action changes (such as `distance`), or state the goal with predicates",
                    ));
                }
                GoalExpr::Fluent(Template {
                    predicate: name.clone(),
                    args: r.args.iter().map(|t| self.term(t)).collect(),
                })
            }
            m::Expr::Neg(x) => GoalExpr::Neg(Box::new(self.expr(x, changing)?)),
            m::Expr::Op(op, x, y) => GoalExpr::Op(
                *op,
                Box::new(self.expr(x, changing)?),
                Box::new(self.expr(y, changing)?),
            ),
            m::Expr::Duration | m::Expr::TotalTime | m::Expr::IsViolated(_) => {
                return Err(unsupported_with(
                    "`?duration`, `(total-time)` or `(is-violated …)` in a problem goal",
                    "these belong in actions and the metric; a goal compares function values",
                ));
            }
        })
    }
}

/// Indices of the functions some action's numeric effect changes.
fn changed_functions(task: &m::Task) -> BTreeSet<usize> {
    let mut out = BTreeSet::new();
    for a in &task.actions {
        let effects: Vec<&m::Effect> = match &a.body {
            m::ActionBody::Instant { effects, .. } => effects.iter().collect(),
            m::ActionBody::Durative(d) => d.start_effects.iter().chain(&d.end_effects).collect(),
        };
        for e in effects {
            if let m::EffectKind::Numeric { fluent, .. } = &e.kind {
                out.insert(fluent.function.index());
            }
        }
    }
    out
}

fn ground_atom(task: &m::Task, a: &m::GroundAtom) -> Atom {
    Atom {
        predicate: task.predicates[a.predicate.index()].name.clone(),
        args: a
            .args
            .iter()
            .map(|o| task.objects[o.index()].name.clone())
            .collect(),
    }
}

/// The open-world domain and problem of `task`, or the constructs it cannot
/// handle.
pub fn from_task(task: &m::Task) -> Result<(Domain, OpenProblem), Vec<Diagnostic>> {
    let mut errors = Vec::new();
    let types: Vec<(String, String)> = task
        .types
        .iter()
        .filter(|t| t.name != "object")
        .map(|t| {
            let parent = t
                .parent
                .map_or("object".to_string(), |p| task.types[p.index()].name.clone());
            (t.name.clone(), parent)
        })
        .collect();
    if let Some(axiom) = task.axioms.first() {
        errors.push(axiom.loc.point(
            unsupported("derived predicates (`:derived`)"),
            "a derived predicate",
        ));
    }
    let domain = Domain::from_task(task);
    let mut p = OpenProblem::new(&task.problem_name);
    for (t, parent) in &types {
        p.add_type(t, parent);
    }
    for o in task.objects.iter().filter(|o| !o.is_runtime()) {
        let t = o
            .types
            .first()
            .map_or("object".to_string(), |t| task.types[t.index()].name.clone());
        p.add_object(&o.name, &t, Origin::Known);
    }
    for f in &task.init.facts {
        p.add_fact(ground_atom(task, f));
    }
    for (f, v) in &task.init.values {
        let atom = Atom {
            predicate: task.functions[f.function.index()].name.clone(),
            args: f
                .args
                .iter()
                .map(|o| task.objects[o.index()].name.clone())
                .collect(),
        };
        p.set_value(atom, *v);
    }
    for t in &task.init.timed {
        match &t.event {
            m::TimedEvent::Add(a) => p.add_timed(t.time, ground_atom(task, a), true),
            m::TimedEvent::Delete(a) => p.add_timed(t.time, ground_atom(task, a), false),
            m::TimedEvent::Assign(..) => {
                let refused = unsupported_with(
                    "numeric timed initial literals (`(at T (= (f …) v))`)",
                    "the executive does not track numeric values over time; state the change with a predicate, `(at T (p …))`",
                );
                errors.push(t.loc.point(refused, "a numeric timed literal"));
            }
        }
    }
    let n = Names {
        task,
        vars: &task.goals.vars,
    };
    let changing = changed_functions(task);
    for g in &task.goals.items {
        match n.formula(&g.condition, &changing) {
            Ok(formula)
                if g.reward.is_none()
                    && g.deadline.is_some()
                    && !formula.is_positive_conjunction() =>
            {
                let refused = unsupported_with(
                    &format!(
                        "a deadline on the hard goal {formula}, which has alternatives or negations"
                    ),
                    "a hard goal's deadline is checked on the facts it needs; make the goal soft with a reward (`[100] - soft` keeps its deadline), or give the deadline to the atoms you want",
                );
                errors.push(g.loc.point(refused, "a hard goal with a deadline"));
            }
            Ok(formula) => {
                p.add_goal(Goal {
                    formula,
                    reward: g.reward,
                    deadline: g.deadline,
                    source: GoalSource::Given,
                });
            }
            Err(e) => errors.push(g.loc.point(e, "in this goal")),
        }
    }
    for pref in &task.goals.preferences {
        if !pref.forall.is_empty() {
            let refused = unsupported_with(
                "PDDL3 preferences under `forall` (one preference per binding)",
                "write the `forall` inside the preference, `(preference p (forall (?r - room) …))`, or give each object its own soft goal `(:goal … [reward] - soft)`",
            );
            errors.push(pref.loc.point(refused, "a preference under `forall`"));
            continue;
        }
        match n.formula(&pref.condition, &changing) {
            Ok(formula) => {
                p.add_goal(Goal {
                    formula,
                    reward: Some(
                        task.preference_costs
                            .get(&pref.name)
                            .copied()
                            .unwrap_or(0.0),
                    ),
                    deadline: None,
                    source: GoalSource::Given,
                });
            }
            Err(e) => errors.push(pref.loc.point(e, "in this preference")),
        }
    }
    for o in &task.open {
        match owqg(task, o) {
            Ok(q) => {
                p.add_owqg(q);
            }
            Err(e) => errors.push(o.loc.point(e, "in this open-world goal")),
        }
    }
    if errors.is_empty() {
        Ok((domain, p))
    } else {
        Err(errors)
    }
}

fn owqg(task: &m::Task, o: &m::OpenGoal) -> Result<Owqg, Diagnostic> {
    let n = Names {
        task,
        vars: &o.vars,
    };
    let mut goals = Vec::new();
    for g in &o.goals {
        let mut lits = Vec::new();
        n.literals(&g.condition, &mut lits, None)
            .map_err(|e| g.loc.point(e, "a compound goal"))?;
        for (_, l) in lits {
            if !l.positive {
                return Err(g.loc.point(
                    unsupported_with("negative goals in an `:open` block", OPEN_GOALS_HELP),
                    "a negative goal",
                ));
            }
            goals.push(GoalTemplate {
                template: l.template,
                reward: g.reward,
                deadline: g.deadline,
            });
        }
    }
    Ok(Owqg {
        quantifier: match o.quantifier {
            m::Quantifier::Forall => Quantifier::Forall,
            m::Quantifier::Exists => Quantifier::Exists,
        },
        over: o.quantified.iter().map(|v| n.var(*v)).collect(),
        sense: (
            n.var(o.sense_var).0,
            task.types[o.sense_type.index()].name.clone(),
        ),
        closure: n.atom(&o.closure),
        within: Vec::new(),
        facts: o.facts.iter().map(|a| n.atom(a)).collect(),
        goals,
    })
}

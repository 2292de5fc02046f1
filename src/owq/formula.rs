//! Problem goals beyond atoms: conjunctions, disjunctions, negations,
//! implications, `forall`/`exists` over the problem's objects, equality and
//! numeric comparisons.
//!
//! A goal formula is kept lifted (quantifiers unexpanded) in the problem as
//! it stands, and expanded over the objects the problem has *now* every time
//! it is lowered ([`GoalFormula::expand`]): a `forall` over `room` therefore
//! covers a room discovered mid-task from the next round on, and an
//! `exists` may be satisfied by it. Quantifiers range over known and sensed
//! objects, never over runtime objects (`medkit!1` stands for an object that
//! may exist; what is sought is an OWQG's business, not a goal's).
//!
//! Numeric comparisons read the problem's values as they stand; the
//! executive does not track numeric effects, so [`super::lower`] accepts
//! them only over functions no action changes (`distance`).

use super::problem::{Binding, OpenProblem, Origin, Template, Term};
use crate::ground::Nnf;
use crate::pddl::model::{BinOp, CompareOp};
use crate::world::Atom;
use std::fmt;

/// A numeric expression in a goal.
#[derive(Clone, Debug, PartialEq)]
pub enum GoalExpr {
    /// A constant.
    Number(f64),
    /// A function's value, e.g. `(distance h1 ?r)`.
    Fluent(Template),
    /// `(- e)`.
    Neg(Box<GoalExpr>),
    /// `(op a b)`.
    Op(BinOp, Box<GoalExpr>, Box<GoalExpr>),
}

/// A goal formula over the problem's objects (variables bound by its
/// quantifiers).
#[derive(Clone, Debug, PartialEq)]
pub enum GoalFormula {
    /// An atom.
    Atom(Template),
    /// Two terms denote the same object.
    Equal(Term, Term),
    /// Negation.
    Not(Box<GoalFormula>),
    /// Conjunction.
    And(Vec<GoalFormula>),
    /// Disjunction.
    Or(Vec<GoalFormula>),
    /// `a → b`.
    Imply(Box<GoalFormula>, Box<GoalFormula>),
    /// Every object of each variable's type (re-expanded each round).
    Forall(Vec<(String, String)>, Box<GoalFormula>),
    /// Some object of each variable's type.
    Exists(Vec<(String, String)>, Box<GoalFormula>),
    /// A numeric comparison.
    Compare(CompareOp, GoalExpr, GoalExpr),
}

/// A goal formula expanded over the problem's objects, in negation normal
/// form: only literals on ground atoms remain (an atom that holds, `true`,
/// or does not; equalities and comparisons are decided during expansion).
pub type GroundGoal = Nnf<(Atom, bool)>;

impl GoalFormula {
    /// The atomic goal `atom`.
    pub fn atom(atom: &Atom) -> GoalFormula {
        GoalFormula::Atom(Template {
            predicate: atom.predicate.clone(),
            args: atom.args.iter().cloned().map(Term::Const).collect(),
        })
    }

    /// The ground atom, when the goal is one.
    pub fn as_atom(&self) -> Option<Atom> {
        match self {
            GoalFormula::Atom(t) => t.instantiate(&Binding::new()),
            _ => None,
        }
    }

    /// Whether the goal is a conjunction of atoms (what a hard goal's
    /// deadline can be checked on).
    pub fn is_positive_conjunction(&self) -> bool {
        match self {
            GoalFormula::Atom(_) => true,
            GoalFormula::And(gs) => gs.iter().all(GoalFormula::is_positive_conjunction),
            _ => false,
        }
    }

    /// Whether the goal names object `name` (the goal of a runtime object
    /// leaves with it).
    pub fn mentions(&self, name: &str) -> bool {
        let term = |t: &Term| matches!(t, Term::Const(c) if c == name);
        let template = |t: &Template| t.args.iter().any(term);
        match self {
            GoalFormula::Atom(t) => template(t),
            GoalFormula::Equal(a, b) => term(a) || term(b),
            GoalFormula::Not(g) => g.mentions(name),
            GoalFormula::And(gs) | GoalFormula::Or(gs) => gs.iter().any(|g| g.mentions(name)),
            GoalFormula::Imply(a, b) => a.mentions(name) || b.mentions(name),
            GoalFormula::Forall(_, g) | GoalFormula::Exists(_, g) => g.mentions(name),
            GoalFormula::Compare(_, a, b) => a.mentions(name) || b.mentions(name),
        }
    }

    /// Whether the goal holds in the problem as it stands.
    pub fn holds(&self, problem: &OpenProblem) -> bool {
        self.expand(problem)
            .eval(&|(a, positive)| problem.facts.contains(a) == *positive)
    }

    /// The goal expanded over the problem's current objects (see the
    /// module docs).
    pub fn expand(&self, problem: &OpenProblem) -> GroundGoal {
        self.expand_in(problem, &mut Binding::new(), true)
    }

    fn expand_in(&self, problem: &OpenProblem, b: &mut Binding, positive: bool) -> GroundGoal {
        let constant = |v: bool| {
            if v == positive {
                GroundGoal::True
            } else {
                GroundGoal::False
            }
        };
        match self {
            GoalFormula::Atom(t) => match t.instantiate(b) {
                Some(a) => GroundGoal::Lit((a, positive)),
                None => constant(false),
            },
            GoalFormula::Equal(x, y) => {
                constant(resolve(x, b).is_some() && resolve(x, b) == resolve(y, b))
            }
            GoalFormula::Not(g) => g.expand_in(problem, b, !positive),
            GoalFormula::And(gs) | GoalFormula::Or(gs) => {
                let parts = gs
                    .iter()
                    .map(|g| g.expand_in(problem, b, positive))
                    .collect();
                if matches!(self, GoalFormula::And(_)) == positive {
                    GroundGoal::and(parts)
                } else {
                    GroundGoal::or(parts)
                }
            }
            GoalFormula::Imply(x, y) => {
                let nx = x.expand_in(problem, b, !positive);
                let py = y.expand_in(problem, b, positive);
                if positive {
                    GroundGoal::or(vec![nx, py])
                } else {
                    GroundGoal::and(vec![nx, py])
                }
            }
            GoalFormula::Forall(vars, g) | GoalFormula::Exists(vars, g) => {
                let mut parts = Vec::new();
                for_each_binding(problem, vars, b, &mut |b| {
                    parts.push(g.expand_in(problem, b, positive));
                });
                if matches!(self, GoalFormula::Forall(..)) == positive {
                    GroundGoal::and(parts)
                } else {
                    GroundGoal::or(parts)
                }
            }
            GoalFormula::Compare(op, x, y) => {
                let (x, y) = (x.eval(problem, b), y.eval(problem, b));
                constant(compare(*op, x, y))
            }
        }
    }
}

fn resolve<'a>(t: &'a Term, b: &'a Binding) -> Option<&'a String> {
    match t {
        Term::Const(c) => Some(c),
        Term::Var(v) => b.get(v),
    }
}

/// Binds `vars` in turn to every known or sensed object of its type.
fn for_each_binding(
    problem: &OpenProblem,
    vars: &[(String, String)],
    b: &mut Binding,
    f: &mut dyn FnMut(&mut Binding),
) {
    let Some(((var, type_name), rest)) = vars.split_first() else {
        f(b);
        return;
    };
    let objects: Vec<String> = problem
        .objects
        .iter()
        .filter(|(_, o)| !matches!(o.origin, Origin::Runtime { .. }))
        .filter(|(_, o)| problem.is_subtype(&o.type_name, type_name))
        .map(|(n, _)| n.clone())
        .collect();
    let old = b.get(var).cloned();
    for o in objects {
        b.insert(var.clone(), o);
        for_each_binding(problem, rest, b, f);
    }
    match old {
        Some(o) => b.insert(var.clone(), o),
        None => b.remove(var),
    };
}

/// `op` on two values (false when either is undefined).
fn compare(op: CompareOp, x: f64, y: f64) -> bool {
    const TOL: f64 = 1e-9;
    if x.is_nan() || y.is_nan() {
        return false;
    }
    match op {
        CompareOp::Lt => x < y - TOL,
        CompareOp::Le => x <= y + TOL,
        CompareOp::Eq => (x - y).abs() <= TOL,
        CompareOp::Ge => x >= y - TOL,
        CompareOp::Gt => x > y + TOL,
    }
}

impl GoalExpr {
    /// The value under `b` in the problem as it stands (NaN: undefined).
    fn eval(&self, problem: &OpenProblem, b: &Binding) -> f64 {
        match self {
            GoalExpr::Number(n) => *n,
            GoalExpr::Fluent(t) => t
                .instantiate(b)
                .and_then(|a| problem.values.get(&a).copied())
                .unwrap_or(f64::NAN),
            GoalExpr::Neg(x) => -x.eval(problem, b),
            GoalExpr::Op(op, x, y) => {
                let (x, y) = (x.eval(problem, b), y.eval(problem, b));
                match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => x / y,
                }
            }
        }
    }

    fn mentions(&self, name: &str) -> bool {
        match self {
            GoalExpr::Number(_) => false,
            GoalExpr::Fluent(t) => t
                .args
                .iter()
                .any(|a| matches!(a, Term::Const(c) if c == name)),
            GoalExpr::Neg(x) => x.mentions(name),
            GoalExpr::Op(_, x, y) => x.mentions(name) || y.mentions(name),
        }
    }
}

impl fmt::Display for GoalExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GoalExpr::Number(n) => write!(f, "{}", crate::ground::expr::fmt_num(*n)),
            GoalExpr::Fluent(t) => write!(f, "{t}"),
            GoalExpr::Neg(x) => write!(f, "(- {x})"),
            GoalExpr::Op(op, x, y) => {
                let s = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                };
                write!(f, "({s} {x} {y})")
            }
        }
    }
}

fn fmt_vars(f: &mut fmt::Formatter<'_>, vars: &[(String, String)]) -> fmt::Result {
    let vs: Vec<String> = vars.iter().map(|(v, t)| format!("?{v} - {t}")).collect();
    write!(f, "({})", vs.join(" "))
}

/// `(head g1 g2 …)`, for the connectives of both goal forms.
fn fmt_list<G: fmt::Display>(f: &mut fmt::Formatter<'_>, head: &str, gs: &[G]) -> fmt::Result {
    write!(f, "({head}")?;
    for g in gs {
        write!(f, " {g}")?;
    }
    write!(f, ")")
}

fn fmt_term(f: &mut fmt::Formatter<'_>, t: &Term) -> fmt::Result {
    match t {
        Term::Var(v) => write!(f, "?{v}"),
        Term::Const(c) => write!(f, "{c}"),
    }
}

impl fmt::Display for GoalFormula {
    /// PDDL syntax; an atomic goal prints as its atom, `(has cmdrZ mk1)`,
    /// so status lines and timelines name compound goals readably.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GoalFormula::Atom(t) => write!(f, "{t}"),
            GoalFormula::Equal(a, b) => {
                write!(f, "(= ")?;
                fmt_term(f, a)?;
                write!(f, " ")?;
                fmt_term(f, b)?;
                write!(f, ")")
            }
            GoalFormula::Not(g) => write!(f, "(not {g})"),
            GoalFormula::And(gs) => fmt_list(f, "and", gs),
            GoalFormula::Or(gs) => fmt_list(f, "or", gs),
            GoalFormula::Imply(a, b) => write!(f, "(imply {a} {b})"),
            GoalFormula::Forall(vs, g) | GoalFormula::Exists(vs, g) => {
                let head = if matches!(self, GoalFormula::Forall(..)) {
                    "forall"
                } else {
                    "exists"
                };
                write!(f, "({head} ")?;
                fmt_vars(f, vs)?;
                write!(f, " {g})")
            }
            GoalFormula::Compare(op, a, b) => {
                let s = match op {
                    CompareOp::Lt => "<",
                    CompareOp::Le => "<=",
                    CompareOp::Eq => "=",
                    CompareOp::Ge => ">=",
                    CompareOp::Gt => ">",
                };
                write!(f, "({s} {a} {b})")
            }
        }
    }
}

impl fmt::Display for GroundGoal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GroundGoal::True => f.write_str("(and)"),
            GroundGoal::False => f.write_str("(or)"),
            GroundGoal::Lit((a, true)) => write!(f, "{a}"),
            GroundGoal::Lit((a, false)) => write!(f, "(not {a})"),
            GroundGoal::And(gs) => fmt_list(f, "and", gs),
            GroundGoal::Or(gs) => fmt_list(f, "or", gs),
        }
    }
}

impl serde::Serialize for GoalFormula {
    /// As its PDDL text.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::owq::problem::{Origin, Owqg, Quantifier};

    fn rooms(names: &[&str]) -> OpenProblem {
        let mut p = OpenProblem::new("t");
        p.add_type("room", "object");
        p.add_type("medkit", "object");
        for r in names {
            p.add_object(r, "room", Origin::Known);
        }
        p
    }

    fn every_room_searched() -> GoalFormula {
        GoalFormula::Forall(
            vec![("r".into(), "room".into())],
            Box::new(GoalFormula::Atom(Template::parse("searched", &["?r"]))),
        )
    }

    #[test]
    fn a_forall_covers_a_room_discovered_later_but_no_runtime_object() {
        let mut p = rooms(&["r1", "r2"]);
        let goal = every_room_searched();
        assert_eq!(
            goal.expand(&p).to_string(),
            "(and (searched r1) (searched r2))"
        );
        p.add_object("r3", "room", Origin::Sensed);
        assert_eq!(
            goal.expand(&p).to_string(),
            "(and (searched r1) (searched r2) (searched r3))"
        );
        // A runtime object stands for what may exist: never quantified over.
        p.add_owqg(Owqg {
            quantifier: Quantifier::Forall,
            over: Vec::new(),
            sense: ("m".into(), "room".into()),
            closure: Template::parse("searched", &["?m"]),
            within: Vec::new(),
            facts: Vec::new(),
            goals: Vec::new(),
        });
        assert!(p.objects.contains_key("room!1"));
        assert_eq!(goal.expand(&p).literals().len(), 3);
    }

    #[test]
    fn negation_implication_and_exists_expand_to_negation_normal_form() {
        let p = rooms(&["r1", "r2"]);
        let at = |r: &str| GoalFormula::Atom(Template::parse("at", &["cindy", r]));
        let g = GoalFormula::Not(Box::new(GoalFormula::Imply(
            Box::new(at("r1")),
            Box::new(GoalFormula::Exists(
                vec![("r".into(), "room".into())],
                Box::new(GoalFormula::Atom(Template::parse("seen", &["?r"]))),
            )),
        )));
        assert_eq!(
            g.expand(&p).to_string(),
            "(and (at cindy r1) (not (seen r1)) (not (seen r2)))"
        );
        assert!(!g.holds(&p));
        let mut q = p.clone();
        q.add_fact(Atom::new("at", &["cindy", "r1"]));
        assert!(g.holds(&q));
    }
}

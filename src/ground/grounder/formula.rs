//! Ground formulas: a schema's condition under a binding, simplified as
//! it is built (static parts folded, fluent atoms read by [`Mode`]), and
//! numeric expressions with static values folded.

use super::{Binding, Gf, Grounder, Miss, Mode, codes};
use crate::diag::Diagnostic;
use crate::ground::expr::{Cmp, NumCond, NumExpr};
use crate::ground::nnf::GroundLit;
use crate::ground::task::Condition;
use crate::pddl::{self, BinOp, CompareOp, Expr, GroundFluent};

impl Grounder<'_> {
    pub(super) fn cond(
        &mut self,
        c: &pddl::Condition,
        vars: &[pddl::Variable],
        b: &mut Binding,
        mode: Mode,
        positive: bool,
    ) -> Gf {
        use pddl::Condition as C;
        match c {
            C::True => {
                if positive {
                    Gf::True
                } else {
                    Gf::False
                }
            }
            C::Atom(a) => {
                let Some(g) = Self::ground_atom(a, b) else {
                    return Gf::False;
                };
                if self.statics.pred[a.predicate.index()] {
                    let holds = self.statics.atoms.contains(&g);
                    if self.recording && !holds {
                        self.misses.push(Miss::Atom(g.clone()));
                    }
                    if mode == Mode::Goal && positive && !holds {
                        let f = self.fact(g);
                        return Gf::Lit(GroundLit::Fact(f, positive));
                    }
                    return if holds == positive {
                        Gf::True
                    } else {
                        Gf::False
                    };
                }
                let reached = self.fix.reached.contains(&g);
                match mode {
                    Mode::Relaxed => {
                        if !positive || reached {
                            Gf::True
                        } else {
                            Gf::False
                        }
                    }
                    Mode::Exact if !reached => {
                        if self.recording {
                            self.misses.push(Miss::Atom(g));
                        }
                        if positive { Gf::False } else { Gf::True }
                    }
                    _ => Gf::Lit(GroundLit::Fact(self.fact(g), positive)),
                }
            }
            C::Equal(x, y) => {
                let eq = Self::resolve(x, b) == Self::resolve(y, b);
                if eq == positive { Gf::True } else { Gf::False }
            }
            C::Not(inner) => self.cond(inner, vars, b, mode, !positive),
            C::And(parts) | C::Or(parts) => {
                let is_and = matches!(c, C::And(_)) == positive;
                let g: Vec<Gf> = parts
                    .iter()
                    .map(|p| self.cond(p, vars, b, mode, positive))
                    .collect();
                if is_and { Gf::and(g) } else { Gf::or(g) }
            }
            C::Imply(x, y) => {
                // x → y  ≡  ¬x ∨ y
                let nx = self.cond(x, vars, b, mode, !positive);
                let py = self.cond(y, vars, b, mode, positive);
                if positive {
                    Gf::or(vec![nx, py])
                } else {
                    Gf::and(vec![nx, py])
                }
            }
            C::Forall(qs, inner) | C::Exists(qs, inner) => {
                let is_and = matches!(c, C::Forall(..)) == positive;
                let mut parts = Vec::new();
                self.for_each_binding(qs, vars, b, &mut |g, b| {
                    parts.push(g.cond(inner, vars, b, mode, positive));
                });
                if is_and {
                    Gf::and(parts)
                } else {
                    Gf::or(parts)
                }
            }
            C::Compare(op, x, y) => {
                let (x, y) = (self.expr(x, b), self.expr(y, b));
                let cmp = compare(*op);
                let cond = NumCond {
                    cmp,
                    lhs: x,
                    rhs: y,
                };
                let result = match (cond.lhs.as_const(), cond.rhs.as_const()) {
                    (Some(l), Some(r)) => {
                        if cmp.test(l, r) == positive {
                            Gf::True
                        } else {
                            Gf::False
                        }
                    }
                    _ if positive => num_lit(cond),
                    _ => negate_num(cond),
                };
                if mode == Mode::Relaxed && matches!(result, Gf::Lit(GroundLit::Num(_)) | Gf::Or(_))
                {
                    Gf::True
                } else {
                    result
                }
            }
            C::Preference(_, _) => Gf::True,
            C::Timed(_, inner) => self.cond(inner, vars, b, mode, positive),
        }
    }

    pub(super) fn for_each_binding(
        &mut self,
        qs: &[pddl::VarId],
        vars: &[pddl::Variable],
        b: &mut Binding,
        f: &mut dyn FnMut(&mut Self, &mut Binding),
    ) {
        let Some((first, rest)) = qs.split_first() else {
            f(self, b);
            return;
        };
        let types = vars
            .get(first.index())
            .map(|v| v.types.clone())
            .unwrap_or_default();
        for o in self.task.objects_of(&types) {
            if b.len() <= first.index() {
                b.resize(first.index() + 1, None);
            }
            let old = b[first.index()];
            b[first.index()] = Some(o);
            self.for_each_binding(rest, vars, b, f);
            b[first.index()] = old;
        }
    }

    pub(super) fn expr(&mut self, e: &Expr, b: &Binding) -> NumExpr {
        let bin = |g: &mut Self, op: BinOp, x: &Expr, y: &Expr| {
            let (x, y) = (Box::new(g.expr(x, b)), Box::new(g.expr(y, b)));
            match op {
                BinOp::Add => NumExpr::Add(x, y),
                BinOp::Sub => NumExpr::Sub(x, y),
                BinOp::Mul => NumExpr::Mul(x, y),
                BinOp::Div => NumExpr::Div(x, y),
            }
        };
        let e = match e {
            Expr::Number(n) => NumExpr::Const(*n),
            Expr::Fluent(r) => {
                let Some(args) = r
                    .args
                    .iter()
                    .map(|t| Self::resolve(t, b))
                    .collect::<Option<Vec<_>>>()
                else {
                    return NumExpr::Const(f64::NAN);
                };
                let key = GroundFluent {
                    function: r.function,
                    args,
                };
                if self.statics.func[r.function.index()] {
                    let value = self.statics.values.get(&key).copied();
                    if value.is_none() && self.recording {
                        self.misses.push(Miss::Value(key));
                    }
                    NumExpr::Const(value.unwrap_or(f64::NAN))
                } else {
                    NumExpr::Fluent(self.fluent(key))
                }
            }
            Expr::Duration => NumExpr::Duration,
            Expr::TotalTime | Expr::IsViolated(_) => NumExpr::Const(f64::NAN),
            Expr::Neg(x) => NumExpr::Neg(Box::new(self.expr(x, b))),
            Expr::Op(op, x, y) => bin(self, *op, x, y),
        };
        e.simplify()
    }

    /// The condition's alternatives (see [`Nnf::conditions`]).
    pub(super) fn dnf(&self, g: Gf) -> Result<Vec<Condition>, Diagnostic> {
        g.conditions(self.options.max_alternatives)
            .ok_or_else(|| self.too_many_alternatives())
    }

    pub(super) fn too_many_alternatives(&self) -> Diagnostic {
        Diagnostic::error(
            codes::E_TOO_LARGE,
            format!(
                "a condition has more than {} alternatives in disjunctive normal form",
                self.options.max_alternatives
            ),
        )
        .with_help("simplify the disjunctions or existential quantifiers of the condition")
    }
}

pub(super) fn compare(op: CompareOp) -> Cmp {
    match op {
        CompareOp::Eq => Cmp::Eq,
        CompareOp::Lt => Cmp::Lt,
        CompareOp::Le => Cmp::Le,
        CompareOp::Gt => Cmp::Gt,
        CompareOp::Ge => Cmp::Ge,
    }
}

/// The comparison as a literal.
pub(super) fn num_lit(c: NumCond) -> Gf {
    Gf::Lit(GroundLit::Num(c))
}

pub(super) fn negate_num(c: NumCond) -> Gf {
    let flip = |cmp| NumCond {
        cmp,
        lhs: c.lhs.clone(),
        rhs: c.rhs.clone(),
    };
    match c.cmp {
        Cmp::Lt => num_lit(flip(Cmp::Ge)),
        Cmp::Le => num_lit(flip(Cmp::Gt)),
        Cmp::Gt => num_lit(flip(Cmp::Le)),
        Cmp::Ge => num_lit(flip(Cmp::Lt)),
        Cmp::Eq => Gf::or(vec![num_lit(flip(Cmp::Lt)), num_lit(flip(Cmp::Gt))]),
    }
}

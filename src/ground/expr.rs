//! Ground numeric expressions, comparisons and updates.
//!
//! Static functions are folded to constants by the grounder, so an
//! expression here mentions only fluents that change, the action's
//! `?duration`, and numbers. Undefined values are NaN, and every comparison
//! with NaN is false (PDDL: a condition on an undefined fluent fails).

use super::task::FluentId;
use std::fmt;

/// A numeric expression over changing fluents.
#[derive(Clone, Debug, PartialEq)]
pub enum NumExpr {
    /// A number.
    Const(f64),
    /// A changing fluent.
    Fluent(FluentId),
    /// `?duration` of the enclosing durative action.
    Duration,
    /// Sum.
    Add(Box<NumExpr>, Box<NumExpr>),
    /// Difference.
    Sub(Box<NumExpr>, Box<NumExpr>),
    /// Product.
    Mul(Box<NumExpr>, Box<NumExpr>),
    /// Quotient.
    Div(Box<NumExpr>, Box<NumExpr>),
    /// Negation.
    Neg(Box<NumExpr>),
}

impl NumExpr {
    /// The value in a state (`values` indexed by fluent) for an action of
    /// duration `duration`.
    pub fn eval(&self, values: &[f64], duration: f64) -> f64 {
        match self {
            NumExpr::Const(c) => *c,
            NumExpr::Fluent(f) => values.get(f.0 as usize).copied().unwrap_or(f64::NAN),
            NumExpr::Duration => duration,
            NumExpr::Add(a, b) => a.eval(values, duration) + b.eval(values, duration),
            NumExpr::Sub(a, b) => a.eval(values, duration) - b.eval(values, duration),
            NumExpr::Mul(a, b) => a.eval(values, duration) * b.eval(values, duration),
            NumExpr::Div(a, b) => {
                let d = b.eval(values, duration);
                if d == 0.0 {
                    f64::NAN
                } else {
                    a.eval(values, duration) / d
                }
            }
            NumExpr::Neg(a) => -a.eval(values, duration),
        }
    }

    /// The constant value, if the expression mentions no fluent and no
    /// duration.
    pub fn as_const(&self) -> Option<f64> {
        match self {
            NumExpr::Const(c) => Some(*c),
            _ => None,
        }
    }

    /// Folds constant subexpressions.
    pub fn simplify(self) -> NumExpr {
        fn bin(
            a: NumExpr,
            b: NumExpr,
            op: fn(f64, f64) -> f64,
            make: fn(Box<NumExpr>, Box<NumExpr>) -> NumExpr,
        ) -> NumExpr {
            let (a, b) = (a.simplify(), b.simplify());
            match (a.as_const(), b.as_const()) {
                (Some(x), Some(y)) => NumExpr::Const(op(x, y)),
                _ => make(Box::new(a), Box::new(b)),
            }
        }
        match self {
            NumExpr::Add(a, b) => bin(*a, *b, |x, y| x + y, NumExpr::Add),
            NumExpr::Sub(a, b) => bin(*a, *b, |x, y| x - y, NumExpr::Sub),
            NumExpr::Mul(a, b) => bin(*a, *b, |x, y| x * y, NumExpr::Mul),
            NumExpr::Div(a, b) => bin(
                *a,
                *b,
                |x, y| if y == 0.0 { f64::NAN } else { x / y },
                NumExpr::Div,
            ),
            NumExpr::Neg(a) => match a.simplify() {
                NumExpr::Const(c) => NumExpr::Const(-c),
                other => NumExpr::Neg(Box::new(other)),
            },
            other => other,
        }
    }

    /// Calls `f` on every fluent the expression reads.
    pub fn for_each_fluent(&self, f: &mut impl FnMut(FluentId)) {
        match self {
            NumExpr::Fluent(id) => f(*id),
            NumExpr::Add(a, b) | NumExpr::Sub(a, b) | NumExpr::Mul(a, b) | NumExpr::Div(a, b) => {
                a.for_each_fluent(f);
                b.for_each_fluent(f);
            }
            NumExpr::Neg(a) => a.for_each_fluent(f),
            NumExpr::Const(_) | NumExpr::Duration => {}
        }
    }
}

/// A comparison operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cmp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `=`
    Eq,
    /// `>=`
    Ge,
    /// `>`
    Gt,
}

impl Cmp {
    /// Applies the comparison (false when either side is NaN).
    pub fn test(self, a: f64, b: f64) -> bool {
        const TOL: f64 = 1e-9;
        match self {
            Cmp::Lt => a < b - TOL,
            Cmp::Le => a <= b + TOL,
            Cmp::Eq => (a - b).abs() <= TOL,
            Cmp::Ge => a >= b - TOL,
            Cmp::Gt => a > b + TOL,
        }
    }

    fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Eq => "=",
            Cmp::Ge => ">=",
            Cmp::Gt => ">",
        }
    }
}

/// `lhs op rhs`.
#[derive(Clone, Debug, PartialEq)]
pub struct NumCond {
    /// Operator.
    pub cmp: Cmp,
    /// Left side.
    pub lhs: NumExpr,
    /// Right side.
    pub rhs: NumExpr,
}

impl NumCond {
    /// Whether it holds.
    pub fn holds(&self, values: &[f64], duration: f64) -> bool {
        self.cmp.test(
            self.lhs.eval(values, duration),
            self.rhs.eval(values, duration),
        )
    }
}

/// How a numeric effect changes its fluent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpdateOp {
    /// `assign`
    Assign,
    /// `increase`
    Increase,
    /// `decrease`
    Decrease,
    /// `scale-up`
    ScaleUp,
    /// `scale-down`
    ScaleDown,
}

impl UpdateOp {
    fn keyword(self) -> &'static str {
        match self {
            UpdateOp::Assign => "assign",
            UpdateOp::Increase => "increase",
            UpdateOp::Decrease => "decrease",
            UpdateOp::ScaleUp => "scale-up",
            UpdateOp::ScaleDown => "scale-down",
        }
    }
}

/// `(op fluent expr)`.
#[derive(Clone, Debug, PartialEq)]
pub struct NumEffect {
    /// The fluent changed.
    pub fluent: FluentId,
    /// How.
    pub op: UpdateOp,
    /// By what (evaluated before the happening).
    pub expr: NumExpr,
}

impl NumEffect {
    /// Applies the effect to `values`, the state being built, with its
    /// expression evaluated in `before`, the state before the happening.
    /// Applied in turn, the simultaneous increases and decreases of one
    /// fluent add up (two actions starting together that both add to
    /// `total-cost` add both), as VAL reads them.
    pub fn apply_onto(&self, before: &[f64], values: &mut [f64], duration: f64) {
        let v = self.expr.eval(before, duration);
        let Some(slot) = values.get_mut(self.fluent.0 as usize) else {
            return;
        };
        *slot = match self.op {
            UpdateOp::Assign => v,
            UpdateOp::Increase => *slot + v,
            UpdateOp::Decrease => *slot - v,
            UpdateOp::ScaleUp => *slot * v,
            UpdateOp::ScaleDown => {
                if v == 0.0 {
                    f64::NAN
                } else {
                    *slot / v
                }
            }
        };
    }
}

/// Formats a number the way dumps and plans print it: integers without a
/// fraction, others with up to six decimals.
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        "undefined".into()
    } else if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        let s = format!("{v:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Prints expressions with fluent names from a table.
pub struct Named<'a, T> {
    /// What to print.
    pub value: &'a T,
    /// Fluent names.
    pub fluents: &'a [String],
}

impl fmt::Display for Named<'_, NumExpr> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = |e: &NumExpr| {
            Named {
                value: e,
                fluents: self.fluents,
            }
            .to_string()
        };
        match self.value {
            NumExpr::Const(c) => f.write_str(&fmt_num(*c)),
            NumExpr::Fluent(id) => f.write_str(
                self.fluents
                    .get(id.0 as usize)
                    .map_or("(?)", String::as_str),
            ),
            NumExpr::Duration => f.write_str("?duration"),
            NumExpr::Add(a, b) => write!(f, "(+ {} {})", n(a), n(b)),
            NumExpr::Sub(a, b) => write!(f, "(- {} {})", n(a), n(b)),
            NumExpr::Mul(a, b) => write!(f, "(* {} {})", n(a), n(b)),
            NumExpr::Div(a, b) => write!(f, "(/ {} {})", n(a), n(b)),
            NumExpr::Neg(a) => write!(f, "(- {})", n(a)),
        }
    }
}

impl fmt::Display for Named<'_, NumCond> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lhs = Named {
            value: &self.value.lhs,
            fluents: self.fluents,
        };
        let rhs = Named {
            value: &self.value.rhs,
            fluents: self.fluents,
        };
        write!(f, "({} {lhs} {rhs})", self.value.cmp.symbol())
    }
}

impl fmt::Display for Named<'_, NumEffect> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let expr = Named {
            value: &self.value.expr,
            fluents: self.fluents,
        };
        let name = self
            .fluents
            .get(self.value.fluent.0 as usize)
            .map_or("(?)", String::as_str);
        write!(f, "({} {name} {expr})", self.value.op.keyword())
    }
}

//! [`BeliefKey`]: a belief term with a total order, so the goal manager
//! can keep beliefs and goals in ordered maps by the terms themselves
//! rather than by their printed text.

use crate::nl::sem::Sem;
use std::cmp::Ordering;

/// A term as a map key. Constants and compounds order by name, then by
/// their arguments (a constant is a compound with none); numbers by value
/// (`f64::total_cmp`, so every number has a place); other kinds after
/// them, each by its parts.
#[derive(Clone, Debug)]
pub struct BeliefKey(pub Sem);

impl PartialEq for BeliefKey {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for BeliefKey {}

impl PartialOrd for BeliefKey {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for BeliefKey {
    fn cmp(&self, other: &Self) -> Ordering {
        order(&self.0, &other.0)
    }
}

impl From<&Sem> for BeliefKey {
    fn from(s: &Sem) -> BeliefKey {
        BeliefKey(s.clone())
    }
}

/// The rank of a term's kind: terms of different kinds order by it.
fn rank(s: &Sem) -> u8 {
    match s {
        Sem::Sym(_) | Sem::App(..) => 0,
        Sem::Int(_) | Sem::Num(_) => 1,
        Sem::Str(_) => 2,
        Sem::Var(_) => 3,
        Sem::Set(_) => 4,
        Sem::Lam(..) => 5,
        Sem::Apply(..) => 6,
    }
}

fn number(s: &Sem) -> f64 {
    match s {
        Sem::Int(i) => *i as f64,
        Sem::Num(x) => *x,
        _ => 0.0,
    }
}

fn all(a: &[Sem], b: &[Sem]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        let o = order(x, y);
        if o != Ordering::Equal {
            return o;
        }
    }
    a.len().cmp(&b.len())
}

fn order(a: &Sem, b: &Sem) -> Ordering {
    match (a, b) {
        (Sem::Sym(x) | Sem::App(x, _), Sem::Sym(y) | Sem::App(y, _)) => {
            let args = |s: &Sem| match s {
                Sem::App(_, args) => args.clone(),
                _ => Vec::new(),
            };
            x.cmp(y).then_with(|| all(&args(a), &args(b)))
        }
        (Sem::Int(x), Sem::Int(y)) => x.cmp(y),
        (Sem::Int(_) | Sem::Num(_), Sem::Int(_) | Sem::Num(_)) => number(a)
            .total_cmp(&number(b))
            .then_with(|| matches!(a, Sem::Num(_)).cmp(&matches!(b, Sem::Num(_)))),
        (Sem::Str(x), Sem::Str(y)) | (Sem::Var(x), Sem::Var(y)) => x.cmp(y),
        (Sem::Set(x), Sem::Set(y)) => all(x, y),
        (Sem::Lam(v, x), Sem::Lam(w, y)) => v.cmp(w).then_with(|| order(x, y)),
        (Sem::Apply(f, x), Sem::Apply(g, y)) => order(f, g).then_with(|| order(x, y)),
        _ => rank(a).cmp(&rank(b)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_terms_are_equal_keys_and_numbers_order_by_value() {
        let g = |u: &str| Sem::app("goal", vec![Sem::sym("self"), Sem::sym("x"), Sem::sym(u)]);
        assert_eq!(
            BeliefKey(g("high")).cmp(&BeliefKey(g("high"))),
            Ordering::Equal
        );
        assert!(BeliefKey(g("high")) < BeliefKey(g("normal")));
        assert!(BeliefKey(Sem::Int(9)) < BeliefKey(Sem::Int(10)));
        assert_eq!(BeliefKey(Sem::Num(f64::NAN)), BeliefKey(Sem::Num(f64::NAN)));
        assert!(BeliefKey(Sem::sym("a")) < BeliefKey(Sem::app("a", vec![Sem::sym("b")])));
    }
}

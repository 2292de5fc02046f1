//! Ground formulas in negation normal form, and their disjunctive normal form.
//!
//! The grounder (action conditions, conditional effects) and open-world goals
//! (`owq`) both hold a formula whose quantifiers are instantiated and whose
//! negations sit on its literals, simplify it as they build it, and hand the
//! planner its alternatives: conjunctions of literals, one of which must hold
//! ([`Condition`]s). [`Nnf`] is that one formula type, generic over what a
//! literal is (a fact or a numeric comparison for the grounder, a named atom
//! for an open-world goal before its facts exist).

use super::{Condition, FactId, NumCond};

/// A formula over literals `L` in negation normal form.
#[derive(Clone, Debug, PartialEq)]
pub enum Nnf<L> {
    /// Holds whatever the state.
    True,
    /// Holds in no state.
    False,
    /// A literal.
    Lit(L),
    /// All parts hold.
    And(Vec<Nnf<L>>),
    /// Some part holds.
    Or(Vec<Nnf<L>>),
}

/// What a literal resolves to when a formula is mapped ([`Nnf::map`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Resolved<L> {
    /// It is decided.
    Const(bool),
    /// It stays a literal.
    Lit(L),
}

/// A literal of a ground condition: a fact that holds (`true`) or does not,
/// or a numeric comparison.
#[derive(Clone, Debug, PartialEq)]
pub enum GroundLit {
    /// The fact holds (`true`) or does not (`false`).
    Fact(FactId, bool),
    /// The comparison holds.
    Num(NumCond),
}

impl<L> Nnf<L> {
    /// A conjunction, simplified: `True` parts dropped, a `False` part wins,
    /// nested conjunctions flattened.
    pub fn and(parts: Vec<Nnf<L>>) -> Nnf<L> {
        Self::connect(parts, true)
    }

    /// A disjunction, simplified like [`Nnf::and`].
    pub fn or(parts: Vec<Nnf<L>>) -> Nnf<L> {
        Self::connect(parts, false)
    }

    /// `and` (`conjunction`) or `or`: the unit is dropped, the zero wins,
    /// parts of the same connective are flattened into this one.
    fn connect(parts: Vec<Nnf<L>>, conjunction: bool) -> Nnf<L> {
        let unit = |c| if c { Nnf::True } else { Nnf::False };
        let mut out = Vec::new();
        for p in parts {
            match p {
                Nnf::True if conjunction => {}
                Nnf::False if !conjunction => {}
                Nnf::True | Nnf::False => return unit(!conjunction),
                Nnf::And(inner) if conjunction => out.extend(inner),
                Nnf::Or(inner) if !conjunction => out.extend(inner),
                other => out.push(other),
            }
        }
        match out.len() {
            0 => unit(conjunction),
            1 => out.pop().unwrap_or_else(|| unit(conjunction)),
            _ if conjunction => Nnf::And(out),
            _ => Nnf::Or(out),
        }
    }

    /// Decided parts propagated through the whole formula (after
    /// [`Nnf::map`], which does not simplify).
    pub fn simplified(self) -> Nnf<L> {
        match self {
            Nnf::And(ps) => Nnf::and(ps.into_iter().map(Nnf::simplified).collect()),
            Nnf::Or(ps) => Nnf::or(ps.into_iter().map(Nnf::simplified).collect()),
            other => other,
        }
    }

    /// Each literal replaced by what `resolve` makes of it (not simplified).
    pub fn map<M>(&self, resolve: &mut dyn FnMut(&L) -> Resolved<M>) -> Nnf<M> {
        match self {
            Nnf::True => Nnf::True,
            Nnf::False => Nnf::False,
            Nnf::Lit(l) => match resolve(l) {
                Resolved::Const(true) => Nnf::True,
                Resolved::Const(false) => Nnf::False,
                Resolved::Lit(m) => Nnf::Lit(m),
            },
            Nnf::And(ps) => Nnf::And(ps.iter().map(|p| p.map(resolve)).collect()),
            Nnf::Or(ps) => Nnf::Or(ps.iter().map(|p| p.map(resolve)).collect()),
        }
    }

    /// Calls `f` on every literal, in order of appearance.
    pub fn for_each_literal<'a>(&'a self, f: &mut dyn FnMut(&'a L)) {
        match self {
            Nnf::True | Nnf::False => {}
            Nnf::Lit(l) => f(l),
            Nnf::And(ps) | Nnf::Or(ps) => ps.iter().for_each(|p| p.for_each_literal(f)),
        }
    }

    /// Every literal, in order of appearance.
    pub fn literals(&self) -> Vec<&L> {
        let mut out = Vec::new();
        self.for_each_literal(&mut |l| out.push(l));
        out
    }

    /// Whether it holds when exactly the literals `holds` accepts hold.
    pub fn eval(&self, holds: &dyn Fn(&L) -> bool) -> bool {
        match self {
            Nnf::True => true,
            Nnf::False => false,
            Nnf::Lit(l) => holds(l),
            Nnf::And(ps) => ps.iter().all(|p| p.eval(holds)),
            Nnf::Or(ps) => ps.iter().any(|p| p.eval(holds)),
        }
    }
}

impl<L: Clone> Nnf<L> {
    /// The alternatives (conjunctions of literals) of the disjunctive normal
    /// form; `None` when there would be more than `limit` at any step. An
    /// empty list never holds; an empty alternative always holds.
    pub fn alternatives(&self, limit: usize) -> Option<Vec<Vec<L>>> {
        match self {
            Nnf::True => Some(vec![Vec::new()]),
            Nnf::False => Some(Vec::new()),
            Nnf::Lit(l) => Some(vec![vec![l.clone()]]),
            Nnf::Or(ps) => {
                let mut out = Vec::new();
                for p in ps {
                    out.extend(p.alternatives(limit)?);
                    if out.len() > limit {
                        return None;
                    }
                }
                Some(out)
            }
            Nnf::And(ps) => {
                let mut out = vec![Vec::new()];
                for p in ps {
                    let alts = p.alternatives(limit)?;
                    let mut next = Vec::with_capacity(out.len() * alts.len());
                    for base in &out {
                        for a in &alts {
                            let mut c: Vec<L> = base.clone();
                            c.extend(a.iter().cloned());
                            next.push(c);
                        }
                    }
                    if next.len() > limit {
                        return None;
                    }
                    out = next;
                }
                Some(out)
            }
        }
    }
}

impl Nnf<GroundLit> {
    /// The alternatives as normalized [`Condition`]s, without those that
    /// need a fact and its negation (they never hold); `None` when there
    /// would be more than `limit` (see [`Nnf::alternatives`]).
    pub fn conditions(&self, limit: usize) -> Option<Vec<Condition>> {
        let mut out = Vec::new();
        for lits in self.alternatives(limit)? {
            let mut c = Condition::default();
            for l in lits {
                match l {
                    GroundLit::Fact(f, true) => c.pos.push(f),
                    GroundLit::Fact(f, false) => c.neg.push(f),
                    GroundLit::Num(n) => c.num.push(n),
                }
            }
            c.normalize();
            if !c.pos.iter().any(|f| c.neg.binary_search(f).is_ok()) {
                out.push(c);
            }
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lit(k: u32) -> Nnf<u32> {
        Nnf::Lit(k)
    }

    #[test]
    fn dnf_multiplies_out_and_respects_its_limit() {
        let g = Nnf::And(vec![
            Nnf::Or(vec![lit(1), lit(2)]),
            Nnf::Or(vec![lit(3), lit(4)]),
        ]);
        assert_eq!(
            g.alternatives(8),
            Some(vec![vec![1, 3], vec![1, 4], vec![2, 3], vec![2, 4]])
        );
        assert_eq!(g.alternatives(3), None);
        assert_eq!(Nnf::<u32>::False.alternatives(8), Some(Vec::new()));
        assert_eq!(Nnf::<u32>::True.alternatives(8), Some(vec![Vec::new()]));
    }

    #[test]
    fn connectives_absorb_their_unit_and_zero_and_flatten_their_kind() {
        assert_eq!(Nnf::and(vec![Nnf::True, lit(1)]), lit(1));
        assert_eq!(Nnf::and(vec![lit(1), Nnf::False, lit(2)]), Nnf::False);
        assert_eq!(Nnf::or(vec![lit(1), Nnf::True]), Nnf::True);
        assert_eq!(Nnf::<u32>::or(vec![Nnf::False]), Nnf::False);
        assert_eq!(Nnf::<u32>::and(Vec::new()), Nnf::True);
        assert_eq!(
            Nnf::and(vec![lit(1), Nnf::And(vec![lit(2), lit(3)])]),
            Nnf::And(vec![lit(1), lit(2), lit(3)])
        );
        // Another connective nests, it is not flattened.
        let or = Nnf::Or(vec![lit(2), lit(3)]);
        assert_eq!(
            Nnf::and(vec![lit(1), or.clone()]),
            Nnf::And(vec![lit(1), or])
        );
    }

    #[test]
    fn a_mapped_formula_simplifies_to_what_its_decided_literals_leave() {
        let g = Nnf::Or(vec![Nnf::And(vec![lit(1), lit(2)]), lit(3)]);
        let decide_odd = |&k: &u32| {
            if k % 2 == 1 {
                Resolved::Const(k == 1)
            } else {
                Resolved::Lit(k * 10)
            }
        };
        assert_eq!(g.map(&mut { decide_odd }).simplified(), lit(20));
        assert!(g.eval(&|&k| k == 3));
        assert!(!g.eval(&|&k| k == 1));
        assert_eq!(g.literals(), vec![&1, &2, &3]);
    }

    #[test]
    fn conditions_drop_contradictory_alternatives() {
        let f = |id, positive| Nnf::Lit(GroundLit::Fact(FactId(id), positive));
        let g = Nnf::And(vec![f(1, true), Nnf::Or(vec![f(1, false), f(2, true)])]);
        let conds = g.conditions(8).expect("within the limit");
        assert_eq!(conds.len(), 1);
        assert_eq!(conds[0].pos, vec![FactId(1), FactId(2)]);
    }
}

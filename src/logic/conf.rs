//! Confidences and their algebra.
//!
//! A confidence is a Dempster–Shafer style interval `[lo, hi]` with
//! `0 ≤ lo ≤ hi ≤ 1`: `lo` is the belief (how much the evidence supports the
//! fact), `hi` the plausibility (how much it fails to contradict it). A point
//! confidence `[c]` is `[c, c]`; the default is `[1, 1]`.
//!
//! The algebra, applied boundwise (each bound is its own max-product
//! semiring):
//!
//! * **Along a derivation** (conjunction): the rule's confidence times the
//!   product of its premises' confidences. Negated literals and built-ins
//!   contribute 1.
//! * **Over alternative derivations** (disjunction): the maximum. A fact
//!   is as believed as its best-supported derivation.
//!
//! **Termination.** Every factor is at most 1, so going round a cycle of
//! rules never raises a bound: the best value of each bound is reached by
//! an acyclic derivation, and there are finitely many of those. The engine
//! updates a fact only when a bound strictly increases, so each fact
//! changes finitely often and the fixpoint is reached.
//!
//! **Why not Dempster's rule of combination.** Combining two derivations
//! with `1 − (1 − a)(1 − b)` counts shared evidence twice (two derivations
//! from the same premise would raise belief), and on cyclic rules it keeps
//! increasing and never reaches a fixpoint. Max is idempotent, so it is the
//! combination that is safe on arbitrary rule graphs; the interval is kept
//! so authors can state ignorance (`[0.6, 0.9]`) and so the dialogue stage
//! can ask when belief (`lo`) is low but plausibility is high.
//!
//! **Adoption.** A derived conclusion whose belief `lo` is below the
//! engine's adoption threshold is not adopted: the engine reports
//! `itk(self, P)` (an intention to know P: the robot will ask) instead of
//! `P`. The decision is taken on the fixpoint's confidences, never on an
//! intermediate one, so it does not depend on evaluation order; because
//! confidences only shrink along derivations, consequences of an unadopted
//! conclusion are unadopted too unless something else supports them.

use crate::diag::Diagnostic;
use crate::syntax::kb::ast::Confidence;
use serde::Serialize;
use std::fmt;

/// Code for a written confidence that is not an interval inside [0, 1]:
/// one code and one message whoever finds it, the KB lint in the text or
/// the engine lowering a KB that was not checked ([`Conf::written`]).
pub const OUT_OF_RANGE: &str = "E0209";

/// A confidence interval `[lo, hi]`. Serialised as `{"lo", "hi"}` rounded
/// to 6 decimals, like its text form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conf {
    /// Belief.
    pub lo: f64,
    /// Plausibility.
    pub hi: f64,
}

impl Conf {
    /// Certainty `[1, 1]`.
    pub const ONE: Conf = Conf { lo: 1.0, hi: 1.0 };

    /// A point confidence `[c, c]`.
    pub fn point(c: f64) -> Conf {
        Conf { lo: c, hi: c }
    }

    /// An interval; `None` unless `0 ≤ lo ≤ hi ≤ 1`.
    pub fn interval(lo: f64, hi: f64) -> Option<Conf> {
        (0.0..=1.0)
            .contains(&lo)
            .then_some(())
            .filter(|_| (lo..=1.0).contains(&hi))
            .map(|_| Conf { lo, hi })
    }

    /// The confidence written as `c` (`[c]` or `[lo, hi]`), or the
    /// `E0209` diagnostic at it when it is not an interval inside [0, 1]
    /// (a bound outside it, NaN, or `lo > hi`).
    pub fn written(c: &Confidence) -> Result<Conf, Diagnostic> {
        if let Some(conf) = Conf::interval(c.lo, c.hi) {
            return Ok(conf);
        }
        let in_range = |x: f64| (0.0..=1.0).contains(&x);
        let problem = if !in_range(c.lo) || !in_range(c.hi) {
            "confidences lie between 0 and 1"
        } else {
            "an interval's lower bound (belief) cannot exceed its upper bound (plausibility)"
        };
        Err(
            Diagnostic::error(OUT_OF_RANGE, format!("confidence {c} is out of range"))
                .with_primary(c.span, problem)
                .with_help(
                    "write `[c]` with 0 ≤ c ≤ 1, or an interval `[lo, hi]` with 0 ≤ lo ≤ hi ≤ 1",
                ),
        )
    }

    /// Conjunction along a derivation: boundwise product.
    pub fn and(self, other: Conf) -> Conf {
        Conf {
            lo: self.lo * other.lo,
            hi: self.hi * other.hi,
        }
    }

    /// Disjunction over derivations: boundwise maximum.
    pub fn or(self, other: Conf) -> Conf {
        Conf {
            lo: self.lo.max(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Whether `self` raises some bound of `old` (the only change the
    /// fixpoint makes).
    pub fn improves(self, old: Conf) -> bool {
        self.lo > old.lo || self.hi > old.hi
    }

    /// Whether two confidences are equal up to rounding: the same
    /// derivation's product taken in another order (an update rederives
    /// along other paths than the load did) differs in the last bits, and
    /// that is no change of belief.
    pub fn same(self, other: Conf) -> bool {
        const ROUNDING: f64 = 1e-12;
        (self.lo - other.lo).abs() <= ROUNDING && (self.hi - other.hi).abs() <= ROUNDING
    }

    /// Whether this is a point confidence.
    pub fn is_point(self) -> bool {
        self.lo == self.hi
    }
}

impl Serialize for Conf {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("Conf", 2)?;
        s.serialize_field("lo", &round(self.lo))?;
        s.serialize_field("hi", &round(self.hi))?;
        s.end()
    }
}

impl fmt::Display for Conf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_point() {
            write!(f, "[{}]", round(self.lo))
        } else {
            write!(f, "[{}, {}]", round(self.lo), round(self.hi))
        }
    }
}

/// Rounds to 6 decimals for printing, so products such as 0.8 × 0.9 read
/// as `0.72` rather than `0.7200000000000001`.
fn round(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn algebra_is_boundwise_product_and_max() {
        let a = Conf::point(0.8);
        let b = Conf::interval(0.5, 0.9).unwrap_or(Conf::ONE);
        assert_eq!(a.and(b).to_string(), "[0.4, 0.72]");
        assert_eq!(a.or(b).to_string(), "[0.8, 0.9]");
        assert!(a.or(b).improves(a));
        assert!(!a.improves(a));
        assert_eq!(Conf::interval(0.9, 0.5), None);
        assert_eq!(Conf::interval(-0.1, 0.5), None);
    }
}

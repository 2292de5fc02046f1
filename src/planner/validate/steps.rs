//! Happenings into steps: which happenings share a time point, the
//! choice among an action's variants, and the checks and effects of one
//! step (no two of its happenings mutex; conditions in the state before
//! it, effects from that state).

use super::{Checker, Happening, Kind};
use crate::ground::{ActionId, Effect, GroundAction};
use crate::planner::mutex::{Touch, mutex};
use crate::planner::plan::fmt_time;

/// What each happening touches, computed when a mutex test first needs it
/// (most happenings are never within ε of another, and computing every
/// one was most of a validation): from the action each happening had
/// before variants were chosen, as when they were all computed up front.
pub(super) struct Touches {
    /// Each happening as it was before variants were chosen.
    initial: Vec<Happening>,
    cache: Vec<Option<Touch>>,
}

impl Touches {
    pub(super) fn new(hs: &[Happening]) -> Touches {
        Touches {
            initial: hs.to_vec(),
            cache: vec![None; hs.len()],
        }
    }

    /// Whether happenings `a` and `b` are mutex.
    pub(super) fn mutex(&mut self, c: &Checker<'_>, a: usize, b: usize) -> bool {
        for k in [a, b] {
            if self.cache[k].is_none() {
                self.cache[k] = Some(c.touch_of(&self.initial[k]));
            }
        }
        match (&self.cache[a], &self.cache[b]) {
            (Some(x), Some(y)) => mutex(x, y),
            _ => false,
        }
    }
}

/// Cuts the sorted happenings into steps: a happening joins the current
/// step when it is at most `window` after the step's first happening. The
/// test is VAL's own float expression (it ends a step when `time > first +
/// window`; times are finite, so that is `time <= first + window` here),
/// so the boundary falls where VAL's does.
pub(super) fn group_happenings(hs: &[Happening], window: f64) -> Vec<std::ops::Range<usize>> {
    let mut groups = Vec::new();
    let mut i = 0;
    while i < hs.len() {
        let first = hs[i].time;
        let mut j = i + 1;
        while j < hs.len() && hs[j].time <= first + window {
            j += 1;
        }
        groups.push(i..j);
        i = j;
    }
    groups
}

/// For each plan step, the steps (groups) of its start and of its end (the
/// same for an instantaneous action).
pub(super) fn step_groups(
    hs: &[Happening],
    groups: &[std::ops::Range<usize>],
    n_steps: usize,
) -> Vec<(usize, usize)> {
    let mut out = vec![(0, 0); n_steps];
    for (g, range) in groups.iter().enumerate() {
        for h in &hs[range.clone()] {
            let Some(slot) = out.get_mut(h.step) else {
                continue;
            };
            match h.kind {
                Kind::Start => slot.0 = g,
                Kind::End => slot.1 = g,
                Kind::Instant => *slot = (g, g),
                Kind::Literal(_) => {}
            }
        }
    }
    out
}

/// For steps whose name has several ground variants (a split disjunctive
/// precondition), picks the first variant applicable at its start, for the
/// start and the end alike; at the end, another variant when that one's
/// at-end condition fails ([`choose_end_variant`]).
pub(super) fn choose_variants(
    c: &Checker<'_>,
    hs: &mut [Happening],
    group: std::ops::Range<usize>,
    candidates: &[Vec<ActionId>],
    tolerance: f64,
) {
    for k in group {
        let step = hs[k].step;
        if step == usize::MAX || candidates[step].len() < 2 {
            continue;
        }
        if hs[k].kind == Kind::End {
            choose_end_variant(c, &mut hs[k], &candidates[step]);
            continue;
        }
        let h = &hs[k];
        if !matches!(h.kind, Kind::Start | Kind::Instant) {
            continue;
        }
        let (step, d) = (h.step, h.duration);
        let pick = candidates[step].iter().copied().find(|&id| {
            let a = c.task.action(id);
            c.failure(&a.start.pre, d).is_none()
                && a.duration
                    .as_ref()
                    .is_none_or(|b| b.admits(&c.values, d, tolerance))
        });
        if let Some(id) = pick {
            for h in hs.iter_mut().filter(|h| h.step == step) {
                h.action = Some(id);
            }
        }
    }
}

/// At a durative step's end, the alternative of its at-end condition that
/// holds. The grounder writes an action with disjunctive conditions as one
/// variant per combination of at-start, over-all and at-end alternatives,
/// all with the same effects, so the end may switch to any variant: which
/// alternative held at the start says nothing about which holds at the end.
pub(super) fn choose_end_variant(c: &Checker<'_>, h: &mut Happening, candidates: &[ActionId]) {
    let Some(current) = h.action else { return };
    let act = c.task.action(current);
    if c.failure(&act.end.pre, h.duration).is_none() {
        return;
    }
    if let Some(id) = candidates.iter().copied().find(|&id| {
        let other = c.task.action(id);
        same_effects(other, act) && c.failure(&other.end.pre, h.duration).is_none()
    }) {
        h.action = Some(id);
    }
}

/// Whether two ground actions change the state alike (variants of one
/// action differ only in their conditions).
pub(super) fn same_effects(a: &GroundAction, b: &GroundAction) -> bool {
    a.start.eff == b.start.eff
        && a.start.cond_eff == b.start.cond_eff
        && a.end.eff == b.end.eff
        && a.end.cond_eff == b.end.cond_eff
}

pub(super) fn check_group(
    c: &Checker<'_>,
    group: &[Happening],
    tolerance: f64,
) -> Result<(), (usize, String)> {
    for (k, h) in group.iter().enumerate() {
        let Some(id) = h.action else { continue };
        let act = c.task.action(id);
        if h.kind == Kind::Start
            && let Some(bounds) = &act.duration
            && !bounds.admits(&c.values, h.duration, tolerance)
        {
            return Err((
                k,
                format!(
                    "duration {} violates the action's duration constraint",
                    fmt_time(h.duration)
                ),
            ));
        }
        if h.kind == Kind::Start && h.duration < 0.0 {
            return Err((k, "a durative action needs a duration of at least 0".into()));
        }
        if let Some(snap) = c.snap_of(h)
            && let Some(why) = c.failure(&snap.pre, h.duration)
        {
            return Err((k, format!("its condition fails: {why}")));
        }
    }
    Ok(())
}

pub(super) fn apply_group(c: &mut Checker<'_>, group: &[Happening]) {
    let facts = c.facts.clone();
    let values = c.values.clone();
    let mut adds = Vec::new();
    let mut dels = Vec::new();
    let mut taken: Vec<(&Effect, f64)> = Vec::new();
    for h in group {
        if let Kind::Literal(i) = h.kind {
            let t = &c.task.timed_literals[i];
            if t.value {
                adds.push(t.fact);
            } else {
                dels.push(t.fact);
            }
            continue;
        }
        let Some(snap) = c.snap_of(h) else { continue };
        taken.push((&snap.eff, h.duration));
        for ce in &snap.cond_eff {
            if ce.when.holds(|f| facts[f.0 as usize], &values, h.duration) {
                taken.push((&ce.effect, h.duration));
            }
        }
    }
    for (e, _) in &taken {
        dels.extend(e.del.iter().copied());
        adds.extend(e.add.iter().copied());
    }
    for f in dels {
        c.facts[f.0 as usize] = false;
    }
    for f in adds {
        c.facts[f.0 as usize] = true;
    }
    for (e, d) in &taken {
        for n in &e.num {
            n.apply_onto(&values, &mut c.values, *d);
        }
    }
}

//! How an update runs inside the engine: plans evaluated over the
//! database, the DRed maintenance of each stratum (overdeletion,
//! rederivation, insertion, saturation), growth limits, and the end of a
//! transaction: commit, rollback, and the delta against the state before.

use super::{Delta, Engine, Tx};
use crate::logic::compile::TriggerKind;
use crate::logic::conf::Conf;
use crate::logic::db::{BASE, Entry};
use crate::logic::eval::{Emission, Emissions, RunCfg, TermLimitHit, View, matches, run_plan};
use crate::logic::limits::{LimitError, LimitKind};
use crate::logic::term::{Pred, Term, TermId};
use rustc_hash::FxHashSet;
use std::collections::BTreeMap;

impl Engine {
    pub(super) fn cfg<'a>(&self, gone: &'a FxHashSet<TermId>, view: View) -> RunCfg<'a> {
        RunCfg {
            gone,
            view,
            max_depth: self.config.limits.max_depth,
            max_size: self.config.limits.max_size,
        }
    }

    /// Runs a rule's plan: `trigger` selects a trigger plan, `None` the full
    /// plan.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn run(
        &mut self,
        tx: &mut Tx,
        r: usize,
        trigger: Option<usize>,
        frame: &mut [TermId],
        facts: &[TermId],
        view: View,
        out: &mut Emissions,
    ) -> Result<(), LimitError> {
        let rule = &self.compiled.rules[r];
        let plan = match trigger {
            Some(t) => &rule.triggers[t].plan,
            None => &rule.full,
        };
        let cfg = RunCfg {
            gone: &tx.gone,
            view,
            max_depth: self.config.limits.max_depth,
            max_size: self.config.limits.max_size,
        };
        run_plan(
            &mut self.store,
            &self.db,
            &cfg,
            r as u32,
            rule,
            plan,
            frame,
            facts,
            out,
        )
        .map_err(|hit| self.term_limit(hit))
    }

    pub(super) fn term_limit(&self, hit: TermLimitHit) -> LimitError {
        let shape = self.store.shape(hit.term);
        let limits = self.config.limits;
        let (kind, value, limit) = if shape.depth > limits.max_depth {
            (
                LimitKind::TermDepth,
                shape.depth as usize,
                limits.max_depth as usize,
            )
        } else {
            (
                LimitKind::TermSize,
                shape.size as usize,
                limits.max_size as usize,
            )
        };
        let rule = &self.compiled.rules[hit.rule as usize];
        let mut text = self.store.show(hit.term).to_string();
        if text.len() > 120 {
            text.truncate(117);
            text.push_str("...");
        }
        LimitError {
            kind,
            limit,
            value,
            rule: Some(rule.text.clone()),
            span: rule.span,
            example: Some(text),
        }
    }

    /// Groups facts by predicate, in predicate order.
    pub(super) fn by_pred(&self, facts: &[TermId]) -> BTreeMap<Pred, Vec<TermId>> {
        let mut groups: BTreeMap<Pred, Vec<TermId>> = BTreeMap::new();
        for &f in facts {
            if let Some(p) = self.store.pred_of(f) {
                groups.entry(p).or_default().push(f);
            }
        }
        groups
    }

    /// Runs every trigger plan of stratum `s` of the given kinds on `facts`.
    pub(super) fn fire(
        &mut self,
        tx: &mut Tx,
        s: usize,
        facts: &[TermId],
        kinds: &[TriggerKind],
        view: View,
        out: &mut Emissions,
    ) -> Result<(), LimitError> {
        if facts.is_empty() {
            return Ok(());
        }
        for (pred, group) in self.by_pred(facts) {
            let mut list: Vec<(usize, usize)> = Vec::new();
            if kinds.contains(&TriggerKind::Pos) {
                list.extend(self.compiled.pos_triggers.get(&pred).into_iter().flatten());
            }
            if kinds.contains(&TriggerKind::Neg) {
                list.extend(self.compiled.neg_triggers.get(&pred).into_iter().flatten());
            }
            for (r, t) in list {
                if self.compiled.rules[r].stratum != s {
                    continue;
                }
                let mut frame = vec![TermId(u32::MAX); self.compiled.rules[r].nvars];
                self.run(tx, r, Some(t), &mut frame, &group, view, out)?;
            }
        }
        if kinds.contains(&TriggerKind::Holds) {
            let holds = self.compiled.holds_triggers.clone();
            for (r, t) in holds {
                if self.compiled.rules[r].stratum != s {
                    continue;
                }
                let mut frame = vec![TermId(u32::MAX); self.compiled.rules[r].nvars];
                self.run(tx, r, Some(t), &mut frame, facts, view, out)?;
            }
        }
        Ok(())
    }

    /// Phase 1: marks everything of stratum `s` that may have depended on a
    /// lost fact or on the absence of a new one.
    pub(super) fn overdelete(&mut self, tx: &mut Tx, s: usize) -> Result<(), LimitError> {
        let mut lost: Vec<TermId> = tx.del_log.clone();
        let mut blocked: Vec<TermId> = tx.ins_log.clone();
        let mut seen = lost.len();
        loop {
            let mut em = Emissions::default();
            self.fire(
                tx,
                s,
                &lost,
                &[TriggerKind::Pos, TriggerKind::Holds],
                View::Old,
                &mut em,
            )?;
            self.fire(tx, s, &blocked, &[TriggerKind::Neg], View::Old, &mut em)?;
            blocked.clear();
            for e in &em.items {
                self.mark(tx, e.fact);
            }
            if tx.del_log.len() == seen {
                return Ok(());
            }
            lost = tx.del_log[seen..].to_vec();
            seen = tx.del_log.len();
        }
    }

    /// Phase 2: brings back marked facts of stratum `s` that are still
    /// asserted or still derivable.
    pub(super) fn rederive(&mut self, tx: &mut Tx, s: usize) -> Result<(), LimitError> {
        let mut marked: Vec<TermId> = tx
            .gone
            .iter()
            .copied()
            .filter(|&f| {
                self.store
                    .pred_of(f)
                    .is_some_and(|p| self.compiled.stratum_of(p) == s)
            })
            .collect();
        marked.sort();
        let mut em = Emissions::default();
        for &f in &marked {
            if let Some((conf, _)) = self.base.get(&f) {
                em.items.push(Emission {
                    fact: f,
                    conf: *conf,
                    rule: u32::MAX,
                    start: 0,
                });
            }
            self.rederive_one(tx, f, &mut em)?;
        }
        self.apply_all(tx, &em)
    }

    pub(super) fn rederive_one(
        &mut self,
        tx: &mut Tx,
        f: TermId,
        em: &mut Emissions,
    ) -> Result<(), LimitError> {
        let Some(pred) = self.store.pred_of(f) else {
            return Ok(());
        };
        let producers = self
            .compiled
            .producers
            .get(&pred)
            .cloned()
            .unwrap_or_default();
        for (r, h) in producers {
            let rule = &self.compiled.rules[r];
            let mut frame = vec![TermId(u32::MAX); rule.nvars];
            let (hpat, plan) = &rule.rederive[h];
            if !matches(&self.store, hpat, f, &mut frame) {
                continue;
            }
            let plan = plan.clone();
            let cfg = self.cfg(&tx.gone, View::New);
            run_plan(
                &mut self.store,
                &self.db,
                &cfg,
                r as u32,
                &self.compiled.rules[r],
                &plan,
                &mut frame,
                &[],
                em,
            )
            .map_err(|hit| self.term_limit(hit))?;
        }
        Ok(())
    }

    /// Phase 3 seeds: new facts through positive and variable literals, lost
    /// facts through negated ones. Returns the log position the semi-naive
    /// rounds continue from.
    pub(super) fn insert_seeds(&mut self, tx: &mut Tx, s: usize) -> Result<usize, LimitError> {
        let new = tx.ins_log.clone();
        let lost = tx.del_log.clone();
        let mut em = Emissions::default();
        self.fire(
            tx,
            s,
            &new,
            &[TriggerKind::Pos, TriggerKind::Holds],
            View::New,
            &mut em,
        )?;
        self.fire(tx, s, &lost, &[TriggerKind::Neg], View::New, &mut em)?;
        let cursor = tx.ins_log.len();
        self.apply_all(tx, &em)?;
        Ok(cursor)
    }

    /// Semi-naive rounds in stratum `s` over facts logged from `cursor` on.
    pub(super) fn saturate(
        &mut self,
        tx: &mut Tx,
        s: usize,
        mut cursor: usize,
    ) -> Result<(), LimitError> {
        let mut rounds = 0usize;
        while cursor < tx.ins_log.len() {
            rounds += 1;
            if rounds > self.config.limits.max_iterations {
                return Err(self.growth_error(tx, LimitKind::Iterations, rounds));
            }
            let delta = tx.ins_log[cursor..].to_vec();
            cursor = tx.ins_log.len();
            let mut em = Emissions::default();
            self.fire(
                tx,
                s,
                &delta,
                &[TriggerKind::Pos, TriggerKind::Holds],
                View::New,
                &mut em,
            )?;
            self.apply_all(tx, &em)?;
        }
        Ok(())
    }

    pub(super) fn growth_error(&self, tx: &Tx, kind: LimitKind, value: usize) -> LimitError {
        let worst = tx
            .per_rule
            .iter()
            .take(self.compiled.rules.len())
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .max_by_key(|(r, n)| (**n, std::cmp::Reverse(*r)))
            .map(|(r, _)| &self.compiled.rules[r]);
        let limit = match kind {
            LimitKind::Facts => self.config.limits.max_facts,
            _ => self.config.limits.max_iterations,
        };
        LimitError {
            kind,
            limit,
            value,
            rule: worst.map(|r| r.text.clone()),
            span: worst.and_then(|r| r.span),
            example: None,
        }
    }

    /// Applies derivations: new facts are stored, marked facts revived,
    /// raised confidences updated; each change is logged.
    pub(super) fn apply_all(&mut self, tx: &mut Tx, em: &Emissions) -> Result<(), LimitError> {
        tx.per_rule.clear();
        tx.per_rule.resize(self.compiled.rules.len() + 1, 0);
        let base_slot = self.compiled.rules.len();
        for e in &em.items {
            let counter = match e.rule {
                BASE => base_slot,
                r => r as usize,
            };
            tx.per_rule[counter] += 1;
            let premises = match e.rule {
                BASE => &[][..],
                r => {
                    let n = self.compiled.rules[r as usize].npremises;
                    let start = e.start as usize;
                    &em.premises[start..start + n]
                }
            };
            let gone = !tx.gone.is_empty() && tx.gone.contains(&e.fact);
            match self.db.get(e.fact).copied() {
                Some(old) if !gone => {
                    if e.conf.improves(old.conf) {
                        let better = e.conf.lo > old.conf.lo;
                        let conf = old.conf.or(e.conf);
                        let entry = if better {
                            self.db.derived(conf, e.rule, premises)
                        } else {
                            Entry { conf, ..old }
                        };
                        self.journal(tx, e.fact);
                        self.db.set(e.fact, entry);
                        tx.ins_log.push(e.fact);
                    }
                }
                Some(_) => {
                    tx.gone.remove(&e.fact);
                    let entry = self.db.derived(e.conf, e.rule, premises);
                    self.db.set(e.fact, entry);
                    tx.ins_log.push(e.fact);
                }
                None => {
                    if self.db.len() >= self.config.limits.max_facts {
                        let value = self.db.len() + 1;
                        return Err(self.growth_error(tx, LimitKind::Facts, value));
                    }
                    if !tx.loading {
                        tx.journal.entry(e.fact).or_insert(None);
                    }
                    let entry = self.db.derived(e.conf, e.rule, premises);
                    self.db.insert(&self.store, e.fact, entry);
                    tx.ins_log.push(e.fact);
                }
            }
        }
        Ok(())
    }

    /// Interns `itk(self, P)` for every touched fact below the threshold,
    /// so the outside view can name its question.
    pub(super) fn intern_questions(&mut self, tx: &Tx) {
        if self.config.threshold <= 0.0 {
            return;
        }
        let touched: Vec<TermId> = if tx.loading {
            self.db.iter().map(|(f, _)| f).collect()
        } else {
            tx.journal.keys().copied().collect()
        };
        let mut below: Vec<TermId> = touched
            .into_iter()
            .filter(|f| !tx.gone.contains(f) && self.db.get(*f).is_some() && !self.adopted(*f))
            .collect();
        below.sort();
        let (itk, me) = (self.compiled.itk.name, self.compiled.self_term);
        for f in below {
            self.store.intern(Term::App(itk, vec![me, f].into()));
        }
    }

    /// Removes facts still marked.
    pub(super) fn finish(&mut self, tx: &mut Tx) {
        let mut gone: Vec<TermId> = tx.gone.drain().collect();
        gone.sort();
        for f in gone {
            self.db.remove(&self.store, f);
        }
        self.db.compact();
    }

    pub(super) fn rollback(&mut self, tx: Tx) {
        for (f, old) in tx.journal {
            match old {
                None => {
                    self.db.remove(&self.store, f);
                }
                Some(entry) => {
                    if self.db.get(f).is_some() {
                        self.db.set(f, entry);
                    } else {
                        self.db.insert(&self.store, f, entry);
                    }
                }
            }
        }
        for (f, old) in tx.base_journal {
            match old {
                Some(v) => {
                    self.base.insert(f, v);
                }
                None => {
                    self.base.remove(&f);
                }
            }
        }
    }

    /// The delta of an update, on the outside view: every term a touched
    /// fact contributes to (itself, or its question), old against new.
    pub(super) fn delta(&self, tx: &Tx) -> Delta {
        let mut terms: FxHashSet<TermId> = FxHashSet::default();
        for &f in tx.journal.keys().chain(tx.base_journal.keys()) {
            terms.insert(f);
            if let Some(q) = self.question_of(f) {
                terms.insert(q);
            }
        }
        let mut d = Delta::default();
        for t in terms {
            match (self.view_at(tx, t, true), self.view_at(tx, t, false)) {
                (None, Some(c)) => d.added.push((t, c)),
                (Some(c), None) => d.removed.push((t, c)),
                (Some(a), Some(b)) if !a.same(b) => d.changed.push((t, a, b)),
                _ => {}
            }
        }
        let order = |a: &TermId, b: &TermId| self.store.compare(*a, *b);
        d.added.sort_by(|a, b| order(&a.0, &b.0));
        d.removed.sort_by(|a, b| order(&a.0, &b.0));
        d.changed.sort_by(|a, b| order(&a.0, &b.0));
        d
    }

    /// A fact's confidence before (`old`) or after the update, if stored.
    pub(super) fn conf_at(&self, tx: &Tx, f: TermId, old: bool) -> Option<Conf> {
        if old {
            if let Some(entry) = tx.journal.get(&f) {
                return entry.as_ref().map(|e| e.conf);
            }
        } else if tx.gone.contains(&f) {
            return None;
        }
        self.db.get(f).map(|e| e.conf)
    }

    pub(super) fn base_at(&self, tx: &Tx, f: TermId, old: bool) -> bool {
        match tx.base_journal.get(&f) {
            Some(before) if old => before.is_some(),
            _ => self.base.contains_key(&f),
        }
    }

    /// The outside-view confidence of term `t` before or after the update.
    pub(super) fn view_at(&self, tx: &Tx, t: TermId, old: bool) -> Option<Conf> {
        let real = self
            .conf_at(tx, t, old)
            .filter(|c| self.adopted_with(t, *c, self.base_at(tx, t, old)));
        let view = self.asked(t).and_then(|p| {
            self.conf_at(tx, p, old)
                .filter(|c| !self.adopted_with(p, *c, self.base_at(tx, p, old)))
        });
        match (real, view) {
            (Some(a), Some(b)) => Some(a.or(b)),
            (a, b) => a.or(b),
        }
    }
}

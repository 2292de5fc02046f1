//! The engine: evaluation to a fixpoint, incremental updates with truth
//! maintenance, and the delta each update reports.
//!
//! # Updates
//!
//! An update is a batch of asserts and retracts of base facts. Strata are
//! processed lowest first; each one sees every change logged so far (base
//! changes and changes of lower strata):
//!
//! 1. **Overdelete** (DRed). Every derivation that may have used a lost fact
//!    (or, through `not`, may have been blocked by a new fact) is found with
//!    the trigger plans in the [`View::Old`] view, and its head is marked.
//!    Marking closes transitively over the stratum's rules. Marked facts
//!    become invisible but stay stored until the update ends.
//! 2. **Rederive.** Each marked fact of the stratum that is still a base
//!    fact comes back; the others are tried goal-directed with the
//!    rederive plans of the rules that could produce them.
//! 3. **Insert.** New facts (and lost facts under `not`) fire the trigger
//!    plans; semi-naive rounds continue until nothing changes, raising
//!    confidences by max.
//!
//! At the end, facts still marked are removed. What changed (compared with
//! the state before the update) is the [`Delta`]. If a limit is hit, the
//! update is rolled back and the database is as it was before it.

use super::compile::Compiled;
use super::conf::Conf;
use super::db::{Db, Entry, Support};
use super::eval::{Emission, Emissions, View, matches};
use super::limits::{LimitError, Limits};
use super::term::{Pred, Term, TermId, TermStore};
use crate::source::Span;
use rustc_hash::{FxHashMap, FxHashSet};
use serde::Serialize;

mod maintain;

/// Engine settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Adoption threshold: a derived fact `P` whose belief is below it is
    /// not adopted: the outside view ([`Engine::facts`], [`Engine::query`],
    /// [`Delta`]) shows the question `itk(self, P)` instead of `P`. Rules
    /// still see `P` with its low belief; whatever they derive from it has
    /// a belief at most as low, so it is not adopted either (unless another
    /// derivation supports it). Asserted facts and `itk/2` facts are always
    /// adopted. 0 adopts everything.
    pub threshold: f64,
    /// Size limits.
    pub limits: Limits,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            threshold: 0.0,
            limits: Limits::default(),
        }
    }
}

/// Where a base fact came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "origin", rename_all = "snake_case")]
pub enum Origin {
    /// A fact written in a KB or facts file.
    Source {
        /// Its span.
        #[serde(skip)]
        span: Span,
    },
    /// Asserted at run time by update number `seq` (counting from 1), with
    /// a label from the caller (e.g. the utterance).
    Update {
        /// Update number.
        seq: u64,
        /// Caller's label.
        label: String,
    },
}

/// One asserted or retracted base fact.
#[derive(Clone, Debug, PartialEq)]
pub enum Change {
    /// Assert with a confidence (replacing an earlier assert's).
    Assert(TermId, Conf, Origin),
    /// Retract.
    Retract(TermId),
}

/// What an update did: facts that became supported, lost all support, or
/// changed confidence. Sorted by the standard term order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Delta {
    /// Newly supported facts.
    pub added: Vec<(TermId, Conf)>,
    /// Facts that lost all support.
    pub removed: Vec<(TermId, Conf)>,
    /// Facts whose confidence changed: (fact, before, after).
    pub changed: Vec<(TermId, Conf, Conf)>,
}

impl Delta {
    /// Whether nothing changed.
    pub fn is_empty(&self) -> bool {
        self.added.is_empty() && self.removed.is_empty() && self.changed.is_empty()
    }

    /// Text for people and snapshots: `+ fact [c]`, `- fact [c]`,
    /// `~ fact [a] -> [b]`.
    pub fn show(&self, store: &TermStore) -> String {
        let mut s = String::new();
        for (f, c) in &self.added {
            s.push_str(&format!("+ {} {c}\n", store.show(*f)));
        }
        for (f, c) in &self.removed {
            s.push_str(&format!("- {} {c}\n", store.show(*f)));
        }
        for (f, a, b) in &self.changed {
            s.push_str(&format!("~ {} {a} -> {b}\n", store.show(*f)));
        }
        s
    }
}

/// The belief engine over one compiled program.
#[derive(Clone, Debug)]
pub struct Engine {
    store: TermStore,
    compiled: Compiled,
    db: Db,
    base: FxHashMap<TermId, (Conf, Origin)>,
    config: Config,
    seq: u64,
}

/// Per-update bookkeeping.
#[derive(Default)]
struct Tx {
    /// Old entry of every fact touched (`None`: it was not stored).
    journal: FxHashMap<TermId, Option<Entry>>,
    /// Old base entry of every base fact changed.
    base_journal: FxHashMap<TermId, Option<(Conf, Origin)>>,
    /// Marked facts (invisible in the new view).
    gone: FxHashSet<TermId>,
    /// Facts inserted or raised, in order.
    ins_log: Vec<TermId>,
    /// Facts marked, in order.
    del_log: Vec<TermId>,
    /// Derivations per rule in the current round (for limit errors),
    /// by rule index; the last slot counts asserted facts.
    per_rule: Vec<usize>,
    /// Loading into an empty engine: new facts are not journaled (rolling
    /// back means emptying the database).
    loading: bool,
}

impl Engine {
    /// Compiles `program` into an engine with no facts.
    pub fn new(
        mut store: TermStore,
        program: &super::program::Program,
        config: Config,
    ) -> Result<Engine, Vec<crate::diag::Diagnostic>> {
        let compiled = super::compile::compile(&mut store, program)?;
        let db = Db::new(&compiled);
        Ok(Engine {
            store,
            compiled,
            db,
            base: FxHashMap::default(),
            config,
            seq: 0,
        })
    }

    /// The term store (to build and print terms).
    pub fn store(&self) -> &TermStore {
        &self.store
    }

    /// The term store, mutable, to build facts and patterns.
    pub fn store_mut(&mut self) -> &mut TermStore {
        &mut self.store
    }

    /// The compiled program.
    pub fn compiled(&self) -> &Compiled {
        &self.compiled
    }

    /// The settings.
    pub fn config(&self) -> Config {
        self.config
    }

    /// A stable dump of strata, rules, plans and indexes.
    pub fn dump(&self) -> String {
        super::compile::Dump {
            store: &self.store,
            compiled: &self.compiled,
        }
        .to_string()
    }

    /// Number of stored facts.
    pub fn len(&self) -> usize {
        self.db.len()
    }

    /// Whether no facts are stored.
    pub fn is_empty(&self) -> bool {
        self.db.is_empty()
    }

    /// Number of stored facts of predicate `name/arity` (adopted or not).
    pub fn count(&self, name: &str, arity: u32) -> usize {
        self.store
            .find_sym(name)
            .map_or(0, |s| self.db.relation(Pred { name: s, arity }).len())
    }

    /// The confidence of a fact, if it holds.
    pub fn conf(&self, fact: TermId) -> Option<Conf> {
        self.db.get(fact).map(|e| e.conf)
    }

    /// The stored entry of a fact.
    pub fn entry(&self, fact: TermId) -> Option<&Entry> {
        self.db.get(fact)
    }

    /// The best derivation recorded in a stored entry.
    pub fn support_of(&self, entry: &Entry) -> Support<'_> {
        self.db.support(entry)
    }

    /// The base entry of a fact, if it is asserted.
    pub fn base(&self, fact: TermId) -> Option<&(Conf, Origin)> {
        self.base.get(&fact)
    }

    /// Whether a stored fact with confidence `conf` is adopted: it is
    /// asserted (`is_base`), it is an `itk/2` fact, or its belief reaches
    /// the threshold.
    fn adopted_with(&self, f: TermId, conf: Conf, is_base: bool) -> bool {
        is_base
            || conf.lo >= self.config.threshold
            || self.store.pred_of(f) == Some(self.compiled.itk)
    }

    /// Whether a stored fact is adopted (see [`Config::threshold`]).
    pub fn adopted(&self, f: TermId) -> bool {
        self.db
            .get(f)
            .is_some_and(|e| self.adopted_with(f, e.conf, self.base.contains_key(&f)))
    }

    /// The question `itk(self, P)` for a fact `P`, if that term exists.
    pub fn question_of(&self, p: TermId) -> Option<TermId> {
        self.store
            .find_app(self.compiled.itk.name, &[self.compiled.self_term, p])
    }

    /// For `itk(self, P)`, the fact `P`.
    pub fn asked(&self, t: TermId) -> Option<TermId> {
        match self.store.get(t) {
            Term::App(f, args)
                if *f == self.compiled.itk.name
                    && args.len() == 2
                    && args[0] == self.compiled.self_term =>
            {
                Some(args[1])
            }
            _ => None,
        }
    }

    /// Every fact as the outside sees it, in the standard term order:
    /// adopted facts with their confidence, and for each derived fact `P`
    /// below the adoption threshold the question `itk(self, P)` with `P`'s
    /// confidence.
    pub fn facts(&self) -> Vec<(TermId, Conf)> {
        let mut view: FxHashMap<TermId, Conf> = FxHashMap::default();
        for (f, e) in self.db.iter() {
            let t = if self.adopted_with(f, e.conf, self.base.contains_key(&f)) {
                f
            } else {
                match self.question_of(f) {
                    Some(q) => q,
                    None => continue,
                }
            };
            view.entry(t)
                .and_modify(|c| *c = c.or(e.conf))
                .or_insert(e.conf);
        }
        let mut all: Vec<(TermId, Conf)> = view.into_iter().collect();
        all.sort_by(|a, b| self.store.compare(a.0, b.0));
        all
    }

    /// The outside view of one term: its confidence as an adopted fact,
    /// or as the question about a fact below the threshold.
    pub fn belief(&self, t: TermId) -> Option<Conf> {
        let real = self.db.get(t).filter(|_| self.adopted(t)).map(|e| e.conf);
        let view = self
            .asked(t)
            .and_then(|p| self.db.get(p).filter(|_| !self.adopted(p)))
            .map(|e| e.conf);
        match (real, view) {
            (Some(a), Some(b)) => Some(a.or(b)),
            (a, b) => a.or(b),
        }
    }

    /// Facts of the outside view ([`Engine::facts`]) matching a pattern
    /// (with `nvars` variables of its own), sorted.
    pub fn query(&self, pattern: &super::program::Pat, nvars: usize) -> Vec<(TermId, Conf)> {
        let mut bound = FxHashSet::default();
        let pat = super::compile::to_mpat(pattern, &mut bound);
        let mut frame = vec![TermId(u32::MAX); nvars.max(1)];
        let pred = pattern.pred(&self.store);
        let mut out: Vec<(TermId, Conf)> = if pred.is_some() && pred != Some(self.compiled.itk) {
            let mut v: Vec<(TermId, Conf)> = pred
                .map(|p| self.db.relation(p))
                .into_iter()
                .flatten()
                .filter(|&&f| self.adopted(f) && matches(&self.store, &pat, f, &mut frame))
                .filter_map(|&f| self.belief(f).map(|c| (f, c)))
                .collect();
            v.sort_by(|a, b| self.store.compare(a.0, b.0));
            v
        } else {
            self.facts()
                .into_iter()
                .filter(|(f, _)| matches(&self.store, &pat, *f, &mut frame))
                .collect()
        };
        out.dedup_by_key(|x| x.0);
        out
    }

    /// Asserts one base fact and returns what became supported.
    pub fn assert(&mut self, fact: TermId, conf: Conf, label: &str) -> Result<Delta, LimitError> {
        let origin = Origin::Update {
            seq: self.seq + 1,
            label: label.to_string(),
        };
        self.update(vec![Change::Assert(fact, conf, origin)])
    }

    /// Retracts one base fact and returns what lost its support. Retracting
    /// a fact that is not asserted changes nothing.
    pub fn retract(&mut self, fact: TermId) -> Result<Delta, LimitError> {
        self.update(vec![Change::Retract(fact)])
    }

    /// Loads base facts and evaluates every stratum from scratch (full
    /// plans, then semi-naive rounds). Meant for an empty engine; on a
    /// non-empty one it behaves like one batch update.
    pub fn load(&mut self, facts: Vec<(TermId, Conf, Origin)>) -> Result<(), LimitError> {
        if !self.db.is_empty() {
            let changes = facts
                .into_iter()
                .map(|(f, c, o)| Change::Assert(f, c, o))
                .collect();
            return self.update(changes).map(|_| ());
        }
        let mut tx = Tx {
            loading: true,
            ..Tx::default()
        };
        let result = self.load_in(&mut tx, facts);
        if let Err(e) = result {
            self.db = Db::new(&self.compiled);
            self.rollback(tx);
            return Err(e);
        }
        Ok(())
    }

    fn load_in(
        &mut self,
        tx: &mut Tx,
        facts: Vec<(TermId, Conf, Origin)>,
    ) -> Result<(), LimitError> {
        for (f, c, o) in facts {
            self.set_base(tx, f, Some((c, o)));
            self.apply_base(tx, f)?;
        }
        for s in 0..self.compiled.strata.len() {
            let rules = self.compiled.strata[s].clone();
            let mut em = Emissions::default();
            for &r in &rules {
                let rule = &self.compiled.rules[r];
                let mut frame = vec![TermId(u32::MAX); rule.nvars];
                self.run(tx, r, None, &mut frame, &[], View::New, &mut em)?;
            }
            let cursor = tx.ins_log.len();
            self.apply_all(tx, &em)?;
            self.saturate(tx, s, cursor)?;
        }
        self.intern_questions(tx);
        self.finish(tx);
        Ok(())
    }

    /// Applies a batch of changes incrementally and returns the delta.
    pub fn update(&mut self, changes: Vec<Change>) -> Result<Delta, LimitError> {
        self.seq += 1;
        let mut tx = Tx::default();
        match self.update_in(&mut tx, changes) {
            Ok(()) => {
                self.intern_questions(&tx);
                let delta = self.delta(&tx);
                self.finish(&mut tx);
                Ok(delta)
            }
            Err(e) => {
                self.rollback(tx);
                Err(e)
            }
        }
    }

    fn update_in(&mut self, tx: &mut Tx, changes: Vec<Change>) -> Result<(), LimitError> {
        for change in changes {
            match change {
                Change::Assert(f, c, o) => {
                    let lowered = self.base.get(&f).is_some_and(|(old, _)| old.improves(c));
                    self.set_base(tx, f, Some((c, o)));
                    if lowered {
                        self.mark(tx, f);
                    } else {
                        self.apply_base(tx, f)?;
                    }
                }
                Change::Retract(f) => {
                    if self.base.contains_key(&f) {
                        self.set_base(tx, f, None);
                        self.mark(tx, f);
                    }
                }
            }
        }
        for s in 0..self.compiled.strata.len() {
            self.overdelete(tx, s)?;
            self.rederive(tx, s)?;
            let cursor = self.insert_seeds(tx, s)?;
            self.saturate(tx, s, cursor)?;
        }
        // Marked facts of predicates no rule derives (and no stratum
        // covered) are base facts: bring back the ones still asserted.
        let left: Vec<TermId> = tx.gone.iter().copied().collect();
        for f in left {
            if self.base.contains_key(&f) {
                self.apply_base(tx, f)?;
            }
        }
        Ok(())
    }

    fn set_base(&mut self, tx: &mut Tx, f: TermId, value: Option<(Conf, Origin)>) {
        let old = match &value {
            Some(v) => self.base.insert(f, v.clone()),
            None => self.base.remove(&f),
        };
        tx.base_journal.entry(f).or_insert(old);
    }

    fn apply_base(&mut self, tx: &mut Tx, f: TermId) -> Result<(), LimitError> {
        let Some((conf, _)) = self.base.get(&f).cloned() else {
            return Ok(());
        };
        let em = Emissions {
            items: vec![Emission {
                fact: f,
                conf,
                rule: u32::MAX,
                start: 0,
            }],
            premises: Vec::new(),
        };
        self.apply_all(tx, &em)
    }

    /// Marks a fact as lost in this update.
    fn mark(&mut self, tx: &mut Tx, f: TermId) {
        if self.db.get(f).is_none() || tx.gone.contains(&f) {
            return;
        }
        self.journal(tx, f);
        tx.gone.insert(f);
        tx.del_log.push(f);
    }

    fn journal(&self, tx: &mut Tx, f: TermId) {
        tx.journal
            .entry(f)
            .or_insert_with(|| self.db.get(f).copied());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::Program;

    /// A fact and its best derivation's rule and premises (`None`: base).
    type Recorded = (TermId, Option<(u32, Vec<TermId>)>);

    fn supports(e: &Engine) -> Vec<Recorded> {
        let mut all: Vec<_> =
            e.db.iter()
                .map(|(f, entry)| {
                    let s = match e.support_of(entry) {
                        Support::Base => None,
                        Support::Rule { rule, premises } => Some((rule, premises.to_vec())),
                    };
                    (f, s)
                })
                .collect();
        all.sort_by_key(|x| x.0);
        all
    }

    #[test]
    fn compacting_premises_keeps_every_derivation() {
        let mut store = TermStore::new();
        let rules = crate::logic::test_support::transitive_closure(&mut store);
        let mut e = match Engine::new(store, &Program { rules }, Config::default()) {
            Ok(e) => e,
            Err(d) => panic!("{d:?}"),
        };
        let mut edges = Vec::new();
        for i in 0..20 {
            let s = e.store_mut();
            let (a, b) = (s.int(i), s.int(i + 1));
            edges.push(s.app("edge", &[a, b]));
        }
        let origin = || Origin::Update {
            seq: 0,
            label: String::new(),
        };
        let facts = edges.iter().map(|&f| (f, Conf::ONE, origin())).collect();
        assert!(e.load(facts).is_ok());
        assert_eq!(e.count("path", 2), 210);
        // Retracting edges from the middle leaves garbage premises; with no
        // minimum every update ends in a compaction.
        e.db.set_compact_min(1);
        let mut compactions = 0;
        for &f in edges.iter().skip(5).step_by(4) {
            let before = e.db.premises_len();
            assert!(e.retract(f).is_ok());
            let facts = supports(&e);
            for (fact, s) in &facts {
                if let Some((rule, premises)) = s {
                    assert_eq!(premises.len(), e.compiled.rules[*rule as usize].npremises);
                    assert!(premises.iter().all(|p| e.db.get(*p).is_some()), "{fact:?}");
                }
            }
            compactions += usize::from(e.db.premises_len() < before);
        }
        assert!(compactions > 0);
        // Garbage never outweighs the live premises after an update.
        let live: usize = supports(&e)
            .iter()
            .filter_map(|x| x.1.as_ref())
            .map(|x| x.1.len())
            .sum();
        assert!(e.db.premises_len() < 2 * live + 2);
    }
}

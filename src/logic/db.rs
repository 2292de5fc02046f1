//! The fact database: one entry per fact (confidence and best support),
//! relations by predicate, and the hash indexes the compiled plans probe.
//!
//! A relation is a vector of fact ids (with each fact's position kept, so
//! removal is a swap); an index bucket holds one fact inline, a few in a
//! short vector, or many in an insertion-ordered set, so a probe of a flat
//! relation's index (mostly one or a few facts per key) reads one small
//! hash slot, removal is a swap, and scanning walks contiguous memory.
//! Entries are small and fixed-size: the premises of each fact's best
//! derivation live in one shared array.

use super::compile::{Compiled, IndexId, IndexSpec, Path};
use super::conf::Conf;
use super::term::{Pred, Term, TermId, TermStore};
use indexmap::IndexSet;
use rustc_hash::{FxBuildHasher, FxHashMap};
use std::cell::OnceCell;

/// An ordered set of facts.
pub type FactSet = IndexSet<TermId, FxBuildHasher>;

/// An index key: up to three subterm ids, unused slots `u32::MAX`.
pub type Key = [u32; 3];

/// Why a fact holds (its best derivation: the one giving the highest
/// belief), as read from the database.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support<'a> {
    /// Asserted directly.
    Base,
    /// Derived by a rule from premises (in body order).
    Rule {
        /// Index of the rule in the compiled program.
        rule: u32,
        /// The facts matched by its positive and variable literals.
        premises: &'a [TermId],
    },
}

/// What the database knows about one fact: 24 bytes, its premises kept in
/// the database's shared premise array rather than in an allocation of
/// their own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// Its confidence (max over derivations).
    pub conf: Conf,
    /// Rule of its best derivation, [`BASE`] when asserted.
    pub rule: u32,
    /// Start of that derivation's premises in the premise array.
    pub start: u32,
}

/// [`Entry::rule`] of an asserted fact.
pub const BASE: u32 = u32::MAX;

impl Entry {
    /// An asserted fact's entry.
    pub fn base(conf: Conf) -> Entry {
        Entry {
            conf,
            rule: BASE,
            start: 0,
        }
    }
}

/// Most facts a [`Bucket::Few`] holds before it becomes a set.
const FEW: usize = 32;

/// The facts of one index key, in insertion order with swap-removal
/// (every form removes the same way, so the order never depends on the
/// form).
#[derive(Clone, Debug)]
enum Bucket {
    /// One fact, inline in the index's hash slot.
    One(TermId),
    /// Up to [`FEW`] facts; removal finds the fact by a scan.
    Few(Vec<TermId>),
    /// More: removal by hash.
    Many(Box<FactSet>),
}

impl Bucket {
    fn facts(&self) -> Facts<'_> {
        match self {
            Bucket::One(f) => Facts::Slice(std::slice::from_ref(f)),
            Bucket::Few(v) => Facts::Slice(v),
            Bucket::Many(s) => Facts::Set(s),
        }
    }

    /// Adds a fact not in the bucket yet.
    fn push(&mut self, fact: TermId) {
        match self {
            Bucket::One(f) => *self = Bucket::Few(vec![*f, fact]),
            Bucket::Few(v) if v.len() < FEW => v.push(fact),
            Bucket::Few(v) => {
                let mut set: FactSet = v.drain(..).collect();
                set.insert(fact);
                *self = Bucket::Many(Box::new(set));
            }
            Bucket::Many(s) => {
                s.insert(fact);
            }
        }
    }

    /// Removes a fact (the last one takes its place); returns whether the
    /// bucket is empty now.
    fn remove(&mut self, fact: TermId) -> bool {
        match self {
            Bucket::One(f) => *f == fact,
            Bucket::Few(v) => {
                if let Some(i) = v.iter().position(|&f| f == fact) {
                    v.swap_remove(i);
                }
                v.is_empty()
            }
            Bucket::Many(s) => {
                s.swap_remove(&fact);
                s.is_empty()
            }
        }
    }
}

/// One index: buckets by key.
type Index = FxHashMap<Key, Bucket>;

/// Adds a fact to its key's bucket.
fn index_insert(index: &mut Index, key: Key, fact: TermId) {
    match index.entry(key) {
        std::collections::hash_map::Entry::Occupied(mut o) => o.get_mut().push(fact),
        std::collections::hash_map::Entry::Vacant(v) => {
            v.insert(Bucket::One(fact));
        }
    }
}

/// The facts a plan step walks: a whole relation or one index bucket.
#[derive(Clone, Copy)]
pub enum Facts<'a> {
    /// A relation's facts, or a small bucket.
    Slice(&'a [TermId]),
    /// A large index bucket.
    Set(&'a FactSet),
}

impl<'a> Facts<'a> {
    /// The facts in storage order.
    pub fn iter(self) -> FactsIter<'a> {
        match self {
            Facts::Slice(s) => FactsIter::Slice(s.iter()),
            Facts::Set(s) => FactsIter::Set(s.iter()),
        }
    }

    /// Number of facts.
    pub fn len(self) -> usize {
        match self {
            Facts::Slice(s) => s.len(),
            Facts::Set(s) => s.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

/// Iterator over [`Facts`].
pub enum FactsIter<'a> {
    /// Over a relation.
    Slice(std::slice::Iter<'a, TermId>),
    /// Over an index bucket.
    Set(indexmap::set::Iter<'a, TermId>),
}

impl Iterator for FactsIter<'_> {
    type Item = TermId;

    #[inline]
    fn next(&mut self) -> Option<TermId> {
        match self {
            FactsIter::Slice(i) => i.next().copied(),
            FactsIter::Set(i) => i.next().copied(),
        }
    }
}

/// One relation: its facts in a vector (scans walk contiguous ids);
/// [`Db`] keeps each fact's position so removal is a swap.
#[derive(Clone, Debug, Default)]
struct Relation {
    facts: Vec<TermId>,
}

/// All facts with their relations and indexes.
#[derive(Clone, Debug, Default)]
pub struct Db {
    /// Entries by term id (dense: a lookup is an index, not a hash).
    entries: Vec<Option<Entry>>,
    /// Position of each stored fact in its relation, by term id.
    positions: Vec<u32>,
    count: usize,
    relations: FxHashMap<Pred, Relation>,
    /// Premises of every entry's best derivation, `npremises` of its rule
    /// from [`Entry::start`]. Entries replaced or removed leave garbage,
    /// compacted by [`Db::compact`] once it outweighs the live part.
    premises: Vec<TermId>,
    garbage: usize,
    /// Garbage below this is never worth a compaction.
    compact_min: usize,
    npremises: Vec<u32>,
    /// Built on first probe of a non-empty relation: an index no plan has
    /// used yet costs nothing to maintain.
    indexes: Vec<OnceCell<Index>>,
    specs: Vec<IndexSpec>,
    indexes_of: FxHashMap<Pred, Vec<IndexId>>,
}

impl Db {
    /// An empty database with the indexes `compiled` needs.
    pub fn new(compiled: &Compiled) -> Db {
        Db {
            indexes: vec![OnceCell::new(); compiled.indexes.len()],
            specs: compiled.indexes.clone(),
            indexes_of: compiled.indexes_of.clone(),
            npremises: compiled.rules.iter().map(|r| r.npremises as u32).collect(),
            compact_min: 1 << 16,
            ..Db::default()
        }
    }

    /// Number of stored facts.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are no facts.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The entry of a stored fact.
    #[inline]
    pub fn get(&self, fact: TermId) -> Option<&Entry> {
        self.entries.get(fact.0 as usize).and_then(Option::as_ref)
    }

    /// A hint that the entry of `fact` will be read soon (see
    /// [`super::term::prefetch`]).
    #[inline]
    pub fn touch(&self, fact: TermId) {
        if let Some(e) = self.entries.get(fact.0 as usize) {
            super::term::prefetch(e);
        }
    }

    /// The best derivation recorded in an entry.
    pub fn support(&self, entry: &Entry) -> Support<'_> {
        match entry.rule {
            BASE => Support::Base,
            r => {
                let n = self.npremises[r as usize] as usize;
                let start = entry.start as usize;
                Support::Rule {
                    rule: r,
                    premises: &self.premises[start..start + n],
                }
            }
        }
    }

    /// An entry for a derivation by `rule` from `premises`, storing the
    /// premises.
    pub fn derived(&mut self, conf: Conf, rule: u32, premises: &[TermId]) -> Entry {
        let start = self.premises.len() as u32;
        self.premises.extend_from_slice(premises);
        Entry { conf, rule, start }
    }

    /// Replaces the entry of a stored fact.
    pub fn set(&mut self, fact: TermId, entry: Entry) {
        if let Some(Some(slot)) = self.entries.get_mut(fact.0 as usize) {
            let old = std::mem::replace(slot, entry);
            if old.rule != BASE && (old.rule, old.start) != (entry.rule, entry.start) {
                self.garbage += self.npremises[old.rule as usize] as usize;
            }
        }
    }

    /// Every stored fact with its entry (unordered).
    pub fn iter(&self) -> impl Iterator<Item = (TermId, &Entry)> {
        self.entries
            .iter()
            .enumerate()
            .filter_map(|(i, e)| e.as_ref().map(|e| (TermId(i as u32), e)))
    }

    /// The facts of one relation.
    pub fn relation(&self, pred: Pred) -> &[TermId] {
        self.relations.get(&pred).map_or(&[], |r| &r.facts)
    }

    /// The bucket of an index for a key (building the index on first use
    /// with a non-empty relation).
    pub fn bucket(&self, store: &TermStore, index: IndexId, key: &Key) -> Facts<'_> {
        let spec = &self.specs[index];
        if self.indexes[index].get().is_none() && self.relation(spec.pred).is_empty() {
            return Facts::Slice(&[]);
        }
        let built = self.indexes[index].get_or_init(|| {
            let mut map = Index::default();
            for &fact in self.relation(spec.pred) {
                if let Some(k) = key_of(store, fact, &spec.paths) {
                    index_insert(&mut map, k, fact);
                }
            }
            map
        });
        built.get(key).map_or(Facts::Slice(&[]), Bucket::facts)
    }

    /// Stores a new fact (it must not be stored yet) and indexes it.
    pub fn insert(&mut self, store: &TermStore, fact: TermId, entry: Entry) {
        let i = fact.0 as usize;
        if self.entries.len() <= i {
            // Exactly to `i`: the vectors' own doubling reserves ahead, and
            // reserved memory is never touched until it is used (resizing
            // to a power of two wrote up to twice the slots a large
            // fixpoint needs).
            self.entries.resize(i + 1, None);
            self.positions.resize(i + 1, u32::MAX);
        }
        if self.entries[i].replace(entry).is_some() {
            return;
        }
        self.count += 1;
        let Some(pred) = store.pred_of(fact) else {
            return;
        };
        let rel = self.relations.entry(pred).or_default();
        self.positions[i] = rel.facts.len() as u32;
        rel.facts.push(fact);
        if let Some(ids) = self.indexes_of.get(&pred) {
            for &id in ids {
                let Some(index) = self.indexes[id].get_mut() else {
                    continue;
                };
                if let Some(key) = key_of(store, fact, &self.specs[id].paths) {
                    index_insert(index, key, fact);
                }
            }
        }
    }

    /// Removes a stored fact from the entries, its relation and indexes.
    pub fn remove(&mut self, store: &TermStore, fact: TermId) -> Option<Entry> {
        let entry = self.entries.get_mut(fact.0 as usize)?.take()?;
        self.count -= 1;
        if entry.rule != BASE {
            self.garbage += self.npremises[entry.rule as usize] as usize;
        }
        if let Some(pred) = store.pred_of(fact) {
            if let Some(rel) = self.relations.get_mut(&pred) {
                let pos = self.positions[fact.0 as usize] as usize;
                rel.facts.swap_remove(pos);
                if let Some(&moved) = rel.facts.get(pos) {
                    self.positions[moved.0 as usize] = pos as u32;
                }
                self.positions[fact.0 as usize] = u32::MAX;
            }
            if let Some(ids) = self.indexes_of.get(&pred) {
                for &id in ids {
                    let Some(index) = self.indexes[id].get_mut() else {
                        continue;
                    };
                    if let Some(key) = key_of(store, fact, &self.specs[id].paths)
                        && let Some(bucket) = index.get_mut(&key)
                        && bucket.remove(fact)
                    {
                        index.remove(&key);
                    }
                }
            }
        }
        Some(entry)
    }

    /// Sets the least garbage worth compacting (tests force compactions).
    pub fn set_compact_min(&mut self, min: usize) {
        self.compact_min = min;
    }

    /// Length of the premise array, garbage included.
    pub fn premises_len(&self) -> usize {
        self.premises.len()
    }

    /// Drops the premises no entry refers to any more, once they are most
    /// of the premise array. Only between updates: a journal of an update
    /// in progress may refer to old premises.
    pub fn compact(&mut self) {
        if self.garbage < self.compact_min || self.garbage * 2 < self.premises.len() {
            return;
        }
        let mut premises = Vec::with_capacity(self.premises.len() - self.garbage);
        for e in self.entries.iter_mut().flatten() {
            if e.rule != BASE {
                let n = self.npremises[e.rule as usize] as usize;
                let start = e.start as usize;
                e.start = premises.len() as u32;
                premises.extend_from_slice(&self.premises[start..start + n]);
            }
        }
        self.premises = premises;
        self.garbage = 0;
    }
}

/// The subterm of `term` at `path`, if the term has that shape.
pub fn subterm(store: &TermStore, term: TermId, path: &[u8]) -> Option<TermId> {
    let mut t = term;
    for &i in path {
        match store.get(t) {
            Term::App(_, args) => t = *args.get(i as usize)?,
            _ => return None,
        }
    }
    Some(t)
}

/// The key of `fact` in an index over `paths`.
pub fn key_of(store: &TermStore, fact: TermId, paths: &[Path]) -> Option<Key> {
    let mut key = [u32::MAX; 3];
    for (slot, path) in key.iter_mut().zip(paths) {
        *slot = subterm(store, fact, path)?.0;
    }
    Some(key)
}

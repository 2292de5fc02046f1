//! The fact database: one entry per fact (confidence and best support),
//! relations by predicate, and the hash indexes the compiled plans probe.
//!
//! Index buckets are insertion-ordered sets, so removing a fact is O(1)
//! and scanning a bucket walks contiguous memory.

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
/// belief).
#[derive(Clone, Debug, PartialEq)]
pub enum Support {
    /// Asserted directly.
    Base,
    /// Derived by a rule from premises (in body order).
    Rule {
        /// Index of the rule in the compiled program.
        rule: u32,
        /// The facts matched by its positive and variable literals.
        premises: Box<[TermId]>,
    },
}

/// What the database knows about one fact.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Its confidence (max over derivations).
    pub conf: Conf,
    /// Its best derivation.
    pub support: Support,
}

/// All facts with their relations and indexes.
#[derive(Clone, Debug, Default)]
pub struct Db {
    /// Entries by term id (dense: a lookup is an index, not a hash).
    entries: Vec<Option<Entry>>,
    count: usize,
    relations: FxHashMap<Pred, FactSet>,
    /// Built on first probe: an index no plan has used yet costs nothing
    /// to maintain.
    indexes: Vec<OnceCell<FxHashMap<Key, FactSet>>>,
    specs: Vec<IndexSpec>,
    indexes_of: FxHashMap<Pred, Vec<IndexId>>,
    empty: FactSet,
}

impl Db {
    /// An empty database with the indexes `compiled` needs.
    pub fn new(compiled: &Compiled) -> Db {
        Db {
            indexes: vec![OnceCell::new(); compiled.indexes.len()],
            specs: compiled.indexes.clone(),
            indexes_of: compiled.indexes_of.clone(),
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
    pub fn get(&self, fact: TermId) -> Option<&Entry> {
        self.entries.get(fact.0 as usize).and_then(Option::as_ref)
    }

    /// Mutable entry of a stored fact.
    pub fn get_mut(&mut self, fact: TermId) -> Option<&mut Entry> {
        self.entries
            .get_mut(fact.0 as usize)
            .and_then(Option::as_mut)
    }

    /// Every stored fact with its entry (unordered).
    pub fn iter(&self) -> impl Iterator<Item = (TermId, &Entry)> {
        self.entries
            .iter()
            .enumerate()
            .filter_map(|(i, e)| e.as_ref().map(|e| (TermId(i as u32), e)))
    }

    /// The facts of one relation.
    pub fn relation(&self, pred: Pred) -> &FactSet {
        self.relations.get(&pred).unwrap_or(&self.empty)
    }

    /// The bucket of an index for a key (building the index on first use).
    pub fn bucket(&self, store: &TermStore, index: IndexId, key: &Key) -> &FactSet {
        let built = self.indexes[index].get_or_init(|| {
            let spec = &self.specs[index];
            let mut map: FxHashMap<Key, FactSet> = FxHashMap::default();
            for &fact in self.relation(spec.pred) {
                if let Some(k) = key_of(store, fact, &spec.paths) {
                    map.entry(k).or_default().insert(fact);
                }
            }
            map
        });
        built.get(key).unwrap_or(&self.empty)
    }

    /// Stores a new fact (it must not be stored yet) and indexes it.
    pub fn insert(&mut self, store: &TermStore, fact: TermId, entry: Entry) {
        let i = fact.0 as usize;
        if self.entries.len() <= i {
            self.entries.resize((i + 1).next_power_of_two(), None);
        }
        if self.entries[i].replace(entry).is_none() {
            self.count += 1;
        }
        let Some(pred) = store.pred_of(fact) else {
            return;
        };
        self.relations.entry(pred).or_default().insert(fact);
        if let Some(ids) = self.indexes_of.get(&pred) {
            for &id in ids {
                let Some(index) = self.indexes[id].get_mut() else {
                    continue;
                };
                if let Some(key) = key_of(store, fact, &self.specs[id].paths) {
                    index.entry(key).or_default().insert(fact);
                }
            }
        }
    }

    /// Removes a stored fact from the entries, its relation and indexes.
    pub fn remove(&mut self, store: &TermStore, fact: TermId) -> Option<Entry> {
        let entry = self.entries.get_mut(fact.0 as usize)?.take()?;
        self.count -= 1;
        if let Some(pred) = store.pred_of(fact) {
            if let Some(rel) = self.relations.get_mut(&pred) {
                rel.swap_remove(&fact);
            }
            if let Some(ids) = self.indexes_of.get(&pred) {
                for &id in ids {
                    let Some(index) = self.indexes[id].get_mut() else {
                        continue;
                    };
                    if let Some(key) = key_of(store, fact, &self.specs[id].paths)
                        && let Some(bucket) = index.get_mut(&key)
                    {
                        bucket.swap_remove(&fact);
                        if bucket.is_empty() {
                            index.remove(&key);
                        }
                    }
                }
            }
        }
        Some(entry)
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

//! A dense bitset of facts: the propositional part of a search state.

use crate::ground::FactId;

/// Which facts hold, one bit per [`FactId`].
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct FactSet {
    words: Vec<u64>,
}

impl FactSet {
    /// An empty set able to hold `n` facts.
    pub fn new(n: usize) -> FactSet {
        FactSet {
            words: vec![0; n.div_ceil(64)],
        }
    }

    /// A set holding exactly `facts`.
    pub fn from_facts(n: usize, facts: &[FactId]) -> FactSet {
        let mut s = FactSet::new(n);
        for &f in facts {
            s.insert(f);
        }
        s
    }

    /// Whether `f` holds.
    #[inline]
    pub fn contains(&self, f: FactId) -> bool {
        let i = f.0 as usize;
        self.words
            .get(i / 64)
            .is_some_and(|w| w & (1u64 << (i % 64)) != 0)
    }

    /// Makes `f` hold.
    #[inline]
    pub fn insert(&mut self, f: FactId) {
        let i = f.0 as usize;
        if let Some(w) = self.words.get_mut(i / 64) {
            *w |= 1u64 << (i % 64);
        }
    }

    /// Makes `f` not hold.
    #[inline]
    pub fn remove(&mut self, f: FactId) {
        let i = f.0 as usize;
        if let Some(w) = self.words.get_mut(i / 64) {
            *w &= !(1u64 << (i % 64));
        }
    }

    /// The facts that hold, in id order.
    pub fn iter(&self) -> impl Iterator<Item = FactId> + '_ {
        self.words.iter().enumerate().flat_map(|(wi, &w)| {
            let mut bits = w;
            std::iter::from_fn(move || {
                (bits != 0).then(|| {
                    let b = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    FactId((wi * 64 + b) as u32)
                })
            })
        })
    }

    /// The raw words (for hashing states).
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// Bytes used (for the memory limit).
    pub fn bytes(&self) -> usize {
        self.words.len() * 8
    }
}

//! The open lists: the order of entries, novelty, type-based exploration
//! and the alternation between regular, preferred and landmark lists.

use super::{Op, Query};
use crate::planner::state::State;
use rustc_hash::FxHashMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Open-list order, smallest first: four ranks (see [`Order`]) and the
/// insertion counter (FIFO among equals).
pub(super) type Prio = [u64; 5];

/// Lazy open-list entries: order, parent node, operator.
pub(super) type Queue = BinaryHeap<Reverse<(Prio, u32, Op)>>;

/// How one search orders its open lists.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Order {
    /// Novelty before the relaxed-plan length (else no novelty at all).
    pub(super) novelty_first: bool,
}

impl Order {
    /// Concurrent searches order by relaxed-plan length, then the makespan
    /// tie (the plans they find first are the ones worth scheduling).
    /// Sequential searches are the fallback when that failed, mostly on
    /// plateaus: there novel states come first (best-first width search's
    /// order), then length, which leaves plateaus that the length order
    /// alone circles on.
    pub(super) fn of(query: &Query<'_>) -> Order {
        Order {
            novelty_first: !query.concurrent,
        }
    }

    /// The order of an entry with heuristic key `h`, novelty rank `nov`
    /// (0 novel) and makespan tie `tie`.
    pub(super) fn rank(&self, h: u64, nov: u64, tie: u64, counter: u64) -> Prio {
        if self.novelty_first {
            [nov, h, tie, 0, counter]
        } else {
            [h, tie, 0, 0, counter]
        }
    }
}

/// Expansions without a better relaxed-plan length after which a search
/// counts as stalled on a plateau and starts taking every third entry from
/// its type-based queue. Below it the ordered lists alone decide, so the
/// plans of searches that progress steadily do not change; above it a
/// plateau is left through exploration instead of through the heuristic's
/// ties.
pub(super) const STALL_EXPANSIONS: u64 = 2000;

/// Novelty of evaluated states within their heuristic value (the
/// partitioned width-1 novelty of best-first width search): a state is
/// novel when some fact of it was never seen in an evaluated state with an
/// equal or lower heuristic value. On plateaus (sokoban) novel states
/// first spreads the search over new situations instead of permutations
/// of known ones.
pub(super) struct Novelty {
    lowest_h: Vec<u64>,
}

impl Novelty {
    pub(super) fn new(n_facts: usize) -> Novelty {
        Novelty {
            lowest_h: vec![u64::MAX; n_facts],
        }
    }

    /// 0 when `state` (with heuristic key `h`) is novel, else 1; records it.
    pub(super) fn rank(&mut self, state: &State, h: u64) -> u64 {
        let mut novel = false;
        for f in state.facts.iter() {
            if let Some(slot) = self.lowest_h.get_mut(f.0 as usize)
                && h < *slot
            {
                *slot = h;
                novel = true;
            }
        }
        u64::from(!novel)
    }
}

/// Type-based exploration (Xie, Müller and Holte 2014): entries bucketed by
/// their (heuristic, depth) type; a pop takes a random entry of a random
/// bucket, so the search keeps sampling every plateau level instead of
/// only the best one. Seeded, so runs are deterministic.
pub(super) struct TypeQueue<E> {
    buckets: Vec<Vec<E>>,
    index: FxHashMap<(u64, u32), usize>,
    live: Vec<usize>,
    rng: u64,
    len: usize,
}

impl<E> TypeQueue<E> {
    pub(super) fn new() -> TypeQueue<E> {
        TypeQueue {
            buckets: Vec::new(),
            index: FxHashMap::default(),
            live: Vec::new(),
            rng: 0x9E37_79B9_7F4A_7C15,
            len: 0,
        }
    }

    pub(super) fn next_random(&mut self) -> u64 {
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        self.rng
    }

    pub(super) fn push(&mut self, kind: (u64, u32), e: E) {
        let next = self.buckets.len();
        let b = *self.index.entry(kind).or_insert(next);
        if b == next {
            self.buckets.push(Vec::new());
        }
        if self.buckets[b].is_empty() {
            self.live.push(b);
        }
        self.buckets[b].push(e);
        self.len += 1;
    }

    pub(super) fn pop(&mut self) -> Option<E> {
        if self.live.is_empty() {
            return None;
        }
        let li = (self.next_random() % self.live.len() as u64) as usize;
        let b = self.live[li];
        let n = self.buckets[b].len() as u64;
        let i = (self.next_random() % n) as usize;
        let e = self.buckets[b].swap_remove(i);
        if self.buckets[b].is_empty() {
            self.live.swap_remove(li);
        }
        self.len -= 1;
        Some(e)
    }
}

/// The open lists of the lazy search: regular, preferred (helpful
/// actions), and type-based exploration (used only while stalled); with
/// landmarks also a regular and a preferred list ordered by the landmark
/// count.
pub(super) struct LazyOpen {
    regular: Queue,
    preferred: Queue,
    lm_regular: Queue,
    lm_preferred: Queue,
    types: TypeQueue<(u32, Op)>,
    pub(super) counter: u64,
    /// With landmarks: Fast Downward's alternation priorities of regular,
    /// preferred, landmark regular and landmark preferred (the lowest
    /// non-empty list is taken and pays 1; progress lowers the preferred
    /// lists' priorities by 1,000).
    priority: Option<[i64; 4]>,
}

impl LazyOpen {
    pub(super) fn new(landmarks: bool) -> LazyOpen {
        LazyOpen {
            regular: BinaryHeap::new(),
            preferred: BinaryHeap::new(),
            lm_regular: BinaryHeap::new(),
            lm_preferred: BinaryHeap::new(),
            types: TypeQueue::new(),
            counter: 0,
            priority: landmarks.then_some([0; 4]),
        }
    }

    pub(super) fn len(&self) -> usize {
        self.regular.len()
            + self.preferred.len()
            + self.lm_regular.len()
            + self.lm_preferred.len()
            + self.types.len
    }

    /// After progress (a better value of either heuristic): the preferred
    /// lists come first for a while (with landmarks; without, the caller's
    /// boost counter does it).
    pub(super) fn boost_preferred(&mut self) {
        if let Some(p) = &mut self.priority {
            p[1] -= 1000;
            p[3] -= 1000;
        }
    }

    /// While `stalled`, every third turn from the type-based queue; else
    /// with landmarks by the alternation priorities, without as
    /// [`pop_alternating`].
    pub(super) fn pop(&mut self, boost: &mut i64, turn: u64, stalled: bool) -> Option<(u32, Op)> {
        if stalled
            && turn % 3 == 2
            && let Some(e) = self.types.pop()
        {
            return Some(e);
        }
        let Some(priority) = &mut self.priority else {
            return pop_alternating(&mut self.preferred, &mut self.regular, boost, turn)
                .map(|Reverse((_, p, op))| (p, op));
        };
        let queues = [
            &mut self.regular,
            &mut self.preferred,
            &mut self.lm_regular,
            &mut self.lm_preferred,
        ];
        let pick = (0..4)
            .filter(|&i| !queues[i].is_empty())
            .min_by_key(|&i| priority[i])?;
        priority[pick] += 1;
        queues[pick].pop().map(|Reverse((_, p, op))| (p, op))
    }

    pub(super) fn push(
        &mut self,
        order: (Prio, Option<Prio>),
        kind: (u64, u32),
        parent: u32,
        op: Op,
        preferred: bool,
    ) {
        let (ff, lm) = order;
        let entry = Reverse((ff, parent, op));
        if preferred {
            self.preferred.push(entry);
        }
        self.regular.push(entry);
        if let Some(lm) = lm {
            let entry = Reverse((lm, parent, op));
            if preferred {
                self.lm_preferred.push(entry);
            }
            self.lm_regular.push(entry);
        }
        self.types.push(kind, (parent, op));
    }
}

/// Takes the next entry of the two open lists: the preferred list every
/// other turn, on every turn while a boost lasts (each use spends one), and
/// whenever the regular list is empty.
pub(super) fn pop_alternating<T: Ord>(
    preferred: &mut BinaryHeap<T>,
    regular: &mut BinaryHeap<T>,
    boost: &mut i64,
    turn: u64,
) -> Option<T> {
    let use_pref =
        !preferred.is_empty() && (*boost > 0 || turn.is_multiple_of(2) || regular.is_empty());
    if use_pref {
        *boost -= 1;
        preferred.pop()
    } else {
        regular.pop()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::search::unreachable_state;

    fn state_with(facts: &[u32]) -> State {
        let mut s = unreachable_state();
        let ids: Vec<crate::ground::FactId> =
            facts.iter().map(|&f| crate::ground::FactId(f)).collect();
        s.facts = crate::planner::facts::FactSet::from_facts(8, &ids);
        s
    }

    #[test]
    fn a_state_is_novel_only_with_a_fact_unseen_at_its_value_or_lower() {
        let mut n = Novelty::new(8);
        assert_eq!(n.rank(&state_with(&[1, 2]), 5), 0, "first state");
        assert_eq!(n.rank(&state_with(&[1, 2]), 5), 1, "same facts, same h");
        assert_eq!(n.rank(&state_with(&[2]), 7), 1, "seen at a lower h");
        assert_eq!(n.rank(&state_with(&[2, 3]), 7), 0, "fact 3 is new");
        assert_eq!(n.rank(&state_with(&[1]), 4), 0, "fact 1 at a lower h");
    }

    #[test]
    fn the_type_queue_returns_every_entry_once_in_a_seeded_order() {
        let run = || {
            let mut q = TypeQueue::new();
            for i in 0..100u32 {
                q.push((u64::from(i % 7), i % 3), i);
            }
            let mut out = Vec::new();
            while let Some(e) = q.pop() {
                out.push(e);
            }
            assert_eq!(q.len, 0);
            out
        };
        let first = run();
        let mut sorted = first.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..100).collect::<Vec<_>>());
        assert_ne!(first, sorted, "random, not insertion order");
        assert_eq!(first, run(), "deterministic");
    }

    #[test]
    fn the_type_queue_samples_buckets_not_entries() {
        // One bucket of 99 entries and one of 1: the single entry comes out
        // early because a bucket is drawn first, then an entry in it.
        let mut q = TypeQueue::new();
        for i in 0..99u32 {
            q.push((1, 1), i);
        }
        q.push((2, 1), 999);
        let position = (0..100).position(|_| q.pop() == Some(999));
        assert!(position.is_some_and(|p| p < 20), "{position:?}");
    }
}

//! Lookup tables for the reachability joins: an argument index over the
//! reached tuples of each predicate, and per schema variable the objects
//! of its type.
//!
//! Without them a join atom with a bound argument scans every tuple of its
//! predicate (a move from a room scanned every `connected` pair: quadratic
//! in the map), and every candidate object's type was found by walking the
//! type tree. The index lists tuple positions in ascending order, so a join
//! visits the matching tuples in the same order as a full scan would and
//! finds the same bindings in the same order.

use crate::pddl::{ObjectId, Task};
use rustc_hash::FxHashMap;

/// Per predicate and argument position: object → positions (ascending) in
/// the predicate's tuple list of the tuples with that object there.
#[derive(Clone, Debug, Default)]
pub(super) struct ArgIndex {
    by_arg: Vec<Vec<FxHashMap<ObjectId, Vec<u32>>>>,
    /// Per predicate: how many of its tuples are indexed.
    indexed: Vec<usize>,
}

impl ArgIndex {
    /// Indexes the tuples added to `by_pred` since the last call (all of
    /// them when a predicate's list was replaced by a shorter one).
    pub(super) fn sync(&mut self, by_pred: &[Vec<Vec<ObjectId>>]) {
        if self.by_arg.len() != by_pred.len() {
            self.by_arg = vec![Vec::new(); by_pred.len()];
            self.indexed = vec![0; by_pred.len()];
        }
        for (p, tuples) in by_pred.iter().enumerate() {
            if tuples.len() < self.indexed[p] {
                self.by_arg[p].clear();
                self.indexed[p] = 0;
            }
            for (k, tuple) in tuples.iter().enumerate().skip(self.indexed[p]) {
                if self.by_arg[p].len() < tuple.len() {
                    self.by_arg[p].resize_with(tuple.len(), FxHashMap::default);
                }
                for (pos, o) in tuple.iter().enumerate() {
                    self.by_arg[p][pos].entry(*o).or_default().push(k as u32);
                }
            }
            self.indexed[p] = tuples.len();
        }
    }

    /// Positions in `lo..hi` of predicate `p`'s tuples that have `o` at
    /// argument `pos` (ascending).
    pub(super) fn matching(
        &self,
        p: usize,
        pos: usize,
        o: ObjectId,
        lo: usize,
        hi: usize,
    ) -> &[u32] {
        let Some(list) = self
            .by_arg
            .get(p)
            .and_then(|a| a.get(pos))
            .and_then(|m| m.get(&o))
        else {
            return &[];
        };
        let start = list.partition_point(|&k| (k as usize) < lo);
        let end = list.partition_point(|&k| (k as usize) < hi);
        &list[start..end]
    }
}

/// Per schema and variable (parameters and quantified variables): whether
/// each object has the variable's type.
pub(super) fn type_members(task: &Task) -> Vec<Vec<Vec<bool>>> {
    task.actions
        .iter()
        .map(|a| {
            a.vars
                .iter()
                .map(|v| {
                    (0..task.objects.len() as u32)
                        .map(|o| task.object_has_type(ObjectId(o), &v.types))
                        .collect()
                })
                .collect()
        })
        .collect()
}

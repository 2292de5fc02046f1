//! The landmark-count heuristic: which landmarks a path has accepted, and
//! a state's count and landmark-preferred actions (see the module
//! [`super`]).

use super::LandmarkGraph;
use crate::ground::{ActionId, FactId};
use crate::planner::state::State;

/// The landmarks accepted on the path to a search node, one bit each.
pub type Accepted = Box<[u64]>;

fn has(set: &[u64], i: usize) -> bool {
    set[i / 64] & (1 << (i % 64)) != 0
}

fn put(set: &mut [u64], i: usize) {
    set[i / 64] |= 1 << (i % 64);
}

/// The landmark-count heuristic over a [`LandmarkGraph`].
pub struct LandmarkCount<'g> {
    graph: &'g LandmarkGraph,
}

/// One evaluation of the count.
#[derive(Clone, Debug, Default)]
pub struct CountEstimate {
    /// Landmarks not accepted plus accepted ones required again.
    pub value: u64,
    /// Actions that may start in the state and achieve a landmark that is
    /// wanted now (not accepted with every predecessor accepted, or
    /// required again); LAMA's landmark-preferred operators.
    pub preferred: Vec<ActionId>,
}

impl<'g> LandmarkCount<'g> {
    /// A count over `graph`.
    pub fn new(graph: &'g LandmarkGraph) -> LandmarkCount<'g> {
        LandmarkCount { graph }
    }

    /// What "holds" means for a state: its facts, or a fact a running
    /// action's end will add (the search cannot undo a started action, so
    /// a start that achieves a landmark at its end counts at once).
    fn holds_in<'s>(&'s self, s: &'s State) -> impl Fn(FactId) -> bool + 's {
        let adds = &self.graph.adds_of;
        move |f| {
            s.facts.contains(f)
                || s.running
                    .iter()
                    .any(|r| adds[r.action.0 as usize].binary_search(&f).is_ok())
        }
    }

    /// The accepted set of the initial state `s`.
    pub fn initial(&self, s: &State) -> Accepted {
        let n = self.graph.landmarks.len();
        let mut acc = vec![0u64; n.div_ceil(64).max(1)].into_boxed_slice();
        let holds = self.holds_in(s);
        for (i, l) in self.graph.landmarks.iter().enumerate() {
            if l.holds(&holds) {
                put(&mut acc, i);
            }
        }
        acc
    }

    /// The accepted set of a child state `s` of a node with accepted set
    /// `parent`: the parent's, plus the landmarks that hold in `s` and
    /// whose predecessors were all accepted in the parent.
    pub fn progress(&self, parent: &[u64], s: &State) -> Accepted {
        let mut acc: Accepted = parent.into();
        let graph = self.graph;
        let consider = |i: usize, acc: &mut Accepted| {
            if !has(acc, i) && graph.before[i].iter().all(|&p| has(parent, p as usize)) {
                put(acc, i);
            }
        };
        for f in s.facts.iter() {
            for &i in &graph.by_fact[f.0 as usize] {
                consider(i as usize, &mut acc);
            }
        }
        for r in &s.running {
            for f in &graph.adds_of[r.action.0 as usize] {
                for &i in &graph.by_fact[f.0 as usize] {
                    consider(i as usize, &mut acc);
                }
            }
        }
        acc
    }

    /// The count in `s` with accepted set `acc`, and the landmark-preferred
    /// actions among `startable` (the actions that may start in `s`).
    pub fn evaluate(
        &self,
        s: &State,
        acc: &[u64],
        startable: impl Iterator<Item = ActionId>,
    ) -> CountEstimate {
        let holds = self.holds_in(s);
        let graph = self.graph;
        let n = graph.landmarks.len();
        let mut wanted = vec![false; n];
        let mut value = 0u64;
        for (i, l) in graph.landmarks.iter().enumerate() {
            if !has(acc, i) {
                value += 1;
                wanted[i] = graph.before[i].iter().all(|&p| has(acc, p as usize));
            } else if !l.holds(&holds)
                && (l.goal || graph.after[i].iter().any(|&c| !has(acc, c as usize)))
            {
                value += 1;
                wanted[i] = true;
            }
        }
        let preferred = if value == 0 {
            Vec::new()
        } else {
            startable
                .filter(|a| {
                    graph.adds_of[a.0 as usize].iter().any(|f| {
                        graph.by_fact[f.0 as usize]
                            .iter()
                            .any(|&i| wanted[i as usize])
                    })
                })
                .collect()
        };
        CountEstimate { value, preferred }
    }
}

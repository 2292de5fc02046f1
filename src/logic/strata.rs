//! Predicate dependency graphs: cycles through negation and strata.
//!
//! One implementation for both places that need it: the lint
//! `negation-through-recursion` (`E0206`, over the KB's text, for authors)
//! and the rule compiler ([`super::compile`]: `E0206` and the strata the
//! engine evaluates in). A rule adds an edge from each body predicate to
//! each head predicate, marked when the body literal is negated; a
//! strongly connected component holding a marked edge is a cycle through
//! negation, and a predicate's stratum is the most marked edges on any
//! path into it.

use petgraph::algo::tarjan_scc;
use petgraph::graph::{DiGraph, EdgeIndex, NodeIndex};
use petgraph::visit::EdgeRef;
use rustc_hash::FxHashMap;
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::hash::Hash;

/// One dependency: the head depends on the body literal, `negative` when
/// the literal is negated; `info` is what a diagnostic shows (a span, a
/// rule).
#[derive(Clone, Copy, Debug)]
pub struct Dependency<E> {
    /// Whether the body literal is negated.
    pub negative: bool,
    /// The caller's data about the first rule that made this edge.
    pub info: E,
}

/// A dependency graph over predicates `N`.
pub struct Dependencies<N, E> {
    graph: DiGraph<N, Dependency<E>>,
    nodes: FxHashMap<N, NodeIndex>,
    edges: FxHashMap<(NodeIndex, NodeIndex, bool), EdgeIndex>,
}

/// A cycle through negation: `head` depends on `not body`, and `body`
/// depends (through `path`) on `head`.
#[derive(Debug)]
pub struct NegativeCycle<'a, N, E> {
    /// The negated predicate.
    pub body: N,
    /// The predicate concluded from its negation.
    pub head: N,
    /// The negative edge's data.
    pub negated: &'a E,
    /// The edges from `head` back to `body` inside the component, as
    /// (body, head, data), shortest first found.
    pub path: Vec<(N, N, &'a E)>,
}

impl<N: Copy + Eq + Hash, E> Default for Dependencies<N, E> {
    fn default() -> Self {
        Dependencies {
            graph: DiGraph::new(),
            nodes: FxHashMap::default(),
            edges: FxHashMap::default(),
        }
    }
}

impl<N: Copy + Eq + Hash, E> Dependencies<N, E> {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The node of `n`, added on first sight.
    pub fn node(&mut self, n: N) -> NodeIndex {
        *self
            .nodes
            .entry(n)
            .or_insert_with(|| self.graph.add_node(n))
    }

    /// `head` depends on `body`. One edge per (body, head, sign): the first
    /// keeps its `info`; parallel edges would change no component.
    pub fn depend(&mut self, body: N, head: N, negative: bool, info: E) {
        let from = self.node(body);
        let to = self.node(head);
        let graph = &mut self.graph;
        self.edges
            .entry((from, to, negative))
            .or_insert_with(|| graph.add_edge(from, to, Dependency { negative, info }));
    }

    /// The components, in the order of [`tarjan_scc`] (reverse
    /// topological), and each node's component.
    fn components(&self) -> (Vec<Vec<NodeIndex>>, Vec<usize>) {
        let components = tarjan_scc(&self.graph);
        let mut component_of = vec![0; self.graph.node_count()];
        for (c, members) in components.iter().enumerate() {
            for n in members {
                component_of[n.index()] = c;
            }
        }
        (components, component_of)
    }

    /// One cycle per component that holds a negative edge: the edge whose
    /// `key` is least (the first added among equals), with the shortest
    /// path back. Components in reverse topological order.
    pub fn negative_cycles<K: Ord>(&self, key: impl Fn(&E) -> K) -> Vec<NegativeCycle<'_, N, E>> {
        let (components, component_of) = self.components();
        let mut first: Vec<Option<EdgeIndex>> = vec![None; components.len()];
        for e in self.graph.edge_references().filter(|e| e.weight().negative) {
            let c = component_of[e.source().index()];
            if c != component_of[e.target().index()] {
                continue;
            }
            let earlier =
                first[c].is_some_and(|f| key(&self.graph[f].info) <= key(&e.weight().info));
            if !earlier {
                first[c] = Some(e.id());
            }
        }
        let mut cycles = Vec::new();
        for (members, edge) in components.into_iter().zip(first) {
            let Some(edge) = edge else { continue };
            let Some((u, v)) = self.graph.edge_endpoints(edge) else {
                continue;
            };
            let members: BTreeSet<NodeIndex> = members.into_iter().collect();
            let path = self
                .path_within(&members, v, u)
                .into_iter()
                .filter_map(|e| {
                    let (from, to) = self.graph.edge_endpoints(e)?;
                    Some((self.graph[from], self.graph[to], &self.graph[e].info))
                })
                .collect();
            cycles.push(NegativeCycle {
                body: self.graph[u],
                head: self.graph[v],
                negated: &self.graph[edge].info,
                path,
            });
        }
        cycles
    }

    /// The edges of a shortest path `from` ⇝ `to` using only `members`
    /// (breadth first, edges in index order, so the result is
    /// deterministic).
    fn path_within(
        &self,
        members: &BTreeSet<NodeIndex>,
        from: NodeIndex,
        to: NodeIndex,
    ) -> Vec<EdgeIndex> {
        if from == to {
            return Vec::new();
        }
        let mut came_by: BTreeMap<NodeIndex, EdgeIndex> = BTreeMap::new();
        let mut queue = VecDeque::from([from]);
        while let Some(n) = queue.pop_front() {
            let mut edges: Vec<_> = self.graph.edges(n).collect();
            edges.sort_by_key(|e| e.id());
            for e in edges {
                let t = e.target();
                if !members.contains(&t) || t == from || came_by.contains_key(&t) {
                    continue;
                }
                came_by.insert(t, e.id());
                if t == to {
                    let mut path = Vec::new();
                    let mut at = to;
                    while let Some(&e) = came_by.get(&at) {
                        path.push(e);
                        at = self.graph.edge_endpoints(e).map_or(from, |(s, _)| s);
                        if at == from {
                            break;
                        }
                    }
                    path.reverse();
                    return path;
                }
                queue.push_back(t);
            }
        }
        Vec::new()
    }

    /// Each predicate's stratum: the most negative edges on a path into it
    /// between components (edges inside a component count nothing; a
    /// negative one there is a [`Self::negative_cycles`] error).
    pub fn strata(&self) -> FxHashMap<N, usize> {
        let (mut components, component_of) = self.components();
        components.reverse();
        let count = components.len();
        let topological = |c: usize| count - 1 - c;
        let mut level = vec![0usize; count];
        for (i, members) in components.iter().enumerate() {
            for &n in members {
                for e in self.graph.edges_directed(n, petgraph::Direction::Incoming) {
                    let from = topological(component_of[e.source().index()]);
                    if from != i {
                        level[i] = level[i].max(level[from] + usize::from(e.weight().negative));
                    }
                }
            }
        }
        self.nodes
            .iter()
            .map(|(p, n)| (*p, level[topological(component_of[n.index()])]))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_through_negation_is_found_with_its_path() {
        let mut g: Dependencies<&str, u32> = Dependencies::new();
        g.depend("p", "r", true, 1);
        g.depend("r", "q", false, 2);
        g.depend("q", "p", false, 3);
        let cycles = g.negative_cycles(|i| *i);
        assert_eq!(cycles.len(), 1);
        let c = &cycles[0];
        assert_eq!((c.body, c.head, *c.negated), ("p", "r", 1));
        let path: Vec<_> = c.path.iter().map(|(a, b, i)| (*a, *b, **i)).collect();
        assert_eq!(path, [("r", "q", 2), ("q", "p", 3)]);
    }

    #[test]
    fn strata_count_negations_between_components() {
        let mut g: Dependencies<&str, ()> = Dependencies::new();
        g.depend("a", "b", false, ());
        g.depend("b", "a", false, ());
        g.depend("a", "c", true, ());
        g.depend("c", "d", true, ());
        g.depend("b", "d", false, ());
        assert!(g.negative_cycles(|_| 0).is_empty());
        let s = g.strata();
        assert_eq!((s["a"], s["b"], s["c"], s["d"]), (0, 0, 1, 2));
    }
}

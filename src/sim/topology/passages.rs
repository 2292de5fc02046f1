//! Doors, passages between locations and their costs, all-pairs distances.

use super::cells::*;
use super::*;
use crate::diag::Diagnostic;
use crate::sim::map::codes;
use petgraph::graph::{NodeIndex, UnGraph};
use std::collections::{BTreeMap, VecDeque};

pub(super) fn doors(
    map: &MapFile,
    kinds: &[Vec<CellKind>],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Door> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let mut assigned = vec![vec![false; width]; height];
    let mut out = Vec::new();
    for (r, row) in kinds.iter().enumerate() {
        for (c, &kind) in row.iter().enumerate() {
            let CellKind::Door(decl) = kind else { continue };
            if assigned[r][c] {
                continue;
            }
            let cells = flood(&[(r, c)], height, width, |x| kinds[x.0][x.1] == kind);
            let mut touches: Vec<LocId> = cells
                .iter()
                .flat_map(|&x| neighbours4(x, height, width))
                .filter_map(|x| match kinds[x.0][x.1] {
                    CellKind::Location(l) => Some(l),
                    _ => None,
                })
                .collect();
            touches.sort_unstable();
            touches.dedup();
            for &(x, y) in &cells {
                assigned[x][y] = true;
            }
            if touches.len() != 2 {
                let names: Vec<&str> = touches
                    .iter()
                    .map(|&l| map.locations[l].name.text.as_str())
                    .collect();
                let found = if names.is_empty() {
                    "no location".to_string()
                } else {
                    format!("{} location(s): {}", names.len(), names.join(", "))
                };
                diagnostics.push(
                    Diagnostic::error(
                        codes::BAD_DOOR,
                        format!("a door must join exactly two locations, this one touches {found}"),
                    )
                    .with_primary(grid_span(map, cells[0]), "this door")
                    .with_secondary(map.doors[decl].cell.span, "door character declared here")
                    .with_help("put a door in a wall between two locations (a room and the hallway, or two rooms)"),
                );
                continue;
            }
            out.push(Door {
                colour: map.doors[decl].colour.text.clone(),
                colour_unknown: map.doors[decl].colour_unknown,
                cells,
                joins: (touches[0], touches[1]),
            });
        }
    }
    out
}

/// BFS steps from a location's anchor to each of its cells.
pub(super) fn inner_distances(
    location: &Location,
    kinds: &[Vec<CellKind>],
    id: LocId,
) -> BTreeMap<Cell, u32> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let mut dist = BTreeMap::new();
    dist.insert(location.anchor, 0);
    let mut queue = VecDeque::from([location.anchor]);
    while let Some(cell) = queue.pop_front() {
        let d = dist[&cell];
        for n in neighbours4(cell, height, width) {
            if kinds[n.0][n.1] == CellKind::Location(id) && !dist.contains_key(&n) {
                dist.insert(n, d + 1);
                queue.push_back(n);
            }
        }
    }
    dist
}

pub(super) fn passages(
    kinds: &[Vec<CellKind>],
    locations: &[Location],
    doors: &[Door],
) -> Vec<Passage> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let inner: Vec<BTreeMap<Cell, u32>> = locations
        .iter()
        .enumerate()
        .map(|(id, l)| inner_distances(l, kinds, id))
        .collect();
    let mut best: BTreeMap<(LocId, LocId), Passage> = BTreeMap::new();
    let mut offer = |p: Passage| {
        let entry = best.entry(p.joins).or_insert_with(|| p.clone());
        if p.steps < entry.steps {
            *entry = p;
        }
    };
    // Open floor: two locations' cells side by side.
    for (a, loc) in locations.iter().enumerate() {
        for &cell in &loc.cells {
            for n in neighbours4(cell, height, width) {
                if let CellKind::Location(b) = kinds[n.0][n.1]
                    && b > a
                {
                    offer(Passage {
                        joins: (a, b),
                        door: None,
                        steps: inner[a][&cell] + 1 + inner[b][&n],
                    });
                }
            }
        }
    }
    // Doors: anchor → door cells → anchor.
    for (d, door) in doors.iter().enumerate() {
        let (a, b) = door.joins;
        let steps = through_door(door, kinds, &inner[a], a, &inner[b], b, height, width);
        if let Some(steps) = steps {
            offer(Passage {
                joins: (a, b),
                door: Some(d),
                steps,
            });
        }
    }
    best.into_values().collect()
}

#[allow(clippy::too_many_arguments)]
pub(super) fn through_door(
    door: &Door,
    kinds: &[Vec<CellKind>],
    from: &BTreeMap<Cell, u32>,
    a: LocId,
    to: &BTreeMap<Cell, u32>,
    b: LocId,
    height: usize,
    width: usize,
) -> Option<u32> {
    let side = |cell: Cell, dist: &BTreeMap<Cell, u32>, loc: LocId| -> Option<u32> {
        neighbours4(cell, height, width)
            .filter(|n| kinds[n.0][n.1] == CellKind::Location(loc))
            .filter_map(|n| dist.get(&n).map(|d| d + 1))
            .min()
    };
    // Dijkstra-free relaxation: door groups are tiny, so iterate to a fixpoint.
    let mut cost: BTreeMap<Cell, u32> = door
        .cells
        .iter()
        .filter_map(|&c| side(c, from, a).map(|d| (c, d)))
        .collect();
    let mut changed = true;
    while changed {
        changed = false;
        for &c in &door.cells {
            let via = neighbours4(c, height, width)
                .filter_map(|n| cost.get(&n).map(|d| d + 1))
                .min();
            if let Some(v) = via
                && cost.get(&c).is_none_or(|&old| v < old)
            {
                cost.insert(c, v);
                changed = true;
            }
        }
    }
    door.cells
        .iter()
        .filter_map(|&c| Some(cost.get(&c)? + side(c, to, b)?))
        .min()
}

pub(super) fn all_pairs(n: usize, passages: &[Passage], scale: f64) -> Vec<Vec<Option<f64>>> {
    let mut graph: UnGraph<LocId, f64> = UnGraph::with_capacity(n, passages.len());
    let nodes: Vec<NodeIndex> = (0..n).map(|i| graph.add_node(i)).collect();
    for p in passages {
        graph.add_edge(nodes[p.joins.0], nodes[p.joins.1], p.steps as f64 * scale);
    }
    (0..n)
        .map(|a| {
            let reached = petgraph::algo::dijkstra(&graph, nodes[a], None, |e| *e.weight());
            (0..n).map(|b| reached.get(&nodes[b]).copied()).collect()
        })
        .collect()
}

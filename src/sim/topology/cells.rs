//! Cells: the legend, each cell's kind, locations as connected groups of
//! cells and their anchors.

use super::*;
use crate::diag::Diagnostic;
use crate::sim::map::{self, CellChar, LocationDecl, codes};
use crate::source::Span;
use std::collections::{BTreeMap, VecDeque};

/// Which character means what.
pub(super) struct Legend {
    /// Locations whose character was already taken (reported once, as a
    /// duplicate, not again as "not drawn").
    pub(super) rejected: std::collections::BTreeSet<LocId>,
    pub(super) locations: BTreeMap<char, LocId>,
    pub(super) entrances: BTreeMap<char, LocId>,
    pub(super) doors: BTreeMap<char, usize>,
}

impl Legend {
    pub(super) fn new(map: &MapFile, diagnostics: &mut Vec<Diagnostic>) -> Legend {
        let mut seen: BTreeMap<char, Span> = BTreeMap::new();
        let mut claim = |c: CellChar, diagnostics: &mut Vec<Diagnostic>| -> bool {
            if let Some(first) = seen.get(&c.ch) {
                diagnostics.push(
                    Diagnostic::error(
                        codes::DUPLICATE_CELL_CHAR,
                        format!("the cell character '{}' is declared twice", c.ch),
                    )
                    .with_primary(c.span, "declared again here")
                    .with_secondary(*first, "first declared here")
                    .with_help(
                        "give every room, hallway, entrance and door character its own character",
                    ),
                );
                false
            } else {
                seen.insert(c.ch, c.span);
                true
            }
        };
        let mut legend = Legend {
            rejected: std::collections::BTreeSet::new(),
            locations: BTreeMap::new(),
            entrances: BTreeMap::new(),
            doors: BTreeMap::new(),
        };
        for (id, decl) in map.locations.iter().enumerate() {
            if claim(decl.cell, diagnostics) {
                legend.locations.insert(decl.cell.ch, id);
            } else {
                legend.rejected.insert(id);
            }
            if let Some(e) = decl.entrance
                && claim(e, diagnostics)
            {
                legend.entrances.insert(e.ch, id);
            }
        }
        for (id, decl) in map.doors.iter().enumerate() {
            if claim(decl.cell, diagnostics) {
                legend.doors.insert(decl.cell.ch, id);
            }
        }
        legend
    }
}

pub(super) fn padded_rows(map: &MapFile) -> Vec<Vec<char>> {
    let width = map
        .grid
        .iter()
        .map(|r| r.text.chars().count())
        .max()
        .unwrap_or(0);
    map.grid
        .iter()
        .map(|r| {
            let mut row: Vec<char> = r.text.chars().collect();
            row.resize(width, map::OUTSIDE);
            row
        })
        .collect()
}

pub(super) fn classify(
    map: &MapFile,
    rows: &[Vec<char>],
    legend: &Legend,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Vec<CellKind>> {
    let mut undeclared: BTreeMap<char, (Span, usize)> = BTreeMap::new();
    let mut kinds = Vec::with_capacity(rows.len());
    for (r, row) in rows.iter().enumerate() {
        let mut kind_row = Vec::with_capacity(row.len());
        let source_row = &map.grid[r];
        let mut byte_offsets = source_row.text.char_indices().map(|(i, _)| i);
        for &ch in row {
            let offset = byte_offsets.next().unwrap_or(source_row.text.len());
            let kind = if ch == map::WALL || ch == map::OUTSIDE {
                CellKind::Blocked
            } else if let Some(&id) = legend.locations.get(&ch).or(legend.entrances.get(&ch)) {
                CellKind::Location(id)
            } else if let Some(&id) = legend.doors.get(&ch) {
                CellKind::Door(id)
            } else {
                let at = source_row.offset + offset;
                let span = Span::new(map.source, at, at + ch.len_utf8());
                undeclared.entry(ch).or_insert((span, 0)).1 += 1;
                CellKind::Blocked
            };
            kind_row.push(kind);
        }
        kinds.push(kind_row);
    }
    for (ch, (span, count)) in undeclared {
        let mut d = Diagnostic::error(
            codes::UNDECLARED_CELL,
            format!("the grid uses the character {ch:?}, which no declaration gives a meaning"),
        )
        .with_primary(span, "undeclared cell character")
        .with_help(format!(
            "declare it, e.g. `room r1 '{ch}'`, `hallway h1 '{ch}'` or `door '{ch}' green`; `#` is a wall and a space is outside"
        ));
        if count > 1 {
            d = d.with_note(format!("it is used in {count} cells"));
        }
        diagnostics.push(d);
    }
    kinds
}

pub(super) fn neighbours4(cell: Cell, height: usize, width: usize) -> impl Iterator<Item = Cell> {
    let (r, c) = cell;
    [
        (r.wrapping_sub(1), c),
        (r + 1, c),
        (r, c.wrapping_sub(1)),
        (r, c + 1),
    ]
    .into_iter()
    .filter(move |&(r, c)| r < height && c < width)
}

pub(super) fn location(
    map: &MapFile,
    kinds: &[Vec<CellKind>],
    id: LocId,
    decl: &LocationDecl,
    cells: Vec<Cell>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Location> {
    let what = if decl.kind.is_some() {
        "room"
    } else {
        "hallway"
    };
    if cells.is_empty() {
        diagnostics.push(
            Diagnostic::error(
                codes::LOCATION_NOT_DRAWN,
                format!("the {what} `{}` is declared but not drawn", decl.name.text),
            )
            .with_primary(
                decl.cell.span,
                format!("no grid cell uses '{}'", decl.cell.ch),
            )
            .with_help("draw its cells in the grid, or remove the declaration"),
        );
        return None;
    }
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let reached = flood(&cells[..1], height, width, |c| {
        kinds[c.0][c.1] == CellKind::Location(id)
    });
    if reached.len() != cells.len() {
        let stray = cells
            .iter()
            .find(|c| reached.binary_search(c).is_err())
            .copied()
            .unwrap_or(cells[0]);
        diagnostics.push(
            Diagnostic::error(
                codes::LOCATION_SPLIT,
                format!("the {what} `{}` is drawn in separate pieces", decl.name.text),
            )
            .with_primary(grid_span(map, stray), "this cell is cut off from the rest")
            .with_secondary(grid_span(map, cells[0]), "first piece starts here")
            .with_help(format!(
                "a {what} is one connected area; join the pieces or give the other piece its own declaration"
            )),
        );
        return None;
    }
    if let Some(entrance) = decl.entrance {
        let count = cells
            .iter()
            .filter(|c| map_char(map, **c) == Some(entrance.ch))
            .count();
        if count != 1 {
            diagnostics.push(
                Diagnostic::error(
                    codes::BAD_ENTRANCE,
                    format!(
                        "the entrance of `{}` must be drawn exactly once, not {count} times",
                        decl.name.text
                    ),
                )
                .with_primary(entrance.span, "entrance character")
                .with_help("draw the entrance character on one cell of the hallway"),
            );
        }
    }
    let anchor = anchor(&cells);
    Some(Location {
        name: decl.name.text.clone(),
        kind: decl.kind.map_or(LocationKind::Hallway, LocationKind::Room),
        cells,
        anchor,
        span: decl.span,
    })
}

pub(super) fn map_char(map: &MapFile, cell: Cell) -> Option<char> {
    map.grid.get(cell.0)?.text.chars().nth(cell.1)
}

/// The span of a grid cell in the map source.
pub(super) fn grid_span(map: &MapFile, cell: Cell) -> Span {
    let row = &map.grid[cell.0];
    let offset = row
        .text
        .char_indices()
        .nth(cell.1)
        .map_or(row.text.len(), |(i, _)| i);
    let len = row.text[offset..].chars().next().map_or(1, char::len_utf8);
    Span::new(map.source, row.offset + offset, row.offset + offset + len)
}

/// The cells of every location, each list in reading order.
pub(super) fn group_cells(kinds: &[Vec<CellKind>], n: usize) -> Vec<Vec<Cell>> {
    let mut out = vec![Vec::new(); n];
    for (r, row) in kinds.iter().enumerate() {
        for (c, &k) in row.iter().enumerate() {
            if let CellKind::Location(id) = k {
                out[id].push((r, c));
            }
        }
    }
    out
}

/// Cells reachable from `seeds` through cells satisfying `inside`, sorted.
pub(super) fn flood(
    seeds: &[Cell],
    height: usize,
    width: usize,
    inside: impl Fn(Cell) -> bool,
) -> Vec<Cell> {
    let mut seen = std::collections::BTreeSet::new();
    let mut queue: VecDeque<Cell> = seeds.iter().copied().collect();
    seen.extend(seeds.iter().copied());
    while let Some(cell) = queue.pop_front() {
        for n in neighbours4(cell, height, width) {
            if inside(n) && seen.insert(n) {
                queue.push_back(n);
            }
        }
    }
    seen.into_iter().collect()
}

pub(super) fn anchor(cells: &[Cell]) -> Cell {
    let n = cells.len() as f64;
    let (sr, sc) = cells
        .iter()
        .fold((0.0, 0.0), |(a, b), &(r, c)| (a + r as f64, b + c as f64));
    let (cr, cc) = (sr / n, sc / n);
    let mut best = cells[0];
    let mut best_d = f64::INFINITY;
    for &(r, c) in cells {
        let d = (r as f64 - cr).powi(2) + (c as f64 - cc).powi(2);
        if d < best_d - 1e-9 {
            best = (r, c);
            best_d = d;
        }
    }
    best
}

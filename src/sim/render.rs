//! Renderings of the world at one moment: ASCII for terminals and snapshots,
//! SVG for a picture (and an HTML page of SVG frames for a whole run).
//!
//! ASCII marks: `@` the robot (on its location's anchor), a human's capital
//! initial (the first capital in the name: `cmdrZ` → `Z`), `+` an item the
//! robot has sensed, `?` an item still hidden from it, `%` a blocked door.
//! Marks are placed on the location's cells in reading order starting at the
//! anchor; a legend under the grid names every mark.

use super::engine::{ItemPlace, State};
use super::model::MapModel;
use super::topology::{Cell, LocId};
use std::collections::BTreeSet;

/// The mark of a human in renderings.
pub fn human_mark(name: &str) -> char {
    name.chars()
        .find(|c| c.is_uppercase())
        .or_else(|| name.chars().next().map(|c| c.to_ascii_uppercase()))
        .unwrap_or('H')
}

/// One mark to draw in a location.
struct Mark {
    ch: char,
    location: LocId,
    label: String,
}

fn marks(model: &MapModel, state: &State) -> Vec<Mark> {
    let mut out = vec![Mark {
        ch: '@',
        location: state.robot_at,
        label: format!("{} (robot)", model.robot),
    }];
    for (h, (name, _)) in model.humans.iter().enumerate() {
        out.push(Mark {
            ch: human_mark(name),
            location: state.humans[h],
            label: format!("{name} (human)"),
        });
    }
    for (i, item) in model.items.iter().enumerate() {
        let ItemPlace::At(location) = state.items[i] else {
            continue;
        };
        let seen = state.seen_items.contains_key(&i);
        out.push(Mark {
            ch: if seen { '+' } else { '?' },
            location,
            label: format!(
                "{} {} ({})",
                item.name,
                item.type_name,
                if seen { "sensed" } else { "hidden" }
            ),
        });
    }
    out
}

/// The cells of `location` in reading order, rotated to start at its anchor.
fn placement_cells(model: &MapModel, location: LocId) -> Vec<Cell> {
    let loc = &model.topology.locations[location];
    let start = loc.cells.iter().position(|&c| c == loc.anchor).unwrap_or(0);
    loc.cells[start..]
        .iter()
        .chain(&loc.cells[..start])
        .copied()
        .collect()
}

/// Where each mark goes (`None` when the location is full).
fn place_marks(model: &MapModel, marks: &[Mark]) -> Vec<Option<Cell>> {
    let mut used: BTreeSet<Cell> = BTreeSet::new();
    marks
        .iter()
        .map(|m| {
            let cell = placement_cells(model, m.location)
                .into_iter()
                .find(|c| !used.contains(c));
            if let Some(c) = cell {
                used.insert(c);
            }
            cell
        })
        .collect()
}

/// The world at `state.now` as text: a header, the grid and a legend.
pub fn ascii(model: &MapModel, state: &State) -> String {
    let topology = &model.topology;
    let mut grid = topology.rows.clone();
    for &(a, b) in &state.blocked {
        for door in topology.doors.iter().filter(|d| d.joins == (a, b)) {
            for &(r, c) in &door.cells {
                grid[r][c] = '%';
            }
        }
    }
    let marks = marks(model, state);
    let cells = place_marks(model, &marks);
    for (m, cell) in marks.iter().zip(&cells) {
        if let Some((r, c)) = *cell {
            grid[r][c] = m.ch;
        }
    }
    let mut out = format!(
        "t={} {} in {}",
        state.now,
        model.robot,
        model.location_name(state.robot_at)
    );
    if let Some(cmd) = &state.running {
        out.push_str(&format!(", doing {cmd}"));
    }
    if let Some(i) = state.holding {
        out.push_str(&format!(", holding {}", model.items[i].name));
    }
    out.push('\n');
    for row in grid {
        let line: String = row.into_iter().collect();
        out.push_str(line.trim_end());
        out.push('\n');
    }
    for (m, cell) in marks.iter().zip(&cells) {
        let place = model.location_name(m.location);
        let note = if cell.is_none() {
            ", not drawn: no room left"
        } else {
            ""
        };
        out.push_str(&format!("  {} {} in {place}{note}\n", m.ch, m.label));
    }
    out
}

/// The world at `state.now` as an SVG picture (16 px per cell).
pub fn svg(model: &MapModel, state: &State) -> String {
    const CELL: usize = 16;
    let topology = &model.topology;
    let height = topology.rows.len();
    let width = topology.rows.first().map_or(0, Vec::len);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"monospace\" font-size=\"12\">\n",
        width * CELL,
        height * CELL + 20
    );
    out.push_str(&format!(
        "<text x=\"2\" y=\"{}\">t={} {} in {}</text>\n",
        height * CELL + 14,
        state.now,
        model.robot,
        model.location_name(state.robot_at)
    ));
    for (r, row) in topology.rows.iter().enumerate() {
        for (c, &ch) in row.iter().enumerate() {
            let fill = cell_fill(model, state, (r, c), ch);
            if let Some(fill) = fill {
                out.push_str(&format!(
                    "<rect x=\"{}\" y=\"{}\" width=\"{CELL}\" height=\"{CELL}\" fill=\"{fill}\"/>\n",
                    c * CELL,
                    r * CELL
                ));
            }
        }
    }
    let marks = marks(model, state);
    for (m, cell) in marks.iter().zip(place_marks(model, &marks)) {
        let Some((r, c)) = cell else { continue };
        let colour = match m.ch {
            '@' => "#d62728",
            '?' => "#999999",
            '+' => "#2ca02c",
            _ => "#1f77b4",
        };
        out.push_str(&format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"6\" fill=\"{colour}\"><title>{}</title></circle>\n",
            c * CELL + CELL / 2,
            r * CELL + CELL / 2,
            xml_escape(&m.label)
        ));
    }
    out.push_str("</svg>\n");
    out
}

fn cell_fill(model: &MapModel, state: &State, cell: Cell, ch: char) -> Option<String> {
    let topology = &model.topology;
    if ch == super::map::WALL {
        return Some("#333333".into());
    }
    if let Some(door) = topology.doors.iter().find(|d| d.cells.contains(&cell)) {
        if state.blocked.contains(&door.joins) {
            return Some("#000000".into());
        }
        return Some(xml_escape(&door.colour));
    }
    match topology.location_at(cell) {
        Some(l) if topology.locations[l].kind.is_room() => Some("#f4f1e8".into()),
        Some(_) => Some("#dde6ee".into()),
        None => None,
    }
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An HTML page showing one SVG frame per rendered moment of a run.
pub fn html(title: &str, frames: &[String]) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{}</title></head><body>\n",
        xml_escape(title)
    );
    for frame in frames {
        out.push_str("<div>\n");
        out.push_str(frame);
        out.push_str("</div>\n");
    }
    out.push_str("</body></html>\n");
    out
}

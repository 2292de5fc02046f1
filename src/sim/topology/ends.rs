//! The room at the end of each hallway, and the `endroom` check.

use super::cells::*;
use super::passages::*;
use super::*;
use crate::diag::Diagnostic;
use crate::sim::map::codes;

#[allow(clippy::too_many_arguments)]
pub(super) fn hallway_ends(
    map: &MapFile,
    rows: &[Vec<char>],
    kinds: &[Vec<CellKind>],
    locations: &[Location],
    passages: &[Passage],
    doors: &[Door],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<HallwayEnd> {
    let height = kinds.len();
    let width = kinds.first().map_or(0, Vec::len);
    let mut out = Vec::new();
    for (h, hallway) in locations.iter().enumerate() {
        if hallway.kind != LocationKind::Hallway {
            continue;
        }
        let entrance_char = map.locations[h].entrance.map(|e| e.ch);
        let entrance = hallway
            .cells
            .iter()
            .copied()
            .find(|c| Some(rows[c.0][c.1]) == entrance_char)
            .unwrap_or(hallway.cells[0]);
        let along = {
            let start = Location {
                anchor: entrance,
                ..hallway.clone()
            };
            inner_distances(&start, kinds, h)
        };
        let mut best: Option<(LocId, u32)> = None;
        for p in passages {
            let room = match p.joins {
                (x, y) if x == h => y,
                (x, y) if y == h => x,
                _ => continue,
            };
            if !locations[room].kind.is_room() {
                continue;
            }
            let contact: Vec<Cell> = match p.door {
                Some(d) => doors[d].cells.clone(),
                None => locations[room].cells.clone(),
            };
            let Some(steps) = contact
                .iter()
                .flat_map(|&c| neighbours4(c, height, width))
                .filter_map(|n| along.get(&n).copied())
                .min()
            else {
                continue;
            };
            let better = match best {
                None => true,
                Some((r, s)) => {
                    steps > s || (steps == s && locations[room].name < locations[r].name)
                }
            };
            if better {
                best = Some((room, steps));
            }
        }
        end_room_check(map, locations, h, best, diagnostics);
        out.push(HallwayEnd {
            hallway: h,
            entrance,
            room: best,
        });
    }
    out
}

pub(super) fn end_room_check(
    map: &MapFile,
    locations: &[Location],
    hallway: LocId,
    end: Option<(LocId, u32)>,
    diagnostics: &mut Vec<Diagnostic>,
) {
    for (id, loc) in locations.iter().enumerate() {
        let declared_end = loc.kind == LocationKind::Room(RoomKind::EndRoom);
        let opens_here = end.is_some_and(|(r, _)| r == id);
        if declared_end && !opens_here && end.is_some() {
            let actual = end.map_or("", |(r, _)| locations[r].name.as_str());
            diagnostics.push(
                Diagnostic::warning(
                    codes::END_ROOM_MISMATCH,
                    format!(
                        "`{}` is declared `endroom`, but the room at the end of `{}` is `{actual}`",
                        loc.name, locations[hallway].name
                    ),
                )
                .with_primary(map.locations[id].span, "declared endroom")
                .with_help("the end of a hallway is the room whose door is farthest along it from its entrance; move the entrance or the declaration"),
            );
        }
    }
}

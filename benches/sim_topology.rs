//! A generated map of 1,000 rooms (500 on each side of one long hallway):
//! parse, check and compute its topology (passages, hallway end, all-pairs
//! shortest paths). Goal: under 1 s. Run with `cargo bench --bench sim_topology`.

use cindy::sim::load_map;
use cindy::source::SourceId;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Instant;

/// Room `i`'s cell character: CJK ideographs, so 1,000 rooms get distinct
/// one-character names (and spans cross multi-byte characters).
fn room_char(i: usize) -> char {
    char::from_u32(0x4E00 + i as u32).unwrap_or('?')
}

/// A map with `rooms` rooms, half above and half below a hallway; each room
/// is 3x2 cells with a door onto the hallway.
pub fn generated_map(rooms: usize) -> String {
    let per_side = rooms.div_ceil(2);
    let width = per_side * 4 + 1;
    let mut rows: Vec<String> = Vec::new();
    let side = |offset: usize, door_row: bool| -> String {
        let mut row = String::from("#");
        for k in 0..per_side {
            let i = offset + k;
            let cell = if i < rooms { room_char(i) } else { '#' };
            if door_row {
                row.push_str(if i < rooms { "#d##" } else { "####" });
            } else {
                row.extend([cell, cell, cell, '#']);
            }
        }
        row
    };
    rows.push("#".repeat(width));
    rows.push(side(0, false));
    rows.push(side(0, false));
    rows.push(side(0, true));
    rows.push(format!(">{}#", ".".repeat(width - 2)));
    rows.push(side(per_side, true));
    rows.push(side(per_side, false));
    rows.push(side(per_side, false));
    rows.push("#".repeat(width));
    let mut text = format!("map generated\ngrid\n{}\nend\n", rows.join("\n"));
    text.push_str("hallway h1 '.' entrance '>'\ndoor 'd' grey\n");
    for i in 0..rooms {
        text.push_str(&format!("room r{i} '{}'\n", room_char(i)));
    }
    text.push_str("robot cindy in h1\nitem mk1 medkit in r999 color white\n");
    text
}

fn bench(c: &mut Criterion) {
    let text = generated_map(1000);
    let started = Instant::now();
    let (model, diagnostics) = load_map(&text, SourceId(0));
    let once = started.elapsed();
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let model = model.expect("the generated map is valid");
    println!(
        "generated map: {} locations, {} passages, end room {:?}; one load in {:.1} ms",
        model.topology.locations.len(),
        model.topology.passages.len(),
        model
            .topology
            .end_room()
            .map(|r| model.location_name(r).to_string()),
        once.as_secs_f64() * 1000.0
    );
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.bench_function("load_map_1000_rooms", |b| {
        b.iter(|| load_map(black_box(&text), SourceId(0)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

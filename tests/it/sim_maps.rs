//! Every map of domains/usar/maps: topology dump, PDDL export, reference
//! descriptions, renderings and the trace of its scenario plan, snapshotted;
//! and every malformed map of tests/fixtures/maps/err with its diagnostics.

use crate::common::cases::{each_fixture, files, stem};
use cindy::diag;
use cindy::sim::describe::{self, Place};
use cindy::sim::export::{self, Knowledge};
use cindy::sim::{SimConfig, Simulator, load_map, render, run, trace};
use cindy::source::Sources;
use cindy::syntax::plan::parse_plan;
use cindy::world::Time;

fn topology_report(model: &cindy::sim::MapModel) -> String {
    let knowledge = Knowledge::of_map(model);
    let mut out = format!("{}\n", model.topology);
    out.push_str(&export::export(model, &knowledge).to_string());
    out.push_str("\nreferences (robot at its start):\n");
    let mut places = vec![Place::RobotIsIn, Place::EndOfHallway { hallway: None }];
    let mut colours: Vec<&str> = model
        .topology
        .doors
        .iter()
        .map(|d| d.colour.as_str())
        .collect();
    colours.sort();
    colours.dedup();
    places.extend(colours.iter().map(|c| Place::WithDoor {
        colour: c.to_string(),
    }));
    for p in &places {
        let r = describe::resolve(model, model.robot_start, &knowledge, p);
        out.push_str(&format!("  {p} -> {r}\n"));
    }
    for (l, loc) in model.topology.locations.iter().enumerate() {
        let ds: Vec<String> = describe::describe(model, model.robot_start, &knowledge, l)
            .iter()
            .map(ToString::to_string)
            .collect();
        out.push_str(&format!(
            "  {} is {}\n",
            loc.name,
            if ds.is_empty() {
                "-".into()
            } else {
                ds.join("; ")
            }
        ));
    }
    out
}

#[test]
fn scenario_maps_topology_renderings_and_traces() {
    let maps = files("domains/usar/maps", "map");
    assert!(maps.len() >= 8, "S1–S4 and a faulted variant of each");
    for path in maps {
        let name = stem(&path);
        let text = std::fs::read_to_string(&path).unwrap();
        let mut sources = Sources::new();
        let id = sources.add(format!("{name}.map"), text.clone());
        let (model, diagnostics) = load_map(&text, id);
        assert!(
            diagnostics.is_empty(),
            "{name}: {}",
            diag::render(&diagnostics, &sources, false)
        );
        let model = model.unwrap();
        insta::assert_snapshot!(format!("{name}_topology"), topology_report(&model));

        let plan_path = path.with_file_name(format!("{}.plan", name.trim_end_matches("-faulted")));
        // Maps without a reference plan (scenario-only buildings) are
        // checked for their topology only.
        let Ok(plan_text) = std::fs::read_to_string(&plan_path) else {
            continue;
        };
        let (plan, plan_diags) = parse_plan(&plan_text, id);
        assert!(plan_diags.is_empty());
        let mut sim = Simulator::new(model, &crate::common::usar_task(), SimConfig { seed: 3 });
        let report = run::run_plan(&mut sim, &plan, Some(Time::from_seconds(10.0)));
        let mut out = trace::to_text(sim.trace());
        out.push_str(&format!(
            "\n{} steps, {} failed or rejected\n",
            report.steps.len(),
            report.failures
        ));
        insta::assert_snapshot!(format!("{name}_trace"), out);
        insta::assert_snapshot!(format!("{name}_frames"), report.ascii_frames(&sim));
        let json = trace::to_json_lines(sim.trace());
        for line in json.lines() {
            let value: serde_json::Value = serde_json::from_str(line).unwrap();
            assert!(
                value["time"].is_number() && value["event"].is_string(),
                "{line}"
            );
        }
        let svg = render::svg(sim.model(), sim.state());
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }
}

#[test]
fn malformed_maps_get_diagnostics() {
    let maps = files("tests/fixtures/maps/err", "map");
    assert!(maps.len() >= 10);
    // Each map is its own case: failures are collected, the walk goes on.
    let mut failures = Vec::new();
    each_fixture(files("tests/fixtures/maps/err", "map"), |path| {
        let name = stem(path);
        let text = std::fs::read_to_string(path).expect("a readable fixture");
        let mut sources = Sources::new();
        let id = sources.add(format!("{name}.map"), text.clone());
        let (model, diagnostics) = load_map(&text, id);
        if diagnostics.is_empty() {
            failures.push(format!("{name} should be reported"));
        }
        let has_error = diagnostics.iter().any(|d| d.is_error());
        if model.is_none() != has_error {
            failures.push(format!("{name}: a model exactly when there is no error"));
        }
        let rendered = diag::render(&diagnostics, &sources, false);
        insta::assert_snapshot!(format!("err_{name}"), format!("{text}\n---\n{rendered}"));
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

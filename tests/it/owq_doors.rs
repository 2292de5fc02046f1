//! Door colours the robot does not know (`door 'c' COLOUR unknown`,
//! `unknown doorcolor`): cognition learns a colour only by sensing it
//! (`lookatdoors` from a hallway the door opens onto), and "the room with
//! the red door" becomes an open-world goal over the room to find, never a
//! guess from the simulator's truth.

use crate::common::world::{cmd, holds};
use cindy::cli::DiskLoader;
use cindy::goals::{Context, Decision, GoalManager, PlaceView, Placed};
use cindy::nl::sem::Sem;
use cindy::owq::{OpenProblem, problem_from_map};
use cindy::play::{self, Prepared};
use cindy::sim::export::{Knowledge, export, known_map};
use cindy::sim::{MapModel, SimConfig, Simulator, load_map};
use cindy::source::{SourceId, Sources};
use cindy::world::{Observation, Outcome, World};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn prepared() -> Prepared {
    let path = root().join("domains/usar/scenarios/d1-red-door.scenario");
    let mut sources = Sources::new();
    let (p, d) = play::prepare(&path, &DiskLoader, &mut sources);
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    p.expect("d1-red-door loads")
}

/// The D1 depot, its map text changed by `edit`.
fn depot(file: &str, edit: impl Fn(String) -> String) -> MapModel {
    let text = std::fs::read_to_string(root().join("domains/usar/maps").join(file)).expect(file);
    let (model, d) = load_map(&edit(text), SourceId(0));
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    model.expect("the map loads")
}

/// The depot with the red door on the cold store instead of the workshop.
fn red_on_coldstore(text: String) -> String {
    text.replace("door 'z' red", "door 'z' TMP")
        .replace("door 'w' white", "door 'w' red")
        .replace("door 'z' TMP", "door 'z' white")
}

fn red_door() -> Sem {
    Sem::app(
        "described",
        vec![
            Sem::sym("room"),
            Sem::app(
                "has",
                vec![
                    Sem::sym("door"),
                    Sem::app("hascolor", vec![Sem::sym("red")]),
                ],
            ),
        ],
    )
}

fn decide(p: &Prepared, model: &MapModel) -> Vec<String> {
    let knowledge = Knowledge::of_map(model);
    let problem: OpenProblem = problem_from_map("t", &p.domain, &export(model, &knowledge));
    let map = known_map(model, &knowledge);
    let mut manager = GoalManager::new(p.mappings.clone());
    let goal = Sem::app(
        "goal",
        vec![
            Sem::sym("self"),
            Sem::app("have", vec![Sem::sym("cmdrZ"), Sem::sym("medkit")]),
            Sem::sym("normal"),
        ],
    );
    let looks = Sem::app(
        "appearance",
        vec![
            Sem::sym("medkit"),
            Sem::app("hascolor", vec![Sem::sym("white")]),
        ],
    );
    let hint = Sem::app(
        "bel",
        vec![
            Sem::sym("self"),
            Sem::app("at", vec![Sem::sym("medkit"), red_door()]),
        ],
    );
    manager.observe(&[goal, looks, hint], &[]);
    let decisions: Vec<Decision> = manager.decide(&Context {
        map: &map,
        robot: &model.robot,
        problem: &problem,
        now: 0.0,
    });
    decisions.iter().map(ToString::to_string).collect()
}

#[test]
fn the_robot_knows_no_colour_the_map_hides() {
    let model = depot("d1.map", |t| t);
    let knowledge = Knowledge::of_map(&model);
    let facts = export(&model, &knowledge).to_string();
    assert!(!facts.contains("doorcolor"), "{facts}");
    assert!(!facts.contains("- color"), "{facts}");
    let map = known_map(&model, &knowledge);
    let workshop = map.location("workshop").expect("the workshop is known");
    assert!(workshop.door_colours.is_empty(), "{workshop:?}");
    assert_eq!(workshop.unseen_doors, 1);
    // `unknown doorcolor` hides every door's colour the same way.
    let all = depot("d1-no-red.map", |t| t);
    let facts = export(&all, &Knowledge::of_map(&all)).to_string();
    assert!(!facts.contains("doorcolor"), "{facts}");
}

#[test]
fn a_hidden_colour_is_unknown_to_the_robots_map_not_nothing() {
    let p = prepared();
    let model = depot("d1.map", |t| t);
    let knowledge = Knowledge::of_map(&model);
    let map = known_map(&model, &knowledge);
    let types = play::domain_types(&p.domain);
    let view = PlaceView {
        map: &map,
        here: Some("office"),
        words: &p.mappings.places,
        types: &types,
    };
    assert_eq!(view.place(&red_door()), Placed::Unknown);
    // Known colours resolve as before.
    let known = depot("d1-known.map", |t| t);
    let map = known_map(&known, &Knowledge::of_map(&known));
    let view = PlaceView { map: &map, ..view };
    assert_eq!(view.place(&red_door()), Placed::At(vec!["workshop".into()]));
}

#[test]
fn the_goal_manager_cannot_learn_a_door_colour_before_sensing_it() {
    let p = prepared();
    let on_workshop = decide(&p, &depot("d1.map", |t| t));
    let on_coldstore = decide(&p, &depot("d1.map", red_on_coldstore));
    // Which door is really red changes nothing the manager decides…
    assert_eq!(on_workshop, on_coldstore);
    let all = on_workshop.join("\n");
    // …it knows `red` from the words alone, and plans to find the room by
    // looking at doors from a hallway, then to search only the room seen
    // to have the red door: never every room, never the true one.
    assert!(all.contains("object red - color"), "{all}");
    assert!(
        all.contains("owqg exists (?h - hallway) sense ?d - room closure (doorslooked ?d red ?h)"),
        "{all}"
    );
    assert!(all.contains("within (doorcolor ?r red)"), "{all}");
    assert!(
        !all.contains("workshop") && !all.contains("coldstore"),
        "{all}"
    );
    assert!(
        !all.contains("unplaced") && !all.contains("unresolved"),
        "{all}"
    );
}

#[test]
fn with_colours_known_the_room_is_searched_at_once() {
    let p = prepared();
    let all = decide(&p, &depot("d1-known.map", |t| t)).join("\n");
    assert!(all.contains("closure (lookedfor ?mk workshop)"), "{all}");
    assert!(!all.contains("doorslooked"), "{all}");
}

#[test]
fn the_world_shows_a_colour_only_from_where_the_door_is_seen() {
    let model = depot("d1.map", |t| t);
    let domain = crate::common::usar_task();
    let mut world = Simulator::new(model, &domain, SimConfig { seed: 0 });
    assert_eq!(
        world.execute(&cmd("move cindy office west")).outcome,
        Outcome::Succeeded
    );
    // From the west corridor: the office's and the mailroom's doors, no red.
    let west = world.execute(&cmd("lookatdoors cindy room!1 red west"));
    assert_eq!(west.outcome, Outcome::Succeeded);
    let red = holds("doorcolor", &["workshop", "red"]);
    assert!(!west.observations.contains(&red), "{:?}", west.observations);
    assert!(
        west.observations
            .contains(&holds("doorslooked", &["room!1", "red", "west"])),
        "{:?}",
        west.observations
    );
    world.execute(&cmd("move cindy west east"));
    let east = world.execute(&cmd("lookatdoors cindy room!2 red east"));
    assert!(east.observations.contains(&red), "{:?}", east.observations);
    assert!(
        !east
            .observations
            .iter()
            .any(|o| matches!(o, Observation::Holds { atom } if atom.args.first().is_some_and(|a| a == "coldstore"))),
        "only the door of the colour looked for is reported: {:?}",
        east.observations
    );
}

/// The commands the robot ran, in order.
fn actions(t: &cindy::agent::Transcript) -> Vec<String> {
    t.entries
        .iter()
        .filter_map(|e| match &e.kind {
            cindy::agent::EntryKind::Action { command, .. } => Some(command.clone()),
            _ => None,
        })
        .collect()
}

#[test]
fn the_robot_looks_at_doors_nearest_first_then_searches_only_the_room_found() {
    let t = crate::common::scenario::play_checked(&crate::common::scenario::scenario_path(
        "usar",
        "d1-red-door",
    ));
    let acts = actions(&t);
    let looks: Vec<&String> = acts
        .iter()
        .filter(|c| c.starts_with("(lookatdoors"))
        .collect();
    // The west corridor, onto which the robot's office opens, first; the
    // red door is on the east corridor.
    assert_eq!(looks.len(), 2, "{t}");
    assert!(
        looks[0].ends_with(" red west)") && looks[1].ends_with(" red east)"),
        "{t}"
    );
    let searched: Vec<&String> = acts.iter().filter(|c| c.starts_with("(lookfor")).collect();
    assert_eq!(
        searched,
        [&"(lookfor cindy medkit!1 workshop)".to_string()],
        "{t}"
    );
    let first_search = acts.iter().position(|c| c.starts_with("(lookfor"));
    let last_look = acts.iter().rposition(|c| c.starts_with("(lookatdoors"));
    assert!(last_look < first_search, "{t}");
}

#[test]
fn a_mistake_in_the_unknown_colour_syntax_gets_a_diagnostic() {
    let text = std::fs::read_to_string(root().join("domains/usar/maps/d1.map")).expect("d1");
    let rendered = |text: &str| {
        let (_, d) = load_map(text, SourceId(0));
        let all: Vec<String> = d
            .iter()
            .map(|d| format!("{} {} {:?}", d.code, d.message, d.help))
            .collect();
        (all.join("\n"), d)
    };
    let misspelt = text.replace(
        "fact handempty cindy",
        "fact handempty cindy\nunknown doorcolour",
    );
    let (all, _) = rendered(&misspelt);
    assert!(
        all.contains("`doorcolour` is not a location, a human, `endroom` or `doorcolor`"),
        "{all}"
    );
    let bad = text.replace("door 'z' red unknown", "door 'z' red hidden");
    let (all, d) = rendered(&bad);
    assert!(
        all.contains("unexpected `hidden` in the `door` declaration")
            && all.contains("door 'c' COLOUR [unknown]"),
        "{all}"
    );
    // Each points at its own word.
    let hidden = bad.find("hidden").expect("hidden") as u32;
    assert!(
        d.iter().any(|d| d
            .labels
            .iter()
            .any(|l| l.span.start == hidden && l.span.end == hidden + 6)),
        "{d:?}"
    );
}

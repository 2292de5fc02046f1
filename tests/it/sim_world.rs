//! Behaviour of the simulator through the `World` interface, the topology's
//! definitions, the export and the reference API, on small inline maps.

use crate::common::world::{cmd, holds, not_holds};
use cindy::sim::describe::{self, Place};
use cindy::sim::export::known_map;
use cindy::sim::export::{self, Knowledge};
use cindy::sim::map::parse_faults;
use cindy::sim::{MapModel, SimConfig, Simulator, load_map, model, trace};
use cindy::source::SourceId;
use cindy::world::map::{PlaceQuery, Resolution};
use cindy::world::{Atom, Failure, Observation, Outcome, Time, World};
use proptest::prelude::*;

const GRID: &str = "grid
###########
#aaaa#bbbb#
##w####g###
>.........#
###########
end
hallway h1 '.' entrance '>'
room r1 'a'
room r2 'b'
door 'w' white
door 'g' green
robot cindy in r1
fact handempty cindy
";

fn model_of(extra: &str) -> MapModel {
    let text = format!("{GRID}{extra}");
    let (model, diagnostics) = load_map(&text, SourceId(0));
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    model.unwrap()
}

fn sim(extra: &str) -> Simulator {
    Simulator::new(
        model_of(extra),
        &crate::common::usar_task(),
        SimConfig { seed: 0 },
    )
}

#[test]
fn moves_take_the_shortest_path_time_and_reveal_humans() {
    let mut world = sim("human cmdrZ in r2\n");
    let step = world.execute(&cmd("move cindy r1 h1"));
    assert_eq!(step.outcome, Outcome::Succeeded);
    assert_eq!(
        step.end,
        Time::from_seconds(world.model().topology.passage_seconds(1, 0).unwrap())
    );
    let step = world.execute(&cmd("move cindy h1 r2"));
    assert_eq!(step.observations, vec![holds("at", &["cmdrZ", "r2"])]);
}

#[test]
fn sensing_reports_only_what_is_really_there_once_as_new() {
    let mut world =
        sim("item mk1 medkit in r1 color white symbol redcross\nitem ext1 extinguisher in r2\n");
    let step = world.execute(&cmd("lookfor cindy medkit!1 r1"));
    assert_eq!(
        step.observations,
        vec![
            Observation::NewObject {
                name: "mk1".into(),
                type_name: "medkit".into()
            },
            holds("at", &["mk1", "r1"]),
            holds("hascolor", &["mk1", "white"]),
            holds("hassymbol", &["mk1", "redcross"]),
            holds("found", &["mk1", "r1"]),
            holds("lookedfor", &["medkit!1", "r1"]),
        ]
    );
    let again = world.execute(&cmd("lookfor cindy medkit!2 r1"));
    assert!(
        !again
            .observations
            .iter()
            .any(|o| matches!(o, Observation::NewObject { .. }))
    );
}

#[test]
fn a_blocked_door_fails_the_move_and_tells_the_executive() {
    let mut world = sim("fault block h1 r2 from 0\n");
    world.execute(&cmd("move cindy r1 h1"));
    let step = world.execute(&cmd("move cindy h1 r2"));
    assert_eq!(
        step.outcome,
        Outcome::Failed {
            failure: Failure::Blocked {
                from: "h1".into(),
                to: "r2".into()
            }
        }
    );
    assert_eq!(step.start, step.end, "a failure at the start takes no time");
    assert!(
        step.observations
            .contains(&not_holds("connected", &["h1", "r2"]))
    );
    assert_eq!(world.model().location_name(world.state().robot_at), "h1");
}

#[test]
fn a_door_blocked_during_the_move_fails_it_at_the_end() {
    let mut world = sim("fault block r1 h1 from 3\n");
    let step = world.execute(&cmd("move cindy r1 h1"));
    assert!(matches!(
        step.outcome,
        Outcome::Failed {
            failure: Failure::Blocked { .. }
        }
    ));
    assert!(step.end > step.start);
    assert_eq!(world.model().location_name(world.state().robot_at), "r1");
}

#[test]
fn a_human_who_leaves_during_the_handover_is_missed() {
    let extra = "human cmdrZ in r1\nitem mk1 medkit in r1\nduration handover 5\nfault move cmdrZ to h1 at 3\n";
    let mut world = sim(extra);
    assert_eq!(
        world.execute(&cmd("pickup cindy mk1 r1")).outcome,
        Outcome::Succeeded
    );
    let step = world.execute(&cmd("handover cindy mk1 cmdrZ r1"));
    assert!(matches!(
        step.outcome,
        Outcome::Failed {
            failure: Failure::Unmet { holds: false, .. }
        }
    ));
    assert!(
        step.observations
            .contains(&not_holds("at", &["cmdrZ", "r1"]))
    );
    assert_eq!(world.state().holding, Some(0));
}

#[test]
fn waiting_shows_humans_coming_and_going_where_the_robot_is() {
    let mut world = sim(
        "human cmdrX in r1\nhuman cmdrZ in r2\nfault move cmdrX to h1 at 2\nfault move cmdrZ to r1 at 4\n",
    );
    assert_eq!(
        world.wait_until(Time::from_seconds(3.0)),
        vec![not_holds("at", &["cmdrX", "r1"])]
    );
    assert_eq!(
        world.wait_until(Time::from_seconds(5.0)),
        vec![holds("at", &["cmdrZ", "r1"])]
    );
    assert!(
        world.wait_until(Time::from_seconds(1.0)).is_empty(),
        "time never goes back"
    );
    assert_eq!(world.now(), Time::from_seconds(5.0));
}

#[test]
fn malformed_commands_are_rejected_without_time_passing() {
    let mut world = sim("");
    for text in [
        "fly cindy r1 h1",
        "move cindy r1",
        "move robbie r1 h1",
        "move cindy r1 r9",
        "lookfor cindy mk h1",
    ] {
        let step = world.execute(&cmd(text));
        assert!(
            matches!(step.outcome, Outcome::Rejected { .. }),
            "{text}: {}",
            step.outcome
        );
        assert_eq!(step.end, Time(0));
    }
    let step = world.execute(&cmd("move cindy r1 r2"));
    assert_eq!(
        step.outcome,
        Outcome::Failed {
            failure: Failure::Unmet {
                atom: Atom::new("connected", &["r1", "r2"]),
                holds: false
            }
        }
    );
}

#[test]
fn runs_are_deterministic_for_a_seed() {
    let extra = "item mk1 medkit in r2\nfault fail move with 0.5\nfault fail lookfor with 0.5\n";
    let run = |seed| {
        let mut world = Simulator::new(
            model_of(extra),
            &crate::common::usar_task(),
            SimConfig { seed },
        );
        for _ in 0..6 {
            world.execute(&cmd("move cindy r1 h1"));
            world.execute(&cmd("move cindy h1 r1"));
        }
        trace::to_json_lines(world.trace())
    };
    assert_eq!(run(11), run(11));
    assert!((0..8).any(|s| run(s) != run(11)), "seeds change the run");
}

#[test]
fn the_end_of_the_hallway_is_farthest_from_its_entrance() {
    let m = model_of("");
    assert_eq!(
        m.topology.end_room().map(|r| m.location_name(r)),
        Some("r2")
    );
    let flipped = GRID.replace(">.........#", "#.........>");
    let (m, d) = load_map(&flipped, SourceId(0));
    assert!(d.is_empty());
    let m = m.unwrap();
    assert_eq!(
        m.topology.end_room().map(|r| m.location_name(r)),
        Some("r1")
    );
}

#[test]
fn rooms_side_by_side_are_connected_by_open_floor() {
    let text = GRID.replace("#aaaa#bbbb#", "#aaaabbbbb#");
    let (m, d) = load_map(&text, SourceId(0));
    assert!(d.is_empty(), "{d:?}");
    let m = m.unwrap();
    let p = m.topology.passage(1, 2).expect("r1 and r2 touch");
    assert_eq!(p.door, None);
}

#[test]
fn references_resolve_against_the_robots_place_and_knowledge() {
    let m = model_of("");
    let k = Knowledge::of_map(&m);
    let map = known_map(&m, &k);
    let r1 = m.robot_start;
    let green = PlaceQuery::WithDoor {
        colour: "green".into(),
    };
    let in_room = |here: &str| PlaceQuery::RobotIsIn {
        here: Some(here.into()),
    };
    assert_eq!(map.resolve(&green), Resolution::Unique("r2".into()));
    assert_eq!(map.resolve(&in_room("r1")), Resolution::Unique("r1".into()));
    assert_eq!(map.resolve(&in_room("h1")), Resolution::Nothing);
    let pink = PlaceQuery::WithDoor {
        colour: "pink".into(),
    };
    assert_eq!(map.resolve(&pink), Resolution::Nothing);
    let blind = Knowledge {
        unknown: ["endroom".to_string()].into(),
    };
    assert_eq!(
        known_map(&m, &blind).resolve(&PlaceQuery::EndOfHallway),
        Resolution::Unknown
    );
    let two_green = GRID.replace("door 'w' white", "door 'w' green");
    let (m2, _) = load_map(&two_green, SourceId(0));
    let m2 = m2.unwrap();
    assert_eq!(
        known_map(&m2, &k).resolve(&green),
        Resolution::Ambiguous(vec!["r1".into(), "r2".into()])
    );
    assert_eq!(
        describe::describe(&m, r1, &k, 2),
        vec![
            Place::EndOfHallway { hallway: None },
            Place::WithDoor {
                colour: "green".into()
            }
        ]
    );
}

#[test]
fn the_export_hides_items_and_unknown_places() {
    let m = model_of("human cmdrZ in r2\nitem mk1 medkit in r2 color white\nunknown r2 cmdrZ\n");
    let text = export::export(&m, &Knowledge::of_map(&m)).to_string();
    assert!(!text.contains("r2"), "{text}");
    assert!(!text.contains("mk1") && !text.contains("white door"));
    assert!(
        text.contains("cmdrZ - human"),
        "the robot knows Z exists: {text}"
    );
    assert!(text.contains("(= (distance r1 h1) "));
}

#[test]
fn a_faults_file_adds_faults_and_rejects_other_lines() {
    let mut m = model_of("");
    let (faults, d) = parse_faults("; faults\nfault block h1 r2 from 4\n", SourceId(1));
    assert!(d.is_empty());
    let mut d = Vec::new();
    model::add_faults(&mut m, &faults, &mut d);
    assert!(d.is_empty() && m.faults.len() == 1);
    let (_, d) = parse_faults("room r9 'z'\nfault block h1 r9 from 4\n", SourceId(1));
    assert_eq!(d.len(), 1, "{d:?}");
    let mut d = Vec::new();
    let (faults, _) = parse_faults("fault block h1 r9 from 4\n", SourceId(1));
    model::add_faults(&mut m, &faults, &mut d);
    assert_eq!(d[0].code, "E0709");
}

proptest! {
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let (_, diagnostics) = load_map(&text, SourceId(0));
        for d in diagnostics {
            if let Some(span) = d.primary_span() {
                prop_assert!(span.end as usize <= text.len() + 1);
            }
        }
    }

    #[test]
    fn mutated_grids_never_panic(pos in 0usize..200, ch in prop::sample::select(vec!['#', ' ', 'a', 'b', 'w', 'g', '.', '>', 'z', '\n'])) {
        let mut chars: Vec<char> = GRID.chars().collect();
        let i = pos % chars.len();
        chars[i] = ch;
        let text: String = chars.into_iter().collect();
        let (model, diagnostics) = load_map(&text, SourceId(0));
        prop_assert_eq!(model.is_none(), diagnostics.iter().any(|d| d.is_error()));
    }
}

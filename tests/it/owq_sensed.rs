//! A place the robot has sensed is not sensed again for another OWQG with
//! the same closure: what it saw there closes the new instance at once; and
//! `within` keeps an OWQG to the bindings whose known facts hold.

use crate::common::usar_domain;
use cindy::owq::*;
use cindy::world::{Atom, Observation};

fn usar() -> OpenProblem {
    let mut p = OpenProblem::new("t");
    for (t, parent) in usar_domain().expect("the bundled USAR domain loads").types {
        p.add_type(&t, &parent);
    }
    p.add_object("cindy", "robot", Origin::Known);
    p.add_object("h", "hallway", Origin::Known);
    for r in ["r1", "r2", "r3"] {
        p.add_object(r, "room", Origin::Known);
        p.add_fact(Atom::new("connected", &["h", r]));
    }
    p
}

fn search(quantifier: Quantifier, over: &[(&str, &str)], room: &str, colour: &str) -> Owqg {
    Owqg {
        quantifier,
        over: over
            .iter()
            .map(|(v, t)| (v.to_string(), t.to_string()))
            .collect(),
        sense: ("mk".into(), "medkit".into()),
        closure: Template::parse("lookedfor", &["?mk", room]),
        within: Vec::new(),
        facts: vec![Template::parse("hascolor", &["?mk", colour])],
        goals: vec![GoalTemplate {
            template: Template::parse("found", &["?mk", room]),
            reward: Some(100.0),
            deadline: None,
        }],
    }
}

/// What `lookfor` in `room` for `runtime` shows: a white medkit `mk1`
/// there when `with_kit`.
fn looked(runtime: &str, room: &str, with_kit: bool) -> Vec<Observation> {
    let mut obs = Vec::new();
    if with_kit {
        obs.push(Observation::NewObject {
            name: "mk1".into(),
            type_name: "medkit".into(),
        });
        for atom in [
            Atom::new("at", &["mk1", room]),
            Atom::new("hascolor", &["mk1", "white"]),
        ] {
            obs.push(Observation::Holds { atom });
        }
    }
    obs.push(Observation::Holds {
        atom: Atom::new("lookedfor", &[runtime, room]),
    });
    obs
}

fn open_rooms(p: &OpenProblem, id: OwqgId) -> Vec<String> {
    let mut rooms: Vec<String> = p
        .instances
        .values()
        .filter(|i| i.owqg == id && i.state == InstanceState::Open)
        .filter_map(|i| i.binding.get("r").cloned())
        .collect();
    rooms.sort();
    rooms
}

#[test]
fn a_room_searched_for_one_goal_is_not_searched_again_for_another() {
    let mut p = usar();
    p.submit_owqg(search(Quantifier::Exists, &[], "r1", "white"));
    let report = apply_observations(&mut p, &looked("medkit!1", "r1", false));
    assert_eq!(report.closed.len(), 1);
    // "Find all medical kits": r1 is known to hold none.
    let all = p.submit_owqg(search(Quantifier::Forall, &[("r", "room")], "?r", "white"));
    assert_eq!(open_rooms(&p, all), ["r2", "r3"]);
    assert_eq!(p.owqg_progress(all).empty, vec![vec!["r1".to_string()]]);
}

#[test]
fn what_the_robot_saw_in_a_searched_room_is_found_at_once() {
    let mut p = usar();
    p.submit_owqg(search(Quantifier::Exists, &[], "r1", "white"));
    apply_observations(&mut p, &looked("medkit!1", "r1", true));
    let all = p.submit_owqg(search(Quantifier::Forall, &[("r", "room")], "?r", "white"));
    assert_eq!(p.owqg_progress(all).found, ["mk1"]);
    assert!(
        p.goals
            .values()
            .any(|g| g.formula.as_atom() == Some(Atom::new("found", &["mk1", "r1"])))
    );
    // A search for a kit of another colour finds none there, and does not
    // look again either.
    let red = p.submit_owqg(search(Quantifier::Forall, &[("r", "room")], "?r", "red"));
    assert!(p.owqg_progress(red).found.is_empty());
    assert_eq!(open_rooms(&p, red), ["r2", "r3"]);
}

#[test]
fn a_place_never_sensed_stays_open() {
    let mut p = usar();
    let all = p.submit_owqg(search(Quantifier::Forall, &[("r", "room")], "?r", "white"));
    assert_eq!(open_rooms(&p, all), ["r1", "r2", "r3"]);
}

#[test]
fn within_keeps_a_search_to_the_places_a_known_fact_relates() {
    let mut p = usar();
    p.add_fact(Atom::new("endof", &["r2", "h"]));
    let mut o = search(Quantifier::Exists, &[("r", "room")], "?r", "white");
    o.within = vec![Template::parse("endof", &["?r", "h"])];
    let id = p.submit_owqg(o);
    assert_eq!(open_rooms(&p, id), ["r2"]);
    // A room learned later to satisfy it gets its instance.
    p.add_fact(Atom::new("endof", &["r4", "h"]));
    p.add_object("r4", "room", Origin::Sensed);
    assert_eq!(open_rooms(&p, id), ["r2", "r4"]);
}

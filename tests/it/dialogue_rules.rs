//! The questions come from the rules, not from special cases: the helping
//! principle's delivery goal, below the KB's adoption threshold, is the
//! question; take away the fact that makes the commander outrank the robot
//! and the deference rule cannot fire, so neither can the helping
//! principle, and the robot acknowledges without asking. Place
//! descriptions resolve against a map that knows the place.
use cindy::nl::discourse::{KnownPlace, KnownPlaces, NoMap, PlaceConstraint};
use cindy::nl::sem::Sem;

const S1_FIRST: &str =
    "H: Cindy, Commander Z really needs a medical kit. There should be one in the room you are in.";

#[test]
fn the_question_comes_from_the_deference_rule() {
    let files = crate::nl_support::shipped_files();
    let (kb, beliefs) = crate::nl_support::build(&files);
    let with_rank = crate::nl_support::run_transcript(&kb, beliefs, &NoMap, S1_FIRST);
    assert!(
        with_rank.contains("question: itk(self, goal(self, deliver(self, cmdrZ, medkit), high))"),
        "{with_rank}"
    );
    assert!(
        with_rank.contains("Should I get one for him?"),
        "{with_rank}"
    );

    let files = crate::nl_support::without_facts(&files, "crewman");
    let (kb, beliefs) = crate::nl_support::build(&files);
    let without_rank = crate::nl_support::run_transcript(&kb, beliefs, &NoMap, S1_FIRST);
    assert!(!without_rank.contains("question:"), "{without_rank}");
    assert!(
        without_rank.contains("R: Okay. Understood. The commander really needs a medkit.\n"),
        "{without_rank}"
    );
}

#[test]
fn a_break_is_not_delivered() {
    let files = crate::nl_support::shipped_files();
    let (kb, beliefs) = crate::nl_support::build(&files);
    let trace = crate::nl_support::run_transcript(
        &kb,
        beliefs,
        &NoMap,
        "H: Commander Z really needs a break.\nH: Yes.\nH: Get him one.",
    );
    // Nothing was asked, so "Yes." adopts nothing (and says so); the
    // instruction gives the goal, and still no delivery follows.
    assert!(trace.contains("I have not asked anything"), "{trace}");
    assert!(
        trace.contains("+ goal(self, have(cmdrZ, break), normal)"),
        "{trace}"
    );
    assert!(!trace.contains("deliver("), "{trace}");
}

fn map() -> KnownPlaces {
    let place = |id: &str, kind: &str, facts: Vec<PlaceConstraint>| KnownPlace {
        id: id.into(),
        kind: kind.into(),
        facts,
    };
    KnownPlaces {
        places: vec![
            place(
                "room1",
                "room",
                vec![PlaceConstraint::Contains(Sem::sym("self"))],
            ),
            place(
                "room2",
                "room",
                vec![PlaceConstraint::Has {
                    part: Sem::sym("door"),
                    properties: vec![Sem::app("hascolor", vec![Sem::sym("green")])],
                }],
            ),
            place("hall1", "hallway", vec![]),
        ],
    }
}

#[test]
fn places_resolve_against_the_map() {
    let files = crate::nl_support::shipped_files();
    let (kb, beliefs) = crate::nl_support::build(&files);
    let places = map();
    let text = "H: Commander Z really needs a medical kit. There should be one in the room you are in.\n\
                H: Yes. He is in the room with the green door.\n\
                H: There is a medical kit in the room at the end of the hallway.";
    let trace = crate::nl_support::run_transcript(&kb, beliefs, &places, text);
    assert!(
        trace.contains("utterance: stmt(cmdrX, self, at(medkit, room1), {should})"),
        "{trace}"
    );
    assert!(
        trace.contains("utterance: stmt(cmdrX, self, at(cmdrZ, room2), {})"),
        "{trace}"
    );
    // The map knows the hallway but not what is at its end.
    assert!(
        trace.contains("at(medkit, described(room, end_of(hall1)))"),
        "{trace}"
    );
}

/// A room the map names but no word entry mentions ("the depot") is that
/// room, and a room: the hint makes the need a fetch the robot offers.
#[test]
fn a_room_named_by_the_map_alone_is_a_place() {
    let files = crate::nl_support::shipped_files();
    let place = |id: &str| KnownPlace {
        id: id.into(),
        kind: "room".into(),
        facts: vec![],
    };
    let places = KnownPlaces {
        places: vec![place("depot"), place("vault"), place("annex")],
    };
    for (hint, room) in [
        ("There should be one in the depot.", "depot"),
        ("One might be in the vault.", "vault"),
        ("I think there is one in the annex.", "annex"),
    ] {
        let (kb, beliefs) = crate::nl_support::build(&files);
        let text = format!("H: Commander Z needs a medical kit. {hint}");
        let trace = crate::nl_support::run_transcript(&kb, beliefs, &places, &text);
        assert!(
            trace.contains(&format!("at(medkit, {room})")),
            "{hint}\n{trace}"
        );
        assert!(
            !trace.contains(&format!("guessed({room}, noun)")),
            "{hint}\n{trace}"
        );
        assert!(
            trace.contains("Should I get one for him?"),
            "{hint}\n{trace}"
        );
    }
}

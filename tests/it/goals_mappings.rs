//! The goal manager plans by the KB's goal mappings and sees the building
//! only as the robot knows it.

use cindy::cli::DiskLoader;
use cindy::goals::{Context, Decision, GoalManager};
use cindy::nl::sem::Sem;
use cindy::owq::{OpenProblem, problem_from_map};
use cindy::play::{self, Prepared};
use cindy::sim::export::{Knowledge, export, known_map};
use cindy::sim::{MapModel, load_map};
use cindy::source::{SourceId, Sources};
use std::path::PathBuf;

fn prepared() -> Prepared {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains/usar/scenarios/s1.scenario");
    let mut sources = Sources::new();
    let (p, d) = play::prepare(&path, &DiskLoader, &mut sources);
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    p.expect("s1 loads")
}

/// The S1 building with the medkit hidden in `room`.
fn building(room: &str) -> MapModel {
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains/usar/maps/s1.map"),
    )
    .expect("s1.map");
    let text = text.replace(
        "item mk1 medkit in room1",
        &format!("item mk1 medkit in {room}"),
    );
    let (model, d) = load_map(&text, SourceId(0));
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    model.expect("the map loads")
}

fn decide(p: &Prepared, model: &MapModel, beliefs: &[&str]) -> Vec<Decision> {
    let knowledge = Knowledge::of_map(model);
    let problem: OpenProblem = problem_from_map("t", &p.domain, &export(model, &knowledge));
    let map = known_map(model, &knowledge);
    let mut manager = GoalManager::new(p.mappings.clone());
    let added: Vec<Sem> = beliefs.iter().map(|b| parse(b)).collect();
    manager.observe(&added, &[]);
    manager.decide(&Context {
        map: &map,
        robot: &model.robot,
        problem: &problem,
        now: 0.0,
    })
}

/// A belief term from KB syntax.
fn parse(text: &str) -> Sem {
    let (file, d) = cindy::syntax::kb::parse(
        &format!("{text}."),
        SourceId(0),
        &cindy::syntax::kb::ParseOptions::default(),
    );
    assert!(d.is_empty(), "{text}: {d:?}");
    match &file.items[0] {
        cindy::syntax::kb::ast::Item::Fact(f) => {
            let args: Vec<Sem> = f
                .atom
                .args
                .iter()
                .map(|t| Sem::from_ast(t).expect("a term"))
                .collect();
            Sem::app(&f.atom.predicate.name, args)
        }
        other => panic!("{text}: not a fact: {other:?}"),
    }
}

fn texts(d: &[Decision]) -> Vec<String> {
    d.iter().map(ToString::to_string).collect()
}

#[test]
fn the_goal_manager_cannot_learn_where_a_hidden_item_is() {
    let p = prepared();
    let beliefs = [
        "goal(self, have(cmdrZ, medkit), high)",
        "appearance(medkit, hascolor(white))",
    ];
    let in_room1 = decide(&p, &building("room1"), &beliefs);
    let in_room3 = decide(&p, &building("room3"), &beliefs);
    // Where the medkit really is changes nothing the manager decides…
    assert_eq!(texts(&in_room1), texts(&in_room3));
    // …and with no hint it searches every room, not the medkit's room.
    let submit = texts(&in_room1)
        .into_iter()
        .find(|t| t.starts_with("submit"))
        .expect("a submission");
    assert!(submit.contains("owqg exists (?r - room)"), "{submit}");
    assert!(submit.contains("closure (lookedfor ?mk ?r)"), "{submit}");
    // The robot's map has no items at all.
    let knowledge = Knowledge::of_map(&building("room3"));
    let map = format!("{:?}", known_map(&building("room3"), &knowledge));
    assert!(!map.contains("mk1") && !map.contains("medkit"), "{map}");
}

#[test]
fn a_map_name_resolves_and_an_unknown_place_is_said() {
    let p = prepared();
    let named = decide(
        &p,
        &building("room3"),
        &[
            "goal(self, have(cmdrZ, medkit), high)",
            "appearance(medkit, hascolor(white))",
            "bel(self, at(medkit, described(room3)))",
        ],
    );
    let submit = texts(&named).join("\n");
    assert!(submit.contains("closure (lookedfor ?mk room3)"), "{submit}");
    let unknown = decide(
        &p,
        &building("room3"),
        &[
            "goal(self, have(cmdrZ, medkit), high)",
            "appearance(medkit, hascolor(white))",
            "bel(self, at(medkit, described(room, has(door, hascolor(purple)))))",
        ],
    );
    let all = texts(&unknown);
    assert!(
        all.iter().any(|t| t.starts_with("say unplaced(medkit")),
        "{all:?}"
    );
    assert!(
        all.iter().any(|t| t.contains("owqg exists (?r - room)")),
        "{all:?}"
    );
}

#[test]
fn a_type_the_domain_lacks_becomes_a_runtime_subtype() {
    let p = prepared();
    let d = texts(&decide(
        &p,
        &building("room1"),
        &[
            "goal(self, have(cmdrZ, radio), normal)",
            "transportable(radio)",
            "appearance(radio, hascolor(black))",
        ],
    ));
    let declare = d.iter().position(|t| t == "type radio - item");
    let submit = d.iter().position(|t| t.contains("sense ?mk - radio"));
    assert!(
        declare.is_some() && submit.is_some() && declare < submit,
        "{d:?}"
    );
}

#[test]
fn without_new_types_a_new_type_is_refused_in_words() {
    let mut p = prepared();
    p.mappings.new_types = None;
    let d = texts(&decide(
        &p,
        &building("room1"),
        &[
            "goal(self, have(cmdrZ, radio), normal)",
            "transportable(radio)",
            "appearance(radio, hascolor(black))",
        ],
    ));
    assert!(
        d.iter()
            .any(|t| t
                .contains("refused(goal(self, have(cmdrZ, radio), normal), cannot_sense(radio))")),
        "{d:?}"
    );
    assert!(!d.iter().any(|t| t.starts_with("submit")), "{d:?}");
}

#[test]
fn a_goal_no_mapping_covers_is_not_taken_on() {
    let p = prepared();
    let d = decide(
        &p,
        &building("room1"),
        &["goal(self, dance(cmdrZ), normal)"],
    );
    assert!(d.is_empty(), "{:?}", texts(&d));
}

#[test]
fn mappings_are_checked_against_the_domain() {
    let text = "section goals {\n    map(have(H, X), { if(object(X, itm)), achieve(hass(H, X)) }).\n    report(lookfr(_, X, _), always, found(type(X))).\n    map(found(X), { exists(Mk, X), achive(found(Mk, X)) }).\n}\n";
    let (file, d) = cindy::syntax::kb::parse(
        text,
        SourceId(0),
        &cindy::syntax::kb::ParseOptions::default(),
    );
    assert!(d.is_empty(), "{d:?}");
    let sections: Vec<_> = file
        .items
        .iter()
        .filter_map(|i| match i {
            cindy::syntax::kb::ast::Item::Section(s) => Some(s),
            _ => None,
        })
        .collect();
    let (mappings, malformed) = cindy::goals::GoalMappings::load(&sections);
    let malformed: Vec<_> = malformed
        .iter()
        .map(|d| (d.code, d.message.clone()))
        .collect();
    assert_eq!(
        malformed,
        [("E0840", "unknown mapping clause `achive/1`".to_string())]
    );
    let domain_text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains/usar/domain.pddl"),
    )
    .expect("the domain");
    let (task, _) = cindy::pddl::load_domain(&domain_text, SourceId(1));
    let vocabulary = cindy::lint::DomainVocabulary::of_task(&task.expect("the domain loads"));
    let found: Vec<(&str, String, Option<String>)> =
        cindy::lint::check_mappings(&mappings, &vocabulary)
            .iter()
            .map(|d| (d.code, d.message.clone(), d.help.clone()))
            .collect();
    assert_eq!(
        found,
        [
            (
                "E0212",
                "the domain has no predicate `hass`".to_string(),
                Some("did you mean `has`?".to_string())
            ),
            (
                "E0212",
                "the domain has no type `itm`".to_string(),
                Some("did you mean `item`?".to_string())
            ),
            (
                "E0212",
                "the domain has no action `lookfr` with 3 parameter(s)".to_string(),
                Some("did you mean `lookfor`?".to_string())
            ),
        ]
    );
    // Every span points into the text.
    for d in cindy::lint::check_mappings(&mappings, &vocabulary) {
        assert!(
            d.labels.iter().all(|l| l.span.end as usize <= text.len()),
            "{d:?}"
        );
    }
}

/// The whole loop, not only the goal manager: with the hint pointing at the
/// robot's own room and the medkit hidden elsewhere, everything the robot
/// says and does is the same whether the medkit is in room3 or in room4,
/// because it never senses either. A goal manager (or agent) that could see
/// the simulator's items would plan differently.
#[test]
fn the_robot_acts_the_same_wherever_an_unsensed_item_is() {
    let run_with_item_in = |room: &str| {
        let mut p = prepared();
        p.model = building(room);
        let t = play::run(p, &cindy::agent::RunConfig::default()).0;
        let text = t.to_string();
        // The outcome names the true holdings; the run before it is what
        // the robot did.
        text.split("outcome after").next().unwrap_or("").to_string()
    };
    let a = run_with_item_in("room3");
    let b = run_with_item_in("room4");
    assert!(a.contains("(lookfor cindy medkit!1 room1)"), "{a}");
    assert!(!a.contains("mk1"), "the robot never saw the medkit: {a}");
    assert_eq!(a, b);
}

#[test]
fn go_to_a_place_resolves_it_in_the_robots_map() {
    let p = prepared();
    let d = texts(&decide(
        &p,
        &building("room1"),
        &["goal(self, at(self, described(room, has(door, hascolor(green)))), normal)"],
    ));
    assert!(
        d.iter().any(|t| t.ends_with("goal (at cindy room2) [100]")),
        "{d:?}"
    );
    let nowhere = texts(&decide(
        &p,
        &building("room1"),
        &["goal(self, at(self, cellar), normal)"],
    ));
    assert!(
        nowhere.iter().any(|t| t.contains("unknown_place(cellar)")),
        "{nowhere:?}"
    );
    assert!(
        !nowhere.iter().any(|t| t.starts_with("submit")),
        "{nowhere:?}"
    );
}

/// A noun's type reaches the planner only if the domain has it or the
/// mappings make it a runtime type: `cindy check --domain` says which
/// nouns would not, where, and the closest domain type.
#[test]
fn a_noun_whose_type_the_domain_lacks_is_a_warning_without_new_types() {
    let dir = std::env::temp_dir().join(format!("cindy-noun-type-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let kb = dir.join("robot.kb");
    let text = "section lexicon {\n    word(radio, noun, radio).\n    word(\"medical kit\", noun, medkt).\n    word(medkit, noun, medkit).\n}\n";
    std::fs::write(&kb, text).expect("the KB is written");
    let domain = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/usar/domain.pddl");
    let kb_path = kb.to_string_lossy().into_owned();
    let (_, out, err) = crate::common::cindy(&["check", &kb_path, "--domain", domain]);
    let all = format!("{out}{err}");
    assert_eq!(all.matches("W0214").count(), 2, "{all}");
    assert!(all.contains("robot.kb:2:"), "{all}");
    assert!(
        all.contains("did you mean the domain's type `medkit`?"),
        "{all}"
    );
    // With `new_types`, a new noun is a runtime subtype: no warning.
    std::fs::write(
        &kb,
        format!("{text}section goals {{\n    new_types(item).\n}}\n"),
    )
    .expect("the KB is written");
    let (_, out, err) = crate::common::cindy(&["check", &kb_path, "--domain", domain]);
    assert!(!format!("{out}{err}").contains("W0214"), "{out}{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A building of no scenario (tests/fixtures/maps/vault.map) where the
/// robot does not know which room ends the hallway; `end` names the room
/// the map puts there, and the medkit is in it.
fn vault_building(end: &str) -> MapModel {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/maps/vault.map");
    let text = std::fs::read_to_string(path).expect("vault.map");
    // The garage and the vault trade places: the other one ends the hallway.
    let text = match end {
        "vault" => text,
        _ => text
            .replace("room garage 'g'", "room garage 'v' endroom")
            .replace("room vault 'v' endroom", "room vault 'g'")
            .replace("medkit in vault", "medkit in garage"),
    };
    let (model, d) = load_map(&text, SourceId(0));
    assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
    model.expect("the map loads")
}

/// The S2 dialogue's beliefs: "the room at the end of the hallway" is a
/// description the robot's map cannot resolve. The goal manager's search
/// is an OWQG over a runtime end room (paper, section 5), the same
/// whichever room really ends the hallway: it names no room.
#[test]
fn an_unknown_end_room_is_a_runtime_object_whatever_room_it_is() {
    let p = prepared();
    let beliefs = [
        "goal(self, have(cmdrZ, medkit), high)",
        "appearance(medkit, hascolor(white))",
        "bel(self, at(medkit, described(room, end_of(hallway))))",
    ];
    let vault = texts(&decide(&p, &vault_building("vault"), &beliefs));
    let garage = texts(&decide(&p, &vault_building("garage"), &beliefs));
    assert_eq!(vault, garage);
    let submit = vault
        .iter()
        .find(|t| t.starts_with("submit"))
        .expect("a submission");
    assert!(
        submit.contains("owqg exists () sense ?e - endroom closure (walked ?e hall)"),
        "{submit}"
    );
    assert!(
        submit.contains("then owqg exists (?r - endroom)"),
        "{submit}"
    );
    assert!(
        !submit.contains("vault") && !submit.contains("garage"),
        "{submit}"
    );
    assert!(
        !vault.iter().any(|t| t.starts_with("say unresolved")),
        "{vault:?}"
    );
}

/// The whole loop in that building: the first plan walks the hallway to
/// its end, the world says which room that is, and the first room searched
/// is that one (the vault, or the garage when it ends the hallway), where
/// the medkit is; no other room is searched.
#[test]
fn the_robot_walks_the_hallway_then_searches_the_room_at_its_end() {
    let s2 = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("domains/usar/scenarios/s2.scenario");
    for end in ["vault", "garage"] {
        let mut sources = Sources::new();
        let (p, d) = play::prepare(&s2, &DiskLoader, &mut sources);
        assert!(!d.iter().any(|d| d.is_error()), "{d:?}");
        let mut p = p.expect("s2 loads");
        p.model = vault_building(end);
        let t = play::run(p, &cindy::agent::RunConfig::default()).0;
        let text = t.to_string();
        let walk = text.find("(walkalong cindy endroom!1 hall)");
        let first_look = text.find("(lookfor cindy medkit!");
        assert!(walk.is_some() && walk < first_look, "{text}");
        let looks: Vec<&str> = text
            .lines()
            .filter(|l| l.contains("[act] (lookfor"))
            .collect();
        assert_eq!(looks.len(), 1, "{text}");
        assert!(looks[0].contains(&format!(" {end})")), "{text}");
        assert!(
            t.outcome.holdings.iter().any(|h| h == "cmdrZ has mk1"),
            "{text}"
        );
    }
}

//! Honest replies, checked by expectations written from what a teammate
//! would expect to hear (not from the program's output): a redirect says
//! "Okay." once; an instruction heard while a question is open is
//! acknowledged; only the person asked answers a question; a hedge keeps
//! the hint; a pronoun about a named person teaches how to speak of them;
//! a container named as a place is a place; a request put as a question
//! or politely is an instruction; thanks are answered and change nothing;
//! a pronoun that refers to nothing mentioned is said not understood.
//! Each behaviour in at least three wordings, in both shipped domains
//! where it applies.

use cindy::dialogue::{Dialogue, TurnReport};
use cindy::nl::discourse::NoMap;
use cindy::nl::sem::Sem;
use cindy::source::Sources;

/// One human turn: who says it, what, and what the reply must (and must
/// not) contain; `trace` is a piece the turn's full trace must contain.
struct Turn {
    speaker: &'static str,
    text: &'static str,
    says: &'static [&'static str],
    not_says: &'static [&'static str],
    trace: &'static [&'static str],
}

const fn h(text: &'static str) -> Turn {
    by("cmdrX", text)
}

const fn by(speaker: &'static str, text: &'static str) -> Turn {
    Turn {
        speaker,
        text,
        says: &[],
        not_says: &[],
        trace: &[],
    }
}

impl Turn {
    const fn says(mut self, says: &'static [&'static str]) -> Turn {
        self.says = says;
        self
    }
    const fn not_says(mut self, not_says: &'static [&'static str]) -> Turn {
        self.not_says = not_says;
        self
    }
    const fn trace(mut self, trace: &'static [&'static str]) -> Turn {
        self.trace = trace;
        self
    }
}

/// Plays the turns on a fresh dialogue over the KB in `dir`; returns every
/// failed expectation.
fn play(dir: &str, turns: &[Turn]) -> Vec<String> {
    let files = crate::nl_support::kb_files(dir);
    let (kb, beliefs) = crate::nl_support::build(&files);
    let mut dialogue = Dialogue::new(&kb, &NoMap, beliefs);
    let mut sources = Sources::new();
    let mut failures = Vec::new();
    for turn in turns {
        let id = sources.add("<turn>", turn.text.to_string());
        let report: TurnReport = dialogue.hear(&Sem::sym(turn.speaker), turn.text, id);
        let reply = report.replies.join(" ");
        let trace = report.to_string();
        let okays = reply.matches("Okay").count();
        let mut fail =
            |what: String| failures.push(format!("{dir}: \"{}\": {what}\n  R: {reply}", turn.text));
        for s in turn.says {
            if !reply.contains(s) {
                fail(format!("expected \"{s}\""));
            }
        }
        for s in turn.not_says {
            if reply.contains(s) {
                fail(format!("did not expect \"{s}\""));
            }
        }
        for t in turn.trace {
            if !trace.contains(t) {
                fail(format!("expected `{t}` in the trace"));
            }
        }
        if okays > 1 {
            fail(format!("\"Okay\" said {okays} times"));
        }
    }
    failures
}

fn check(cases: &[(&str, &[Turn])]) {
    let failures: Vec<String> = cases
        .iter()
        .flat_map(|(dir, turns)| play(dir, turns))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

const USAR: &str = "kb";
const HOUSEHOLD: &str = "domains/household/kb";

#[test]
fn a_redirect_says_okay_once_and_what_it_gives_up() {
    check(&[
        (
            USAR,
            &[
                h("Captain W needs a blanket. There should be one in the kitchen."),
                h("Yes."),
                h("Bring it to Commander Y instead.").says(&[
                    "I will get one for him",
                    "I will not get a blanket for the captain",
                ]),
            ],
        ),
        (
            USAR,
            &[
                h("Lieutenant Q really needs a radio. There might be one in the kitchen."),
                h("Yeah."),
                h("Take it to Doctor P instead.")
                    .says(&["I will not get a radio for the lieutenant"]),
            ],
        ),
        (
            USAR,
            &[
                h("Commander Y needs a flashlight. There is one in the kitchen."),
                h("Sure."),
                h("Get it for Lieutenant Q instead.")
                    .says(&["I will not get a flashlight for the commander"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                by("ann", "Ben needs a cup."),
                by("ann", "Yes."),
                by("ann", "Bring it to Carl instead.").says(&["I will not get a cup for"]),
            ],
        ),
    ]);
}

#[test]
fn an_instruction_while_a_question_is_open_is_acknowledged() {
    let open = "Commander Z needs a medkit. There should be one in the kitchen.";
    check(&[
        (
            USAR,
            &[
                h(open).says(&["Should I get one for him?"]),
                h("Find all medical kits.").says(&["I will look for every medkit."]),
            ],
        ),
        (
            USAR,
            &[
                h(open),
                h("Look for all medkits.").says(&["I will look for every medkit."]),
            ],
        ),
        (
            USAR,
            &[
                h(open),
                h("Search for a medkit.").says(&["I will look for a medkit."]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                h("Ann needs a cup.").says(&["Should I get one for her?"]),
                by("ann", "Find all plates.").says(&["I will look for every plate."]),
            ],
        ),
    ]);
}

#[test]
fn only_the_person_asked_answers_a_question() {
    check(&[
        (
            HOUSEHOLD,
            &[
                by("ben", "Ann needs a cup.").says(&["Should I get one for her?"]),
                by("eve", "Yes.")
                    .says(&["I asked Ben"])
                    .not_says(&["I will get"]),
                by("ben", "Yes.").says(&["I will get one for her"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                by("ann", "Ben needs a towel."),
                by("carl", "Sure.")
                    .says(&["I asked Ann"])
                    .not_says(&["I will get"]),
                by("ann", "Sure.").says(&["I will get one for him"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                by("dana", "Carl needs a plate."),
                by("eve", "No.").says(&["I asked Dana"]),
                by("dana", "Yeah.").says(&["I will get one for him"]),
            ],
        ),
    ]);
}

#[test]
fn a_hedge_keeps_the_hint() {
    let need = "Commander Z needs a medkit.";
    check(&[
        (
            USAR,
            &[
                h(need),
                h("I think there should be one in the kitchen.")
                    .says(&["should I get it for him?"])
                    .not_says(&["did not understand"])
                    .trace(&["should(at(medkit, described(kitchen)))"]),
            ],
        ),
        (
            USAR,
            &[
                h(need),
                h("Maybe there is one in the room with the green door.")
                    .says(&["should I get it for him?"])
                    .not_says(&["did not understand"])
                    .trace(&["should(at(medkit, described(room, has(door, hascolor(green)))))"]),
            ],
        ),
        (
            USAR,
            &[
                h(need),
                h("I guess there might be one in the kitchen.")
                    .not_says(&["did not understand"])
                    .trace(&["should(at(medkit, described(kitchen)))"]),
            ],
        ),
        (
            USAR,
            &[
                h(need),
                h("I believe he is in the kitchen.")
                    .not_says(&["did not understand"])
                    .trace(&["bel(self, at(cmdrZ, described(kitchen))) [0.8]"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                h("Ann needs a cup."),
                h("I think there should be one in the kitchen.")
                    .not_says(&["did not understand"])
                    .trace(&["should(at(cup, described(kitchen)))"]),
            ],
        ),
    ]);
}

#[test]
fn a_pronoun_about_a_named_person_teaches_their_pronouns() {
    check(&[
        (
            USAR,
            &[
                h("Commander Z needs a medkit."),
                h("She is in the kitchen.").trace(&["gender(cmdrZ, female)"]),
                h("There should be one in the room with the green door.")
                    .says(&["should I get it for her?"]),
            ],
        ),
        (
            USAR,
            &[
                h("Alice needs a blanket."),
                h("He went to the kitchen."),
                h("Where is Alice?").says(&["He is in the kitchen."]),
            ],
        ),
        (
            USAR,
            &[
                h("Doctor P needs a radio."),
                h("She is in the room with the blue door."),
                h("Where is she?").says(&["She is in the room with the blue door."]),
                h("What is she doing?").not_says(&["they", "They"]),
            ],
        ),
    ]);
}

#[test]
fn a_container_named_as_the_place_is_a_place_and_the_offer_is_made_once() {
    let need = "Ann needs a cup.";
    check(&[
        (
            HOUSEHOLD,
            &[
                h(need).says(&["Should I get one for her?"]),
                h("There should be one in the cupboard.")
                    .not_says(&["Should I", "should I"])
                    .trace(&[
                        "should(at(cup, described(container)))",
                        "transportable(cup)",
                    ]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                h(need),
                h("There might be one in the drawer.")
                    .not_says(&["Should I", "should I"])
                    .trace(&["should(at(cup, described(container)))"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                h(need),
                h("I think there is one in the cabinet.")
                    .not_says(&["Should I", "should I"])
                    .trace(&["should(at(cup, described(container)))"]),
                h("Yes.").says(&["I will get one for her"]),
            ],
        ),
    ]);
}

#[test]
fn a_request_put_as_a_question_or_politely_is_an_instruction() {
    check(&[
        (
            USAR,
            &[
                h("Could you bring a medical kit to Commander Z?")
                    .says(&["I will get one for him"])
                    .not_says(&["did not understand"]),
                h("Would you get a medkit for Commander Y, please?")
                    .says(&["I will get one for him"]),
                h("Please fetch a medkit for Commander W.").says(&["I will get one for him"]),
                h("Give Commander V a medkit.").says(&["I will get one for him"]),
                h("Can you find a medkit?").says(&["I will look for a medkit"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                by("ann", "Could you bring a cup to Ben?").says(&["I will get one for"]),
                by("ann", "Would you give me a towel, please?").says(&["I will get one for you"]),
                by("ann", "Can you find a plate?").says(&["I will look for a plate"]),
            ],
        ),
    ]);
}

#[test]
fn a_need_said_politely_is_a_need() {
    check(&[
        (
            USAR,
            &[h("Commander Z would like a medical kit.")
                .says(&["needs a medkit"])
                .not_says(&["did not understand"])],
        ),
        (
            USAR,
            &[
                h("Commander Z would like a medkit. There should be one in the kitchen.")
                    .says(&["Should I get one for him?"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[
                by("ann", "Ben would like a cup.").says(&["needs a cup"]),
                by("ann", "I would like a towel.").says(&["need a towel"]),
            ],
        ),
    ]);
}

#[test]
fn thanks_get_a_reply_and_leave_an_open_question_open() {
    check(&[
        (
            USAR,
            &[h("Thanks.")
                .says(&["You are welcome."])
                .not_says(&["Okay", "changes nothing"])],
        ),
        (
            USAR,
            &[
                h("Commander Z needs a medkit. There should be one in the kitchen."),
                h("Thank you.").says(&["You are welcome."]),
                h("Yes.").says(&["I will get one for him"]),
            ],
        ),
        (
            HOUSEHOLD,
            &[by("ann", "Thank you.")
                .says(&["You are welcome."])
                .not_says(&["did not understand"])],
        ),
    ]);
}

#[test]
fn a_pronoun_that_refers_to_nothing_is_said_not_understood() {
    check(&[
        (
            USAR,
            &[
                h("Would you get one for Commander Y, please?")
                    .says(&["did not understand \"one\""])
                    .not_says(&["Okay", "pro("]),
                h("Get it for Commander Y.")
                    .says(&["did not understand \"it\""])
                    .not_says(&["Okay", "pro("]),
            ],
        ),
        (
            HOUSEHOLD,
            &[by("ann", "Bring one to Ben.")
                .says(&["did not understand \"one\""])
                .not_says(&["Okay", "pro("])],
        ),
    ]);
}

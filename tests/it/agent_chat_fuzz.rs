//! A chat-session driver under random input: sequences of lines (utterances
//! from a small vocabulary, random bytes, `:wait` with extreme numbers,
//! `:as`, empty lines, `:run`) driven through the session API on S1's world,
//! as `cindy chat` drives it. No case may panic or hang: simulated time is
//! bounded by `Time::MAX`, `:run` by a number of ticks, and a watchdog ends
//! the process, naming the case, if one case takes longer than
//! `CINDY_CHAT_CASE_SECONDS` (default 60) of wall-clock time.
//!
//! `CINDY_CHAT_CASES` sets the number of cases (default 12, a few seconds);
//! docs/robustness.md describes a long run.

use cindy::agent::RunConfig;
use cindy::cli::DiskLoader;
use cindy::goals::PlaceView;
use cindy::play::{self, Prepared};
use cindy::source::Sources;
use cindy::world::Time;
use proptest::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

const WORDS: &[&str] = &[
    "Cindy,",
    "Commander",
    "Z",
    "really",
    "needs",
    "a",
    "medical",
    "kit.",
    "There",
    "should",
    "be",
    "one",
    "in",
    "the",
    "room",
    "you",
    "are",
    "Yes.",
    "No.",
    "He",
    "is",
    "with",
    "green",
    "door.",
    "It",
    "white",
    "box",
    "red",
    "cross",
    "on",
    "it.",
    "Forget",
    "medkit.",
    "Where",
    "?",
    "room1",
    "room2",
    "hall",
    "I",
    "moved",
    "to",
    "You",
    "have",
    "five",
    "minutes.",
    "not",
    "and",
    "or",
    "é",
    "→",
    ",",
    ".",
    "!",
    "'s",
    "42",
    "-1e308",
];

/// One line a person types.
#[derive(Clone, Debug)]
enum Line {
    Say(String),
    As(String, String),
    Wait(f64),
    Empty,
    Run,
}

fn utterance() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::collection::vec(proptest::sample::select(WORDS), 1..14)
            .prop_map(|w| w.join(" ")),
        1 => proptest::collection::vec(any::<u8>(), 0..40)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        1 => "\\PC{0,30}",
    ]
}

fn seconds() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0004),
        Just(25.0019999),
        Just(1e300),
        Just(f64::INFINITY),
        Just(f64::NAN),
        Just(-3.0),
        Just(999_999_999.999_6),
        Just(1e9),
        0.0..100.0f64,
        any::<f64>(),
    ]
}

fn line() -> impl Strategy<Value = Line> {
    prop_oneof![
        5 => utterance().prop_map(Line::Say),
        1 => (proptest::sample::select(&["cmdrZ", "cmdrX", "é", ""][..]), utterance())
            .prop_map(|(w, t)| Line::As(w.to_string(), t)),
        3 => seconds().prop_map(Line::Wait),
        2 => Just(Line::Empty),
        1 => Just(Line::Run),
    ]
}

/// S1 loaded once per test thread (the belief engine is not `Sync`).
fn prepared() -> &'static Prepared {
    thread_local! {
        static PREPARED: &'static Prepared = Box::leak(Box::new(load_s1()));
    }
    PREPARED.with(|p| *p)
}

fn load_s1() -> Prepared {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/usar/scenarios/s1.scenario");
    let mut sources = Sources::new();
    let (prepared, diagnostics) = play::prepare(&path, &DiskLoader, &mut sources);
    prepared.unwrap_or_else(|| panic!("S1 loads: {diagnostics:?}"))
}

const TICK: Time = Time(10_000);
const MAX_RUN_TICKS: usize = 200;

/// Drives one conversation as `cindy chat` does; returns the simulated
/// time at the end.
fn drive(lines: &[Line], scripted: bool) -> Time {
    let p = prepared();
    let config = RunConfig::default();
    let start = play::robot_start(&p.model);
    let types = play::domain_types(&p.domain);
    let view = PlaceView {
        map: &start.map,
        here: None,
        words: &p.mappings.places,
        types: &types,
    };
    let mut session = play::session(p, &view, &config);
    if scripted {
        session.script(&p.scenario.turns);
    }
    for line in lines {
        let now = session.now();
        match line {
            Line::Say(text) if !text.trim().is_empty() => {
                session.hear_now("cmdrX", text.trim());
                session.advance(now.after(TICK));
            }
            Line::As(who, text) if !who.is_empty() && !text.trim().is_empty() => {
                session.hear_now(who, text.trim());
                session.advance(now.after(TICK));
            }
            Line::Say(_) | Line::As(..) | Line::Empty => session.advance(now.after(TICK)),
            // `cindy chat` refuses a time out of range.
            Line::Wait(s) => {
                if let Ok(t) = Time::parse_seconds(*s) {
                    session.advance(now.after(t));
                }
            }
            Line::Run => {
                let mut ticks = 0;
                while session.busy() && session.now() < p.scenario.limit && ticks < MAX_RUN_TICKS {
                    ticks += 1;
                    let now = session.now();
                    session.advance(now.after(TICK).min(p.scenario.limit));
                }
            }
        }
        assert!(session.now() >= now, "time went backwards");
        assert!(
            session.now() <= Time::MAX.after(Time(3_600_000)),
            "time overflowed"
        );
    }
    let _ = play::outcome(&session, &p.scenario.expect);
    session.now()
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Ends the process, naming the case, when one case runs too long.
struct Watchdog {
    started_ms: Arc<AtomicU64>,
    case: Arc<Mutex<String>>,
    epoch: Instant,
}

impl Watchdog {
    fn start() -> &'static Watchdog {
        static DOG: OnceLock<Watchdog> = OnceLock::new();
        DOG.get_or_init(|| {
            let dog = Watchdog {
                started_ms: Arc::new(AtomicU64::new(u64::MAX)),
                case: Arc::new(Mutex::new(String::new())),
                epoch: Instant::now(),
            };
            let (started, case, epoch) = (dog.started_ms.clone(), dog.case.clone(), dog.epoch);
            let limit = env_number("CINDY_CHAT_CASE_SECONDS", 60) * 1000;
            std::thread::spawn(move || {
                loop {
                    std::thread::sleep(Duration::from_millis(500));
                    let at = started.load(Ordering::SeqCst);
                    let now = epoch.elapsed().as_millis() as u64;
                    if at != u64::MAX && now.saturating_sub(at) > limit {
                        let case = case.lock().map(|c| c.clone()).unwrap_or_default();
                        eprintln!("a chat case hung (over {limit} ms):\n{case}");
                        std::process::exit(101);
                    }
                }
            });
            dog
        })
    }

    fn begin(&self, case: String) {
        if let Ok(mut c) = self.case.lock() {
            *c = case;
        }
        self.started_ms
            .store(self.epoch.elapsed().as_millis() as u64, Ordering::SeqCst);
    }

    fn end(&self) {
        self.started_ms.store(u64::MAX, Ordering::SeqCst);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: env_number("CINDY_CHAT_CASES", 12) as u32,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_chats_never_panic_or_hang(
        lines in proptest::collection::vec(line(), 0..10),
        scripted in any::<bool>(),
    ) {
        let dog = Watchdog::start();
        dog.begin(format!("scripted {scripted}: {lines:?}"));
        let end = drive(&lines, scripted);
        dog.end();
        prop_assert!(end <= Time::MAX.after(Time(3_600_000)));
    }
}

/// The cases of the issue that hung, each ending.
#[test]
fn the_hanging_chats_of_the_issue_end() {
    let s1 = [
        Line::Say("Cindy, Commander Z really needs a medical kit. There should be one in the room you are in.".into()),
        Line::Say("Yes. He is in the room with the green door.".into()),
        Line::Say("It is a white box with a red cross on it.".into()),
        Line::Empty,
        Line::Empty,
        Line::Empty,
    ];
    let dog = Watchdog::start();
    for (lines, scripted) in [
        (&s1[..], false),
        (&[Line::Empty, Line::Empty][..], true),
        (&[Line::Wait(0.0004)][..], false),
        (&[Line::Wait(1e300), Line::Run][..], true),
        (
            &[Line::Wait(999_999_999.999_6), Line::Wait(1e9), Line::Run][..],
            true,
        ),
    ] {
        dog.begin(format!("{lines:?}"));
        drive(lines, scripted);
        dog.end();
    }
}

//! Property tests: random sequences of lexicon words, punctuation and
//! random bytes never panic or hang the pipeline (understanding, pragmatic
//! rules, the belief engine, generation), and every turn gets a reply.
use cindy::dialogue::Dialogue;
use cindy::nl::discourse::NoMap;
use cindy::nl::sem::Sem;
use cindy::source::SourceId;
use proptest::prelude::*;
use std::sync::OnceLock;

struct Fixture {
    files: Vec<cindy::syntax::kb::ast::KbFile>,
    words: Vec<String>,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let files = crate::nl_support::shipped_files();
        let (kb, _) = crate::nl_support::build(&files);
        let mut words: Vec<String> = kb.lexicon.forms().map(str::to_string).collect();
        words.extend(
            [
                "Cindy",
                "Commander",
                "Z",
                ",",
                ".",
                "?",
                "!",
                "Y",
                "'ll",
                "n't",
            ]
            .map(String::from),
        );
        Fixture { files, words }
    })
}

fn run(turns: &[String]) {
    let f = fixture();
    let (kb, beliefs) = crate::nl_support::build(&f.files);
    let mut d = Dialogue::new(&kb, &NoMap, beliefs);
    for t in turns {
        let report = d.hear(&Sem::sym("cmdrX"), t, SourceId(0));
        let understood_something = !report.heard.sentences.is_empty();
        assert!(
            !understood_something || !report.replies.is_empty(),
            "no reply to {t:?}"
        );
        let _ = report.to_string();
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn lexicon_word_sequences_never_panic(picks in prop::collection::vec(prop::collection::vec(any::<prop::sample::Index>(), 0..14), 1..4)) {
        let words = &fixture().words;
        let turns: Vec<String> = picks
            .iter()
            .map(|turn| turn.iter().map(|i| words[i.index(words.len())].as_str()).collect::<Vec<_>>().join(" "))
            .collect();
        run(&turns);
    }

    #[test]
    fn random_text_never_panics(turns in prop::collection::vec(".{0,80}", 1..3)) {
        run(&turns);
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..120)) {
        run(&[String::from_utf8_lossy(&bytes).into_owned()]);
    }
}

#[test]
fn a_very_long_turn_is_bounded() {
    let words = &fixture().words;
    let long: Vec<&str> = (0..400)
        .map(|i| words[(i * 7919) % words.len()].as_str())
        .collect();
    run(&[long.join(" "), "the ".repeat(300)]);
}

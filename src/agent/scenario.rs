//! The scenario format (`domains/usar/scenarios/*.scenario`, documented in
//! `docs/scenarios.md`): which map, KB and domain a run uses, the human's
//! timed turns, scripted faults and expectations about the final world.
//!
//! One directive per line; `#` starts a comment line. Paths are relative to
//! the scenario file; the caller resolves and reads them.
//!
//! ```text
//! scenario s1 "the evaluation dialogue"
//! map ../maps/s1.map
//! kb ../../../kb
//! domain ../domain.pddl
//! seed 0
//! speaker cmdrX
//! fault absent mk1
//! at 0 H: Cindy, Commander Z really needs a medical kit.
//! after "Should I get one" H: Yes.
//! expect has cmdrZ mk1
//! ```

use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use crate::world::Time;
use std::fmt;

/// Diagnostic codes of the scenario format.
pub mod codes {
    /// An unknown directive.
    pub const E_DIRECTIVE: &str = "E1101";
    /// A directive is missing its argument or the argument is malformed.
    pub const E_ARGUMENT: &str = "E1102";
    /// A required directive (`map`, `kb`, `domain`) is missing.
    pub const E_MISSING: &str = "E1103";
    /// A directive that may appear once appears twice.
    pub const E_DUPLICATE: &str = "E1104";
    /// A turn's text is empty.
    pub const E_EMPTY_TURN: &str = "E1105";
    /// A referenced file could not be read.
    pub const E_FILE: &str = "E1106";
    /// An expectation failed at the end of the run.
    pub const E_EXPECTATION: &str = "E1107";
    /// The scenario file is not UTF-8 text.
    pub const E_NOT_UTF8: &str = "E1108";
}

/// When a human turn is spoken.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Trigger {
    /// At this simulated time (seconds), or as soon after it as the robot
    /// can listen.
    At {
        /// Simulated time since the start.
        at: Time,
    },
    /// Right after the robot says something containing this text
    /// (case-insensitive).
    After {
        /// The text to wait for.
        said: String,
    },
}

impl fmt::Display for Trigger {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Trigger::At { at } => write!(f, "at {at}"),
            Trigger::After { said } => write!(f, "after {said:?}"),
        }
    }
}

/// One scripted human turn.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HumanTurn {
    /// When it is spoken.
    pub trigger: Trigger,
    /// Who speaks (`cmdrX` unless the line names another speaker).
    pub speaker: String,
    /// What is said.
    pub text: String,
    /// Where in the scenario file.
    #[serde(skip)]
    pub span: Span,
}

/// Something that must hold when the run ends.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Expectation {
    /// `expect has HUMAN ITEM`: the human holds the item.
    Has {
        /// The human.
        human: String,
        /// The item.
        item: String,
    },
    /// `expect nobody-has ITEM`: no human was handed the item.
    NobodyHas {
        /// The item.
        item: String,
    },
    /// `expect said "TEXT"`: the robot said something containing TEXT.
    Said {
        /// The text.
        text: String,
    },
    /// `expect not-said "TEXT"`: the robot never said TEXT.
    NotSaid {
        /// The text.
        text: String,
    },
}

impl fmt::Display for Expectation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expectation::Has { human, item } => write!(f, "has {human} {item}"),
            Expectation::NobodyHas { item } => write!(f, "nobody-has {item}"),
            Expectation::Said { text } => write!(f, "said {text:?}"),
            Expectation::NotSaid { text } => write!(f, "not-said {text:?}"),
        }
    }
}

/// A parsed scenario.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// A one-line description.
    pub title: String,
    /// The map file, relative to the scenario.
    pub map: String,
    /// The KB: a directory with robot.kb, or a .kb file.
    pub kb: String,
    /// The planning domain.
    pub domain: Option<String>,
    /// Seed of the simulator.
    pub seed: u64,
    /// The `fault` lines, as a text whose byte offsets match the scenario
    /// file (other lines blanked), for the simulator's fault parser.
    #[serde(skip)]
    pub fault_text: String,
    /// Number of fault lines.
    pub faults: usize,
    /// The human's turns in file order.
    pub turns: Vec<HumanTurn>,
    /// Expectations about the end.
    pub expect: Vec<Expectation>,
    /// Simulated-time limit of the run.
    pub limit: Time,
}

/// Parses a scenario file. Returns the scenario (when the required
/// directives are there) and every problem found.
pub fn parse_scenario(text: &str, source: SourceId) -> (Option<Scenario>, Vec<Diagnostic>) {
    let mut p = Parser {
        source,
        diagnostics: Vec::new(),
        scenario: Scenario::empty(),
        map: None,
        kb: None,
    };
    let mut fault_text = String::with_capacity(text.len());
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        let is_fault = p.line(body, offset);
        if is_fault {
            fault_text.push_str(line);
        } else {
            // Blank the line byte for byte, so spans stay right.
            for c in line.chars() {
                if c == '\n' {
                    fault_text.push('\n');
                } else {
                    fault_text.extend(std::iter::repeat_n(' ', c.len_utf8()));
                }
            }
        }
        offset += line.len();
    }
    p.scenario.fault_text = fault_text;
    let end = Span::new(source, text.len(), text.len());
    let mut scenario = p.scenario;
    match (p.map, p.kb, &scenario.domain) {
        (Some(map), Some(kb), Some(_)) => {
            scenario.map = map;
            scenario.kb = kb;
            (Some(scenario), p.diagnostics)
        }
        (map, kb, domain) => {
            let mut diagnostics = p.diagnostics;
            // No domain is built in: a run plans with the domain the
            // scenario names, so that its KB's goal mappings are checked
            // against it and a new type can be planned for.
            for (what, missing) in [
                ("map", map.is_none()),
                ("kb", kb.is_none()),
                ("domain", domain.is_none()),
            ] {
                if missing {
                    diagnostics.push(
                        Diagnostic::error(
                            codes::E_MISSING,
                            format!("the scenario has no `{what}` line"),
                        )
                        .with_primary(end, format!("expected a `{what} PATH` line"))
                        .with_help(format!(
                            "add e.g. `{}`",
                            match what {
                                "map" => "map ../maps/s1.map",
                                "kb" => "kb ../../../kb",
                                _ => "domain ../domain.pddl",
                            }
                        )),
                    );
                }
            }
            (None, diagnostics)
        }
    }
}

struct Parser {
    source: SourceId,
    diagnostics: Vec<Diagnostic>,
    scenario: Scenario,
    map: Option<String>,
    kb: Option<String>,
}

impl Scenario {
    fn empty() -> Scenario {
        Scenario {
            name: String::new(),
            title: String::new(),
            map: String::new(),
            kb: String::new(),
            domain: None,
            seed: 0,
            fault_text: String::new(),
            faults: 0,
            turns: Vec::new(),
            expect: Vec::new(),
            limit: Time::from_millis(3_600_000),
        }
    }
}

impl Parser {
    fn span(&self, start: usize, len: usize) -> Span {
        Span::new(self.source, start, start + len)
    }

    fn error(&mut self, code: &'static str, span: Span, message: String, label: &str, help: &str) {
        self.diagnostics.push(
            Diagnostic::error(code, message)
                .with_primary(span, label)
                .with_help(help),
        );
    }

    /// Handles one line; returns whether it is a fault line.
    fn line(&mut self, line: &str, offset: usize) -> bool {
        let trimmed = line.trim_start();
        let start = offset + (line.len() - trimmed.len());
        let trimmed = trimmed.trim_end();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            return false;
        }
        let (word, rest) = trimmed
            .split_once(char::is_whitespace)
            .unwrap_or((trimmed, ""));
        let rest = rest.trim();
        let rest_at = start + trimmed.len() - rest.len();
        let whole = self.span(start, trimmed.len());
        let word_span = self.span(start, word.len());
        match word {
            "scenario" => {
                let (name, title) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
                if name.is_empty() {
                    self.error(codes::E_ARGUMENT, whole, "`scenario` needs a name".into(), "expected `scenario NAME \"title\"`", "e.g. `scenario s1 \"the evaluation dialogue\"`");
                }
                self.scenario.name = name.to_string();
                self.scenario.title = title.trim().trim_matches('"').to_string();
            }
            "map" => self.path(word, rest, whole, |p| &mut p.map),
            "kb" => self.path(word, rest, whole, |p| &mut p.kb),
            "domain" => {
                let mut d = self.scenario.domain.take();
                if d.is_some() {
                    self.error(codes::E_DUPLICATE, word_span, "a second `domain` line".into(), "the first one counts", "remove one of them");
                } else if rest.is_empty() {
                    self.error(codes::E_ARGUMENT, whole, "`domain` needs a path".into(), "expected `domain PATH`", "e.g. `domain ../domain.pddl`");
                } else {
                    d = Some(rest.to_string());
                }
                self.scenario.domain = d;
            }
            "seed" => match rest.parse::<u64>() {
                Ok(s) => self.scenario.seed = s,
                Err(_) => self.error(codes::E_ARGUMENT, self.span(rest_at, rest.len().max(1)), format!("`{rest}` is not a seed"), "expected a whole number", "e.g. `seed 0`"),
            },
            "limit" => match parse_seconds(rest).map(Time::parse_seconds) {
                Some(Ok(t)) if t > Time(0) => self.scenario.limit = t,
                Some(Err(_)) => self.error(codes::E_ARGUMENT, self.span(rest_at, rest.len().max(1)), format!("`{rest}` is out of range for a time limit"), "expected seconds, e.g. `limit 600`", &out_of_range()),
                _ => self.error(codes::E_ARGUMENT, self.span(rest_at, rest.len().max(1)), format!("`{rest}` is not a time limit"), "expected seconds, e.g. `limit 600`", "give the longest simulated time the run may take"),
            },
            "fault" => {
                self.scenario.faults += 1;
                return true;
            }
            "at" => {
                let (time, turn) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
                match parse_seconds(time).map(Time::parse_seconds) {
                    Some(Ok(at)) => {
                        let turn_at = rest_at + rest.len() - turn.trim_start().len();
                        self.turn(Trigger::At { at }, turn.trim(), turn_at, whole);
                    }
                    Some(Err(e)) if e.seconds > 0.0 => self.error(codes::E_ARGUMENT, self.span(rest_at, time.len().max(1)), format!("`{time}` is out of range for a time"), "expected seconds, e.g. `at 0` or `at 1:30`", &out_of_range()),
                    _ => self.error(codes::E_ARGUMENT, self.span(rest_at, time.len().max(1)), format!("`{time}` is not a time"), "expected seconds, e.g. `at 0` or `at 1:30`", "times are seconds of simulated time (or minutes:seconds)"),
                }
            }
            "after" => match quoted(rest) {
                Some((said, turn)) if !said.is_empty() => {
                    let turn_at = rest_at + rest.len() - turn.trim_start().len();
                    self.turn(Trigger::After { said: said.to_string() }, turn.trim(), turn_at, whole);
                }
                _ => self.error(codes::E_ARGUMENT, self.span(rest_at, rest.len().max(1)), "`after` needs the robot's words in quotes".into(), "expected `after \"TEXT\" H: …`", "e.g. `after \"What does it look like?\" H: It is a white box.`"),
            },
            "expect" => self.expect(rest, rest_at, whole),
            _ => self.error(
                codes::E_DIRECTIVE,
                word_span,
                format!("unknown directive `{word}`"),
                "expected a directive",
                "directives are scenario, map, kb, domain, seed, limit, fault, at, after and expect",
            ),
        }
        false
    }

    fn path(
        &mut self,
        word: &str,
        rest: &str,
        whole: Span,
        slot: fn(&mut Parser) -> &mut Option<String>,
    ) {
        if rest.is_empty() {
            self.error(
                codes::E_ARGUMENT,
                whole,
                format!("`{word}` needs a path"),
                "expected a path after it",
                "paths are relative to the scenario file",
            );
        } else if slot(self).is_some() {
            self.error(
                codes::E_DUPLICATE,
                whole,
                format!("a second `{word}` line"),
                "the first one counts",
                "remove one of them",
            );
        } else {
            *slot(self) = Some(rest.to_string());
        }
    }

    fn turn(&mut self, trigger: Trigger, turn: &str, at: usize, whole: Span) {
        let (speaker, text) = match turn.split_once(':') {
            Some(("H", text)) => ("cmdrX".to_string(), text.trim()),
            Some((who, text))
                if !who.is_empty() && who.chars().all(|c| c.is_ascii_alphanumeric()) =>
            {
                (who.to_string(), text.trim())
            }
            _ => ("cmdrX".to_string(), turn),
        };
        if text.is_empty() {
            self.error(
                codes::E_EMPTY_TURN,
                whole,
                "the turn says nothing".into(),
                "expected `H: what the human says`",
                "write the human's words after `H:`",
            );
            return;
        }
        let span = self.span(at, turn.len());
        self.scenario.turns.push(HumanTurn {
            trigger,
            speaker,
            text: text.to_string(),
            span,
        });
    }

    fn expect(&mut self, rest: &str, at: usize, whole: Span) {
        let (kind, args) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        let words: Vec<&str> = args.split_whitespace().collect();
        let text = quoted(args.trim()).map(|(t, _)| t.to_string());
        let e = match (kind, words.as_slice(), text) {
            ("has", [human, item], _) => Some(Expectation::Has {
                human: human.to_string(),
                item: item.to_string(),
            }),
            ("nobody-has", [item], _) => Some(Expectation::NobodyHas {
                item: item.to_string(),
            }),
            ("said", _, Some(text)) => Some(Expectation::Said { text }),
            ("not-said", _, Some(text)) => Some(Expectation::NotSaid { text }),
            _ => None,
        };
        match e {
            Some(e) => self.scenario.expect.push(e),
            None => {
                let span = if rest.is_empty() {
                    whole
                } else {
                    self.span(at, rest.len())
                };
                self.error(codes::E_ARGUMENT, span, format!("cannot read the expectation `{rest}`"), "expected an expectation", "write `expect has HUMAN ITEM`, `expect nobody-has ITEM`, `expect said \"TEXT\"` or `expect not-said \"TEXT\"`");
            }
        }
    }
}

/// The help of a time that is too large.
fn out_of_range() -> String {
    format!(
        "simulated times go up to {} s (about 31 years), in whole milliseconds",
        Time::MAX.0 / 1000
    )
}

/// `90`, `1.5`, `1:30` (minutes:seconds).
fn parse_seconds(text: &str) -> Option<f64> {
    if let Some((m, s)) = text.split_once(':') {
        let m: f64 = m.parse().ok()?;
        let s: f64 = s.parse().ok()?;
        return Some(m * 60.0 + s).filter(|v: &f64| v.is_finite());
    }
    text.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// `"text" rest` → (`text`, `rest`).
fn quoted(text: &str) -> Option<(&str, &str)> {
    let inner = text.strip_prefix('"')?;
    let end = inner.find('"')?;
    Some((&inner[..end], &inner[end + 1..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fault_text_keeps_offsets() {
        let text = "map a.map\nkb k\ndomain d.pddl\nfault absent mk1\nat 0 H: Hi.\n";
        let (s, d) = parse_scenario(text, SourceId(0));
        assert!(d.is_empty(), "{d:?}");
        let s = s.unwrap_or_else(|| panic!("no scenario"));
        assert_eq!(s.fault_text.len(), text.len());
        assert_eq!(s.fault_text.trim(), "fault absent mk1");
        assert_eq!(s.turns[0].text, "Hi.");
        assert_eq!(s.turns[0].speaker, "cmdrX");
    }

    #[test]
    fn times_become_whole_milliseconds_once_and_out_of_range_ones_are_errors() {
        let text =
            "map a.map\nkb k\ndomain d.pddl\nlimit 1:30.0004\nat 0.0004 H: a\nat 25.002 H: b\n";
        let (s, d) = parse_scenario(text, SourceId(0));
        assert!(d.is_empty(), "{d:?}");
        let s = s.unwrap_or_else(|| panic!("no scenario"));
        assert_eq!(s.limit, Time::from_millis(90_000));
        let times: Vec<String> = s.turns.iter().map(|t| t.trigger.to_string()).collect();
        assert_eq!(times, ["at 0.000", "at 25.002"]);
        for bad in ["limit 1e308", "limit 1e10", "at 1e300 H: x", "at 2e9 H: x"] {
            let (_, d) = parse_scenario(
                &format!("map a.map\nkb k\ndomain d.pddl\n{bad}\n"),
                SourceId(0),
            );
            assert_eq!(d.len(), 1, "{bad}: {d:?}");
            assert!(d[0].message.contains("out of range"), "{bad}: {d:?}");
            assert!(
                d[0].help.as_deref().unwrap_or("").contains("1000000000 s"),
                "{bad}"
            );
        }
        for bad in [
            "limit inf",
            "limit NaN",
            "limit 0",
            "limit -5",
            "at -1 H: x",
            "at inf H: x",
        ] {
            let (_, d) = parse_scenario(
                &format!("map a.map\nkb k\ndomain d.pddl\n{bad}\n"),
                SourceId(0),
            );
            assert_eq!(d.len(), 1, "{bad}: {d:?}");
        }
    }

    #[test]
    fn bad_lines_are_reported_and_parsing_goes_on() {
        let (s, d) = parse_scenario(
            "mapp x\nat soon H: hi\nafter nothing\nexpect has\n",
            SourceId(0),
        );
        assert!(s.is_none());
        let codes: Vec<&str> = d.iter().map(|d| d.code).collect();
        assert_eq!(
            codes,
            [
                "E1101", "E1102", "E1102", "E1102", "E1103", "E1103", "E1103"
            ]
        );
    }
}

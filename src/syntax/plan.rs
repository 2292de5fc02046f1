//! IPC-format temporal plans: `0.000: (move cindy r1 h1) [4.000]`.
//!
//! One step per line: a start time, a colon, a parenthesised ground action and
//! an optional bracketed duration. `;` starts a comment that runs to the end
//! of the line. Blank lines are ignored. The parser is hand-written (the
//! format is line-based), keeps going after an error so one run reports every
//! bad line, and never panics. Steps keep spans so `cindy validate` and the
//! simulator can point back at the plan file.
//!
//! ```
//! use cindy::source::Sources;
//! use cindy::syntax::plan::parse_plan;
//! let mut sources = Sources::new();
//! let id = sources.add("p.plan", "0.000: (move cindy r1 h1) [4.000]\n");
//! let (plan, diagnostics) = parse_plan("0.000: (move cindy r1 h1) [4.000]\n", id);
//! assert!(diagnostics.is_empty());
//! assert_eq!(plan.steps[0].name.text, "move");
//! assert_eq!(plan.to_string(), "0.000: (move cindy r1 h1) [4.000]\n");
//! ```

use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use serde::Serialize;

/// A name as written in a plan (action or argument), with its span.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlanName {
    /// The text as written (case kept; PDDL compares case-insensitively).
    pub text: String,
    /// Where it is.
    #[serde(skip)]
    pub span: Span,
}

/// One step of a plan: `start: (name args…) [duration]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimedAction {
    /// Start time in seconds.
    pub start: f64,
    /// The action's name.
    pub name: PlanName,
    /// The ground arguments in order.
    pub args: Vec<PlanName>,
    /// The duration in seconds, if the step gives one.
    pub duration: Option<f64>,
    /// The whole step (start time to closing bracket or parenthesis).
    #[serde(skip)]
    pub span: Span,
}

impl TimedAction {
    /// The ground action as `(name arg…)`.
    pub fn action_text(&self) -> String {
        let mut out = format!("({}", self.name.text);
        for arg in &self.args {
            out.push(' ');
            out.push_str(&arg.text);
        }
        out.push(')');
        out
    }

    /// The end time: start plus duration (zero when none is given).
    pub fn end(&self) -> f64 {
        self.start + self.duration.unwrap_or(0.0)
    }
}

/// A parsed plan: its steps in file order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// The text it came from.
    #[serde(skip)]
    pub source: SourceId,
    /// Steps in file order (not re-sorted by start time).
    pub steps: Vec<TimedAction>,
}

impl std::fmt::Display for Plan {
    /// The canonical IPC form: three decimals, one step per line.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for step in &self.steps {
            write!(f, "{:.3}: {}", step.start, step.action_text())?;
            if let Some(d) = step.duration {
                write!(f, " [{d:.3}]")?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

/// Diagnostic codes of the plan parser (E0780–E0789).
pub mod codes {
    /// A step does not start with a time.
    pub const EXPECTED_TIME: &str = "E0780";
    /// The plan file is not UTF-8 text.
    pub const NOT_UTF8: &str = "E0788";
    /// The time is not followed by `:`.
    pub const EXPECTED_COLON: &str = "E0781";
    /// No `(` where the action should start.
    pub const EXPECTED_ACTION: &str = "E0782";
    /// `(` followed by no action name.
    pub const EXPECTED_NAME: &str = "E0783";
    /// The action's `(` is never closed on its line.
    pub const UNCLOSED_ACTION: &str = "E0784";
    /// The bracketed duration is missing, unclosed or not a number.
    pub const BAD_DURATION: &str = "E0785";
    /// Text after the step.
    pub const TRAILING_TEXT: &str = "E0786";
    /// A negative start time or duration.
    pub const NEGATIVE_TIME: &str = "E0787";
}

/// Parses an IPC plan. Returns every well-formed step and a diagnostic for
/// each bad line (a bad line contributes no step).
pub fn parse_plan(text: &str, source: SourceId) -> (Plan, Vec<Diagnostic>) {
    let mut steps = Vec::new();
    let mut diagnostics = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        let body = match body.find(';') {
            Some(i) => &body[..i],
            None => body,
        };
        if !body.trim().is_empty() {
            let mut cursor = LineCursor {
                text: body,
                pos: 0,
                base: offset,
                source,
            };
            match cursor.step() {
                Ok(step) => steps.push(step),
                Err(d) => diagnostics.push(*d),
            }
        }
        offset += line.len();
    }
    (Plan { source, steps }, diagnostics)
}

/// Reads one line of a plan.
struct LineCursor<'a> {
    text: &'a str,
    pos: usize,
    base: usize,
    source: SourceId,
}

type StepResult<T> = Result<T, Box<Diagnostic>>;

impl LineCursor<'_> {
    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.source, self.base + start, self.base + end)
    }

    fn skip_space(&mut self) {
        while let Some(c) = self.peek() {
            if !c.is_whitespace() {
                break;
            }
            self.pos += c.len_utf8();
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    /// A span over the next token (or one past the end when there is none).
    fn here(&self) -> Span {
        let rest = &self.text[self.pos..];
        let len = rest
            .find(|c: char| c.is_whitespace())
            .unwrap_or(rest.len())
            .max(rest.chars().next().map_or(0, char::len_utf8));
        self.span(self.pos, self.pos + len)
    }

    fn error(&self, code: &'static str, message: &str, label: &str, help: &str) -> Box<Diagnostic> {
        Box::new(
            Diagnostic::error(code, message)
                .with_primary(self.here(), label)
                .with_help(help),
        )
    }

    fn word(&mut self) -> (usize, usize) {
        let start = self.pos;
        while let Some(c) = self.peek() {
            if c.is_whitespace() || "()[]:;".contains(c) {
                break;
            }
            self.pos += c.len_utf8();
        }
        (start, self.pos)
    }

    fn number(&mut self) -> Option<(f64, Span)> {
        let start = self.pos;
        while let Some(c) = self.peek() {
            if !(c.is_ascii_digit() || "+-.eE".contains(c)) {
                break;
            }
            self.pos += 1;
        }
        let value = self.text[start..self.pos].parse::<f64>().ok();
        match value {
            Some(v) if v.is_finite() => Some((v, self.span(start, self.pos))),
            _ => {
                self.pos = start;
                None
            }
        }
    }

    fn step(&mut self) -> StepResult<TimedAction> {
        self.skip_space();
        let step_start = self.pos;
        let Some((start, start_span)) = self.number() else {
            return Err(self.error(
                codes::EXPECTED_TIME,
                "expected the step's start time",
                "a plan step starts with a time such as `0.000`",
                "write steps as `0.000: (move cindy r1 h1) [4.000]`",
            ));
        };
        if start < 0.0 {
            return Err(Box::new(
                Diagnostic::error(codes::NEGATIVE_TIME, "a step cannot start before time 0")
                    .with_primary(start_span, "negative start time"),
            ));
        }
        self.skip_space();
        if self.peek() != Some(':') {
            return Err(self.error(
                codes::EXPECTED_COLON,
                "expected `:` after the start time",
                "here",
                "write the start time followed by a colon: `0.000: (…)`",
            ));
        }
        self.pos += 1;
        let (name, args, close) = self.action()?;
        let duration = self.duration()?;
        self.skip_space();
        if self.pos < self.text.len() {
            return Err(self.error(
                codes::TRAILING_TEXT,
                "unexpected text after the plan step",
                "not part of the step",
                "one step per line; comments start with `;`",
            ));
        }
        let end = duration.map_or(close, |(_, span)| span.end as usize - self.base);
        Ok(TimedAction {
            start,
            name,
            args,
            duration: duration.map(|(d, _)| d),
            span: self.span(step_start, end),
        })
    }

    /// `(name arg…)`; returns the name, the arguments and the offset after `)`.
    fn action(&mut self) -> StepResult<(PlanName, Vec<PlanName>, usize)> {
        self.skip_space();
        if self.peek() != Some('(') {
            return Err(self.error(
                codes::EXPECTED_ACTION,
                "expected `(` starting the ground action",
                "here",
                "the action is written in parentheses: `(move cindy r1 h1)`",
            ));
        }
        let open = self.pos;
        self.pos += 1;
        self.skip_space();
        let (s, e) = self.word();
        if s == e {
            return Err(self.error(
                codes::EXPECTED_NAME,
                "expected the action's name after `(`",
                "no name here",
                "the first word inside the parentheses names the action",
            ));
        }
        let name = PlanName {
            text: self.text[s..e].to_string(),
            span: self.span(s, e),
        };
        let mut args = Vec::new();
        loop {
            self.skip_space();
            match self.peek() {
                Some(')') => {
                    self.pos += 1;
                    return Ok((name, args, self.pos));
                }
                None | Some('(' | '[' | ']' | ':') => {
                    return Err(Box::new(
                        Diagnostic::error(codes::UNCLOSED_ACTION, "the action is never closed")
                            .with_primary(self.here(), "expected `)` or an argument")
                            .with_secondary(self.span(open, open + 1), "opened here")
                            .with_help("close the action with `)` on the same line"),
                    ));
                }
                Some(_) => {
                    let (s, e) = self.word();
                    args.push(PlanName {
                        text: self.text[s..e].to_string(),
                        span: self.span(s, e),
                    });
                }
            }
        }
    }

    /// An optional `[duration]`.
    fn duration(&mut self) -> StepResult<Option<(f64, Span)>> {
        self.skip_space();
        if self.peek() != Some('[') {
            return Ok(None);
        }
        let open = self.pos;
        self.pos += 1;
        self.skip_space();
        let Some((value, value_span)) = self.number() else {
            return Err(self.error(
                codes::BAD_DURATION,
                "expected a number for the duration",
                "not a number",
                "durations are written in brackets: `[4.000]`",
            ));
        };
        if value < 0.0 {
            return Err(Box::new(
                Diagnostic::error(codes::NEGATIVE_TIME, "a duration cannot be negative")
                    .with_primary(value_span, "negative duration"),
            ));
        }
        self.skip_space();
        if self.peek() != Some(']') {
            return Err(Box::new(
                Diagnostic::error(codes::BAD_DURATION, "the duration is never closed")
                    .with_primary(self.here(), "expected `]`")
                    .with_secondary(self.span(open, open + 1), "opened here"),
            ));
        }
        self.pos += 1;
        Ok(Some((value, self.span(open, self.pos))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (Plan, Vec<Diagnostic>) {
        parse_plan(text, SourceId(0))
    }

    #[test]
    fn reads_steps_comments_and_optional_durations() {
        let (plan, diags) = parse(
            "; a plan\n0.000: (move cindy r1 h1) [4.000] ; go\n\n4.5:(lookfor cindy medkit!1 r2)\n",
        );
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(
            plan.to_string(),
            "0.000: (move cindy r1 h1) [4.000]\n4.500: (lookfor cindy medkit!1 r2)\n"
        );
        assert_eq!(plan.steps[0].args[2].span.range(), 31..33);
        assert_eq!(plan.steps[0].end(), 4.0);
    }

    #[test]
    fn keeps_going_after_bad_lines() {
        let (plan, diags) = parse("(move a b)\n1: move a b\n2: (move a\n3: (x) [z]\n4: (ok)\n");
        let codes: Vec<_> = diags.iter().map(|d| d.code).collect();
        assert_eq!(
            codes,
            [
                codes::EXPECTED_TIME,
                codes::EXPECTED_ACTION,
                codes::UNCLOSED_ACTION,
                codes::BAD_DURATION
            ]
        );
        assert_eq!(plan.steps.len(), 1);
    }

    #[test]
    fn rejects_trailing_text_and_negative_times() {
        let (_, diags) = parse("1: (a) [2] extra\n-1: (a)\n1: (a) [-2]\n");
        let codes: Vec<_> = diags.iter().map(|d| d.code).collect();
        assert_eq!(
            codes,
            [
                codes::TRAILING_TEXT,
                codes::NEGATIVE_TIME,
                codes::NEGATIVE_TIME
            ]
        );
    }
}

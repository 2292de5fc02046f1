//! What one turn did, as the agent and the trace printers read it: the
//! per-sentence reports, the turn's report and the pieces of its reply
//! line, which the agent puts its own sentences in between.

use super::beliefs::BeliefChange;
use super::capitalise;
use super::pragmatics::Update;
use crate::nl::sem::Sem;
use crate::nl::{Turn, Utterance};
use std::fmt;

/// What happened to one sentence.
#[derive(Clone, Debug, PartialEq)]
pub struct SentenceReport {
    /// The utterance, when it was understood.
    pub utterance: Option<Utterance>,
    /// Belief updates from guesses and pragmatic rules.
    pub updates: Vec<Update>,
    /// What the belief engine concluded from them.
    pub changes: Vec<BeliefChange>,
    /// Errors the belief engine reported (limits).
    pub errors: Vec<String>,
    /// Questions the speaker asked the robot (`at(self, wh)`), answered in
    /// the reply rather than believed.
    pub asked: Vec<Sem>,
    /// Whether a pragmatic rule applied to the sentence.
    pub ruled: bool,
    /// Whether what the rules did changed a belief or settled a question
    /// (the parser's guesses about words do not count).
    pub changed: bool,
}

/// Everything one turn did.
#[derive(Clone, Debug, PartialEq)]
pub struct TurnReport {
    /// Understanding's trace.
    pub heard: Turn,
    /// Per understood sentence.
    pub sentences: Vec<SentenceReport>,
    /// New questions (intentions to know).
    pub questions: Vec<Sem>,
    /// The robot's replies, in order.
    pub replies: Vec<String>,
    /// The parts the reply was made of, for a caller (the agent) that
    /// puts its own sentences (the goal manager's commitments) in between.
    pub parts: ReplyParts,
}

/// The pieces of one reply line, in the order they are said.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReplyParts {
    /// The acknowledgement of what was heard ("Okay. Understood. …").
    pub ack: Option<String>,
    /// Conclusions announced.
    pub says: Vec<String>,
    /// Questions this turn raised.
    pub questions: Vec<String>,
    /// The question still open, asked again after an answer to the
    /// human's own question, so the human knows what the robot waits for.
    pub reasked: Vec<String>,
    /// "Okay.", when nothing more specific is said.
    pub generic: Option<String>,
    /// The KB's generic acknowledgement (`ack(understood, …)`), whether or
    /// not it is said: a line says it once, however many of its sentences
    /// begin with it ("Okay. I will get one for him. I will not get …").
    pub okay: Option<String>,
    /// Sentences not understood.
    pub failures: Vec<String>,
    /// Words it did not know in sentences it otherwise understood, said
    /// last ("Okay. I do not know the word \"shiny\".").
    pub unknown_words: Vec<String>,
}

impl ReplyParts {
    /// The reply line with `more` said after the conclusions; the generic
    /// acknowledgement only when nothing else answers the turn.
    pub fn line_with(&self, more: &[String]) -> Option<String> {
        let mut line: Vec<String> = self.ack.iter().cloned().collect();
        line.extend(self.says.iter().cloned());
        line.extend(more.iter().cloned());
        line.extend(self.questions.iter().cloned());
        if line.is_empty() && self.failures.is_empty() {
            line.extend(self.generic.iter().cloned());
        }
        line.extend(self.reasked.iter().cloned());
        line.extend(self.failures.iter().cloned());
        line.extend(self.unknown_words.iter().cloned());
        let line = match &self.okay {
            Some(okay) => once_okay(line, okay),
            None => line,
        };
        (!line.is_empty()).then(|| line.join(" "))
    }
}

/// The sentences of a line with the acknowledgement word (`okay`, "Okay.")
/// said at most once: a later sentence that begins with it ("Okay. I will
/// not …", "Okay, should I …") loses it, and one that is only that is left
/// out.
fn once_okay(line: Vec<String>, okay: &str) -> Vec<String> {
    let stem = okay.trim_end_matches(|c: char| c.is_ascii_punctuation());
    if stem.is_empty() {
        return line;
    }
    let mut said = false;
    let mut out = Vec::with_capacity(line.len());
    for piece in line {
        let rest = piece
            .strip_prefix(stem)
            .filter(|r| r.is_empty() || r.starts_with(['.', ',', '!']));
        match rest {
            Some(rest) if said => {
                let rest = rest.trim_start_matches(['.', ',', '!']).trim_start();
                if !rest.is_empty() {
                    out.push(capitalise(rest));
                }
            }
            Some(_) => {
                said = true;
                out.push(piece);
            }
            None => out.push(piece),
        }
    }
    out
}

/// The heard sentence as a pattern for the `ack` templates (`nothing`
/// when it was not understood).
pub(super) fn report_pattern(report: &SentenceReport) -> Sem {
    report
        .utterance
        .as_ref()
        .map_or_else(|| Sem::sym("nothing"), Utterance::pattern)
}

impl fmt::Display for TurnReport {
    /// The stage-by-stage trace of a turn.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.heard)?;
        for s in &self.sentences {
            if let Some(u) = &s.utterance {
                writeln!(f, "in context: {u}")?;
            }
            for up in &s.updates {
                writeln!(f, "update: {up}")?;
            }
            for c in &s.changes {
                writeln!(f, "belief: {c}")?;
            }
            for e in &s.errors {
                writeln!(f, "error: {e}")?;
            }
        }
        for q in &self.questions {
            writeln!(f, "question: {q}")?;
        }
        for r in &self.replies {
            writeln!(f, "R: {r}")?;
        }
        Ok(())
    }
}

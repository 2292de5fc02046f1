//! Answering a human's question ("Where are you?", "Where is he?", "What
//! are you doing?") from what the robot believes and what it is doing.
//!
//! A pragmatic rule turns the question into the speaker's intention to
//! know, `itk(Speaker, Q)`, where `Q` holds the symbol `wh` at the place
//! asked about (`at(self, wh)`, `doing(self, wh)`). The answer is every
//! fact matching `Q` with `wh` open: first the robot's [`Situation`] (its
//! own place and the goals it pursues, which only the agent knows), then
//! its beliefs (`bel(self, at(cmdrZ, room2))`). Each is said with the
//! KB's `say(answer(F), …)` template, and no fact with `say(unknown(Q), …)`.

use crate::nl::pattern::{Bindings, match_term};
use crate::nl::sem::Sem;
use crate::source::{SourceId, Span};
use crate::syntax::kb::ast::Ident;
use crate::syntax::kb::ast::{Term, TermKind};

/// What the robot can tell about itself beyond its beliefs, filled in by
/// whoever runs it (the agent, from its position in the planning problem
/// and the goals the goal manager pursues). A typed, read-only snapshot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Situation {
    /// Where the robot is (a location of its map), when known.
    pub place: Option<Sem>,
    /// The goals it is pursuing (`have(cmdrZ, medkit)`), most urgent
    /// first; empty when it has nothing to do.
    pub doing: Vec<Sem>,
}

impl Situation {
    /// The situation as facts about `me`: `at(self, room1)`,
    /// `doing(self, have(cmdrZ, medkit))`.
    pub fn facts(&self, me: &Sem) -> Vec<Sem> {
        let mut out: Vec<Sem> = self
            .place
            .iter()
            .map(|p| Sem::app("at", vec![me.clone(), p.clone()]))
            .collect();
        out.extend(
            self.doing
                .iter()
                .map(|g| Sem::app("doing", vec![me.clone(), g.clone()])),
        );
        out
    }
}

/// The symbol a question's open place is written with.
pub const WH: &str = "wh";

/// `Q` with `wh` replaced by a variable: the pattern its answers match.
pub fn question_pattern(question: &Sem) -> Term {
    fn go(sem: &Sem) -> Term {
        let span = Span::new(SourceId(0), 0, 0);
        let kind = match sem {
            Sem::Sym(s) if s == WH => TermKind::Variable("Answer".into()),
            Sem::Sym(s) => TermKind::Symbol(s.clone()),
            Sem::Int(i) => TermKind::Integer(*i),
            Sem::Num(n) => TermKind::Decimal(*n),
            Sem::Str(s) => TermKind::String(s.clone()),
            Sem::App(f, args) => TermKind::Compound {
                functor: Ident {
                    name: f.clone(),
                    span,
                },
                args: args.iter().map(go).collect(),
            },
            Sem::Set(items) => TermKind::Set(items.iter().map(go).collect()),
            other => TermKind::Symbol(other.canonical().to_string()),
        };
        Term { kind, span }
    }
    go(question)
}

/// The facts among `candidates` that answer `question`, in order, once each.
pub fn answers(question: &Sem, candidates: &[Sem]) -> Vec<Sem> {
    let pattern = question_pattern(question);
    let mut out: Vec<Sem> = Vec::new();
    for c in candidates {
        if match_term(&pattern, c, &mut Bindings::new()) && !out.contains(c) {
            out.push(c.clone());
        }
    }
    out
}

/// Whether `sem` asks something: it holds the open place `wh`.
pub fn is_open(sem: &Sem) -> bool {
    match sem {
        Sem::Sym(s) => s == WH,
        Sem::App(_, args) | Sem::Set(args) => args.iter().any(is_open),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_situation_answers_where_the_robot_is() {
        let me = Sem::sym("self");
        let s = Situation {
            place: Some(Sem::sym("room3")),
            doing: vec![Sem::app("have", vec![Sem::sym("bob"), Sem::sym("radio")])],
        };
        let q = Sem::app("at", vec![me.clone(), Sem::sym(WH)]);
        assert!(is_open(&q));
        let found = answers(&q, &s.facts(&me));
        assert_eq!(
            found,
            vec![Sem::app("at", vec![me.clone(), Sem::sym("room3")])]
        );
        let q = Sem::app("doing", vec![me.clone(), Sem::sym(WH)]);
        assert_eq!(answers(&q, &s.facts(&me)).len(), 1);
        let nobody = Sem::app("at", vec![Sem::sym("alice"), Sem::sym(WH)]);
        assert!(answers(&nobody, &s.facts(&me)).is_empty());
    }
}

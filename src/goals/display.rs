//! How the goal manager's decisions and submissions print in the trace
//! (`[goals] submit …`): the words the transcripts and their tests read.

use super::{Decision, Submission};
use crate::owq::Quantifier;
use std::fmt;

impl fmt::Display for Submission {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Submission::Goal { atom, reward, .. } => write!(f, "goal {atom} [{reward}]"),
            Submission::Referent { find, then } => write!(
                f,
                "{}; then {}",
                Submission::Owqg((**find).clone()),
                Submission::Owqg((**then).clone())
            ),
            Submission::Owqg(o) => {
                let q = match o.quantifier {
                    Quantifier::Forall => "forall",
                    Quantifier::Exists => "exists",
                };
                let over: Vec<String> = o.over.iter().map(|(v, t)| format!("?{v} - {t}")).collect();
                let facts: Vec<String> = o.facts.iter().map(ToString::to_string).collect();
                let goals: Vec<String> = o
                    .goals
                    .iter()
                    .map(|g| format!("{} [{}]", g.template, g.reward.unwrap_or(0.0)))
                    .collect();
                let within: String = o.within.iter().map(|w| format!(" within {w}")).collect();
                write!(
                    f,
                    "owqg {q} ({}){within} sense ?{} - {} closure {} facts ({}) goals ({})",
                    over.join(" "),
                    o.sense.0,
                    o.sense.1,
                    o.closure,
                    facts.join(" "),
                    goals.join(" ")
                )
            }
        }
    }
}

impl fmt::Display for Decision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Decision::Ask(q) => write!(f, "ask {q}"),
            Decision::AskAgain(q) => write!(f, "ask again {q}"),
            Decision::Commit(g) => write!(f, "commit {g}"),
            Decision::Say(s) => write!(f, "say {s}"),
            Decision::Submit { key, submission } => write!(f, "submit {key}: {submission}"),
            Decision::Withdraw { key } => write!(f, "withdraw {key}"),
            Decision::Learn { fact, .. } => write!(f, "learn {fact}"),
            Decision::Deadline(s) => write!(f, "deadline {s} s"),
            Decision::Declare { name, parent } => write!(f, "type {name} - {parent}"),
            Decision::Object { name, type_name } => write!(f, "object {name} - {type_name}"),
        }
    }
}

//! Language understanding and generation: tokenizer, lexicon, chart parser,
//! references, templates.
//!
//! The stages, each with a printable result:
//!
//! ```text
//! text ─▶ token::tokenize ─▶ sentences (split at . ? ! ;) ─▶ vocative
//!      ─▶ chart::parse (lexicon + guesses) ─▶ modifiers pulled out
//!      ─▶ discourse::Discourse::resolve (pronouns, places) ─▶ Utterance
//! ```
//!
//! Understanding never fails as a whole: a sentence the grammar cannot
//! cover becomes [`Sentence::NotUnderstood`] naming the words it could not
//! use, and the rest of the turn goes on.

pub mod category;
pub mod chart;
pub mod discourse;
pub mod generate;
pub mod lexicon;
pub mod pattern;
pub mod sem;
pub mod token;

use crate::source::SourceId;
use chart::{ChartLimits, ChartResult, Derivation, Edge};
use discourse::{Discourse, EntityKind, Participants, PlaceMap, Resolution};
use lexicon::Lexicon;
use sem::Sem;
use std::fmt;
use token::{Token, TokenKind};

/// One understood sentence: the paper's `UtteranceType(α, β, φ, M)` plus
/// what the parser guessed and how references were resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Utterance {
    /// `stmt`, `instr`, `question`, `ack`…
    pub kind: String,
    /// α.
    pub speaker: Sem,
    /// β.
    pub listener: Sem,
    /// φ, with references resolved.
    pub semantics: Sem,
    /// M, sorted.
    pub modifiers: Vec<Sem>,
    /// Guesses about unknown words (`guessed(cmdrZ, name)`).
    pub guesses: Vec<Sem>,
    /// φ before references were resolved.
    pub surface: Sem,
    /// The derivation that won.
    pub derivation: String,
    /// How references were resolved.
    pub resolutions: Vec<Resolution>,
    /// A vocative that opened the sentence ("Cindy, …").
    pub vocative: Option<Sem>,
    /// The sentence as written, for replies that quote it.
    pub text: String,
}

impl Utterance {
    /// `stmt(cmdrX, self, needs(cmdrZ, medkit), {really})`.
    pub fn pattern(&self) -> Sem {
        Sem::app(
            &self.kind,
            vec![
                self.speaker.clone(),
                self.listener.clone(),
                self.semantics.clone(),
                Sem::Set(self.modifiers.clone()),
            ],
        )
    }
}

impl fmt::Display for Utterance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.pattern())
    }
}

/// The word of a pronoun the discourse could not resolve, if the meaning
/// still has one (`pro(one)`).
fn unresolved_pronoun(sem: &Sem) -> Option<String> {
    match sem {
        Sem::App(f, args) if f == "pro" => match args.as_slice() {
            [Sem::Sym(word)] => Some(word.clone()),
            _ => None,
        },
        Sem::App(_, args) | Sem::Set(args) => args.iter().find_map(unresolved_pronoun),
        Sem::Lam(_, body) => unresolved_pronoun(body),
        _ => None,
    }
}

/// One sentence of a turn.
#[derive(Clone, Debug, PartialEq)]
pub enum Sentence {
    /// Parsed and resolved.
    Understood(Box<Utterance>),
    /// The grammar could not cover it.
    NotUnderstood {
        /// The sentence as written.
        text: String,
        /// The parts it could not use, as written.
        unusable: Vec<String>,
        /// Why, for the trace.
        reason: String,
    },
}

/// Everything understanding produced for one turn.
#[derive(Clone, Debug, PartialEq)]
pub struct Turn {
    /// The tokens of the whole turn.
    pub tokens: Vec<Token>,
    /// Its sentences in order.
    pub sentences: Vec<Sentence>,
}

/// The fixed inputs of understanding.
pub struct Understander<'a> {
    /// The lexicon.
    pub lexicon: &'a Lexicon,
    /// What the robot knows of the map.
    pub places: &'a dyn PlaceMap,
    /// Parser limits.
    pub limits: ChartLimits,
}

impl Understander<'_> {
    /// Understands one turn of `who.speaker` addressed (by default) to
    /// `who.listener`, updating the discourse model.
    pub fn understand(
        &self,
        text: &str,
        source: SourceId,
        who: &Participants,
        discourse: &mut Discourse,
    ) -> Turn {
        let tokens = token::tokenize(text, source);
        let mut who = who.clone();
        let mut sentences = Vec::new();
        for (words, end) in split_sentences(&tokens) {
            if words.is_empty() {
                continue;
            }
            sentences.push(self.sentence(text, &words, end, &mut who, discourse));
        }
        Turn { tokens, sentences }
    }

    fn sentence(
        &self,
        text: &str,
        words: &[Token],
        end: Option<&Token>,
        who: &mut Participants,
        discourse: &mut Discourse,
    ) -> Sentence {
        let (vocative, body) = self.vocative(words);
        if let Some(v) = &vocative {
            who.listener = v.clone();
        }
        let body: Vec<Token> = body
            .iter()
            .filter(|t| !(t.kind == TokenKind::Punct && t.text == ","))
            .cloned()
            .collect();
        match chart::parse(&body, self.lexicon, &self.limits) {
            ChartResult::Parsed { edge, mood } => {
                let question = end.is_some_and(|t| t.text == "?");
                let kind = if question && mood == "stmt" {
                    "question".to_string()
                } else {
                    mood
                };
                let mut u = self.utterance(&edge, kind, vocative, who, discourse);
                u.text = slice(text, words);
                // "Get one for him." with nothing mentioned: "one" stands
                // for nothing, and the sentence cannot be acted on.
                if let Some(word) = unresolved_pronoun(&u.semantics) {
                    return Sentence::NotUnderstood {
                        text: u.text,
                        reason: format!("\"{word}\" refers to nothing mentioned"),
                        unusable: vec![word],
                    };
                }
                self.remember_wordings(
                    &edge,
                    &u,
                    &Said {
                        text,
                        tokens: &body,
                    },
                    discourse,
                );
                Sentence::Understood(Box::new(u))
            }
            ChartResult::Failed { unusable, reason } => Sentence::NotUnderstood {
                text: slice(text, words),
                unusable: unusable
                    .iter()
                    .map(|&(s, e)| slice(text, &body[s..e.min(body.len())]))
                    .collect(),
                reason,
            },
        }
    }

    /// Keeps how the sentence worded its things and places: each type noun
    /// (with its number) and each place description it resolved, so a
    /// reply can say them back in the teammate's words.
    fn remember_wordings(
        &self,
        edge: &Edge,
        u: &Utterance,
        said: &Said<'_>,
        discourse: &mut Discourse,
    ) {
        for leaf in edge.leaves() {
            let (
                Derivation::Leaf {
                    family: Some(family),
                    guess: None,
                    ..
                },
                Sem::Sym(_),
            ) = (&leaf.derivation, &leaf.sem)
            else {
                continue;
            };
            if self.lexicon.referent_kind(family) != Some("type") {
                continue;
            }
            let plural = self
                .lexicon
                .inflections()
                .iter()
                .any(|(_, _, target)| target == family);
            let words = said.words(leaf);
            discourse.word(leaf.sem.clone(), discourse::Wording { words, plural });
        }
        let kinds = self.lexicon.place_kinds();
        for r in &u.resolutions {
            // A description relative to who speaks ("the room you are in")
            // is not said back: it would name another place in the
            // robot's mouth.
            let described = match r.from.functor() {
                Some(("the", [inner])) => {
                    discourse::place_description(inner, kinds).is_some_and(|d| {
                        !d.constraints
                            .iter()
                            .any(|c| matches!(c, discourse::PlaceConstraint::Contains(_)))
                    })
                }
                _ => false,
            };
            if let Some(np) = described.then(|| edge_of(edge, &r.from)).flatten() {
                let words = said.words(np);
                discourse.word(
                    r.to.clone(),
                    discourse::Wording {
                        words,
                        plural: false,
                    },
                );
            }
        }
    }

    /// "Cindy, …": a proper name first, then a comma.
    fn vocative<'t>(&self, words: &'t [Token]) -> (Option<Sem>, &'t [Token]) {
        let Some(comma) = words.iter().position(|t| t.text == ",") else {
            return (None, words);
        };
        if comma == 0 || comma > 3 {
            return (None, words);
        }
        let form = words[..comma]
            .iter()
            .map(Token::lower)
            .collect::<Vec<_>>()
            .join(" ");
        match self.lexicon.lookup(&form).iter().find(|e| e.proper) {
            Some(entry) => (Some(entry.sem.clone()), &words[comma + 1..]),
            None => (None, words),
        }
    }

    fn utterance(
        &self,
        edge: &Edge,
        kind: String,
        vocative: Option<Sem>,
        who: &Participants,
        discourse: &mut Discourse,
    ) -> Utterance {
        let mut modifiers = Vec::new();
        let surface = pull_modifiers(&edge.sem, &mut modifiers).canonical();
        modifiers.sort_by_key(|m| m.to_string());
        modifiers.dedup();
        let (semantics, resolutions) =
            discourse.resolve(&surface, who, self.places, self.lexicon.place_kinds());
        self.mention(edge, &semantics, &resolutions, discourse);
        Utterance {
            kind,
            speaker: who.speaker.clone(),
            listener: who.listener.clone(),
            semantics,
            modifiers,
            guesses: self.guesses_left(edge),
            surface,
            derivation: edge.to_string(),
            resolutions,
            vocative,
            text: String::new(),
        }
    }

    /// The guesses made for unknown words, except a noun the robot's map
    /// names as one of its places ("the depot"): that word is known.
    fn guesses_left(&self, edge: &Edge) -> Vec<Sem> {
        edge.guesses
            .iter()
            .filter(|g| match g.functor() {
                Some(("guessed", [Sem::Sym(word), Sem::Sym(kind)])) if kind == "noun" => {
                    self.places.kind_of(word).is_none()
                }
                _ => true,
            })
            .cloned()
            .collect()
    }

    /// Brings the sentence's names and types into the discourse, in order,
    /// then what its pronouns referred to (the most salient now).
    fn mention(
        &self,
        edge: &Edge,
        semantics: &Sem,
        resolutions: &[Resolution],
        discourse: &mut Discourse,
    ) {
        for leaf in edge.leaves() {
            let Derivation::Leaf {
                guess,
                family,
                proper,
                ..
            } = &leaf.derivation
            else {
                continue;
            };
            let Sem::Sym(id) = &leaf.sem else {
                continue;
            };
            if *proper || guess.as_deref() == Some("name") {
                let sort = leaf.guesses.iter().find_map(|g| match g.functor() {
                    Some((kind, [who])) if who == &leaf.sem && self.lexicon.is_title_kind(kind) => {
                        Some(kind.to_string())
                    }
                    _ => None,
                });
                discourse.mention_person(leaf.sem.clone(), sort);
                continue;
            }
            let kind =
                if self.lexicon.place_kinds().contains(id) || self.places.kind_of(id).is_some() {
                    Some(EntityKind::Place)
                } else {
                    match family
                        .as_deref()
                        .and_then(|f| self.lexicon.referent_kind(f))
                    {
                        Some("type") => Some(EntityKind::Type),
                        Some("person") => Some(EntityKind::Person),
                        _ => None,
                    }
                };
            if let Some(kind) = kind {
                discourse.mention(leaf.sem.clone(), kind);
            }
        }
        for r in resolutions {
            if let Some(e) = discourse.entities().iter().find(|e| e.id == r.to).cloned() {
                discourse.mention(e.id, e.kind);
            }
        }
        // The subject stays the most salient thing ("Medkits are white boxes
        // with a red cross. It looks like …": "it" is the medkit).
        if let Some((_, [subject, ..])) = semantics.functor()
            && let Some(e) = discourse
                .entities()
                .iter()
                .find(|e| e.id == *subject)
                .cloned()
        {
            discourse.mention(e.id, e.kind);
        }
    }
}

/// `modified(really, P)` anywhere → `P`, with `really` collected.
fn pull_modifiers(sem: &Sem, out: &mut Vec<Sem>) -> Sem {
    match sem {
        Sem::App(f, args) if f == "modified" && args.len() == 2 => {
            out.push(args[0].clone());
            pull_modifiers(&args[1], out)
        }
        Sem::App(f, args) => Sem::App(
            f.clone(),
            args.iter().map(|a| pull_modifiers(a, out)).collect(),
        ),
        Sem::Set(items) => Sem::Set(items.iter().map(|a| pull_modifiers(a, out)).collect()),
        Sem::Lam(v, b) => Sem::Lam(v.clone(), Box::new(pull_modifiers(b, out))),
        other => other.clone(),
    }
}

/// Splits at `.`, `?`, `!`, `;`, returning each sentence's tokens and its
/// end mark.
fn split_sentences(tokens: &[Token]) -> Vec<(Vec<Token>, Option<&Token>)> {
    let mut out = Vec::new();
    let mut current = Vec::new();
    for t in tokens {
        if t.kind == TokenKind::Punct && matches!(t.text.as_str(), "." | "?" | "!" | ";") {
            out.push((std::mem::take(&mut current), Some(t)));
        } else {
            current.push(t.clone());
        }
    }
    if !current.is_empty() {
        out.push((current, None));
    }
    out
}

/// A sentence as written and its tokens, for the words under an edge.
struct Said<'a> {
    text: &'a str,
    tokens: &'a [Token],
}

impl Said<'_> {
    /// The words under `edge` as written, the first letter lowered when
    /// they open the sentence.
    fn words(&self, edge: &Edge) -> String {
        let end = edge.end.min(self.tokens.len());
        let words = slice(self.text, &self.tokens[edge.start.min(end)..end]);
        if edge.start > 0 {
            return words;
        }
        let mut chars = words.chars();
        chars
            .next()
            .map(|c| c.to_lowercase().chain(chars).collect())
            .unwrap_or_default()
    }
}

/// The outermost edge of the derivation whose meaning (modifiers pulled
/// out) is `target`.
fn edge_of<'e>(edge: &'e Edge, target: &Sem) -> Option<&'e Edge> {
    if pull_modifiers(&edge.sem, &mut Vec::new()).canonical() == *target {
        return Some(edge);
    }
    match &edge.derivation {
        Derivation::Leaf { .. } => None,
        Derivation::Binary { left, right, .. } => {
            edge_of(left, target).or_else(|| edge_of(right, target))
        }
        Derivation::Unary { child, .. } => edge_of(child, target),
    }
}

/// The text from the first to the last token, as written.
fn slice(text: &str, tokens: &[Token]) -> String {
    match (tokens.first(), tokens.last()) {
        (Some(a), Some(b)) => text
            .get(a.span.start as usize..b.span.end as usize)
            .unwrap_or("")
            .to_string(),
        _ => String::new(),
    }
}

impl fmt::Display for Turn {
    /// The stage-by-stage trace of a turn.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "tokens: {}", token::dump(&self.tokens))?;
        for s in &self.sentences {
            match s {
                Sentence::Understood(u) => {
                    writeln!(f, "parse: {}", u.derivation)?;
                    if let Some(v) = &u.vocative {
                        writeln!(f, "vocative: {v}")?;
                    }
                    for g in &u.guesses {
                        writeln!(f, "guess: {g}")?;
                    }
                    writeln!(
                        f,
                        "surface: {} {}",
                        u.surface,
                        Sem::Set(u.modifiers.clone())
                    )?;
                    for r in &u.resolutions {
                        writeln!(f, "reference: {r}")?;
                    }
                    writeln!(f, "utterance: {u}")?;
                }
                Sentence::NotUnderstood {
                    text,
                    unusable,
                    reason,
                } => {
                    writeln!(
                        f,
                        "not understood: {text:?} ({reason}); unusable: {unusable:?}"
                    )?;
                }
            }
        }
        Ok(())
    }
}

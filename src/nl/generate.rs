//! Generation: templates from `section generation { … }` in kb/ turn
//! utterances, conclusions and requests into English.
//!
//! Entries (terms of the rule language):
//!
//! | entry | meaning |
//! |---|---|
//! | `ack(stmt(_, _, needs(G, X), {really}), "Okay. Understood. {the:G} really needs {a:X}.").` | how to acknowledge an utterance |
//! | `ask(itk(self, goal(self, have(H, X), _)), "Should I get {one:X} for {obj:H}?").` | how to ask about an intention to know |
//! | `say(goal(self, have(H, X), _), "Okay. I will get {one:X} for {obj:H}.").` | how to announce a conclusion |
//! | `fail(not_understood(T), "I did not understand \"{text:T}\".").` | how to report a failure |
//! | `noun(medkit, "medkit").` | the word for a type |
//! | `noun(box, "box", "boxes").` | the word for a type and its plural (without one, the plural is the word and "s") |
//! | `person(commander, "commander", he, him).` | how to refer to someone with a title |
//! | `pronouns(female, she, her).` | the pronouns for people a belief `gender(P, female)` says it of; `pronouns(person, they, them)` for any other person (a title's own pronouns come before it) |
//! | `silent(itk(self, goal(self, have(_, _), _))).` | an intention to know the robot settles by reasoning, never asks |
//! | `verb(be, "is", "are", "am").` | a verb's forms: third person singular, plural (and "you"), first person singular |
//!
//! Slots `{how:Var}` refer to the pattern's variables: `a` ("a medkit"),
//! `the` ("the commander"), `one` ("one" when the type is the most salient,
//! else "a medkit"), `subj`/`obj` (a pronoun when the referent is salient,
//! else a description), `text` (a string as it is), `noun` (the bare word
//! for a type: "medkit"), `nouns` (its plural: "medkits"), `count` (a
//! number in words: "two"), `name` (how to address someone: "Commander Z"),
//! `place` (a place: a `say(place(P), …)` template, "room 3", "the
//! hallway"), `said` (a thing as the teammate called it, in their number:
//! "survivors", "a survivor"; else as `a`), `said_place` (a place as the
//! teammate described it: "the kitchenette"; else as `place`),
//! `verb:Var:lemma` (the verb agreeing with Var: "I need", "you
//! need", "he needs").
//! The first template of
//! a kind whose pattern matches wins, so specific templates go first.

use super::discourse::Discourse;
use super::pattern::{Bindings, match_term};
use super::sem::Sem;
use crate::diag::Diagnostic;
use crate::syntax::kb::ast::{Section, Term, TermKind};
use std::collections::BTreeMap;

/// What a template is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum TemplateKind {
    /// Acknowledging an utterance.
    Ack,
    /// Asking a question for an intention to know.
    Ask,
    /// Announcing a conclusion.
    Say,
    /// Reporting a failure.
    Fail,
}

/// One piece of a template's text.
#[derive(Clone, Debug, PartialEq)]
enum Piece {
    Text(String),
    /// `{how:Var}`, or `{verb:Var:lemma}` (the verb agreeing with Var).
    Slot {
        how: String,
        var: String,
        arg: Option<String>,
    },
}

/// The forms of a verb by person and number (`verb(need, "needs", "need")`,
/// `verb(be, "is", "are", "am")`).
#[derive(Clone, Debug, PartialEq)]
struct VerbForms {
    third_singular: String,
    plural: String,
    first_singular: Option<String>,
}

/// A template.
#[derive(Clone, Debug)]
struct Template {
    kind: TemplateKind,
    pattern: Term,
    pieces: Vec<Piece>,
}

/// How to refer to people with a title.
#[derive(Clone, Debug, PartialEq)]
struct PersonForm {
    noun: String,
    subject: String,
    object: String,
}

/// Who is who, for referring expressions.
pub struct RefContext<'a> {
    /// Salience.
    pub discourse: &'a Discourse,
    /// Titles of people (`cmdrZ` → `commander`).
    pub titles: &'a BTreeMap<String, String>,
    /// Names of people without a title (`bob` → `Bob`).
    pub names: &'a BTreeMap<String, String>,
    /// Declared genders of people (`ann` → `female`, from the beliefs'
    /// `gender(ann, female)`), for their pronouns.
    pub genders: &'a BTreeMap<String, String>,
    /// Everyone the beliefs say is a person (`human(ann)`), so that a
    /// person is never "it".
    pub people: &'a std::collections::BTreeSet<String>,
    /// The robot itself (`self`).
    pub me: Sem,
    /// Whom the robot is talking to.
    pub you: Sem,
}

/// The loaded templates and word choices.
#[derive(Clone, Debug, Default)]
pub struct Generator {
    templates: Vec<Template>,
    nouns: BTreeMap<String, String>,
    /// Plurals declared by `noun/3`.
    plurals: BTreeMap<String, String>,
    people: BTreeMap<String, PersonForm>,
    /// Pronouns by gender (`female` → she/her; `person`: the default).
    pronouns: BTreeMap<String, (String, String)>,
    silent: Vec<Term>,
    verbs: BTreeMap<String, VerbForms>,
}

/// The gender a `pronouns` entry names for people with none declared.
const DEFAULT_GENDER: &str = "person";

const SLOTS: [&str; 14] = [
    "a",
    "the",
    "one",
    "subj",
    "obj",
    "text",
    "noun",
    "nouns",
    "count",
    "name",
    "verb",
    "place",
    "said",
    "said_place",
];

impl Generator {
    /// Loads every `section generation` among `sections`.
    pub fn load(sections: &[&Section]) -> (Generator, Vec<Diagnostic>) {
        let mut g = Generator::default();
        let mut diagnostics = Vec::new();
        for term in sections
            .iter()
            .filter(|s| s.name.name == "generation")
            .flat_map(|s| &s.entries)
        {
            if let Err(d) = g.entry(term) {
                diagnostics.push(d);
            }
        }
        (g, diagnostics)
    }

    fn entry(&mut self, term: &Term) -> Result<(), Diagnostic> {
        let bad = |message: &str| {
            Diagnostic::error("E0811", message.to_string())
                .with_primary(term.span, "this entry")
                .with_help("entries are ack/2, ask/2, say/2, fail/2 (pattern, \"text\"), noun/2 or noun/3, person/4, pronouns/3, verb/3, verb/4 and silent/1")
        };
        let TermKind::Compound { functor, args } = &term.kind else {
            return Err(bad(
                "a generation entry must be a term such as `noun(medkit, \"medkit\")`",
            ));
        };
        let text = |t: &Term| match &t.kind {
            TermKind::String(s) | TermKind::Symbol(s) => Some(s.clone()),
            _ => None,
        };
        let kind = match functor.name.as_str() {
            "ack" => Some(TemplateKind::Ack),
            "ask" => Some(TemplateKind::Ask),
            "say" => Some(TemplateKind::Say),
            "fail" => Some(TemplateKind::Fail),
            _ => None,
        };
        match (kind, functor.name.as_str(), args.as_slice()) {
            (Some(kind), _, [pattern, body]) => {
                let body = text(body).ok_or_else(|| bad("the template text must be a string"))?;
                let pieces = parse_template(&body).map_err(|m| bad(&m))?;
                self.templates.push(Template {
                    kind,
                    pattern: pattern.clone(),
                    pieces,
                });
            }
            (None, "silent", [pattern]) => self.silent.push(pattern.clone()),
            (None, "verb", [lemma, third, plural, rest @ ..]) if rest.len() <= 1 => {
                let (Some(lemma), Some(third), Some(plural)) =
                    (text(lemma), text(third), text(plural))
                else {
                    return Err(bad("write `verb(need, \"needs\", \"need\")`"));
                };
                let first_singular = match rest {
                    [first] => {
                        Some(text(first).ok_or_else(|| bad("a verb form must be a string"))?)
                    }
                    _ => None,
                };
                self.verbs.insert(
                    lemma,
                    VerbForms {
                        third_singular: third,
                        plural,
                        first_singular,
                    },
                );
            }
            (None, "noun", [ty, word]) => {
                let (Some(ty), Some(word)) = (text(ty), text(word)) else {
                    return Err(bad("write `noun(type, \"word\")`"));
                };
                self.nouns.insert(ty, word);
            }
            (None, "noun", [ty, word, plural]) => {
                let (Some(ty), Some(word), Some(plural)) = (text(ty), text(word), text(plural))
                else {
                    return Err(bad("write `noun(type, \"word\", \"plural\")`"));
                };
                self.nouns.insert(ty.clone(), word);
                self.plurals.insert(ty, plural);
            }
            (None, "person", [kind, noun, subject, object]) => {
                let (Some(kind), Some(noun), Some(subject), Some(object)) =
                    (text(kind), text(noun), text(subject), text(object))
                else {
                    return Err(bad("write `person(commander, \"commander\", he, him)`"));
                };
                self.people.insert(
                    kind,
                    PersonForm {
                        noun,
                        subject,
                        object,
                    },
                );
            }
            (None, "pronouns", [gender, subject, object]) => {
                let (Some(gender), Some(subject), Some(object)) =
                    (text(gender), text(subject), text(object))
                else {
                    return Err(bad("write `pronouns(female, she, her)`"));
                };
                self.pronouns.insert(gender, (subject, object));
            }
            _ => {
                return Err(bad(&format!(
                    "unknown generation entry `{}/{}`",
                    functor.name,
                    args.len()
                )));
            }
        }
        Ok(())
    }

    /// The gender whose pronouns include `word` ("she" → `female`), when
    /// exactly one declared gender other than the default has it: a
    /// pronoun used about a named person says their gender.
    pub fn gender_of_pronoun(&self, word: &str) -> Option<&str> {
        let mut found = self
            .pronouns
            .iter()
            .filter(|(g, (subject, object))| {
                g.as_str() != DEFAULT_GENDER
                    && (subject.eq_ignore_ascii_case(word) || object.eq_ignore_ascii_case(word))
            })
            .map(|(g, _)| g.as_str());
        let first = found.next()?;
        found.next().is_none().then_some(first)
    }

    /// Whether `question` is an intention to know the KB keeps unasked
    /// (`silent(…)`): one the robot settles by its own reasoning.
    pub fn is_silent(&self, question: &Sem) -> bool {
        self.silent
            .iter()
            .any(|p| match_term(p, question, &mut Bindings::new()))
    }

    /// Renders the first template of `kind` matching `value`.
    pub fn render(&self, kind: TemplateKind, value: &Sem, ctx: &RefContext<'_>) -> Option<String> {
        self.templates
            .iter()
            .filter(|t| t.kind == kind)
            .find_map(|t| {
                let mut b = Bindings::new();
                if !match_term(&t.pattern, value, &mut b) {
                    return None;
                }
                // How each variable was last said, so that a verb agrees
                // with the words its subject became ("the captain needs",
                // "they need").
                let mut said: BTreeMap<&str, String> = BTreeMap::new();
                let mut text = String::new();
                for (i, p) in t.pieces.iter().enumerate() {
                    match p {
                        Piece::Text(s) => text.push_str(s),
                        Piece::Slot { how, var, arg } => {
                            let Some(v) = b.get(var) else {
                                text.push_str(&format!("{{{var}}}"));
                                continue;
                            };
                            let words = match arg {
                                Some(lemma) => {
                                    let subject = said.get(var.as_str()).cloned().or_else(|| {
                                        self.said_later(&t.pieces[i + 1..], var, v, ctx)
                                    });
                                    self.agree(lemma, v, subject.as_ref(), ctx)
                                }
                                None if how == "place" => self.place(v, ctx),
                                None if how == "said" => self.said(v, ctx),
                                None if how == "said_place" => self.said_place(v, ctx),
                                None if how == "nouns" => self.plural(v),
                                None if how == "count" => number_in_words(v),
                                None => self.refer(how, v, ctx),
                            };
                            if arg.is_none() {
                                said.insert(var, words.clone());
                            }
                            text.push_str(&words);
                        }
                    }
                }
                Some(capitalise_sentences(&text))
            })
    }

    /// The plural of a type's word: declared by `noun/3`, else the word
    /// and "s".
    fn plural(&self, ty: &Sem) -> String {
        match ty {
            Sem::Sym(s) if self.plurals.contains_key(s) => self.plurals[s].clone(),
            _ => format!("{}s", self.noun(ty)),
        }
    }

    fn noun(&self, ty: &Sem) -> String {
        match ty {
            Sem::Sym(s) => self
                .nouns
                .get(s)
                .cloned()
                .unwrap_or_else(|| s.replace('_', " ")),
            Sem::Str(s) => s.clone(),
            other => other.to_string(),
        }
    }

    /// The words a later slot of the same variable becomes, for a verb
    /// said before its subject ("Where are they?").
    fn said_later(
        &self,
        rest: &[Piece],
        var: &str,
        v: &Sem,
        ctx: &RefContext<'_>,
    ) -> Option<String> {
        rest.iter().find_map(|p| match p {
            Piece::Slot {
                how,
                var: w,
                arg: None,
            } if w == var && how == "said" => Some(self.said(v, ctx)),
            Piece::Slot {
                how,
                var: w,
                arg: None,
            } if w == var && how != "place" && how != "said_place" => Some(self.refer(how, v, ctx)),
            _ => None,
        })
    }

    /// The form of verb `lemma` agreeing with its subject `v`: "I am",
    /// "you need", "he needs" (a verb without a `verb` entry adds "s").
    fn agree(
        &self,
        lemma: &str,
        v: &Sem,
        subject: Option<&String>,
        ctx: &RefContext<'_>,
    ) -> String {
        let forms = self.verbs.get(lemma);
        let is_plural_pronoun = subject.is_some_and(|w| w.eq_ignore_ascii_case("they"));
        if *v == ctx.me {
            forms
                .and_then(|f| f.first_singular.clone().or(Some(f.plural.clone())))
                .unwrap_or_else(|| lemma.to_string())
        } else if *v == ctx.you || is_plural_pronoun {
            forms.map_or_else(|| lemma.to_string(), |f| f.plural.clone())
        } else {
            forms.map_or_else(|| format!("{lemma}s"), |f| f.third_singular.clone())
        }
    }

    /// A thing as the teammate last called it, with the number they used
    /// ("survivors", "a survivor"); a thing they never named, as `a` says
    /// it ("a human").
    fn said(&self, v: &Sem, ctx: &RefContext<'_>) -> String {
        match ctx.discourse.wording(v) {
            Some(w) if w.plural => w.words.clone(),
            Some(w) => with_article(&w.words),
            None => self.refer("a", v, ctx),
        }
    }

    /// A place as the teammate described it ("the kitchenette", "the room
    /// at the end of the corridor"), else as `place` says it.
    fn said_place(&self, v: &Sem, ctx: &RefContext<'_>) -> String {
        match ctx.discourse.wording(v) {
            Some(w) => w.words.clone(),
            None => self.place(v, ctx),
        }
    }

    /// A place in words: the KB's `say(place(P), …)` template for it
    /// ("the room with the green door"), else a map name as a teammate
    /// says it ("room 3"), else "the" and its noun ("the hallway").
    fn place(&self, v: &Sem, ctx: &RefContext<'_>) -> String {
        let term = Sem::app("place", vec![v.clone()]);
        if let Some(words) = self.render(TemplateKind::Say, &term, ctx) {
            return lower_first(&words);
        }
        match v {
            Sem::Sym(s) => {
                let digits = s.trim_start_matches(|c: char| !c.is_ascii_digit());
                let stem = &s[..s.len() - digits.len()];
                if !digits.is_empty()
                    && !stem.is_empty()
                    && digits.chars().all(|c| c.is_ascii_digit())
                {
                    format!("{} {digits}", self.noun(&Sem::sym(stem)))
                } else {
                    format!("the {}", self.noun(v))
                }
            }
            other => format!("the {}", self.noun(other)),
        }
    }

    /// Whether someone else the dialogue knows has `v`'s title, so that
    /// "the commander" would not say which one is meant.
    fn title_shared(&self, v: &Sem, ctx: &RefContext<'_>) -> bool {
        let id = v.to_string();
        let Some(kind) = ctx.titles.get(&id) else {
            return false;
        };
        ctx.titles.iter().any(|(other, k)| {
            k == kind && *other != id && Sem::sym(other) != ctx.you && Sem::sym(other) != ctx.me
        })
    }

    /// The pronouns for a person: those of a declared gender, else those
    /// of their title, else the KB's default for people (`pronouns(person,
    /// they, them)`). `None` for what is not a person ("it").
    fn pronouns_of(
        &self,
        v: &Sem,
        titled: Option<&PersonForm>,
        ctx: &RefContext<'_>,
    ) -> Option<(String, String)> {
        let id = v.to_string();
        if let Some(p) = ctx.genders.get(&id).and_then(|g| self.pronouns.get(g)) {
            return Some(p.clone());
        }
        if let Some(p) = titled {
            return Some((p.subject.clone(), p.object.clone()));
        }
        let person = ctx.people.contains(&id) || ctx.names.contains_key(&id);
        person
            .then(|| self.pronouns.get(DEFAULT_GENDER).cloned())
            .flatten()
            .or_else(|| person.then(|| ("they".to_string(), "them".to_string())))
    }

    fn refer(&self, how: &str, v: &Sem, ctx: &RefContext<'_>) -> String {
        if *v == ctx.me {
            return if how == "obj" {
                "me".into()
            } else {
                "I".into()
            };
        }
        // Addressing someone ("Here is the cup, Ann.") names them even
        // when they are the one spoken to.
        if *v == ctx.you && how != "name" {
            return "you".into();
        }
        if let Some(name) = ctx.names.get(&v.to_string())
            && !ctx.titles.contains_key(&v.to_string())
            && !matches!(how, "subj" | "obj")
        {
            return name.clone();
        }
        let person = ctx
            .titles
            .get(&v.to_string())
            .and_then(|k| self.people.get(k).map(|p| (k, p)));
        let salient = ctx.discourse.is_salient(v);
        if salient
            && matches!(how, "subj" | "obj")
            && let Some((subject, object)) = self.pronouns_of(v, person.map(|(_, p)| p), ctx)
        {
            return if how == "subj" { subject } else { object };
        }
        // A person without a title, not salient: by name ("for Ben").
        let id = v.to_string();
        if person.is_none() && how != "noun" && how != "text" {
            if let Some(name) = ctx.names.get(&id) {
                return name.clone();
            }
            if ctx.people.contains(&id) {
                return capitalise_first(&id);
            }
        }
        match (how, person) {
            ("noun", _) => self.noun(v),
            ("name", Some((_, p))) => address(&p.noun, &v.to_string()),
            ("name", None) => capitalise_first(&v.to_string()),
            ("text", _) => match v {
                Sem::Str(s) => s.clone(),
                other => other.to_string(),
            },
            ("subj", Some((_, p))) if salient => p.subject.clone(),
            ("obj", Some((_, p))) if salient => p.object.clone(),
            // A name when "the commander" could mean someone else.
            (_, Some((_, p))) if self.title_shared(v, ctx) => address(&p.noun, &v.to_string()),
            (_, Some((_, p))) => format!("the {}", p.noun),
            ("subj" | "obj", None) if salient => "it".into(),
            // "one": a new instance of a type the dialogue has mentioned.
            ("one", None) if ctx.discourse.entities().iter().any(|e| e.id == *v) => "one".into(),
            ("a" | "one", None) => with_article(&self.noun(v)),
            (_, None) => match v {
                Sem::Sym(s) if s.chars().next().is_some_and(char::is_uppercase) => s.clone(),
                _ => format!("the {}", self.noun(v)),
            },
        }
    }
}

/// `cmdrZ` with the title noun "commander" → "Commander Z": the title,
/// then what follows the id's lower-case prefix (the lexicon's `title`
/// entries make ids such as `cmdrZ`, `captB`).
fn address(title: &str, id: &str) -> String {
    let rest = id.trim_start_matches(|c: char| c.is_ascii_lowercase());
    if rest.is_empty() {
        capitalise_first(id)
    } else {
        format!("{} {rest}", capitalise_first(title))
    }
}

fn lower_first(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map(|c| c.to_lowercase().chain(chars).collect())
        .unwrap_or_default()
}

fn capitalise_first(word: &str) -> String {
    let mut chars = word.chars();
    chars
        .next()
        .map(|c| c.to_uppercase().chain(chars).collect())
        .unwrap_or_default()
}

fn with_article(noun: &str) -> String {
    let vowel = noun.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {noun}", if vowel { "an" } else { "a" })
}

/// Capitalises the first letter of the text and after `. `, `? `, `! `.
fn capitalise_sentences(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut upper = true;
    for c in text.chars() {
        if upper && c.is_alphabetic() {
            out.extend(c.to_uppercase());
            upper = false;
        } else {
            out.push(c);
            if matches!(c, '.' | '?' | '!') {
                upper = true;
            } else if !c.is_whitespace() && c != '"' {
                upper = false;
            }
        }
    }
    out
}

fn parse_template(text: &str) -> Result<Vec<Piece>, String> {
    let mut pieces = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find('{') {
        if open > 0 {
            pieces.push(Piece::Text(rest[..open].to_string()));
        }
        let after = &rest[open + 1..];
        let close = after
            .find('}')
            .ok_or("a `{` in the template text has no `}`")?;
        let slot = &after[..close];
        let (how, var) = slot
            .split_once(':')
            .ok_or_else(|| format!("slot `{{{slot}}}` must be `{{how:Var}}`, e.g. `{{a:X}}`"))?;
        if !SLOTS.contains(&how) {
            return Err(format!(
                "unknown slot kind `{how}`; use one of {}",
                SLOTS.join(", ")
            ));
        }
        let (var, arg) = match var.split_once(':') {
            Some((v, lemma)) if how == "verb" => (v, Some(lemma.to_string())),
            None if how == "verb" => {
                return Err(format!(
                    "slot `{{{slot}}}` must name its verb: `{{verb:Subject:lemma}}`, e.g. `{{verb:G:need}}`"
                ));
            }
            _ => (var, None),
        };
        pieces.push(Piece::Slot {
            how: how.to_string(),
            var: var.to_string(),
            arg,
        });
        rest = &after[close + 1..];
    }
    if !rest.is_empty() {
        pieces.push(Piece::Text(rest.to_string()));
    }
    Ok(pieces)
}

/// A count as a listener hears it: "two" to "twelve" in words, larger
/// numbers in digits.
fn number_in_words(n: &Sem) -> String {
    const WORDS: [&str; 13] = [
        "no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
        "eleven", "twelve",
    ];
    match n {
        Sem::Int(k) if (0..=12).contains(k) => WORDS[*k as usize].to_string(),
        other => other.to_string(),
    }
}

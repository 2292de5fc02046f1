//! The dialogue component: pragmatic rules and discourse state.
//!
//! One turn goes: understanding ([`crate::nl`]) → for each sentence, the
//! parser's guesses and the pragmatic rules' effects become belief updates
//! → the belief engine's changes are read back: a new `itk(self, Q)` is a
//! question to ask, a new `goal(self, …)` a commitment to announce → the
//! generation templates say it. The dialogue state remembers the questions
//! asked and not yet answered (so "Yes." can confirm the pending one), who
//! spoke last and to whom.

pub mod answer;
mod background;
pub mod beliefs;
pub mod pragmatics;
mod report;

use crate::diag::Diagnostic;
use crate::nl::chart::ChartLimits;
use crate::nl::discourse::{Discourse, EntityKind, Participants, PlaceMap};
use crate::nl::generate::{Generator, RefContext, TemplateKind};
use crate::nl::lexicon::Lexicon;
use crate::nl::sem::Sem;
use crate::nl::{Sentence, Turn, Understander, Utterance};
use crate::source::SourceId;
use crate::syntax::kb::ast::{Ident, Item, KbFile, PragmaticRule, Section, Term, TermKind};
use answer::Situation;
use beliefs::{BeliefChange, Beliefs, ChangeKind};
use pragmatics::{Heard, Update};
use report::report_pattern;
pub use report::{ReplyParts, SentenceReport, TurnReport};
use std::collections::{BTreeMap, BTreeSet};

/// What the dialogue needs from the KB: the lexicon, the templates and the
/// pragmatic rules.
#[derive(Clone, Debug, Default)]
pub struct DialogueKb {
    /// The lexicon.
    pub lexicon: Lexicon,
    /// The generation templates.
    pub generator: Generator,
    /// Pragmatic rules in file order.
    pub rules: Vec<PragmaticRule>,
}

impl DialogueKb {
    /// Collects the lexicon and generation sections and the pragmatic rules
    /// of parsed KB files.
    pub fn from_files(files: &[&KbFile]) -> (DialogueKb, Vec<Diagnostic>) {
        let mut sections: Vec<&Section> = Vec::new();
        let mut rules = Vec::new();
        for file in files {
            for item in &file.items {
                match item {
                    Item::Section(s) => sections.push(s),
                    Item::Pragmatic(r) => rules.push(r.as_ref().clone()),
                    _ => {}
                }
            }
        }
        let (lexicon, mut diagnostics) = Lexicon::load(&sections);
        let (generator, more) = Generator::load(&sections);
        diagnostics.extend(more);
        (
            DialogueKb {
                lexicon,
                generator,
                rules,
            },
            diagnostics,
        )
    }
}

/// The dialogue state.
#[derive(Clone, Debug, Default)]
pub struct DialogueState {
    /// Questions asked and not yet answered, oldest first.
    pub pending: Vec<Sem>,
    /// Every question ever asked (so none is asked twice).
    pub asked: Vec<Sem>,
    /// Whom each pending question was asked of: only they can answer it
    /// (a visitor's "Yes." does not confirm an offer made to a resident).
    pub asked_of: Vec<(Sem, Sem)>,
    /// Who spoke last, and to whom.
    pub last: Option<Participants>,
    /// Titles of people met (`cmdrZ` → `commander`), from the guesses.
    pub titles: BTreeMap<String, String>,
    /// Names of people met without a title (`bob` → `Bob`).
    pub names: BTreeMap<String, String>,
    /// Declared genders (`gender(ann, female)` in the beliefs), for the
    /// pronouns generation uses.
    pub genders: BTreeMap<String, String>,
    /// Everyone believed a person (`human(ann)`): never "it".
    pub people: BTreeSet<String>,
}

impl DialogueState {
    /// The pending questions `speaker` was asked (one asked before the
    /// robot knew who would answer is anyone's).
    pub fn pending_for(&self, speaker: &Sem) -> Vec<&Sem> {
        self.pending
            .iter()
            .filter(|q| {
                self.asked_of
                    .iter()
                    .find(|(asked, _)| asked == *q)
                    .is_none_or(|(_, whom)| whom == speaker)
            })
            .collect()
    }

    /// Who was asked `question`, when it is pending for someone else.
    fn asked_someone_else(&self, speaker: &Sem) -> Option<&Sem> {
        self.pending.iter().find_map(|q| {
            self.asked_of
                .iter()
                .find(|(asked, whom)| asked == q && whom != speaker)
                .map(|(_, whom)| whom)
        })
    }

    /// Remembers a question as asked of `whom` and waiting for an answer.
    fn ask(&mut self, question: &Sem, whom: Option<&Sem>) {
        self.asked.push(question.clone());
        self.pending.push(question.clone());
        self.asked_of.retain(|(q, _)| q != question);
        if let Some(whom) = whom {
            self.asked_of.push((question.clone(), whom.clone()));
        }
    }

    /// The facts pragmatic contexts can test when `speaker` speaks: the
    /// questions pending for them.
    fn facts(&self, speaker: &Sem) -> Vec<Sem> {
        let mut facts: Vec<Sem> = self
            .pending_for(speaker)
            .into_iter()
            .map(|q| Sem::app("pending", vec![q.clone()]))
            .collect();
        if let Some(p) = &self.last {
            facts.push(Sem::app("speaker", vec![p.speaker.clone()]));
            facts.push(Sem::app("addressee", vec![p.listener.clone()]));
        }
        facts
    }
}

/// A dialogue with one robot over a belief store.
pub struct Dialogue<'k, B: Beliefs> {
    kb: &'k DialogueKb,
    places: &'k dyn PlaceMap,
    /// The belief store.
    pub beliefs: B,
    /// The discourse model.
    pub discourse: Discourse,
    /// The dialogue state.
    pub state: DialogueState,
    me: Sem,
    current_speaker: Option<Sem>,
    answered: bool,
    /// Parser limits.
    pub limits: ChartLimits,
    /// Leave the announcement of the robot's own goals (`goal(self, …)`)
    /// to the caller: in the whole robot the goal manager decides whether
    /// a goal is pursued, so the robot promises only what it will do.
    pub defer_commitments: bool,
    /// What the robot can tell about itself (its place, what it does) for
    /// answering questions; the caller keeps it current.
    pub situation: Situation,
}

impl<'k, B: Beliefs> Dialogue<'k, B> {
    /// A new dialogue; the robot is `self`.
    pub fn new(kb: &'k DialogueKb, places: &'k dyn PlaceMap, beliefs: B) -> Dialogue<'k, B> {
        Dialogue {
            kb,
            places,
            beliefs,
            discourse: Discourse::default(),
            state: DialogueState::default(),
            me: Sem::sym("self"),
            current_speaker: None,
            answered: false,
            limits: ChartLimits::default(),
            defer_commitments: false,
            situation: Situation::default(),
        }
    }

    /// Handles one turn of `speaker`: understands it, takes in each
    /// sentence, then puts the reply line together.
    pub fn hear(&mut self, speaker: &Sem, text: &str, source: SourceId) -> TurnReport {
        let heard = self.understand(speaker, text, source);
        let mut turn = Gathered::default();
        for sentence in &heard.sentences {
            match sentence {
                Sentence::Understood(u) => self.take_understood(u, &mut turn),
                Sentence::NotUnderstood { text, unusable, .. } => {
                    let failure = self.not_understood(text, unusable);
                    turn.failures.push(failure);
                }
            }
        }
        if !turn.sentences.iter().any(|s| s.changed) {
            let known = std::mem::take(&mut turn.known);
            turn.failures.extend(known);
        }
        let reasked = self.reminder(speaker, &turn);
        let parts = self.reply_parts(&mut turn, reasked.as_ref());
        let replies: Vec<String> = parts.line_with(&[]).into_iter().collect();
        self.state.last = Some(Participants {
            speaker: speaker.clone(),
            listener: self.me.clone(),
        });
        TurnReport {
            heard,
            sentences: turn.sentences,
            questions: turn.questions,
            replies,
            parts,
        }
    }

    /// Parses and resolves the turn, with `speaker` talking to the robot.
    fn understand(&mut self, speaker: &Sem, text: &str, source: SourceId) -> Turn {
        let who = Participants {
            speaker: speaker.clone(),
            listener: self.me.clone(),
        };
        self.current_speaker = Some(speaker.clone());
        self.refresh_people();
        let understander = Understander {
            lexicon: &self.kb.lexicon,
            places: self.places,
            limits: self.limits,
        };
        understander.understand(text, source, &who, &mut self.discourse)
    }

    /// One understood sentence: its updates, what they concluded, the
    /// answers to its questions and how it is acknowledged.
    fn take_understood(&mut self, u: &Utterance, turn: &mut Gathered) {
        turn.unknown_words.extend(self.unknown_words(u));
        let report = self.sentence(u);
        if !report.changes.is_empty() {
            self.refresh_people();
        }
        self.read_changes(&report.changes, &mut turn.says, &mut turn.questions);
        for q in &report.asked {
            let answers = self.answer(q);
            turn.says.extend(answers);
        }
        let heard = report_pattern(&report);
        // An acknowledgement only for what changed something:
        // a hint heard again is "I knew that already.".
        let ack = if report.changed {
            self.render(TemplateKind::Ack, &heard)
        } else {
            None
        };
        match ack {
            Some(text) => turn.acks.push((text, heard)),
            None if !report.asked.is_empty() => {}
            // "Okay." only for what really changed something.
            None if report.changed => turn.generic = true,
            // Something already known, said beside news, goes
            // without remark; alone, the turn is told so.
            None if report.ruled && self.unchanged_text(&report).is_none() => {
                turn.known.push(self.gap(u, &report))
            }
            None => turn.failures.push(self.gap(u, &report)),
        }
        turn.sentences.push(report);
    }

    /// "I did not understand …", naming the parts it could not use.
    fn not_understood(&self, text: &str, unusable: &[String]) -> String {
        let part = if unusable.is_empty() {
            text.to_string()
        } else {
            unusable.join("\", \"")
        };
        let term = Sem::app("not_understood", vec![Sem::Str(part.clone())]);
        self.render(TemplateKind::Fail, &term)
            .unwrap_or_else(|| format!("I did not understand \"{part}\"."))
    }

    /// The question to ask again, if any. Each question is asked once; the
    /// open one is asked again only after answering the human's own
    /// question ("Where are you?"), as a reminder of what the robot waits
    /// for.
    fn reminder(&mut self, speaker: &Sem, turn: &Gathered) -> Option<Sem> {
        let answered = self.answered;
        self.answered = false;
        let only_asked =
            !turn.sentences.is_empty() && turn.sentences.iter().all(|s| !s.asked.is_empty());
        if turn.questions.is_empty() && !answered && only_asked && turn.failures.is_empty() {
            self.state.pending_for(speaker).first().cloned().cloned()
        } else {
            None
        }
    }

    /// The pieces of the reply line: the first acknowledgement (joined with
    /// the first question when the KB says how), conclusions, questions,
    /// the reminder and "Okay." when nothing else answers.
    fn reply_parts(&mut self, turn: &mut Gathered, reasked: Option<&Sem>) -> ReplyParts {
        let first_ack = std::mem::take(&mut turn.acks).into_iter().next();
        let mut parts = ReplyParts {
            ack: first_ack.as_ref().map(|(text, _)| text.clone()),
            says: std::mem::take(&mut turn.says),
            failures: std::mem::take(&mut turn.failures),
            unknown_words: std::mem::take(&mut turn.unknown_words),
            ..ReplyParts::default()
        };
        let heard = first_ack.as_ref().map(|(_, heard)| heard);
        for q in &turn.questions {
            self.put_question(q, heard, &mut parts);
        }
        if let Some(q) = reasked
            && let Some(text) = self.render(TemplateKind::Ask, q)
        {
            parts.reasked.push(text);
        }
        parts.okay = self.render(TemplateKind::Ack, &Sem::sym("understood"));
        if turn.generic {
            parts.generic = parts.okay.clone();
        }
        parts
    }

    /// One question of the turn into the reply: the acknowledgement and the
    /// first question after it are said as one sentence when the KB has an
    /// `ack(then(Heard, Q), …)` template for the pair ("Okay, should I get
    /// it for him?").
    fn put_question(&mut self, q: &Sem, heard: Option<&Sem>, parts: &mut ReplyParts) {
        let joined = heard
            .filter(|_| parts.questions.is_empty())
            .and_then(|heard| {
                let pair = Sem::app("then", vec![heard.clone(), q.clone()]);
                self.render(TemplateKind::Ack, &pair)
            });
        if let Some(text) = joined {
            parts.ack = Some(text);
        } else if let Some(text) = self.render(TemplateKind::Ask, q) {
            parts.questions.push(text);
        }
        self.mention_args(q);
    }

    /// Asks a question another component needs answered (the goal manager:
    /// `itk(self, looks(medkit))`, "What does it look like?"). Returns the
    /// text, or `None` when it was asked before or no template fits.
    pub fn ask(&mut self, question: &Sem) -> Option<String> {
        if self.state.asked.contains(question) {
            return None;
        }
        let text = self.render(TemplateKind::Ask, question)?;
        self.state.ask(question, self.current_speaker.as_ref());
        self.mention_args(question);
        Some(text)
    }

    /// Asks a question again although it was asked before: its answer
    /// proved wrong (the person was not where the robot was told).
    pub fn ask_again(&mut self, question: &Sem) -> Option<String> {
        self.state.asked.retain(|q| q != question);
        self.ask(question)
    }

    /// Says a conclusion or report another component made (the goal
    /// manager: `goal(self, have(cmdrZ, medkit), high)` → "Okay. I will
    /// get one for him.", `report(found(medkit))` → "I found a medkit.")
    /// with the KB's `say` templates; what it talks about becomes salient.
    /// `None` when no template fits.
    pub fn say(&mut self, value: &Sem) -> Option<String> {
        let text = self.phrase(value)?;
        self.mention_args(value);
        Some(text)
    }

    /// The text of `say(value)` without changing the discourse.
    pub fn phrase(&self, value: &Sem) -> Option<String> {
        self.render(TemplateKind::Say, value)
    }

    /// A line for each adjective the parser had to guess ("the magenta
    /// door"): what the robot believes of it stands on a word with no
    /// meaning, so the teammate hears which word it did not know. Guessed
    /// names ("Commander Z") and nouns ("a radio", a thing of a new type,
    /// which the open world allows) get none.
    fn unknown_words(&self, u: &Utterance) -> Vec<String> {
        u.guesses
            .iter()
            .filter_map(|g| match g.functor() {
                Some(("guessed", [word, kind])) if kind.as_sym() == Some("adjective") => {
                    let word = word.to_string().replace('_', " ");
                    let term = Sem::app("unknown_word", vec![Sem::Str(word.clone())]);
                    Some(
                        self.render(TemplateKind::Fail, &term)
                            .unwrap_or_else(|| format!("I do not know the word \"{word}\".")),
                    )
                }
                _ => None,
            })
            .collect()
    }

    /// What the KB says of this very utterance changing nothing ("Stop."
    /// with nothing to stop), if anything.
    fn unchanged_text(&self, report: &SentenceReport) -> Option<String> {
        let unchanged = Sem::app("unchanged", vec![report_pattern(report)]);
        self.render(TemplateKind::Fail, &unchanged)
    }

    /// What to say for an understood sentence that changed nothing: no
    /// question to answer ("Yes." when nothing was asked), no rule for it
    /// (the words are known, what they ask of the robot is not), or
    /// nothing new.
    fn gap(&self, u: &Utterance, report: &SentenceReport) -> String {
        // What the KB says of this very utterance changing nothing
        // ("Stop." with nothing to stop), before the general gaps.
        if let Some(text) = self.unchanged_text(report) {
            return text;
        }
        let text = Sem::Str(u.text.clone());
        let term = if report.ruled {
            Sem::app("nothing_new", vec![text])
        } else if u.kind == "ack"
            && let Some(whom) = self.state.asked_someone_else(&u.speaker)
            && self.state.pending_for(&u.speaker).is_empty()
        {
            Sem::app("asked_other", vec![whom.clone(), text])
        } else if u.kind == "ack" && self.state.pending.is_empty() {
            Sem::app("unasked", vec![u.semantics.clone(), text])
        } else {
            Sem::app("no_rule", vec![Sem::sym(&u.kind), text])
        };
        self.render(TemplateKind::Fail, &term)
            .unwrap_or_else(|| format!("I did not understand what to do with \"{}\".", u.text))
    }

    /// The answer to a question the human asked (`at(self, wh)`): what the
    /// robot's situation and beliefs say, or that it does not know.
    fn answer(&mut self, question: &Sem) -> Vec<String> {
        let mut candidates = self.situation.facts(&self.me);
        if self.situation == Situation::default() {
            // Nobody runs the robot (the dialogue alone): what it does is
            // the goals it has adopted.
            candidates.extend(self.adopted_goals());
        }
        let believed = Sem::app("bel", vec![self.me.clone(), question.clone()]);
        for fact in self.beliefs.query(&answer::question_pattern(&believed)) {
            if let Some(("bel", [_, content])) = fact.functor() {
                candidates.push(content.clone());
            }
        }
        let found = answer::answers(question, &candidates);
        if found.is_empty() {
            let unknown = Sem::app("unknown", vec![question.clone()]);
            return self.say(&unknown).into_iter().collect();
        }
        // Someone is in one place: the latest belief about it.
        let found: Vec<Sem> = match question.functor() {
            Some(("at", _)) => found.into_iter().take(1).collect(),
            _ => found,
        };
        found
            .iter()
            .filter_map(|f| self.say(&Sem::app("answer", vec![f.clone()])))
            .collect()
    }

    /// `doing(self, G)` for each goal `goal(self, G, _)` the robot believes.
    fn adopted_goals(&mut self) -> Vec<Sem> {
        let pattern = variables_pattern("goal", &[Some(self.me.clone()), None, None]);
        self.beliefs
            .query(&pattern)
            .into_iter()
            .filter_map(|g| match g.functor() {
                Some(("goal", [_, wanted, _])) => {
                    Some(Sem::app("doing", vec![self.me.clone(), wanted.clone()]))
                }
                _ => None,
            })
            .collect()
    }

    /// Who the beliefs say is a person, and their declared genders, for
    /// the pronouns generation picks.
    fn refresh_people(&mut self) {
        let humans = self.beliefs.query(&variables_pattern("human", &[None]));
        self.state.people = humans
            .iter()
            .filter_map(|h| match h.functor() {
                Some(("human", [who])) => Some(who.to_string()),
                _ => None,
            })
            .collect();
        let genders = self
            .beliefs
            .query(&variables_pattern("gender", &[None, None]));
        self.state.genders = genders
            .iter()
            .filter_map(|g| match g.functor() {
                Some(("gender", [who, gender])) => Some((who.to_string(), gender.to_string())),
                _ => None,
            })
            .collect();
    }

    fn sentence(&mut self, u: &Utterance) -> SentenceReport {
        let u = u.clone();
        let mut updates = Vec::new();
        for g in &u.guesses {
            match g.functor() {
                Some((kind, [who])) if self.kb.lexicon.is_title_kind(kind) => {
                    self.state.titles.insert(who.to_string(), kind.to_string());
                }
                Some(("guessed", [Sem::Sym(who), kind])) if kind.as_sym() == Some("name") => {
                    self.state.names.insert(who.clone(), capitalise(who));
                }
                _ => {}
            }
            updates.push(Update {
                rule: "guess".into(),
                assert: true,
                fact: g.clone(),
            });
        }
        updates.extend(self.places_named(&u));
        updates.extend(self.genders_taught(&u));
        let heard = Heard {
            kind: &u.kind,
            speaker: &u.speaker,
            listener: &u.listener,
            semantics: &u.semantics,
            modifiers: &u.modifiers,
        };
        let guesses = updates.len();
        let state = self.state.facts(&u.speaker);
        updates.extend(pragmatics::apply(
            &self.kb.rules,
            &heard,
            &state,
            &mut self.beliefs,
        ));
        // The speaker's own intention to know is a question to answer
        // now, not a belief to keep (asked again, it is answered again).
        let mut asked = Vec::new();
        updates.retain(|up| match up.fact.functor() {
            Some(("itk", [who, q])) if up.assert && *who != self.me && answer::is_open(q) => {
                asked.push(q.clone());
                false
            }
            _ => true,
        });
        let ruled_question = !asked.is_empty();
        // A question is answered when a rule asserted its content ("Yes."
        // confirms `itk(self, G)` by asserting G) or retracted it.
        let before = self.state.pending.len();
        self.state.pending.retain(|q| {
            let content = q.functor().and_then(|(_, args)| args.get(1));
            !updates
                .iter()
                .any(|up| (up.assert && Some(&up.fact) == content) || (!up.assert && up.fact == *q))
        });
        let settled = self.state.pending.len() < before;
        if settled {
            self.answered = true;
        }
        let mut changes = Vec::new();
        let mut errors = Vec::new();
        let mut changed = settled;
        for (k, up) in updates.iter().enumerate() {
            let result = if up.assert {
                self.beliefs.assert(&up.fact, &up.rule)
            } else {
                self.beliefs.retract(&up.fact)
            };
            match result {
                Ok(c) => {
                    changed |= k >= guesses && !c.is_empty();
                    changes.extend(c)
                }
                Err(e) => errors.push(e),
            }
        }
        SentenceReport {
            utterance: Some(u),
            ruled: ruled_question || updates.len() > guesses,
            asked,
            updates,
            changes,
            errors,
            changed,
        }
    }

    /// New `itk(self, Q)` → a question; new `goal(self, …)` → announce it.
    fn read_changes(
        &mut self,
        changes: &[BeliefChange],
        says: &mut Vec<String>,
        questions: &mut Vec<Sem>,
    ) {
        for c in changes {
            match (c.kind, c.fact.functor()) {
                (ChangeKind::Added, Some(("itk", [who, _])))
                    if *who == self.me
                        && !self.kb.generator.is_silent(&c.fact)
                        && !self.state.asked.contains(&c.fact)
                        && !questions.contains(&c.fact) =>
                {
                    questions.push(c.fact.clone());
                    let whom = self.current_speaker.clone();
                    self.state.ask(&c.fact, whom.as_ref());
                }
                (ChangeKind::Added, Some(("itk", [who, _]))) if *who == self.me => {}
                (ChangeKind::Removed, Some(("itk", _))) => {
                    self.state.pending.retain(|q| *q != c.fact)
                }
                // The caller announces it (or refuses it) in this reply, so
                // what it is about is salient already.
                (ChangeKind::Added, Some(("goal", [who, ..])))
                    if self.defer_commitments && *who == self.me =>
                {
                    self.mention_args(&c.fact)
                }
                // A goal of the robot's given up ("Stop.", "Continue."
                // ending a pause) is said, as its adoption was (one never
                // announced, such as the helping principle's, goes silently).
                (ChangeKind::Removed, Some(("goal", [who, ..])))
                    if !self.defer_commitments
                        && *who == self.me
                        && self.render(TemplateKind::Say, &c.fact).is_some() =>
                {
                    let withdrawn = Sem::app("withdrawn", vec![c.fact.clone()]);
                    if let Some(text) = self.render(TemplateKind::Say, &withdrawn) {
                        says.push(text);
                    }
                }
                (ChangeKind::Added, _) => {
                    if let Some(text) = self.render(TemplateKind::Say, &c.fact) {
                        says.push(text);
                        // What the robot just talked about is salient now.
                        self.mention_args(&c.fact);
                    }
                }
                _ => {}
            }
        }
    }

    fn render(&self, kind: TemplateKind, value: &Sem) -> Option<String> {
        let you = self
            .current_speaker
            .clone()
            .unwrap_or_else(|| Sem::sym("you"));
        let ctx = RefContext {
            discourse: &self.discourse,
            titles: &self.state.titles,
            names: &self.state.names,
            genders: &self.state.genders,
            people: &self.state.people,
            me: self.me.clone(),
            you,
        };
        self.kb.generator.render(kind, value, &ctx)
    }

    /// What the robot asks about becomes salient ("What does it look like?"
    /// makes the medkit what "it" refers to next).
    fn mention_args(&mut self, question: &Sem) {
        let mut syms = Vec::new();
        collect_syms(question, &mut syms);
        for s in syms {
            if let Some(e) = self
                .discourse
                .entities()
                .iter()
                .find(|e| e.id == s)
                .cloned()
            {
                self.discourse.mention(e.id, e.kind);
            } else if self.state.titles.contains_key(&s.to_string()) {
                self.discourse.mention(s, EntityKind::Person);
            }
        }
    }
}

/// `functor(A1, …)` with each `None` a fresh variable, as a query pattern.
/// What the sentences of one turn gathered for its reply.
#[derive(Default)]
struct Gathered {
    sentences: Vec<SentenceReport>,
    /// Acknowledgements, each with the pattern of what it acknowledges.
    acks: Vec<(String, Sem)>,
    says: Vec<String>,
    failures: Vec<String>,
    unknown_words: Vec<String>,
    questions: Vec<Sem>,
    /// Something changed that no acknowledgement says: "Okay.".
    generic: bool,
    /// Sentences that told the robot only what it knew.
    known: Vec<String>,
}

fn variables_pattern(functor: &str, args: &[Option<Sem>]) -> Term {
    let span = crate::source::Span::new(SourceId(0), 0, 0);
    let args = args
        .iter()
        .enumerate()
        .map(|(k, a)| match a {
            Some(sem) => answer::question_pattern(sem),
            None => Term {
                kind: TermKind::Variable(format!("V{k}")),
                span,
            },
        })
        .collect();
    Term {
        kind: TermKind::Compound {
            functor: Ident {
                name: functor.to_string(),
                span,
            },
            args,
        },
        span,
    }
}

pub(crate) fn capitalise(name: &str) -> String {
    let mut chars = name.chars();
    chars
        .next()
        .map(|c| c.to_uppercase().chain(chars).collect())
        .unwrap_or_default()
}

fn collect_syms(sem: &Sem, out: &mut Vec<Sem>) {
    match sem {
        Sem::Sym(_) if !out.contains(sem) => out.push(sem.clone()),
        Sem::App(_, args) | Sem::Set(args) => args.iter().for_each(|a| collect_syms(a, out)),
        _ => {}
    }
}

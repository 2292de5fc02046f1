//! The lexicon: what words mean, loaded from `section lexicon { … }` in kb/.
//!
//! A KB author extends what the robot understands by adding entries, never
//! Rust. The entries (terms of the rule language):
//!
//! | entry | meaning |
//! |---|---|
//! | `category(tv, "(s[dcl]\\np)/np", lam(O, lam(S, sem(S, O)))).` | a family: words of family `tv` get this category; `sem` stands for the word's meaning |
//! | `word(needs, tv, needs).` | a word form (a symbol, or a string for several words: `"medical kit"`), its family, its meaning |
//! | `word("be found", "(s[b]\\np)/pp", lam(P, P)).` | a word with its own category and full meaning |
//! | `inflect(noun, "s", plural).` | every `noun` plus `s` (on its last word) is also a word of family `plural` |
//! | `name("Cindy", self).` | a proper name and whom it denotes |
//! | `title(commander, cmdr, commander).` | a title: "Commander Z" denotes `cmdrZ`, a `commander` |
//! | `unary(relative, "s[dcl]/np", "n\\n", lam(P, lam(N, that(N, P)))).` | a type-changing rule the parser may apply once to an edge |
//! | `mood("s[dcl]", stmt).` | a sentence of this category is an utterance of this type |
//! | `guess(noun, noun, 3).` | an unknown word may be guessed to be of this kind, with this family and cost |
//! | `place(room).` | a type of place: "the room …" is resolved against the map |
//! | `referent(noun, type).` | words of this family bring a type into the discourse ("one" refers to it) |
//!
//! Loading checks every entry and reports what is wrong with a diagnostic
//! pointing at it; the good entries still load.

use super::category::Category;
use super::sem::Sem;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::{Section, Term, TermKind};
use std::collections::BTreeMap;

/// One way a word (or word sequence) can be used.
#[derive(Clone, Debug, PartialEq)]
pub struct LexEntry {
    /// The form as listed (lower case, words separated by spaces).
    pub form: String,
    /// Its category.
    pub category: Category,
    /// Its meaning (λ-term), with the family's `sem` already filled in.
    pub sem: Sem,
    /// The family it came from, when it came from one.
    pub family: Option<String>,
    /// Whether it is a proper name (candidates for vocatives).
    pub proper: bool,
}

/// A category a family gives its words, with the meaning template.
#[derive(Clone, Debug, PartialEq)]
pub struct FamilyMember {
    /// The category.
    pub category: Category,
    /// The meaning with `sem` standing for the word's own meaning.
    pub template: Sem,
}

/// A title word ("Commander") that turns the name after it into a constant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Title {
    /// Prefix of the constant: `cmdr` makes `cmdrZ`.
    pub prefix: String,
    /// What someone with this title is (`commander`).
    pub kind: String,
}

/// A unary type-changing rule.
#[derive(Clone, Debug, PartialEq)]
pub struct UnaryRule {
    /// Its name, shown in derivations.
    pub name: String,
    /// The category it applies to.
    pub from: Category,
    /// The category it makes.
    pub to: Category,
    /// How the meaning changes (applied to the edge's meaning).
    pub sem: Sem,
}

/// What an unknown word may be guessed to be.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct GuessRule {
    /// The kind recorded in `guessed(X, kind)`: `name`, `noun`, `adjective`.
    pub kind: String,
    /// The family a guessed word gets.
    pub family: String,
    /// Parse cost of the guess (known words cost 1).
    pub cost: u32,
}

/// The whole lexicon.
#[derive(Clone, Debug, Default)]
pub struct Lexicon {
    families: BTreeMap<String, Vec<FamilyMember>>,
    words: BTreeMap<String, Vec<LexEntry>>,
    titles: BTreeMap<String, Title>,
    unary: Vec<UnaryRule>,
    moods: Vec<(Category, String)>,
    guesses: Vec<GuessRule>,
    longest_form: usize,
    place_kinds: std::collections::BTreeSet<String>,
    referents: BTreeMap<String, String>,
    inflections: Vec<(String, String, String)>,
}

impl Lexicon {
    /// Entries for a form (lower case, words joined by single spaces).
    pub fn lookup(&self, form: &str) -> &[LexEntry] {
        self.words.get(form).map_or(&[], Vec::as_slice)
    }

    /// Whether any entry has this form.
    pub fn knows(&self, form: &str) -> bool {
        self.words.contains_key(form)
    }

    /// The most words any entry has.
    pub fn longest_form(&self) -> usize {
        self.longest_form.max(1)
    }

    /// The title a word is, if any.
    pub fn title(&self, word: &str) -> Option<&Title> {
        self.titles.get(word)
    }

    /// The inflection rules: (family, suffix, family of the inflected form).
    pub fn inflections(&self) -> &[(String, String, String)] {
        &self.inflections
    }

    /// Whether `kind` is what some title makes someone (`commander`).
    pub fn is_title_kind(&self, kind: &str) -> bool {
        self.titles.values().any(|t| t.kind == kind)
    }

    /// The unary rules.
    pub fn unary_rules(&self) -> &[UnaryRule] {
        &self.unary
    }

    /// The utterance type of a sentence category, if it is a sentence.
    pub fn mood_of(&self, category: &Category) -> Option<&str> {
        self.moods
            .iter()
            .find(|(c, _)| {
                c.unify(category, &mut Default::default())
                    && category.unify(c, &mut Default::default())
            })
            .map(|(_, m)| m.as_str())
    }

    /// The guess rules, cheapest first.
    pub fn guess_rules(&self) -> &[GuessRule] {
        &self.guesses
    }

    /// Types that are places (`place(room).`): their definite descriptions
    /// are resolved against the map.
    pub fn place_kinds(&self) -> &std::collections::BTreeSet<String> {
        &self.place_kinds
    }

    /// What a word of this family introduces into the discourse
    /// (`referent(noun, type).`): `type` or `person`.
    pub fn referent_kind(&self, family: &str) -> Option<&str> {
        self.referents.get(family).map(String::as_str)
    }

    /// The members of a family.
    pub fn family(&self, name: &str) -> &[FamilyMember] {
        self.families.get(name).map_or(&[], Vec::as_slice)
    }

    /// Every word form, sorted (for property tests and the trace).
    pub fn forms(&self) -> impl Iterator<Item = &str> {
        self.words.keys().map(String::as_str)
    }

    /// The entries a word of `family` with meaning `sem` gets.
    pub fn instantiate(&self, form: &str, family: &str, sem: &Sem, proper: bool) -> Vec<LexEntry> {
        self.family(family)
            .iter()
            .map(|m| LexEntry {
                form: form.to_string(),
                category: m.category.clone(),
                sem: m.template.fill_placeholder(sem),
                family: Some(family.to_string()),
                proper,
            })
            .collect()
    }

    fn add(&mut self, entry: LexEntry) {
        self.longest_form = self.longest_form.max(entry.form.split(' ').count());
        let list = self.words.entry(entry.form.clone()).or_default();
        if !list.contains(&entry) {
            list.push(entry);
        }
    }

    /// Loads every `section lexicon` among `sections`. Bad entries are
    /// reported and skipped.
    pub fn load(sections: &[&Section]) -> (Lexicon, Vec<Diagnostic>) {
        let mut loader = Loader::default();
        let entries: Vec<&Term> = sections
            .iter()
            .filter(|s| s.name.name == "lexicon")
            .flat_map(|s| s.entries.iter())
            .collect();
        // Families and inflections first, so words may come in any order.
        for term in &entries {
            loader.first_pass(term);
        }
        for term in &entries {
            loader.second_pass(term);
        }
        loader.inflect();
        loader.lexicon.guesses.sort_by_key(|g| g.cost);
        (loader.lexicon, loader.diagnostics)
    }
}

/// Normalises a form as written in the lexicon: lower case, single spaces.
pub fn normalise_form(text: &str) -> String {
    text.split_whitespace()
        .map(str::to_lowercase)
        .collect::<Vec<_>>()
        .join(" ")
}

#[derive(Default)]
struct Loader {
    lexicon: Lexicon,
    diagnostics: Vec<Diagnostic>,
    /// `(family, word)` pairs to inflect, with `(suffix, target family)`.
    inflections: Vec<(String, String, String)>,
    pending_words: Vec<(String, String, Sem)>,
}

impl Loader {
    fn error(&mut self, span: Span, message: String, label: &str, help: &str) {
        self.diagnostics.push(
            Diagnostic::error("E0801", message)
                .with_primary(span, label.to_string())
                .with_help(help.to_string()),
        );
    }

    fn first_pass(&mut self, term: &Term) {
        let Some((functor, args)) = compound(term) else {
            return;
        };
        match (functor, args) {
            ("category", [name, cat, sem]) => {
                let (Some(name), Some(cat), Some(sem)) =
                    (self.symbol(name), self.category(cat), self.sem(sem))
                else {
                    return;
                };
                self.lexicon
                    .families
                    .entry(name)
                    .or_default()
                    .push(FamilyMember {
                        category: cat,
                        template: sem,
                    });
            }
            ("inflect", [family, suffix, target]) => {
                let (Some(f), Some(s), Some(t)) =
                    (self.symbol(family), self.text(suffix), self.symbol(target))
                else {
                    return;
                };
                self.inflections.push((f, s, t));
            }
            _ => {}
        }
    }

    fn second_pass(&mut self, term: &Term) {
        let Some((functor, args)) = compound(term) else {
            self.error(
                term.span,
                "a lexicon entry must be a term such as `word(needs, tv, needs)`".into(),
                "not an entry",
                "entries are word/3, name/2, title/3, category/3, inflect/3, unary/4, mood/2, guess/3, place/1, referent/2",
            );
            return;
        };
        match (functor, args) {
            ("category", [_, _, _]) | ("inflect", [_, _, _]) => {}
            ("word", [form, family, sem]) => self.word(form, family, sem),
            ("name", [form, sem]) => {
                let (Some(form), Some(sem)) = (self.text(form), self.sem(sem)) else {
                    return;
                };
                let category = Category::Atom("np".into(), super::category::Feature::Any);
                let entry = LexEntry { form: normalise_form(&form), category, sem, family: None, proper: true };
                self.lexicon.add(entry);
            }
            ("title", [form, prefix, kind]) => {
                let (Some(form), Some(prefix), Some(kind)) = (self.text(form), self.symbol(prefix), self.symbol(kind)) else {
                    return;
                };
                self.lexicon.titles.insert(normalise_form(&form), Title { prefix, kind });
            }
            ("unary", [name, from, to, sem]) => {
                let (Some(name), Some(from), Some(to), Some(sem)) =
                    (self.symbol(name), self.category(from), self.category(to), self.sem(sem))
                else {
                    return;
                };
                self.lexicon.unary.push(UnaryRule { name, from, to, sem });
            }
            ("mood", [cat, kind]) => {
                let (Some(cat), Some(kind)) = (self.category(cat), self.symbol(kind)) else {
                    return;
                };
                self.lexicon.moods.push((cat, kind));
            }
            ("place", [kind]) => {
                if let Some(kind) = self.symbol(kind) {
                    self.lexicon.place_kinds.insert(kind);
                }
            }
            ("referent", [family, kind]) => {
                let (Some(family), Some(kind)) = (self.symbol(family), self.symbol(kind)) else {
                    return;
                };
                self.lexicon.referents.insert(family, kind);
            }
            ("guess", [kind, family, cost]) => {
                let (Some(kind), Some(family)) = (self.symbol(kind), self.symbol(family)) else {
                    return;
                };
                let cost = match cost.kind {
                    TermKind::Integer(c) if (1..=100).contains(&c) => c as u32,
                    _ => {
                        self.error(cost.span, "a guess cost must be an integer from 1 to 100".into(), "here", "known words cost 1; guesses should cost more, e.g. 3");
                        return;
                    }
                };
                if !self.lexicon.families.contains_key(&family) {
                    self.unknown_family(family.clone(), args[1].span);
                    return;
                }
                self.lexicon.guesses.push(GuessRule { kind, family, cost });
            }
            (other, args) => self.error(
                term.span,
                format!("unknown lexicon entry `{other}/{}`", args.len()),
                "not a lexicon entry",
                "entries are word/3, name/2, title/3, category/3, inflect/3, unary/4, mood/2, guess/3, place/1, referent/2",
            ),
        }
    }

    fn unknown_family(&mut self, family: String, span: Span) {
        let known: Vec<&str> = self.lexicon.families.keys().map(String::as_str).collect();
        self.error(
            span,
            format!("no category family `{family}`"),
            "unknown family",
            &format!(
                "define it with `category({family}, \"…\", …)`; known families: {}",
                known.join(", ")
            ),
        );
    }

    fn word(&mut self, form: &Term, family: &Term, sem: &Term) {
        let (Some(text), Some(meaning)) = (self.text(form), self.sem(sem)) else {
            return;
        };
        let form_text = normalise_form(&text);
        if form_text.is_empty() {
            self.error(
                form.span,
                "a word form must not be empty".into(),
                "empty",
                "write the word, e.g. \"medkit\"",
            );
            return;
        }
        if let TermKind::String(cat) = &family.kind {
            let Some(category) = self.category_text(cat, family.span) else {
                return;
            };
            self.lexicon.add(LexEntry {
                form: form_text,
                category,
                sem: meaning,
                family: None,
                proper: false,
            });
            return;
        }
        let Some(family_name) = self.symbol(family) else {
            return;
        };
        if !self.lexicon.families.contains_key(&family_name) {
            self.unknown_family(family_name, family.span);
            return;
        }
        for entry in self
            .lexicon
            .instantiate(&form_text, &family_name, &meaning, false)
        {
            self.lexicon.add(entry);
        }
        self.pending_words.push((form_text, family_name, meaning));
    }

    fn inflect(&mut self) {
        let words = std::mem::take(&mut self.pending_words);
        let rules = std::mem::take(&mut self.inflections);
        self.lexicon.inflections = rules.clone();
        for (form, family, sem) in &words {
            for (from, suffix, to) in &rules {
                if from == family {
                    let inflected = format!("{form}{suffix}");
                    for entry in self.lexicon.instantiate(&inflected, to, sem, false) {
                        self.lexicon.add(entry);
                    }
                }
            }
        }
    }

    fn symbol(&mut self, term: &Term) -> Option<String> {
        match &term.kind {
            TermKind::Symbol(s) => Some(s.clone()),
            _ => {
                self.error(
                    term.span,
                    "expected a lower-case name here".into(),
                    "not a name",
                    "e.g. `tv`, `noun`, `commander`",
                );
                None
            }
        }
    }

    fn text(&mut self, term: &Term) -> Option<String> {
        match &term.kind {
            TermKind::Symbol(s) | TermKind::String(s) => Some(s.clone()),
            _ => {
                self.error(
                    term.span,
                    "expected a word: a name or a quoted string".into(),
                    "not a word",
                    "write several words as a string: \"medical kit\"",
                );
                None
            }
        }
    }

    fn sem(&mut self, term: &Term) -> Option<Sem> {
        let sem = Sem::from_ast(term);
        if sem.is_none() {
            self.error(
                term.span,
                "arithmetic has no meaning in the lexicon".into(),
                "arithmetic",
                "write a term such as `needs(S, O)`",
            );
        }
        sem
    }

    fn category(&mut self, term: &Term) -> Option<Category> {
        match &term.kind {
            TermKind::String(s) => self.category_text(s, term.span),
            TermKind::Symbol(s) => self.category_text(s, term.span),
            _ => {
                self.error(
                    term.span,
                    "expected a category string such as \"(s[dcl]\\\\np)/np\"".into(),
                    "not a category",
                    "write categories in double quotes",
                );
                None
            }
        }
    }

    fn category_text(&mut self, text: &str, span: Span) -> Option<Category> {
        match Category::parse(text) {
            Ok(c) => Some(c),
            Err(e) => {
                self.error(
                    span,
                    format!("bad category \"{text}\": expected {} at character {}", e.expected, e.offset + 1),
                    "cannot read this category",
                    "categories are atoms such as np, n, s[dcl], combined with / and \\ and brackets",
                );
                None
            }
        }
    }
}

fn compound(term: &Term) -> Option<(&str, &[Term])> {
    match &term.kind {
        TermKind::Compound { functor, args } => Some((functor.name.as_str(), args.as_slice())),
        _ => None,
    }
}

//! What a file names and where: the language-neutral index behind
//! definition, references, completion and document symbols.
//!
//! Each front end's walk ([`super::kb_symbols`], [`super::pddl`],
//! [`super::map`]) reduces its AST to [`Occurrence`]s of [`Symbol`]s and an
//! [`Outline`]; the features then never look at an AST again.

use std::ops::Range;

/// What kind of thing a name is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A KB predicate (with its arity in [`Symbol::arity`]).
    Predicate,
    /// A KB constant (a lower-case symbol used as a term).
    Constant,
    /// A named KB rule (belief or pragmatic).
    Rule,
    /// A KB section kind (`lexicon`, `generation`, …).
    Section,
    /// A PDDL type.
    PddlType,
    /// A PDDL predicate.
    PddlPredicate,
    /// A PDDL function (numeric fluent).
    PddlFunction,
    /// A PDDL action.
    PddlAction,
    /// A PDDL object or constant.
    PddlObject,
    /// A location of a map (room or hallway).
    Location,
    /// A robot, human or item of a map.
    Entity,
}

impl Kind {
    /// How hover texts and completion details name the kind.
    pub fn noun(self) -> &'static str {
        match self {
            Kind::Predicate | Kind::PddlPredicate => "predicate",
            Kind::Constant => "constant",
            Kind::Rule => "rule",
            Kind::Section => "section",
            Kind::PddlType => "type",
            Kind::PddlFunction => "function",
            Kind::PddlAction => "action",
            Kind::PddlObject => "object",
            Kind::Location => "location",
            Kind::Entity => "entity",
        }
    }
}

/// A named thing. PDDL names are case-insensitive and stored lower-cased.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol {
    /// What it is.
    pub kind: Kind,
    /// Its name.
    pub name: String,
    /// Number of arguments, for KB predicates (a name used with two arities
    /// is two predicates, as in the lints).
    pub arity: Option<usize>,
}

impl Symbol {
    /// A symbol without arity.
    pub fn new(kind: Kind, name: impl Into<String>) -> Symbol {
        Symbol {
            kind,
            name: name.into(),
            arity: None,
        }
    }

    /// How the symbol is shown: `goal/3`, `room1`.
    pub fn shown(&self) -> String {
        match self.arity {
            Some(arity) => format!("{}/{arity}", self.name),
            None => self.name.clone(),
        }
    }
}

/// How an occurrence relates to its symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Role {
    /// Defines or produces it (a declaration, a fact, a rule head, an effect,
    /// a rule's name, a PDDL definition).
    Defines,
    /// Uses it (a condition, a PDDL reference).
    Uses,
    /// Mentions it inside a term (a nested `goal(…)` in `bel(self, goal(…))`).
    Mentions,
}

/// One name at one place.
#[derive(Clone, Debug, PartialEq)]
pub struct Occurrence {
    /// Byte range of the name.
    pub range: Range<usize>,
    /// Which symbol.
    pub symbol: Symbol,
    /// How.
    pub role: Role,
    /// The file's item it is in (an index into [`FileSymbols::items`]).
    pub item: usize,
}

/// A top-level thing of a file (a rule, a section, an action), for hover
/// texts ("produced by rule `helping`") and the outline.
#[derive(Clone, Debug, PartialEq)]
pub struct ItemInfo {
    /// The name to show (`helping`, `fact`, `section lexicon`).
    pub label: String,
    /// The whole item.
    pub range: Range<usize>,
}

/// A document symbol: a node of the file's outline.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// Its name.
    pub name: String,
    /// A short detail (a confidence, an arity).
    pub detail: Option<String>,
    /// What it is.
    pub kind: lsp_types::SymbolKind,
    /// The whole construct.
    pub range: Range<usize>,
    /// Its name.
    pub selection: Range<usize>,
    /// What it contains.
    pub children: Vec<Outline>,
}

/// Everything one file names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FileSymbols {
    /// Occurrences sorted by start.
    pub occurrences: Vec<Occurrence>,
    /// Top-level items.
    pub items: Vec<ItemInfo>,
    /// The outline.
    pub outline: Vec<Outline>,
    /// Includes and similar references to other files: the byte range of
    /// the written path and the path it resolves to.
    pub links: Vec<(Range<usize>, std::path::PathBuf)>,
}

impl FileSymbols {
    /// Sorts the occurrences (walks push them in any order).
    pub fn finish(mut self) -> FileSymbols {
        self.occurrences
            .sort_by_key(|o| (o.range.start, o.range.end));
        self
    }

    /// The occurrence whose name contains `offset` or ends at it (a cursor
    /// just after a name is on it).
    pub fn at(&self, offset: usize) -> Option<&Occurrence> {
        let after = self
            .occurrences
            .partition_point(|o| o.range.start <= offset);
        self.occurrences[..after]
            .iter()
            .rev()
            .take(8)
            .filter(|o| o.range.start <= offset && offset <= o.range.end)
            .min_by_key(|o| o.range.len())
    }

    /// The link (include path) at `offset`.
    pub fn link_at(&self, offset: usize) -> Option<&std::path::Path> {
        self.links
            .iter()
            .find(|(range, _)| range.start <= offset && offset <= range.end)
            .map(|(_, path)| path.as_path())
    }

    /// Every occurrence of `symbol`.
    pub fn of<'a>(&'a self, symbol: &'a Symbol) -> impl Iterator<Item = &'a Occurrence> + 'a {
        self.occurrences.iter().filter(move |o| o.symbol == *symbol)
    }
}

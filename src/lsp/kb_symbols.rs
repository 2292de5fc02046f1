//! The KB walk: predicates, constants, rules, sections and includes of one
//! parsed `.kb` file, through the generic AST (items, sections of entries,
//! terms), so a new section kind needs nothing here.

use super::symbols::{FileSymbols, ItemInfo, Kind, Occurrence, Outline, Role, Symbol};
use crate::source::Span;
use crate::syntax::kb::ast::{
    Atom, Effect, Ident, Item, KbFile, Literal, Term, TermKind, UtterancePattern,
};
use lsp_types::SymbolKind;
use std::path::Path;

/// Indexes `file`, which was loaded from `path` (includes resolve relative
/// to it).
pub fn index(file: &KbFile, path: &Path) -> FileSymbols {
    let mut walk = Walk::default();
    for item in &file.items {
        walk.item(item, path);
    }
    walk.symbols.finish()
}

#[derive(Default)]
struct Walk {
    symbols: FileSymbols,
    item: usize,
}

fn range(span: Span) -> std::ops::Range<usize> {
    span.range()
}

/// The span of an atom's predicate name: an atom starts with it.
fn name_span(span: Span, name: &str) -> std::ops::Range<usize> {
    let start = span.start as usize;
    start..start + name.len()
}

impl Walk {
    fn push(&mut self, range: std::ops::Range<usize>, symbol: Symbol, role: Role) {
        self.symbols.occurrences.push(Occurrence {
            range,
            symbol,
            role,
            item: self.item,
        });
    }

    fn begin(&mut self, label: String, span: Span) {
        self.item = self.symbols.items.len();
        self.symbols.items.push(ItemInfo {
            label,
            range: range(span),
        });
    }

    fn outline(
        &mut self,
        name: String,
        detail: Option<String>,
        kind: SymbolKind,
        span: Span,
        selection: Span,
    ) {
        self.symbols.outline.push(Outline {
            name,
            detail,
            kind,
            range: range(span),
            selection: range(selection),
            children: Vec::new(),
        });
    }

    fn item(&mut self, item: &Item, path: &Path) {
        match item {
            Item::Include(include) => {
                self.begin(format!("include \"{}\"", include.path), include.span);
                let target = crate::syntax::kb::load::normalize(
                    &path.parent().unwrap_or(Path::new("")).join(&include.path),
                );
                self.symbols.links.push((range(include.path_span), target));
            }
            Item::Fact(fact) => {
                self.begin(format!("fact {}", fact.atom), fact.span);
                self.atom(&fact.atom, Role::Defines);
            }
            Item::Rule(rule) => {
                let label = rule
                    .name
                    .as_ref()
                    .map_or_else(|| "a rule".to_string(), |n| format!("rule `{}`", n.name));
                self.begin(label, rule.span);
                if let Some(name) = &rule.name {
                    self.rule_name(name, rule.span, rule.confidence.map(|c| c.to_string()));
                }
                for literal in &rule.body {
                    self.literal(literal);
                }
                for head in &rule.head {
                    self.atom(head, Role::Defines);
                }
            }
            Item::Pragmatic(rule) => {
                let label = rule.name.as_ref().map_or_else(
                    || "a pragmatic rule".to_string(),
                    |n| format!("pragmatic rule `{}`", n.name),
                );
                self.begin(label, rule.span);
                if let Some(name) = &rule.name {
                    self.rule_name(name, rule.span, Some(rule.utterance.kind.name.clone()));
                }
                self.utterance(&rule.utterance);
                for literal in &rule.context {
                    self.literal(literal);
                }
                for effect in &rule.effects {
                    let (Effect::Assert { term } | Effect::Retract { term }) = effect;
                    self.top_term(term, Role::Defines);
                }
            }
            Item::Declaration(declaration) => {
                let name = &declaration.predicate;
                self.begin(
                    format!("declaration of `{}/{}`", name.name, declaration.arity),
                    declaration.span,
                );
                let symbol = Symbol {
                    kind: Kind::Predicate,
                    name: name.name.clone(),
                    arity: Some(declaration.arity),
                };
                self.push(range(name.span), symbol, Role::Defines);
                self.outline(
                    format!("external {}/{}", name.name, declaration.arity),
                    declaration
                        .origin
                        .as_ref()
                        .map(|o| format!("from {}", o.name)),
                    SymbolKind::INTERFACE,
                    declaration.span,
                    name.span,
                );
            }
            Item::Section(section) => {
                self.section(&section.name, &section.entries, section.span);
            }
        }
    }

    fn rule_name(&mut self, name: &Ident, span: Span, detail: Option<String>) {
        self.push(
            range(name.span),
            Symbol::new(Kind::Rule, name.name.clone()),
            Role::Defines,
        );
        self.outline(
            name.name.clone(),
            detail,
            SymbolKind::FUNCTION,
            span,
            name.span,
        );
    }

    fn section(&mut self, name: &Ident, entries: &[Term], span: Span) {
        self.begin(format!("section {}", name.name), span);
        self.push(
            range(name.span),
            Symbol::new(Kind::Section, name.name.clone()),
            Role::Defines,
        );
        let children = entries
            .iter()
            .map(|entry| {
                self.term(entry);
                let mut shown = entry.to_string();
                if shown.chars().count() > 60 {
                    shown = shown.chars().take(59).collect::<String>() + "…";
                }
                Outline {
                    name: shown,
                    detail: None,
                    kind: SymbolKind::FIELD,
                    range: range(entry.span),
                    selection: range(entry.span),
                    children: Vec::new(),
                }
            })
            .collect();
        self.symbols.outline.push(Outline {
            name: format!("section {}", name.name),
            detail: Some(format!("{} entries", entries.len())),
            kind: SymbolKind::NAMESPACE,
            range: range(span),
            selection: range(name.span),
            children,
        });
    }

    fn utterance(&mut self, utterance: &UtterancePattern) {
        for term in [
            &utterance.speaker,
            &utterance.listener,
            &utterance.semantics,
        ] {
            self.term(term);
        }
        for term in &utterance.modifiers.items {
            self.term(term);
        }
    }

    fn literal(&mut self, literal: &Literal) {
        match literal {
            Literal::Positive(atom) | Literal::Negative { atom, .. } => self.atom(atom, Role::Uses),
            Literal::Compare { lhs, rhs, .. } => {
                self.term(lhs);
                self.term(rhs);
            }
            Literal::Variable(term) => self.term(term),
        }
    }

    fn atom(&mut self, atom: &Atom, role: Role) {
        let symbol = Symbol {
            kind: Kind::Predicate,
            name: atom.predicate.name.clone(),
            arity: Some(atom.args.len()),
        };
        self.push(range(atom.predicate.span), symbol, role);
        for arg in &atom.args {
            self.term(arg);
        }
    }

    /// A term that stands for an atom (a pragmatic effect).
    fn top_term(&mut self, term: &Term, role: Role) {
        match &term.kind {
            TermKind::Compound { functor, args } => {
                let symbol = Symbol {
                    kind: Kind::Predicate,
                    name: functor.name.clone(),
                    arity: Some(args.len()),
                };
                self.push(range(functor.span), symbol, role);
                for arg in args {
                    self.term(arg);
                }
            }
            TermKind::Symbol(name) => {
                let symbol = Symbol {
                    kind: Kind::Predicate,
                    name: name.clone(),
                    arity: Some(0),
                };
                self.push(name_span(term.span, name), symbol, role);
            }
            _ => self.term(term),
        }
    }

    /// A term inside an atom or entry: compounds mention predicates (terms
    /// such as `goal(…)` inside `bel(self, …)` are atoms-as-data), symbols
    /// are constants.
    fn term(&mut self, term: &Term) {
        // An explicit stack: terms nest as deep as the parser allows.
        let mut stack = vec![term];
        while let Some(term) = stack.pop() {
            match &term.kind {
                TermKind::Compound { functor, args } => {
                    let symbol = Symbol {
                        kind: Kind::Predicate,
                        name: functor.name.clone(),
                        arity: Some(args.len()),
                    };
                    self.push(range(functor.span), symbol, Role::Mentions);
                    stack.extend(args.iter().rev());
                }
                TermKind::Symbol(name) => {
                    self.push(
                        name_span(term.span, name),
                        Symbol::new(Kind::Constant, name.clone()),
                        Role::Mentions,
                    );
                }
                TermKind::Set(items) => stack.extend(items.iter().rev()),
                TermKind::Arith { lhs, rhs, .. } => {
                    stack.push(rhs);
                    stack.push(lhs);
                }
                TermKind::Neg(inner) => stack.push(inner),
                TermKind::Variable(_)
                | TermKind::Wildcard
                | TermKind::Integer(_)
                | TermKind::Decimal(_)
                | TermKind::String(_) => {}
            }
        }
    }
}

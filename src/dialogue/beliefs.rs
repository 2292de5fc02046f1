//! The dialogue's view of the belief engine: assert, retract and query
//! ground terms, and see what changed.
//!
//! The dialogue speaks [`Sem`] terms; [`EngineBeliefs`] translates them to
//! and from the belief engine's interned terms.

use crate::nl::sem::Sem;
use crate::syntax::kb::ast::Term;
use std::fmt;

/// How a belief changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ChangeKind {
    /// Newly supported.
    Added,
    /// Lost all support.
    Removed,
    /// Its confidence changed.
    Changed,
}

/// One change to the beliefs, as the engine reported it.
#[derive(Clone, Debug, PartialEq)]
pub struct BeliefChange {
    /// Added, removed or changed.
    pub kind: ChangeKind,
    /// The fact.
    pub fact: Sem,
    /// Its confidence as the engine prints it.
    pub confidence: String,
}

impl fmt::Display for BeliefChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = match self.kind {
            ChangeKind::Added => '+',
            ChangeKind::Removed => '-',
            ChangeKind::Changed => '~',
        };
        write!(f, "{sign} {} {}", self.fact, self.confidence)
    }
}

/// What the dialogue needs of a belief store.
pub trait Beliefs {
    /// Asserts a ground fact; returns every change it caused.
    fn assert(&mut self, fact: &Sem, label: &str) -> Result<Vec<BeliefChange>, String>;
    /// Retracts a fact asserted earlier; returns every change it caused.
    fn retract(&mut self, fact: &Sem) -> Result<Vec<BeliefChange>, String>;
    /// The facts matching a pattern, sorted.
    fn query(&mut self, pattern: &Term) -> Vec<Sem>;
}

/// [`Beliefs`] over the belief engine ([`crate::logic::Engine`]).
#[derive(Clone)]
pub struct EngineBeliefs {
    engine: Engine,
}

use crate::diag::Diagnostic;
use crate::logic::{self, Conf, Config, Delta, Engine, TermId, TermStore};
use crate::syntax::kb::ast::KbFile;

impl EngineBeliefs {
    /// Lowers the belief rules and facts of `files` and loads them into a
    /// new engine. Returns the diagnostics of lowering and compiling; the
    /// engine is `None` when the program could not be compiled.
    pub fn from_files(
        files: &[&KbFile],
        config: Config,
    ) -> (Option<EngineBeliefs>, Vec<Diagnostic>) {
        let mut store = TermStore::new();
        let (lowered, mut diagnostics) = logic::lower(&mut store, files);
        let mut engine = match Engine::new(store, &lowered.program, config) {
            Ok(e) => e,
            Err(d) => {
                diagnostics.extend(d);
                return (None, diagnostics);
            }
        };
        if let Err(e) = engine.load(lowered.facts) {
            diagnostics.push(Diagnostic::error(
                "E0821",
                format!("loading the KB facts hit a limit: {e}"),
            ));
            return (None, diagnostics);
        }
        (Some(EngineBeliefs { engine }), diagnostics)
    }

    /// The adoption threshold the KB declares (`adoption_threshold(0.6).`,
    /// a number in [0, 1]), if it does: below it a conclusion becomes a
    /// question.
    pub fn kb_threshold(files: &[&KbFile]) -> Option<f64> {
        use crate::syntax::kb::ast::{Item, TermKind};
        files
            .iter()
            .flat_map(|f| &f.items)
            .find_map(|item| match item {
                Item::Fact(fact) if fact.atom.predicate.name == "adoption_threshold" => {
                    match fact.atom.args.as_slice() {
                        [t] => match t.kind {
                            TermKind::Decimal(x) => Some(x),
                            TermKind::Integer(i) => Some(i as f64),
                            _ => None,
                        },
                        _ => None,
                    }
                    .filter(|x| (0.0..=1.0).contains(x))
                }
                _ => None,
            })
    }

    /// The engine (for dumps and explanations).
    pub fn engine(&self) -> &Engine {
        &self.engine
    }

    fn term(&mut self, sem: &Sem) -> TermId {
        let store = self.engine.store_mut();
        to_term(store, sem)
    }

    fn changes(&self, delta: &Delta) -> Vec<BeliefChange> {
        let store = self.engine.store();
        let one = |kind, f: &TermId, c: String| BeliefChange {
            kind,
            fact: from_term(store, *f),
            confidence: c,
        };
        let mut out: Vec<BeliefChange> = Vec::new();
        out.extend(
            delta
                .added
                .iter()
                .map(|(f, c)| one(ChangeKind::Added, f, c.to_string())),
        );
        out.extend(
            delta
                .removed
                .iter()
                .map(|(f, c)| one(ChangeKind::Removed, f, c.to_string())),
        );
        out.extend(
            delta
                .changed
                .iter()
                .map(|(f, a, b)| one(ChangeKind::Changed, f, format!("{a} -> {b}"))),
        );
        out
    }
}

impl Beliefs for EngineBeliefs {
    fn assert(&mut self, fact: &Sem, label: &str) -> Result<Vec<BeliefChange>, String> {
        let id = self.term(fact);
        let delta = self
            .engine
            .assert(id, Conf::ONE, label)
            .map_err(|e| e.to_string())?;
        Ok(self.changes(&delta))
    }

    fn retract(&mut self, fact: &Sem) -> Result<Vec<BeliefChange>, String> {
        let id = self.term(fact);
        let delta = self.engine.retract(id).map_err(|e| e.to_string())?;
        Ok(self.changes(&delta))
    }

    fn query(&mut self, pattern: &Term) -> Vec<Sem> {
        let (pat, vars) = logic::lower_pattern(self.engine.store_mut(), pattern);
        let found = self.engine.query(&pat, vars.len());
        found
            .into_iter()
            .map(|(f, _)| from_term(self.engine.store(), f))
            .collect()
    }
}

/// A ground semantic term as an engine term. A λ (an unresolved relative
/// clause) has no engine form and becomes a string of its text.
fn to_term(store: &mut TermStore, sem: &Sem) -> TermId {
    match sem {
        Sem::Sym(s) => store.constant(s),
        Sem::Int(i) => store.int(*i),
        Sem::Num(n) => store.float(*n),
        Sem::Str(s) => store.string(s),
        Sem::App(f, args) => {
            let ids: Vec<TermId> = args.iter().map(|a| to_term(store, a)).collect();
            store.app(f, &ids)
        }
        Sem::Set(items) => {
            let ids: Vec<TermId> = items.iter().map(|a| to_term(store, a)).collect();
            if ids.is_empty() {
                store.constant("set")
            } else {
                store.app("set", &ids)
            }
        }
        Sem::Var(_) | Sem::Lam(..) | Sem::Apply(..) => store.string(&sem.canonical().to_string()),
    }
}

fn from_term(store: &TermStore, id: TermId) -> Sem {
    match store.get(id) {
        logic::Term::Sym(s) => Sem::Sym(store.name(*s).to_string()),
        logic::Term::Int(i) => Sem::Int(*i),
        logic::Term::Float(bits) => Sem::Num(f64::from_bits(*bits)),
        logic::Term::Str(s) => Sem::Str(store.name(*s).to_string()),
        logic::Term::App(f, args) => Sem::App(
            store.name(*f).to_string(),
            args.iter().map(|a| from_term(store, *a)).collect(),
        ),
    }
}

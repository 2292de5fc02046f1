//! The belief engine: interned terms, matching, join plans, semi-naive
//! forward chaining with stratified negation, confidences, truth maintenance
//! and explanations.
//!
//! # Pipeline
//!
//! KB AST ([`lower`]) → [`Program`] (rules over [`Pat`]terns) →
//! [`compile::compile`] (safety, strata from petgraph SCCs, join plans and
//! the indexes they probe; dump with [`Engine::dump`]) → [`Engine`]
//! (facts, fixpoint, updates, deltas) → [`explain`] and [`Engine::query`].
//!
//! # Public API (used by the dialogue and belief stages)
//!
//! ```text
//! let (lowered, diags) = logic::lower(&mut store, &[&kb_file]);
//! let mut engine = Engine::new(store, &lowered.program, Config { threshold: 0.9, ..Config::default() })?;
//! engine.load(lowered.facts)?;                       // from-scratch evaluation
//! let f = engine.store_mut().app("want", &[cmdr_x, belief]);   // build a ground term
//! let delta = engine.assert(f, Conf::ONE, "utterance 3")?;     // incremental
//! delta.added / delta.removed / delta.changed        // (fact, conf) sorted by term order
//! let delta = engine.retract(f)?;                    // truth maintenance
//! let delta = engine.update(vec![Change::Assert(..), Change::Retract(..)])?;  // batch
//! engine.facts();          // the outside view: adopted facts + itk(self, P) questions, sorted
//! engine.belief(term);      // a term's confidence in that view; engine.conf(fact): internal
//! engine.query(&pattern, nvars); engine.count("path", 2);
//! logic::explain(&engine, fact, &locate);           // derivation tree (text or JSON)
//! engine.dump();            // strata, rules, join plans, indexes
//! ```
//!
//! * Facts are ground terms ([`TermId`]); an atom `p(a, f(b))` is the term
//!   itself, so a variable can stand for a whole atom (`itk(self, G), G`).
//! * Confidences follow the algebra in [`conf`]: boundwise product along a
//!   derivation, max over derivations; below [`Config::threshold`] a head
//!   `P` is derived as `itk(self, P)` instead (the robot will ask). Such
//!   facts appear in deltas like any other.
//! * Every update returns the exact [`Delta`] against the state before it,
//!   or a [`LimitError`] naming the rule that grew without bound, in which
//!   case nothing changed.
//! * Output is deterministic: deltas, queries and fact lists are sorted by
//!   [`TermStore::compare`].

pub mod builtins;
pub mod codes;
pub mod compile;
pub mod conf;
pub mod db;
pub mod engine;
pub mod eval;
pub mod explain;
pub mod limits;
pub mod lower;
pub mod program;
pub mod safety;
pub mod strata;
pub mod term;
#[doc(hidden)]
pub mod test_support;
pub mod text;

pub use conf::Conf;
pub use engine::{Change, Config, Delta, Engine, Origin};
pub use explain::{Explanation, Why, explain};
pub use limits::{LimitError, LimitKind, Limits};
pub use lower::{Lowered, lower, lower_pattern};
pub use program::{BodyLit, Builtin, Pat, Program, Rule, RuleBuilder, Var};
pub use term::{Pred, Sym, Term, TermId, TermStore};

//! Explanations: the derivation tree behind a fact, following each fact's
//! best support (the derivation that gave it its belief) down to asserted
//! facts, with rule names and where every rule and fact came from.

use super::compile::{Arg, CRule, MPat, Step};
use super::conf::Conf;
use super::db::Support;
use super::engine::{Engine, Origin};
use super::eval;
use super::term::{TermId, TermStore};
use crate::source::Span;
use rustc_hash::FxHashSet;
use serde::Serialize;

/// One node of a derivation tree.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Explanation {
    /// The fact, as text.
    pub fact: String,
    /// Its confidence.
    pub conf: Conf,
    /// Why it holds.
    #[serde(flatten)]
    pub why: Why,
}

/// How a fact holds.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Why {
    /// Asserted.
    Asserted {
        /// Where: `file:line` or `update N (label)`.
        from: String,
    },
    /// Derived by a rule.
    Derived {
        /// Rule name.
        rule: String,
        /// Where the rule is written, when known.
        #[serde(skip_serializing_if = "Option::is_none")]
        at: Option<String>,
        /// The premises, each explained.
        premises: Vec<Explanation>,
    },
    /// A question: the conclusion was derived with a belief below the
    /// adoption threshold, so the robot asks instead of adopting it.
    BelowThreshold {
        /// The threshold.
        threshold: f64,
        /// The conclusion, explained.
        conclusion: Box<Explanation>,
    },
    /// A built-in condition (`symbol(redcross)`) the engine evaluated
    /// itself: no fact, no rule.
    BuiltIn,
    /// Already explained higher up this branch (support cycles cannot
    /// arise under max-product, but the printer never loops).
    Repeated,
}

/// The derivation tree of `fact`, or `None` when it does not hold.
/// `locate` turns a span into `file:line` text.
pub fn explain(
    engine: &Engine,
    fact: TermId,
    locate: &dyn Fn(Span) -> String,
) -> Option<Explanation> {
    let mut path = FxHashSet::default();
    node(engine, fact, locate, &mut path)
}

fn node(
    engine: &Engine,
    fact: TermId,
    locate: &dyn Fn(Span) -> String,
    path: &mut FxHashSet<TermId>,
) -> Option<Explanation> {
    let text = engine.store().show(fact).to_string();
    let question = engine
        .asked(fact)
        .filter(|p| engine.entry(*p).is_some() && !engine.adopted(*p));
    let real = engine.entry(fact).filter(|_| engine.adopted(fact));
    let entry = match (real, question) {
        (Some(e), _) => e,
        (None, Some(p)) => {
            let asked = node(engine, p, locate, path)?;
            return Some(Explanation {
                fact: text,
                conf: asked.conf,
                why: Why::BelowThreshold {
                    threshold: engine.config().threshold,
                    conclusion: Box::new(asked),
                },
            });
        }
        (None, None) => engine.entry(fact)?,
    };
    if !path.insert(fact) {
        return Some(Explanation {
            fact: text,
            conf: entry.conf,
            why: Why::Repeated,
        });
    }
    let support = engine.support_of(entry);
    let why = match support {
        Support::Base => Why::Asserted {
            from: match engine.base(fact).map(|b| &b.1) {
                Some(Origin::Source { span }) => locate(*span),
                Some(Origin::Update { seq, label }) if label.is_empty() => format!("update {seq}"),
                Some(Origin::Update { seq, label }) => format!("update {seq} ({label})"),
                None => "an earlier update".to_string(),
            },
        },
        Support::Rule { rule, premises } => {
            let r = &engine.compiled().rules[rule as usize];
            let mut explained: Vec<Explanation> = premises
                .iter()
                .filter_map(|p| node(engine, *p, locate, path))
                .collect();
            explained.extend(builtin_premises(engine, r, premises));
            Why::Derived {
                rule: r.name.clone(),
                at: r.span.map(locate),
                premises: explained,
            }
        }
    };
    path.remove(&fact);
    Some(Explanation {
        fact: text,
        conf: entry.conf,
        why,
    })
}

/// The built-in conditions of `rule` as they held in the derivation from
/// `premises`: the rule's variables are bound again by matching its body
/// against the premises in order, then each built-in is evaluated and shown
/// with its arguments.
fn builtin_premises(engine: &Engine, rule: &CRule, premises: &[TermId]) -> Vec<Explanation> {
    if !rule
        .full
        .steps
        .iter()
        .any(|s| matches!(s, Step::Builtin(..)))
    {
        return Vec::new();
    }
    // Built-ins and arithmetic may need terms interned: a scratch copy of
    // the store, made only for rules that have built-ins.
    let mut store = engine.store().clone();
    let mut frame = vec![TermId(u32::MAX); rule.nvars];
    let mut out = Vec::new();
    for step in &rule.full.steps {
        match step {
            Step::Scan { pat, slot, .. }
            | Step::Trigger {
                pat,
                slot: Some(slot),
                ..
            } => {
                if let Some(&fact) = premises.get(*slot as usize) {
                    eval::matches(&store, pat, fact, &mut frame);
                }
            }
            Step::Holds(var, slot) => {
                if let Some(&fact) = premises.get(*slot as usize) {
                    frame[*var as usize] = fact;
                }
            }
            Step::Unify(pat, expr) => {
                if let Some(value) = eval::eval(&mut store, expr, &frame) {
                    eval::matches(&store, pat, value, &mut frame);
                }
            }
            Step::Builtin(builtin, args) => {
                if !eval::builtin_holds(&mut store, *builtin, args, &mut frame) {
                    continue;
                }
                let values: Option<Vec<TermId>> = args
                    .iter()
                    .map(|a| match a {
                        Arg::In(e) => eval::eval(&mut store, e, &frame),
                        Arg::Out(p) => pattern_value(&mut store, p, &frame),
                    })
                    .collect();
                if let Some(values) = values {
                    let atom = store.app(builtin.name(), &values);
                    out.push(Explanation {
                        fact: store.show(atom).to_string(),
                        conf: Conf::ONE,
                        why: Why::BuiltIn,
                    });
                }
            }
            _ => {}
        }
    }
    out
}

/// The term a pattern stands for once its variables are bound (`_` for a
/// wildcard).
fn pattern_value(store: &mut TermStore, pat: &MPat, frame: &[TermId]) -> Option<TermId> {
    match pat {
        MPat::Bind(v) | MPat::Check(v) => Some(frame[*v as usize]).filter(|t| t.0 != u32::MAX),
        MPat::Wild => Some(store.app("_", &[])),
        MPat::Const(t) => Some(*t),
        MPat::App(f, args) => {
            let values: Option<Vec<TermId>> = args
                .iter()
                .map(|a| pattern_value(store, a, frame))
                .collect();
            Some(store.app_sym(*f, &values?))
        }
    }
}

impl Explanation {
    /// The tree as indented text, one fact per line.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        self.write(0, &mut out);
        out
    }

    fn write(&self, depth: usize, out: &mut String) {
        let pad = "  ".repeat(depth);
        match &self.why {
            Why::Asserted { from } => {
                out.push_str(&format!(
                    "{pad}{} {}  <- asserted at {from}\n",
                    self.fact, self.conf
                ));
            }
            Why::Derived { rule, at, premises } => {
                let at = at.as_ref().map(|a| format!(" ({a})")).unwrap_or_default();
                out.push_str(&format!(
                    "{pad}{} {}  <- rule `{rule}`{at}\n",
                    self.fact, self.conf
                ));
                for p in premises {
                    p.write(depth + 1, out);
                }
            }
            Why::BelowThreshold {
                threshold,
                conclusion,
            } => {
                out.push_str(&format!(
                    "{pad}{} {}  <- belief below the adoption threshold {threshold}\n",
                    self.fact, self.conf
                ));
                conclusion.write(depth + 1, out);
            }
            Why::BuiltIn => {
                out.push_str(&format!("{pad}{} — built-in\n", self.fact));
            }
            Why::Repeated => {
                out.push_str(&format!("{pad}{} {}  (see above)\n", self.fact, self.conf));
            }
        }
    }
}

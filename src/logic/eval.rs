//! Running one join plan: matching patterns against facts, probing
//! indexes, evaluating built-ins, and emitting head facts with the
//! confidence and premises of each derivation.

use super::compile::{Arg, CRule, Expr, FlatHead, KeySrc, MPat, Plan, Step};
use super::conf::Conf;
use super::db::{Db, Facts, Key};
use super::program::Builtin;
use super::term::{Number, Term, TermId, TermStore};
use crate::syntax::kb::ast::{ArithOp, CompareOp};
use rustc_hash::FxHashSet;

/// Which state of the database a plan sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The state being built: facts marked as lost are invisible.
    New,
    /// An over-approximation of the state before the update: every stored
    /// fact is visible and negations are assumed to hold. Used to find
    /// every derivation that might have used a lost fact.
    Old,
}

/// One derivation found by a plan.
#[derive(Clone, Debug)]
pub struct Emission {
    /// The derived fact.
    pub fact: TermId,
    /// Confidence of the derivation.
    pub conf: Conf,
    /// Rule index.
    pub rule: u32,
    /// Start of its premises in [`Emissions::premises`].
    pub start: u32,
}

/// Emissions of one or more plan runs, premises stored flat.
#[derive(Clone, Debug, Default)]
pub struct Emissions {
    /// The derivations.
    pub items: Vec<Emission>,
    /// Premises of all derivations, `npremises` per derivation.
    pub premises: Vec<TermId>,
}

/// A head that broke a term limit.
#[derive(Clone, Debug)]
pub struct TermLimitHit {
    /// The rule.
    pub rule: u32,
    /// The offending term.
    pub term: TermId,
}

/// Settings one run needs from the engine.
pub struct RunCfg<'a> {
    /// The facts visible as lost.
    pub gone: &'a FxHashSet<TermId>,
    /// The view.
    pub view: View,
    /// Term depth limit.
    pub max_depth: u32,
    /// Term size limit.
    pub max_size: u32,
}

/// Runs `plan` of `rule` with the frame pre-filled, appending derivations.
#[allow(clippy::too_many_arguments)]
pub fn run_plan(
    store: &mut TermStore,
    db: &Db,
    cfg: &RunCfg<'_>,
    rule_id: u32,
    rule: &CRule,
    plan: &Plan,
    frame: &mut [TermId],
    triggers: &[TermId],
    out: &mut Emissions,
) -> Result<(), TermLimitHit> {
    let mut premises = vec![TermId(u32::MAX); rule.npremises];
    let mut join = Join {
        store,
        db,
        cfg,
        rule_id,
        rule,
        triggers,
        premises: &mut premises,
        out,
        batch: Batch {
            on: rule.flat_heads.is_some(),
            heads: rule.flat_heads.as_deref().unwrap_or_default(),
            ..Batch::default()
        },
    };
    join.step(&plan.steps, 0, frame, rule.conf)?;
    join.flush()
}

/// Derivations of a rule with flat heads, held back so that their heads
/// are interned in groups: each head's slot in the term table is touched
/// when it is found and read when the group is full, so the cache misses
/// of a group overlap instead of coming one after another (a derived head
/// of a large relation is almost always a miss). Order is kept: the group
/// is emitted as if each derivation had been emitted when found.
#[derive(Default)]
struct Batch<'a> {
    /// Whether the rule's heads are all flat.
    on: bool,
    heads: &'a [FlatHead],
    /// Held derivations: head number, its arguments, confidence and the
    /// start of its premises in `premises`.
    items: Vec<(usize, [TermId; 3], Conf, usize)>,
    premises: Vec<TermId>,
    /// The interned heads of `items`, while they are emitted.
    facts: Vec<TermId>,
}

/// Derivations held before their heads are interned.
const BATCH: usize = 16;

struct Join<'a, 'b> {
    store: &'a mut TermStore,
    db: &'a Db,
    cfg: &'a RunCfg<'b>,
    rule_id: u32,
    rule: &'a CRule,
    triggers: &'a [TermId],
    premises: &'a mut Vec<TermId>,
    out: &'a mut Emissions,
    batch: Batch<'a>,
}

impl Join<'_, '_> {
    /// Visibility of a fact found in a relation or index (always stored).
    fn visible_stored(&self, fact: TermId) -> bool {
        self.cfg.view == View::Old || self.cfg.gone.is_empty() || !self.cfg.gone.contains(&fact)
    }

    fn visible(&self, fact: TermId) -> bool {
        match self.db.get(fact) {
            None => false,
            Some(_) => {
                self.cfg.view == View::Old
                    || self.cfg.gone.is_empty()
                    || !self.cfg.gone.contains(&fact)
            }
        }
    }

    fn conf_of(&self, fact: TermId) -> Conf {
        self.db.get(fact).map_or(Conf::ONE, |e| e.conf)
    }

    fn step(
        &mut self,
        steps: &[Step],
        i: usize,
        frame: &mut [TermId],
        conf: Conf,
    ) -> Result<(), TermLimitHit> {
        let Some(step) = steps.get(i) else {
            return self.emit(frame, conf);
        };
        match step {
            Step::Trigger { pred, pat, slot } => {
                for &fact in self.triggers {
                    if pred.is_some() && self.store.pred_of(fact) != *pred {
                        continue;
                    }
                    if !matches(self.store, pat, fact, frame) {
                        continue;
                    }
                    let c = match slot {
                        Some(s) => {
                            if !self.visible(fact) {
                                continue;
                            }
                            self.premises[*s as usize] = fact;
                            conf.and(self.conf_of(fact))
                        }
                        None => conf,
                    };
                    self.step(steps, i + 1, frame, c)?;
                }
            }
            Step::Scan {
                pred,
                pat,
                index,
                slot,
            } => {
                let db = self.db;
                let facts = match index {
                    Some((id, srcs)) => db.bucket(self.store, *id, &key(srcs, frame)),
                    None => Facts::Slice(db.relation(*pred)),
                };
                for fact in facts.iter() {
                    if !self.visible_stored(fact) || !matches(self.store, pat, fact, frame) {
                        continue;
                    }
                    self.premises[*slot as usize] = fact;
                    let c = conf.and(self.conf_of(fact));
                    self.step(steps, i + 1, frame, c)?;
                }
            }
            Step::Holds(v, slot) => {
                let fact = frame[*v as usize];
                if self.visible(fact) {
                    self.premises[*slot as usize] = fact;
                    let c = conf.and(self.conf_of(fact));
                    self.step(steps, i + 1, frame, c)?;
                }
            }
            Step::Neg { pred, pat, index } => {
                if self.cfg.view == View::Old || !self.any_match(*pred, pat, index, frame) {
                    self.step(steps, i + 1, frame, conf)?;
                }
            }
            Step::Filter(op, a, b) => {
                let (Some(x), Some(y)) = (self.eval(a, frame), self.eval(b, frame)) else {
                    return Ok(());
                };
                if compare(self.store, *op, x, y) {
                    self.step(steps, i + 1, frame, conf)?;
                }
            }
            Step::Unify(p, e) => {
                let Some(value) = self.eval(e, frame) else {
                    return Ok(());
                };
                if matches(self.store, p, value, frame) {
                    self.step(steps, i + 1, frame, conf)?;
                }
            }
            Step::Builtin(b, args) => {
                if self.builtin(*b, args, frame) {
                    self.step(steps, i + 1, frame, conf)?;
                }
            }
        }
        Ok(())
    }

    fn any_match(
        &self,
        pred: super::term::Pred,
        pat: &MPat,
        index: &Option<(usize, Vec<KeySrc>)>,
        frame: &mut [TermId],
    ) -> bool {
        if index.is_none()
            && let Some(t) = ground(self.store, pat, frame)
        {
            return self.visible(t);
        }
        let facts = match index {
            Some((id, srcs)) => self.db.bucket(self.store, *id, &key(srcs, frame)),
            None => Facts::Slice(self.db.relation(pred)),
        };
        facts
            .iter()
            .any(|f| self.visible_stored(f) && matches(self.store, pat, f, frame))
    }

    fn emit(&mut self, frame: &mut [TermId], conf: Conf) -> Result<(), TermLimitHit> {
        if self.batch.on {
            return self.hold(frame, conf);
        }
        let start = self.out.premises.len() as u32;
        let mut kept = false;
        for h in 0..self.rule.heads.len() {
            let Some(head) = self.eval(&self.rule.heads[h], frame) else {
                continue;
            };
            if self.known(head, conf) {
                continue;
            }
            let shape = self.store.shape(head);
            if shape.depth > self.cfg.max_depth || shape.size > self.cfg.max_size {
                return Err(TermLimitHit {
                    rule: self.rule_id,
                    term: head,
                });
            }
            self.out.items.push(Emission {
                fact: head,
                conf,
                rule: self.rule_id,
                start,
            });
            kept = true;
        }
        if kept {
            self.out.premises.extend_from_slice(self.premises);
        }
        Ok(())
    }

    /// Holds a derivation of a rule with flat heads (see [`Batch`]).
    fn hold(&mut self, frame: &[TermId], conf: Conf) -> Result<(), TermLimitHit> {
        let start = self.batch.premises.len();
        self.batch.premises.extend_from_slice(self.premises);
        for (h, head) in self.batch.heads.iter().enumerate() {
            let mut args = [TermId(0); 3];
            for (slot, a) in args.iter_mut().zip(&head.args) {
                *slot = match a {
                    Ok(v) => frame[*v as usize],
                    Err(t) => *t,
                };
            }
            self.store.touch_app(head.functor, &args[..head.args.len()]);
            self.batch.items.push((h, args, conf, start));
        }
        if self.batch.items.len() >= BATCH {
            self.flush()?;
        }
        Ok(())
    }

    /// Interns and emits the held derivations, in the order they were found.
    fn flush(&mut self) -> Result<(), TermLimitHit> {
        let n = self.rule.npremises;
        let mut last = usize::MAX;
        let mut out_start = 0;
        // Intern every head first (their slots were touched when held),
        // touching each head's entry, then look the entries up.
        self.batch.facts.clear();
        for &(h, args, _, _) in &self.batch.items {
            let head = &self.batch.heads[h];
            let fact = self
                .store
                .intern_app(head.functor, &args[..head.args.len()]);
            self.db.touch(fact);
            self.batch.facts.push(fact);
        }
        for i in 0..self.batch.items.len() {
            let (_, _, conf, start) = self.batch.items[i];
            let fact = self.batch.facts[i];
            if self.known(fact, conf) {
                continue;
            }
            let shape = self.store.shape(fact);
            if shape.depth > self.cfg.max_depth || shape.size > self.cfg.max_size {
                self.batch.items.clear();
                self.batch.premises.clear();
                return Err(TermLimitHit {
                    rule: self.rule_id,
                    term: fact,
                });
            }
            if start != last {
                last = start;
                out_start = self.out.premises.len() as u32;
                self.out
                    .premises
                    .extend_from_slice(&self.batch.premises[start..start + n]);
            }
            self.out.items.push(Emission {
                fact,
                conf,
                rule: self.rule_id,
                start: out_start,
            });
        }
        self.batch.items.clear();
        self.batch.premises.clear();
        Ok(())
    }

    /// Whether deriving `fact` with `conf` cannot change the new state: the
    /// fact is stored, visible and at least as believed already, so
    /// applying the derivation would do nothing. Such derivations (most of
    /// them in a dense transitive closure) are dropped before they are
    /// recorded. Never in the old view, where every derivation marks its
    /// head.
    fn known(&self, fact: TermId, conf: Conf) -> bool {
        self.cfg.view == View::New
            && self.db.get(fact).is_some_and(|e| !conf.improves(e.conf))
            && (self.cfg.gone.is_empty() || !self.cfg.gone.contains(&fact))
    }

    fn eval(&mut self, e: &Expr, frame: &[TermId]) -> Option<TermId> {
        eval(self.store, e, frame)
    }

    fn builtin(&mut self, b: Builtin, args: &[Arg], frame: &mut [TermId]) -> bool {
        builtin_holds(self.store, b, args, frame)
    }
}

/// Whether built-in `b` holds for `args` under `frame`, binding its output
/// arguments (`functor/3`'s F and N, `arg/3`'s A) in `frame`.
pub fn builtin_holds(
    store: &mut TermStore,
    b: Builtin,
    args: &[Arg],
    frame: &mut [TermId],
) -> bool {
    let mut vals = Vec::with_capacity(args.len());
    for a in args {
        vals.push(match a {
            Arg::In(e) => Some(match eval(store, e, frame) {
                Some(v) => v,
                None => return false,
            }),
            Arg::Out(_) => None,
        });
    }
    let out = |store: &TermStore, frame: &mut [TermId], i: usize, value: TermId| match &args[i] {
        Arg::In(_) => vals[i] == Some(value),
        Arg::Out(p) => matches(store, p, value, frame),
    };
    let Some(t) = vals
        .get(match b {
            Builtin::Arg => 1,
            _ => 0,
        })
        .copied()
        .flatten()
    else {
        return false;
    };
    match b {
        Builtin::Compound => matches!(store.get(t), Term::App(..)),
        Builtin::Symbol => matches!(store.get(t), Term::Sym(_)),
        Builtin::Number => store.number(t).is_some(),
        Builtin::String => matches!(store.get(t), Term::Str(_)),
        Builtin::Functor => {
            let (name, arity) = match store.get(t).clone() {
                Term::App(f, a) => (f, a.len()),
                Term::Sym(s) => (s, 0),
                _ => {
                    return out(store, frame, 1, t) && {
                        let zero = store.int(0);
                        out(store, frame, 2, zero)
                    };
                }
            };
            let f = store.intern(Term::Sym(name));
            let n = store.int(arity as i64);
            out(store, frame, 1, f) && out(store, frame, 2, n)
        }
        Builtin::Arg => {
            let Some(Number::Int(n)) = vals[0].and_then(|v| store.number(v)) else {
                return false;
            };
            let args_t = store.args(t);
            if n < 1 || n as usize > args_t.len() {
                return false;
            }
            let a = args_t[n as usize - 1];
            out(store, frame, 2, a)
        }
    }
}

fn key(srcs: &[KeySrc], frame: &[TermId]) -> Key {
    let mut k = [u32::MAX; 3];
    for (slot, src) in k.iter_mut().zip(srcs) {
        *slot = match src {
            KeySrc::Const(t) => t.0,
            KeySrc::Var(v) => frame[*v as usize].0,
        };
    }
    k
}

/// Matches a ground term against a pattern, binding `Bind` variables.
pub fn matches(store: &TermStore, pat: &MPat, t: TermId, frame: &mut [TermId]) -> bool {
    match pat {
        MPat::App(f, args) => match store.get(t) {
            Term::App(g, targs) if g == f && targs.len() == args.len() => {
                // The arguments of a flat atom are leaves: matched here,
                // not by a call each (matching was a sixth of the
                // instructions of same-generation).
                args.iter().zip(targs.iter()).all(|(p, &a)| {
                    match_leaf(p, a, frame).unwrap_or_else(|| matches(store, p, a, frame))
                })
            }
            _ => false,
        },
        leaf => match_leaf(leaf, t, frame).unwrap_or(false),
    }
}

/// Matches `t` against a pattern that is not a compound; `None` for a
/// compound pattern.
#[inline(always)]
fn match_leaf(pat: &MPat, t: TermId, frame: &mut [TermId]) -> Option<bool> {
    Some(match pat {
        MPat::Bind(v) => {
            frame[*v as usize] = t;
            true
        }
        MPat::Check(v) => frame[*v as usize] == t,
        MPat::Wild => true,
        MPat::Const(c) => *c == t,
        MPat::App(..) => return None,
    })
}

/// The ground term a check-only pattern denotes, if it has no wildcards and
/// the term exists (a term never interned cannot be a fact).
fn ground(store: &TermStore, pat: &MPat, frame: &[TermId]) -> Option<TermId> {
    match pat {
        MPat::Check(v) | MPat::Bind(v) => Some(frame[*v as usize]),
        MPat::Wild => None,
        MPat::Const(c) => Some(*c),
        MPat::App(f, args) => {
            let mut small = [TermId(0); 8];
            let mut big = Vec::new();
            for (i, a) in args.iter().enumerate() {
                let t = ground(store, a, frame)?;
                if args.len() <= small.len() {
                    small[i] = t;
                } else {
                    big.push(t);
                }
            }
            let ids = if args.len() <= small.len() {
                &small[..args.len()]
            } else {
                &big[..]
            };
            // A missing subterm means the whole term was never built: report
            // a term id no fact has.
            Some(store.find_app(*f, ids).unwrap_or(TermId(u32::MAX)))
        }
    }
}

/// Evaluates an expression over bound variables: builds compound terms,
/// computes arithmetic. `None` when arithmetic fails (non-numbers,
/// division by zero, overflow): the derivation is dropped.
pub fn eval(store: &mut TermStore, e: &Expr, frame: &[TermId]) -> Option<TermId> {
    match e {
        Expr::Var(v) => Some(frame[*v as usize]),
        Expr::Const(t) => Some(*t),
        Expr::App(f, args) => {
            let mut small = [TermId(0); 8];
            if args.len() <= small.len() {
                for (slot, a) in small.iter_mut().zip(args.iter()) {
                    *slot = eval(store, a, frame)?;
                }
                return Some(store.intern_app(*f, &small[..args.len()]));
            }
            let mut ids = Vec::with_capacity(args.len());
            for a in args.iter() {
                ids.push(eval(store, a, frame)?);
            }
            Some(store.intern_app(*f, &ids))
        }
        Expr::Arith(op, a, b) => {
            let x = eval(store, a, frame).and_then(|t| store.number(t))?;
            let y = eval(store, b, frame).and_then(|t| store.number(t))?;
            let n = arith(*op, x, y)?;
            Some(match n {
                Number::Int(i) => store.int(i),
                Number::Float(f) => store.float(f),
            })
        }
        Expr::Neg(a) => {
            let x = eval(store, a, frame).and_then(|t| store.number(t))?;
            Some(match x {
                Number::Int(i) => store.int(i.checked_neg()?),
                Number::Float(f) => store.float(-f),
            })
        }
    }
}

fn arith(op: ArithOp, x: Number, y: Number) -> Option<Number> {
    match (x, y) {
        (Number::Int(a), Number::Int(b)) => Some(Number::Int(match op {
            ArithOp::Add => a.checked_add(b)?,
            ArithOp::Sub => a.checked_sub(b)?,
            ArithOp::Mul => a.checked_mul(b)?,
            ArithOp::Div => a.checked_div(b)?,
            ArithOp::Mod => a.checked_rem_euclid(b)?,
        })),
        _ => {
            let (a, b) = (x.as_f64(), y.as_f64());
            let r = match op {
                ArithOp::Add => a + b,
                ArithOp::Sub => a - b,
                ArithOp::Mul => a * b,
                ArithOp::Div => a / b,
                ArithOp::Mod => a.rem_euclid(b),
            };
            r.is_finite().then_some(Number::Float(r))
        }
    }
}

/// Compares two terms: numbers by value (so `1 = 1.0`), other terms by
/// identity for `=`/`!=` and by the standard order for `<` and friends.
pub fn compare(store: &TermStore, op: CompareOp, a: TermId, b: TermId) -> bool {
    use std::cmp::Ordering;
    let ord = match (store.number(a), store.number(b)) {
        (Some(x), Some(y)) => match x.partial_cmp(&y) {
            Some(o) => o,
            None => return op == CompareOp::Ne,
        },
        _ if a == b => Ordering::Equal,
        _ => match store.compare(a, b) {
            Ordering::Equal => Ordering::Less,
            o => o,
        },
    };
    match op {
        CompareOp::Eq => ord == Ordering::Equal,
        CompareOp::Ne => ord != Ordering::Equal,
        CompareOp::Lt => ord == Ordering::Less,
        CompareOp::Le => ord != Ordering::Greater,
        CompareOp::Gt => ord == Ordering::Greater,
        CompareOp::Ge => ord != Ordering::Less,
    }
}

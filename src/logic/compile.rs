//! Rule compilation: strata from the predicate dependency graph, join plans
//! with their join order and the indexes they probe, all decided before
//! any fact is seen.
//!
//! Each rule gets
//! * a **full plan**, used when a stratum is first evaluated;
//! * one **trigger plan** per positive literal, negated literal and
//!   variable literal: the literal is matched against a small set of changed
//!   facts first, then the rest of the body is joined against the database
//!   (semi-naive evaluation, overdeletion and re-insertion all use these);
//! * one **rederive plan** per head: the head's variables are bound from a
//!   fact that lost a derivation, and the body is evaluated goal-directed to
//!   see whether another derivation remains.
//!
//! Join order is greedy: filters (comparisons, negations, built-ins, bound
//! variable literals) run as soon as their variables are bound; among the
//! positive atoms, the one with the most bound positions (constants or
//! bound variables, at any depth inside nested terms) goes next. The bound
//! positions of that atom, up to [`MAX_KEY`] of them, form the key of a hash
//! index on its predicate, identified by the paths from the atom's root
//! (`[1, 0]` is the first argument of the second argument).

use super::conf::Conf;
use super::program::{BodyLit, Builtin, Pat, Program, Var};
use super::safety;
use super::term::{Pred, Sym, TermId, TermStore};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::{ArithOp, CompareOp};
use rustc_hash::{FxHashMap, FxHashSet};
mod dump;
mod errors;
mod stratify;

pub use dump::{Dump, rule_text};
use dump::{lit_text, pat_text};
use errors::{arithmetic_in_atom, rule_error, unsafe_literal};
use stratify::stratify;

/// Most positions one index key covers; further bound positions are
/// checked by matching.
pub const MAX_KEY: usize = 3;

/// A path from an atom's root to a subterm: argument numbers from 0.
pub type Path = Vec<u8>;

/// A matching pattern where each variable occurrence already knows whether
/// it binds (first occurrence in plan order) or checks.
#[derive(Clone, Debug, PartialEq)]
pub enum MPat {
    /// First occurrence: bind the variable to the subterm.
    Bind(u16),
    /// Later occurrence: the subterm must equal the variable's value.
    Check(u16),
    /// `_`.
    Wild,
    /// A ground subterm.
    Const(TermId),
    /// `f(…)` with some non-ground argument.
    App(Sym, Box<[MPat]>),
}

/// An arithmetic or term expression evaluated over bound variables.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A bound variable.
    Var(u16),
    /// A ground term.
    Const(TermId),
    /// A compound built from bound parts.
    App(Sym, Box<[Expr]>),
    /// Arithmetic.
    Arith(ArithOp, Box<Expr>, Box<Expr>),
    /// Negation.
    Neg(Box<Expr>),
}

/// Where one component of an index key comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KeySrc {
    /// A constant in the pattern.
    Const(TermId),
    /// A variable bound earlier.
    Var(u16),
}

/// An index: a predicate and the positions its key is made of.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct IndexSpec {
    /// Which relation.
    pub pred: Pred,
    /// Paths of the key positions.
    pub paths: Vec<Path>,
}

/// Identifies an [`IndexSpec`] in [`Compiled::indexes`].
pub type IndexId = usize;

/// One step of a join plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Match the trigger facts (the delta) against this literal's pattern.
    Trigger {
        /// The literal's predicate (`None` for a variable literal).
        pred: Option<Pred>,
        /// The pattern (for a variable literal, `Bind(v)`).
        pat: MPat,
        /// Premise slot of the matched fact (`None` for a negated literal).
        slot: Option<u8>,
    },
    /// Join with a relation, through an index when some position is bound.
    Scan {
        /// The relation.
        pred: Pred,
        /// The pattern.
        pat: MPat,
        /// Index and key sources, or `None` for a full scan.
        index: Option<(IndexId, Vec<KeySrc>)>,
        /// Premise slot (the literal's rank among premise literals).
        slot: u8,
    },
    /// A bound variable literal: its value must be a fact (variable, slot).
    Holds(u16, u8),
    /// `not atom` with every variable bound (wildcards allowed).
    Neg {
        /// The relation.
        pred: Pred,
        /// The pattern (checks only).
        pat: MPat,
        /// Index and key sources when the pattern has wildcards.
        index: Option<(IndexId, Vec<KeySrc>)>,
    },
    /// A comparison between two evaluable sides.
    Filter(CompareOp, Expr, Expr),
    /// `pattern = expr`: evaluate `expr`, match the value against `pattern`.
    Unify(MPat, Expr),
    /// A term-inspection built-in; unbound argument patterns bind.
    Builtin(Builtin, Vec<Arg>),
}

/// An argument of a built-in: evaluated when bound, matched when not.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    /// Bound: its value.
    In(Expr),
    /// Not bound yet: match the built-in's result against it.
    Out(MPat),
}

/// A join plan: steps in order; at the end the heads are built.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Plan {
    /// The steps.
    pub steps: Vec<Step>,
}

/// How a trigger plan's first literal relates to the changed facts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TriggerKind {
    /// A positive literal: new facts derive more, lost facts lose support.
    Pos,
    /// A negated literal: new facts remove support, lost facts add it.
    Neg,
    /// A variable literal (`G`): any fact.
    Holds,
}

/// A trigger plan of one rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Trigger {
    /// Position of the triggering literal in the body.
    pub literal: usize,
    /// What kind of literal it is.
    pub kind: TriggerKind,
    /// The plan, starting with [`Step::Trigger`].
    pub plan: Plan,
}

/// A compiled rule.
#[derive(Clone, Debug, PartialEq)]
pub struct CRule {
    /// Name for explanations and errors.
    pub name: String,
    /// Confidence of the step.
    pub conf: Conf,
    /// Where it is written.
    pub span: Option<Span>,
    /// Heads, as expressions over the body's variables.
    pub heads: Vec<Expr>,
    /// The heads as flat atoms, when every one is (computed once here, not
    /// per evaluation).
    pub flat_heads: Option<Vec<FlatHead>>,
    /// Head predicates.
    pub head_preds: Vec<Pred>,
    /// Plan evaluating the whole body.
    pub full: Plan,
    /// Semi-naive / update plans.
    pub triggers: Vec<Trigger>,
    /// Goal-directed plans, one per head, with that head's variables bound.
    pub rederive: Vec<(MPat, Plan)>,
    /// Number of variables.
    pub nvars: usize,
    /// Number of premises a derivation records (positive and variable
    /// literals, in body order).
    pub npremises: usize,
    /// Stratum it is evaluated in.
    pub stratum: usize,
    /// The rule's text, for dumps and limit errors.
    pub text: String,
}

/// The compiled program.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// Rules in source order.
    pub rules: Vec<CRule>,
    /// Rule ids per stratum, lowest first.
    pub strata: Vec<Vec<usize>>,
    /// Stratum of each predicate that is derived or used; others are 0.
    pub pred_stratum: FxHashMap<Pred, usize>,
    /// Every index some plan probes.
    pub indexes: Vec<IndexSpec>,
    /// Indexes per predicate.
    pub indexes_of: FxHashMap<Pred, Vec<IndexId>>,
    /// Trigger plans by the predicate of their literal: (rule, trigger).
    pub pos_triggers: FxHashMap<Pred, Vec<(usize, usize)>>,
    /// Negated-literal triggers by predicate.
    pub neg_triggers: FxHashMap<Pred, Vec<(usize, usize)>>,
    /// Variable-literal triggers (fire on any fact).
    pub holds_triggers: Vec<(usize, usize)>,
    /// Rules and heads that may derive a predicate: (rule, head).
    pub producers: FxHashMap<Pred, Vec<(usize, usize)>>,
    /// The `itk/2` predicate of intentions to know.
    pub itk: Pred,
    /// The constant `self`.
    pub self_term: TermId,
}

impl Compiled {
    /// The stratum of a predicate.
    pub fn stratum_of(&self, pred: Pred) -> usize {
        self.pred_stratum.get(&pred).copied().unwrap_or(0)
    }
}

/// Compiles a program: checks safety and stratification, orders joins and
/// chooses indexes. Errors name the rule and point at it when it has a span.
pub fn compile(store: &mut TermStore, program: &Program) -> Result<Compiled, Vec<Diagnostic>> {
    let itk_sym = store.sym("itk");
    let itk = Pred {
        name: itk_sym,
        arity: 2,
    };
    let self_term = store.constant("self");
    let mut errors = Vec::new();
    let mut ctx = IndexTable::default();
    let mut rules = Vec::new();
    for rule in &program.rules {
        match compile_rule(store, rule, &mut ctx) {
            Ok(r) => rules.push(r),
            Err(d) => errors.push(d),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let (strata, pred_stratum) = stratify(store, &mut rules, itk, &mut errors);
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut compiled = Compiled {
        rules,
        strata,
        pred_stratum,
        indexes: ctx.specs,
        indexes_of: FxHashMap::default(),
        pos_triggers: FxHashMap::default(),
        neg_triggers: FxHashMap::default(),
        holds_triggers: Vec::new(),
        producers: FxHashMap::default(),
        itk,
        self_term,
    };
    for (i, spec) in compiled.indexes.iter().enumerate() {
        compiled.indexes_of.entry(spec.pred).or_default().push(i);
    }
    for (r, rule) in compiled.rules.iter().enumerate() {
        for (t, trig) in rule.triggers.iter().enumerate() {
            let Some(Step::Trigger { pred, .. }) = trig.plan.steps.first() else {
                continue;
            };
            match (trig.kind, pred) {
                (TriggerKind::Pos, Some(p)) => compiled.pos_triggers.entry(*p).or_default(),
                (TriggerKind::Neg, Some(p)) => compiled.neg_triggers.entry(*p).or_default(),
                _ => &mut compiled.holds_triggers,
            }
            .push((r, t));
        }
        for (h, pred) in rule.head_preds.iter().enumerate() {
            compiled.producers.entry(*pred).or_default().push((r, h));
        }
    }
    Ok(compiled)
}

#[derive(Default)]
struct IndexTable {
    specs: Vec<IndexSpec>,
    ids: FxHashMap<IndexSpec, IndexId>,
}

impl IndexTable {
    fn id(&mut self, spec: IndexSpec) -> IndexId {
        if let Some(&id) = self.ids.get(&spec) {
            return id;
        }
        self.specs.push(spec.clone());
        self.ids.insert(spec, self.specs.len() - 1);
        self.specs.len() - 1
    }
}

fn compile_rule(
    store: &mut TermStore,
    rule: &super::program::Rule,
    table: &mut IndexTable,
) -> Result<CRule, Diagnostic> {
    let text = rule_text(store, rule);
    let mut head_preds = Vec::new();
    for head in &rule.heads {
        match head.pred(store) {
            Some(p) if Builtin::find(store.name(p.name), p.arity as usize).is_some() => {
                return Err(rule_error(
                    super::builtins::RESERVED,
                    rule,
                    format!(
                        "rule `{}` derives `{}/{}`, which is a built-in",
                        rule.name,
                        store.name(p.name),
                        p.arity
                    ),
                    "rename the predicate; built-ins cannot be derived",
                ));
            }
            Some(_) if has_wild(head) => {
                return Err(safety::wildcard_in_head("head", rule.span)
                    .with_note(format!("in rule `{}`", rule.name)));
            }
            Some(_) if head.has_arith() => {
                return Err(arithmetic_in_atom(
                    store,
                    rule,
                    head,
                    "head",
                    "bind the value in the body first: `N = M + 1 => p(N)`",
                ));
            }
            Some(p) => head_preds.push(p),
            None => {
                return Err(rule_error(
                    super::codes::BAD_LITERAL,
                    rule,
                    format!(
                        "a head of rule `{}` is not an atom: {}",
                        rule.name,
                        pat_text(store, rule, head)
                    ),
                    "a head must be `name` or `name(args)`",
                ));
            }
        }
    }
    if rule.heads.is_empty() {
        return Err(rule_error(
            super::codes::BAD_LITERAL,
            rule,
            format!("rule `{}` has no head", rule.name),
            "write at least one atom after `=>`",
        ));
    }
    let full = order(store, rule, &[], None, table)?;
    let mut triggers = Vec::new();
    for (i, lit) in rule.body.iter().enumerate() {
        let kind = match lit {
            BodyLit::Pos(_) => TriggerKind::Pos,
            BodyLit::Neg(_) => TriggerKind::Neg,
            BodyLit::Holds(_) => TriggerKind::Holds,
            _ => continue,
        };
        let plan = order(store, rule, &[], Some(i), table)?;
        triggers.push(Trigger {
            literal: i,
            kind,
            plan: plan.0,
        });
    }
    let mut rederive = Vec::new();
    for head in &rule.heads {
        let mut vars = Vec::new();
        head.vars(&mut vars);
        let mut bound = FxHashSet::default();
        let hpat = to_mpat(head, &mut bound);
        let plan = order(store, rule, &vars, None, table)?;
        rederive.push((hpat, plan.0));
    }
    let bound: FxHashSet<u16> = full.1;
    let heads = rule
        .heads
        .iter()
        .map(|h| {
            let mut vars = Vec::new();
            h.vars(&mut vars);
            match vars.iter().find(|v| !bound.contains(&v.0)) {
                Some(v) => Err(safety::unsafe_head(var_name(rule, *v), "head", rule.span)
                    .with_note(format!("in rule `{}`", rule.name))),
                None => Ok(to_expr(h)),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CRule {
        name: rule.name.clone(),
        conf: rule.conf,
        span: rule.span,
        flat_heads: flat_heads(&heads),
        heads,
        head_preds,
        full: full.0,
        triggers,
        rederive,
        nvars: rule.var_names.len(),
        npremises: rule
            .body
            .iter()
            .filter(|l| matches!(l, BodyLit::Pos(_) | BodyLit::Holds(_)))
            .count(),
        stratum: 0,
        text,
    })
}

/// A head `f(X, c, …)` of one to three variables and constants.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatHead {
    /// The head's functor.
    pub functor: Sym,
    /// Each argument: a variable's slot (`Ok`) or a constant (`Err`).
    pub args: Vec<Result<u16, TermId>>,
}

/// The heads if every one is flat (the evaluator then interns derived
/// heads in groups; see `eval::Batch`).
fn flat_heads(heads: &[Expr]) -> Option<Vec<FlatHead>> {
    let arg = |a: &Expr| match a {
        Expr::Var(v) => Some(Ok(*v)),
        Expr::Const(t) => Some(Err(*t)),
        _ => None,
    };
    heads
        .iter()
        .map(|h| match h {
            Expr::App(f, args) if (1..=3).contains(&args.len()) => Some(FlatHead {
                functor: *f,
                args: args.iter().map(arg).collect::<Option<_>>()?,
            }),
            _ => None,
        })
        .collect()
}

fn var_name(rule: &super::program::Rule, v: Var) -> &str {
    rule.var_names
        .get(v.0 as usize)
        .map(String::as_str)
        .unwrap_or("?")
}

/// Orders the body. `prebound` variables are bound before the first step;
/// `first` forces a literal to be the trigger. Returns the plan and the
/// variables bound at its end.
fn order(
    store: &TermStore,
    rule: &super::program::Rule,
    prebound: &[Var],
    first: Option<usize>,
    table: &mut IndexTable,
) -> Result<(Plan, FxHashSet<u16>), Diagnostic> {
    let mut bound: FxHashSet<u16> = prebound.iter().map(|v| v.0).collect();
    let mut steps = Vec::new();
    let mut slots = Vec::new();
    let mut next = 0u8;
    for lit in &rule.body {
        if matches!(lit, BodyLit::Pos(_) | BodyLit::Holds(_)) {
            slots.push(Some(next));
            next = next.saturating_add(1);
        } else {
            slots.push(None);
        }
    }
    let mut left: Vec<usize> = (0..rule.body.len()).collect();
    if let Some(i) = first {
        left.retain(|&j| j != i);
        let step = match &rule.body[i] {
            BodyLit::Pos(p) | BodyLit::Neg(p) => Step::Trigger {
                pred: p.pred(store),
                pat: to_mpat(p, &mut bound),
                slot: slots[i],
            },
            BodyLit::Holds(v) => Step::Trigger {
                pred: None,
                pat: to_mpat(&Pat::Var(*v), &mut bound),
                slot: slots[i],
            },
            _ => unreachable_literal(),
        };
        steps.push(step);
        if matches!(rule.body[i], BodyLit::Neg(_)) {
            // The negation must still hold in the new state: keep the check.
            left.insert(0, i);
        }
    }
    while !left.is_empty() {
        if let Some(pos) = left
            .iter()
            .position(|&j| filter_ready(&rule.body[j], &bound))
        {
            let j = left.remove(pos);
            steps.push(filter_step(
                store,
                &rule.body[j],
                slots[j],
                &mut bound,
                table,
            ));
            continue;
        }
        let best = left
            .iter()
            .enumerate()
            .filter(|(_, j)| matches!(rule.body[**j], BodyLit::Pos(_)))
            .max_by_key(|(k, j)| {
                let BodyLit::Pos(p) = &rule.body[**j] else {
                    return (0, 0, 0);
                };
                let mut leaves = Vec::new();
                key_leaves(p, &bound, &mut Vec::new(), &mut leaves);
                let bound_vars = leaves
                    .iter()
                    .filter(|(_, s)| matches!(s, KeySrc::Var(_)))
                    .count();
                (bound_vars, leaves.len(), usize::MAX - k)
            })
            .map(|(k, _)| k);
        let Some(k) = best else {
            let j = left[0];
            return Err(unsafe_literal(store, rule, j, &bound));
        };
        let j = left.remove(k);
        let BodyLit::Pos(p) = &rule.body[j] else {
            continue;
        };
        let pred = p.pred(store).ok_or_else(|| {
            rule_error(
                super::codes::BAD_LITERAL,
                rule,
                format!("a body literal of rule `{}` is not an atom", rule.name),
                "write `name(args)`, a comparison, or a variable bound to an atom",
            )
        })?;
        if p.has_arith() {
            return Err(arithmetic_in_atom(
                store,
                rule,
                p,
                "atom",
                "bind the value first: `N = M + 1, p(N)`",
            ));
        }
        let index = index_for(pred, p, &bound, table);
        steps.push(Step::Scan {
            pred,
            pat: to_mpat(p, &mut bound),
            index,
            slot: slots[j].unwrap_or(0),
        });
    }
    Ok((Plan { steps }, bound))
}

fn unreachable_literal() -> Step {
    Step::Holds(u16::MAX, 0)
}

fn lit_vars(lit: &BodyLit, out: &mut Vec<Var>) {
    match lit {
        BodyLit::Pos(p) | BodyLit::Neg(p) => p.vars(out),
        BodyLit::Cmp(_, a, b) => {
            a.vars(out);
            b.vars(out);
        }
        BodyLit::Holds(v) => out.push(*v),
        BodyLit::Builtin(_, args) => args.iter().for_each(|a| a.vars(out)),
    }
}

fn all_bound(p: &Pat, bound: &FxHashSet<u16>) -> bool {
    let mut vars = Vec::new();
    p.vars(&mut vars);
    vars.iter().all(|v| bound.contains(&v.0))
}

fn filter_ready(lit: &BodyLit, bound: &FxHashSet<u16>) -> bool {
    match lit {
        BodyLit::Pos(_) => false,
        BodyLit::Neg(p) => all_bound(p, bound),
        BodyLit::Holds(v) => bound.contains(&v.0),
        BodyLit::Cmp(CompareOp::Eq, a, b) => {
            (all_bound(a, bound) && (all_bound(b, bound) || !b.has_arith()))
                || (all_bound(b, bound) && !a.has_arith())
        }
        BodyLit::Cmp(_, a, b) => all_bound(a, bound) && all_bound(b, bound),
        BodyLit::Builtin(b, args) => {
            let need: &[usize] = match b {
                Builtin::Functor => &[0],
                Builtin::Arg => &[0, 1],
                _ => &[0],
            };
            need.iter()
                .all(|&i| args.get(i).is_some_and(|a| all_bound(a, bound)))
        }
    }
}

fn filter_step(
    store: &TermStore,
    lit: &BodyLit,
    slot: Option<u8>,
    bound: &mut FxHashSet<u16>,
    table: &mut IndexTable,
) -> Step {
    match lit {
        BodyLit::Neg(p) => {
            let pred = p.pred(store).unwrap_or(Pred {
                name: Sym(u32::MAX),
                arity: 0,
            });
            let index = if has_wild(p) {
                index_for(pred, p, bound, table)
            } else {
                None
            };
            Step::Neg {
                pred,
                pat: to_mpat(p, bound),
                index,
            }
        }
        BodyLit::Holds(v) => Step::Holds(v.0, slot.unwrap_or(0)),
        BodyLit::Cmp(op, a, b) => {
            let (ab, bb) = (all_bound(a, bound), all_bound(b, bound));
            if ab && bb {
                Step::Filter(*op, to_expr(a), to_expr(b))
            } else if ab {
                Step::Unify(to_mpat(b, bound), to_expr(a))
            } else {
                Step::Unify(to_mpat(a, bound), to_expr(b))
            }
        }
        BodyLit::Builtin(b, args) => {
            let args = args
                .iter()
                .map(|a| {
                    if all_bound(a, bound) {
                        Arg::In(to_expr(a))
                    } else {
                        Arg::Out(to_mpat(a, bound))
                    }
                })
                .collect();
            Step::Builtin(*b, args)
        }
        BodyLit::Pos(_) => Step::Holds(u16::MAX, 0),
    }
}

fn has_wild(p: &Pat) -> bool {
    match p {
        Pat::Wild => true,
        Pat::App(_, args) => args.iter().any(has_wild),
        _ => false,
    }
}

/// Bound leaves of a pattern with their paths: constants and variables
/// already bound.
fn key_leaves(p: &Pat, bound: &FxHashSet<u16>, path: &mut Path, out: &mut Vec<(Path, KeySrc)>) {
    if let Pat::App(_, args) = p {
        {
            for (i, a) in args.iter().enumerate() {
                path.push(i as u8);
                match a {
                    Pat::Const(t) => out.push((path.clone(), KeySrc::Const(*t))),
                    Pat::Var(v) if bound.contains(&v.0) => {
                        out.push((path.clone(), KeySrc::Var(v.0)))
                    }
                    Pat::App(..) => key_leaves(a, bound, path, out),
                    _ => {}
                }
                path.pop();
            }
        }
    }
}

fn index_for(
    pred: Pred,
    p: &Pat,
    bound: &FxHashSet<u16>,
    table: &mut IndexTable,
) -> Option<(IndexId, Vec<KeySrc>)> {
    if pred.arity as usize > u8::MAX as usize {
        return None;
    }
    let mut leaves = Vec::new();
    key_leaves(p, bound, &mut Vec::new(), &mut leaves);
    if leaves.is_empty() {
        return None;
    }
    // Bound variables first (most selective), then constants; shallow first.
    leaves.sort_by_key(|(path, src)| (matches!(src, KeySrc::Const(_)), path.len(), path.clone()));
    leaves.truncate(MAX_KEY);
    leaves.sort_by(|a, b| a.0.cmp(&b.0));
    let (paths, srcs): (Vec<Path>, Vec<KeySrc>) = leaves.into_iter().unzip();
    Some((table.id(IndexSpec { pred, paths }), srcs))
}

pub(crate) fn to_mpat(p: &Pat, bound: &mut FxHashSet<u16>) -> MPat {
    match p {
        Pat::Var(v) => {
            if bound.insert(v.0) {
                MPat::Bind(v.0)
            } else {
                MPat::Check(v.0)
            }
        }
        Pat::Wild => MPat::Wild,
        Pat::Const(t) => MPat::Const(*t),
        Pat::App(f, args) => MPat::App(*f, args.iter().map(|a| to_mpat(a, bound)).collect()),
        // Arithmetic patterns only reach here as `Unify` left sides, where
        // the safety check keeps them out; treat as wildcard defensively.
        Pat::Arith(..) | Pat::Neg(_) => MPat::Wild,
    }
}

fn to_expr(p: &Pat) -> Expr {
    match p {
        Pat::Var(v) => Expr::Var(v.0),
        Pat::Wild => Expr::Const(TermId(u32::MAX)),
        Pat::Const(t) => Expr::Const(*t),
        Pat::App(f, args) => Expr::App(*f, args.iter().map(to_expr).collect()),
        Pat::Arith(op, a, b) => Expr::Arith(*op, Box::new(to_expr(a)), Box::new(to_expr(b))),
        Pat::Neg(a) => Expr::Neg(Box::new(to_expr(a))),
    }
}

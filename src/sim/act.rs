//! A domain's actions on the true state: a command bound to an action
//! schema of the PDDL domain, its conditions evaluated on the true facts, its
//! duration from the duration expression, its effects ground.
//!
//! Sensing is found in the schema, not by name. An add effect whose atom the
//! action's own condition requires false (`at start (not (lookedfor ?i ?l))`
//! with effect `(lookedfor ?i ?l)`) is a *closure*: it records that the
//! action was done. The closure's first argument is what the action looks
//! for; the other add effects naming it are *claims* (optimistic: `(at ?i
//! ?l)`, `(found ?i ?l)`), which the world never simply makes true: each
//! object the world really has of that parameter's type is seen when the
//! claims the world decides (predicates some action changes, or that the
//! map states) hold for it, and reported with its other claims.

use crate::pddl::{
    Action, ActionBody, BinOp, CompareOp, Condition, Effect, EffectKind, Expr, Task, Term, TypeId,
    VarId,
};
use crate::world::Atom;
use std::collections::BTreeSet;

use super::truth::Truth;

/// A command bound to its action schema: an object name per variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Bound {
    /// Index of the action in the domain.
    pub action: usize,
    /// Object names of the parameters (and quantified variables while
    /// evaluating), by variable index.
    pub names: Vec<Option<String>>,
}

/// The sensing part of an action schema.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sensing {
    /// The parameter looked for (the closure's first argument).
    pub sought: Option<VarId>,
    /// Indices (into start effects then end effects) of closure effects.
    pub closures: BTreeSet<usize>,
    /// Indices of claim effects.
    pub claims: BTreeSet<usize>,
}

/// An action's start effects then its end effects (instant actions: all
/// at the end).
pub fn effects(action: &Action) -> (Vec<&Effect>, Vec<&Effect>) {
    match &action.body {
        ActionBody::Instant { effects, .. } => (Vec::new(), effects.iter().collect()),
        ActionBody::Durative(d) => (
            d.start_effects.iter().collect(),
            d.end_effects.iter().collect(),
        ),
    }
}

/// The conditions that must hold when the action starts.
pub fn start_conditions(action: &Action) -> Vec<&Condition> {
    match &action.body {
        ActionBody::Instant { precondition, .. } => vec![precondition],
        ActionBody::Durative(d) => vec![&d.at_start, &d.over_all],
    }
}

/// The conditions that must hold when the action ends (on the state with
/// its start effects).
pub fn end_conditions(action: &Action) -> Vec<&Condition> {
    match &action.body {
        ActionBody::Instant { .. } => Vec::new(),
        ActionBody::Durative(d) => vec![&d.over_all, &d.at_end],
    }
}

fn negated_atoms<'c>(c: &'c Condition, out: &mut Vec<&'c crate::pddl::Atom>) {
    match c {
        Condition::And(parts) => parts.iter().for_each(|p| negated_atoms(p, out)),
        Condition::Not(inner) => {
            if let Condition::Atom(a) = inner.as_ref() {
                out.push(a);
            }
        }
        Condition::Timed(_, inner) => negated_atoms(inner, out),
        _ => {}
    }
}

/// The sensing part of `action` (empty for an action that senses nothing).
pub fn sensing(action: &Action) -> Sensing {
    let mut negated = Vec::new();
    for c in start_conditions(action) {
        negated_atoms(c, &mut negated);
    }
    let (start, end) = effects(action);
    let all: Vec<&Effect> = start.into_iter().chain(end).collect();
    let mut out = Sensing::default();
    for (i, e) in all.iter().enumerate() {
        if let EffectKind::Add(a) = &e.kind
            && e.forall.is_empty()
            && negated.contains(&a)
        {
            out.closures.insert(i);
            if out.sought.is_none()
                && let Some(Term::Var(v)) = a.args.first()
            {
                out.sought = Some(*v);
            }
        }
    }
    let Some(sought) = out.sought else {
        return Sensing::default();
    };
    for (i, e) in all.iter().enumerate() {
        if let EffectKind::Add(a) = &e.kind
            && !out.closures.contains(&i)
            && a.args.contains(&Term::Var(sought))
        {
            out.claims.insert(i);
        }
    }
    if out.claims.is_empty() {
        return Sensing::default();
    }
    out
}

/// Predicates the world decides: those the map states and those some
/// action changes other than by a claim.
pub fn decided_predicates(domain: &Task, truth: &Truth) -> BTreeSet<String> {
    let mut out: BTreeSet<String> = truth.facts.iter().map(|a| a.predicate.clone()).collect();
    for action in &domain.actions {
        let claims = sensing(action).claims;
        let (start, end) = effects(action);
        for (i, e) in start.into_iter().chain(end).enumerate() {
            if claims.contains(&i) {
                continue;
            }
            if let EffectKind::Add(a) | EffectKind::Delete(a) = &e.kind {
                out.insert(domain.predicate(a.predicate).name.clone());
            }
        }
    }
    out
}

/// Evaluates conditions, durations and effects of one bound action.
pub struct Eval<'a> {
    /// The domain.
    pub domain: &'a Task,
    /// The world's objects and their types.
    pub truth: &'a Truth,
    /// The facts to evaluate on.
    pub facts: &'a BTreeSet<Atom>,
}

/// The first literal of a condition that does not hold.
#[derive(Clone, Debug, PartialEq)]
pub enum Unmet {
    /// An atom that should hold does not (`false`) or one that should not
    /// hold does (`true`).
    Literal(Atom, bool),
    /// A condition that is not a literal (a disjunction, a comparison…).
    Formula,
}

impl Eval<'_> {
    fn name(&self, t: &Term, b: &Bound) -> Option<String> {
        match t {
            Term::Object(o) => Some(self.domain.object(*o).name.clone()),
            Term::Var(v) => b.names.get(v.index()).cloned().flatten(),
        }
    }

    /// The ground atom of `a` under `b`.
    pub fn atom(&self, a: &crate::pddl::Atom, b: &Bound) -> Option<Atom> {
        let args = a
            .args
            .iter()
            .map(|t| self.name(t, b))
            .collect::<Option<Vec<_>>>()?;
        Some(Atom {
            predicate: self.domain.predicate(a.predicate).name.clone(),
            args,
        })
    }

    fn var_types(&self, b: &Bound, v: VarId) -> Vec<TypeId> {
        self.domain.actions[b.action].vars[v.index()].types.clone()
    }

    /// Every binding of `vars` to world objects of their types.
    fn bindings(&self, b: &Bound, vars: &[VarId]) -> Vec<Bound> {
        let mut out = vec![b.clone()];
        for &v in vars {
            let types = self.var_types(b, v);
            let mut next = Vec::new();
            for partial in &out {
                for (name, _) in &self.truth.objects {
                    if self.truth.has_type(self.domain, name, &types) {
                        let mut more = partial.clone();
                        if more.names.len() <= v.index() {
                            more.names.resize(v.index() + 1, None);
                        }
                        more.names[v.index()] = Some(name.clone());
                        next.push(more);
                    }
                }
            }
            out = next;
        }
        out
    }

    /// Whether `c` holds under `b`.
    pub fn holds(&self, c: &Condition, b: &Bound) -> bool {
        match c {
            Condition::True | Condition::Preference(..) => true,
            Condition::Atom(a) => self.atom(a, b).is_some_and(|g| self.facts.contains(&g)),
            Condition::Equal(x, y) => self.name(x, b) == self.name(y, b),
            Condition::Not(inner) => !self.holds(inner, b),
            Condition::And(parts) => parts.iter().all(|p| self.holds(p, b)),
            Condition::Or(parts) => parts.iter().any(|p| self.holds(p, b)),
            Condition::Imply(x, y) => !self.holds(x, b) || self.holds(y, b),
            Condition::Forall(vars, inner) => {
                self.bindings(b, vars).iter().all(|e| self.holds(inner, e))
            }
            Condition::Exists(vars, inner) => {
                self.bindings(b, vars).iter().any(|e| self.holds(inner, e))
            }
            Condition::Compare(op, x, y) => match (self.value(x, b), self.value(y, b)) {
                (Some(x), Some(y)) => compare(*op, x, y),
                _ => false,
            },
            Condition::Timed(_, inner) => self.holds(inner, b),
        }
    }

    /// The first literal of `c` that fails under `b`, if `c` fails.
    pub fn unmet(&self, c: &Condition, b: &Bound) -> Option<Unmet> {
        if self.holds(c, b) {
            return None;
        }
        match c {
            Condition::And(parts) => parts.iter().find_map(|p| self.unmet(p, b)),
            Condition::Timed(_, inner) => self.unmet(inner, b),
            Condition::Atom(a) => Some(match self.atom(a, b) {
                Some(g) => Unmet::Literal(g, false),
                None => Unmet::Formula,
            }),
            Condition::Not(inner) => match inner.as_ref() {
                Condition::Atom(a) => Some(match self.atom(a, b) {
                    Some(g) => Unmet::Literal(g, true),
                    None => Unmet::Formula,
                }),
                _ => Some(Unmet::Formula),
            },
            _ => Some(Unmet::Formula),
        }
    }

    /// The value of a numeric expression (`None` for an undefined fluent).
    pub fn value(&self, e: &Expr, b: &Bound) -> Option<f64> {
        match e {
            Expr::Number(n) => Some(*n),
            Expr::Fluent(f) => {
                let args = f
                    .args
                    .iter()
                    .map(|t| self.name(t, b))
                    .collect::<Option<Vec<_>>>()?;
                let atom = Atom {
                    predicate: self.domain.function(f.function).name.clone(),
                    args,
                };
                self.truth.values.get(&atom).copied()
            }
            Expr::Neg(x) => self.value(x, b).map(|v| -v),
            Expr::Op(op, x, y) => {
                let (x, y) = (self.value(x, b)?, self.value(y, b)?);
                Some(match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => x / y,
                })
            }
            Expr::Duration | Expr::TotalTime | Expr::IsViolated(_) => None,
        }
    }

    /// The action's duration in seconds: the bound of its first duration
    /// constraint (0 for an instant action or an undefined value).
    pub fn duration(&self, b: &Bound) -> f64 {
        match &self.domain.actions[b.action].body {
            ActionBody::Durative(d) => d
                .duration
                .first()
                .and_then(|c| self.value(&c.value, b))
                .filter(|v| v.is_finite() && *v >= 0.0)
                .unwrap_or(0.0),
            ActionBody::Instant { .. } => 0.0,
        }
    }

    /// The ground changes of one effect under `b`: (atom, true for an add),
    /// over every binding of its `forall` variables whose `when` holds.
    pub fn changes(&self, e: &Effect, b: &Bound) -> Vec<(Atom, bool)> {
        let mut out = Vec::new();
        for binding in self.bindings(b, &e.forall) {
            if !self.holds(&e.condition, &binding) {
                continue;
            }
            match &e.kind {
                EffectKind::Add(a) => out.extend(self.atom(a, &binding).map(|g| (g, true))),
                EffectKind::Delete(a) => out.extend(self.atom(a, &binding).map(|g| (g, false))),
                EffectKind::Numeric { .. } => {}
            }
        }
        out
    }
}

fn compare(op: CompareOp, x: f64, y: f64) -> bool {
    match op {
        CompareOp::Eq => (x - y).abs() < 1e-9,
        CompareOp::Lt => x < y,
        CompareOp::Le => x <= y,
        CompareOp::Gt => x > y,
        CompareOp::Ge => x >= y,
    }
}

/// Why a command cannot be bound: which argument (none: the name or the
/// arity) and why, in words (the `Rejected` reason).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rejection {
    /// The argument at fault, if one is.
    pub arg: Option<usize>,
    /// Why.
    pub reason: String,
}

/// The variables of a sensing action's closures (what it looks for and
/// where: `?l ?c ?h` of `(doorslooked ?l ?c ?h)`).
fn closure_vars(action: &Action, sensing: &Sensing) -> Vec<VarId> {
    let (start, end) = effects(action);
    start
        .into_iter()
        .chain(end)
        .enumerate()
        .filter(|(i, _)| sensing.closures.contains(i))
        .filter_map(|(_, e)| match &e.kind {
            EffectKind::Add(a) => Some(a),
            _ => None,
        })
        .flat_map(|a| &a.args)
        .filter_map(|t| match t {
            Term::Var(v) => Some(*v),
            Term::Object(_) => None,
        })
        .collect()
}

/// Binds a command to the action `name` of `domain`: arity and each
/// argument's type. An argument the world does not have is accepted only
/// for a parameter of a sensing action's closure: the parameter it looks
/// for (a runtime object of the planner such as `medkit!1`) or what it
/// looks for it by (a colour no door of the world has), which it then
/// does not find.
pub fn bind(domain: &Task, truth: &Truth, name: &str, args: &[String]) -> Result<Bound, Rejection> {
    let reject = |arg, reason| Rejection { arg, reason };
    let Some(index) = domain.actions.iter().position(|a| a.name == name) else {
        let names: Vec<&str> = domain.actions.iter().map(|a| a.name.as_str()).collect();
        let reason = format!(
            "`{name}` is not an action of the domain `{}` (its actions: {})",
            domain.domain_name,
            names.join(", ")
        );
        return Err(reject(None, reason));
    };
    let action = &domain.actions[index];
    if args.len() != action.params.len() {
        let reason = format!(
            "`{name}` takes {} arguments, not {}",
            action.params.len(),
            args.len()
        );
        return Err(reject(None, reason));
    }
    let open = closure_vars(action, &sensing(action));
    let mut names = vec![None; action.vars.len()];
    for (k, (&v, arg)) in action.params.iter().zip(args).enumerate() {
        let var = &action.vars[v.index()];
        if truth.type_of(arg).is_none() {
            if !open.contains(&v) {
                return Err(reject(
                    Some(k),
                    format!("`{arg}` is not an object of the world"),
                ));
            }
        } else if !truth.has_type(domain, arg, &var.types) {
            let wanted: Vec<&str> = var
                .types
                .iter()
                .map(|t| domain.type_def(*t).name.as_str())
                .collect();
            let reason = format!(
                "`{arg}` is a {}, not a {} (`?{}` of `{name}`)",
                truth.type_of(arg).unwrap_or("thing"),
                wanted.join(" or "),
                var.name.trim_start_matches('?')
            );
            return Err(reject(Some(k), reason));
        }
        names[v.index()] = Some(arg.clone());
    }
    Ok(Bound {
        action: index,
        names,
    })
}

/// What perceiving one object by a sensing action shows, given the true
/// facts: the decided claims hold for it.
pub fn claims_of(
    eval: &Eval<'_>,
    all: &[&Effect],
    sensing: &Sensing,
    b: &Bound,
    object: &str,
) -> Vec<Atom> {
    let Some(sought) = sensing.sought else {
        return Vec::new();
    };
    let mut bound = b.clone();
    bound.names[sought.index()] = Some(object.to_string());
    sensing
        .claims
        .iter()
        .flat_map(|&i| eval.changes(all[i], &bound))
        .map(|(a, _)| a)
        .collect()
}

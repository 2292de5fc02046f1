//! Lowering formulas: conditions, terms (with argument type checks), numeric
//! expressions and effects (flattened into simple effects under their
//! `forall` and `when` guards).

use super::codes;
use super::lower::{Lowerer, Place, Scope, article, conj};
use super::model::*;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::pddl::ast;

impl Lowerer {
    pub(crate) fn cond(
        &mut self,
        scope: &mut Scope,
        g: &ast::Gd,
        place: Place,
    ) -> Option<Condition> {
        use ast::GdKind as K;
        Some(match &g.kind {
            K::And(gs) => {
                let parts: Vec<Condition> = gs
                    .iter()
                    .filter_map(|x| self.cond(scope, x, place))
                    .collect();
                if parts.is_empty() {
                    Condition::True
                } else {
                    Condition::And(parts)
                }
            }
            K::Or(gs) => {
                self.feature("disjunctive-preconditions", g.span);
                Condition::Or(
                    gs.iter()
                        .filter_map(|x| self.cond(scope, x, place))
                        .collect(),
                )
            }
            K::Not(x) => {
                self.feature("negative-preconditions", g.span);
                Condition::Not(Box::new(self.cond(scope, x, place)?))
            }
            K::Imply(a, b) => {
                self.feature("disjunctive-preconditions", g.span);
                let a = self.cond(scope, a, place);
                let b = self.cond(scope, b, place);
                Condition::Imply(Box::new(a?), Box::new(b?))
            }
            K::Exists(vars, body) | K::Forall(vars, body) => {
                let is_exists = matches!(g.kind, K::Exists(..));
                self.feature(
                    if is_exists {
                        "existential-preconditions"
                    } else {
                        "universal-preconditions"
                    },
                    g.span,
                );
                let ids = self.bind(scope, vars);
                let body = self.cond(scope, body, place);
                scope.stack.truncate(scope.stack.len() - ids.len());
                let body = Box::new(body?);
                if is_exists {
                    Condition::Exists(ids, body)
                } else {
                    Condition::Forall(ids, body)
                }
            }
            K::Atom(a) => Condition::Atom(self.atom(scope, a)?),
            K::Equal(a, b) => {
                self.feature("equality", g.span);
                let a = self.term(scope, a);
                let b = self.term(scope, b);
                Condition::Equal(a?, b?)
            }
            K::Compare(op, a, b) => {
                self.feature("numeric-fluents", g.span);
                let a = self.expr(scope, a, place);
                let b = self.expr(scope, b, place);
                Condition::Compare(*op, a?, b?)
            }
            K::Preference(name, body) => {
                self.feature("preferences", g.span);
                if !place.preference {
                    self.report(
                        Diagnostic::error(codes::E_MISPLACED, "a preference cannot appear here")
                            .with_primary(g.span, "preferences belong in goals and preconditions, not nested in other formulas"),
                    );
                    return None;
                }
                let inner = Place {
                    preference: false,
                    ..place
                };
                let name = name
                    .as_ref()
                    .map(|n| n.text.clone())
                    .unwrap_or_else(|| "anonymous".into());
                Condition::Preference(name, Box::new(self.cond(scope, body, inner)?))
            }
            K::Timed(t, body) => {
                if !place.timed {
                    self.report(
                        Diagnostic::error(
                            codes::E_MISPLACED,
                            format!("`{t}` only has a meaning in a durative action"),
                        )
                        .with_primary(g.span, "no time point here")
                        .with_help(
                            "instantaneous actions and goals have no start or end; drop the time",
                        ),
                    );
                    return None;
                }
                Condition::Timed(
                    *t,
                    Box::new(self.cond(
                        scope,
                        body,
                        Place {
                            timed: false,
                            ..place
                        },
                    )?),
                )
            }
            K::Within(_, _) => {
                self.report(
                    Diagnostic::error(
                        codes::E_MISPLACED,
                        "`within` is a goal deadline and only stands at the top of a goal",
                    )
                    .with_primary(g.span, "a deadline here has no meaning"),
                );
                return None;
            }
        })
    }

    pub(crate) fn term(&mut self, scope: &Scope, t: &ast::Term) -> Option<Term> {
        match t {
            ast::Term::Var(n) => match scope.lookup(&n.text) {
                Some(v) => Some(Term::Var(v)),
                None => {
                    let mut d = Diagnostic::error(
                        codes::E_UNBOUND_VARIABLE,
                        format!("variable `?{}` is not bound here", n.text),
                    )
                    .with_primary(n.span, "no parameter or quantifier declares it");
                    d = match self.closest(scope.vars.iter().map(|v| v.name.as_str()), &n.text) {
                        Some(s) if scope.lookup(&s).is_some() => {
                            d.with_help(format!("did you mean `?{s}`?"))
                        }
                        _ => d.with_help(
                            "add it to `:parameters`, or bind it with `forall` or `exists`",
                        ),
                    };
                    self.report(d);
                    None
                }
            },
            ast::Term::Name(n) => match self.task.object_id(&n.text) {
                Some(o) => Some(Term::Object(o)),
                None => {
                    let mut d = Diagnostic::error(
                        codes::E_UNDEFINED_OBJECT,
                        format!("there is no object or constant `{}`", n.text),
                    )
                    .with_primary(n.span, "undefined");
                    d = match self.closest(self.task.objects.iter().map(|o| o.name.as_str()), &n.text) {
                        Some(s) => d.with_help(format!("did you mean `{s}`?")).with_fix(n.span, s),
                        None if self.context.first().is_some_and(|c| c.0.starts_with("in action")) => {
                            d.with_help("actions can only name the domain's `(:constants …)`; use a parameter instead")
                        }
                        None => d.with_help("declare it in `(:objects …)`"),
                    };
                    self.report(d);
                    None
                }
            },
        }
    }

    pub(crate) fn term_types(&self, scope: &Scope, t: Term) -> Vec<TypeId> {
        match t {
            Term::Object(o) => self.task.object(o).types.clone(),
            Term::Var(v) => scope.vars[v.index()].types.clone(),
        }
    }

    /// Resolves arguments and checks count and types against `params`.
    pub(crate) fn args(
        &mut self,
        scope: &Scope,
        what: &str,
        name: &ast::Name,
        args: &[ast::Term],
        params: &[Param],
        span: Span,
    ) -> Option<Vec<Term>> {
        let terms: Vec<Option<Term>> = args.iter().map(|a| self.term(scope, a)).collect();
        if params.len() != args.len() {
            self.arity(what, &name.text, params.len(), args.len(), span);
            return None;
        }
        let terms: Vec<Term> = terms.into_iter().collect::<Option<_>>()?;
        let mut ok = true;
        for ((t, p), a) in terms.iter().zip(params).zip(args) {
            let fits = self.fits(scope, *t, &p.types);
            if !fits {
                ok = false;
                let show = |ts: &[TypeId]| {
                    ts.iter()
                        .map(|t| format!("`{}`", self.task.type_def(*t).name))
                        .collect::<Vec<_>>()
                        .join(" or ")
                };
                let have = self.term_types(scope, *t);
                let (want, got) = (show(&p.types), show(&have));
                let arg = match a {
                    ast::Term::Var(n) => format!("?{}", n.text),
                    ast::Term::Name(n) => n.text.clone(),
                };
                self.report(
                    Diagnostic::error(
                        codes::E_TYPE_MISMATCH,
                        format!(
                            "`{arg}` is {} {got}, but `{}` of {what} `{}` must be {} {want}",
                            article(&got),
                            p.name,
                            name.text,
                            article(&want)
                        ),
                    )
                    .with_primary(a.span(), format!("of type {got}")),
                );
            }
        }
        ok.then_some(terms)
    }

    /// Whether term `t` can be of one of `types`. A variable fits when its
    /// type and the parameter's overlap: a wider variable type only
    /// restricts which bindings apply.
    fn fits(&self, scope: &Scope, t: Term, types: &[TypeId]) -> bool {
        match t {
            Term::Object(o) => self.task.object_has_type(o, types),
            Term::Var(v) => scope.vars[v.index()].types.iter().any(|&h| {
                types
                    .iter()
                    .any(|&w| self.task.is_subtype(h, w) || self.task.is_subtype(w, h))
            }),
        }
    }

    /// An atom an effect may change: derived predicates follow from their
    /// rules and cannot be set.
    fn changeable_atom(&mut self, scope: &Scope, a: &ast::Atom) -> Option<Atom> {
        let atom = self.atom(scope, a)?;
        if self.task.predicate(atom.predicate).derived {
            self.report(
                Diagnostic::error(
                    codes::E_MISPLACED,
                    format!(
                        "`{}` is a derived predicate: effects cannot change it",
                        a.name.text
                    ),
                )
                .with_primary(a.span, "effect on a derived predicate")
                .with_help("change the facts its `:derived` rule reads instead"),
            );
            return None;
        }
        Some(atom)
    }

    pub(crate) fn atom(&mut self, scope: &Scope, a: &ast::Atom) -> Option<Atom> {
        let Some(pred) = self.task.predicate_id(&a.name.text) else {
            let mut d = Diagnostic::error(
                codes::E_UNDEFINED_PREDICATE,
                format!("there is no predicate `{}`", a.name.text),
            )
            .with_primary(a.name.span, "undefined");
            d = match self.closest(
                self.task.predicates.iter().map(|p| p.name.as_str()),
                &a.name.text,
            ) {
                Some(s) => d
                    .with_help(format!("did you mean `{s}`?"))
                    .with_fix(a.name.span, s),
                None => d.with_help("declare it in `(:predicates …)`"),
            };
            if self.task.function_id(&a.name.text).is_some() {
                d = d.with_note(format!(
                    "`{}` is a function; compare it with `(= ({} …) VALUE)`",
                    a.name.text, a.name.text
                ));
            }
            self.report(d);
            return None;
        };
        // Borrow the parameters out of the task while checking (no copy per atom).
        let params = std::mem::take(&mut self.task.predicates[pred.index()].params);
        let args = self.args(scope, "predicate", &a.name, &a.args, &params, a.span);
        self.task.predicates[pred.index()].params = params;
        let args = args?;
        Some(Atom {
            predicate: pred,
            args,
        })
    }

    pub(crate) fn fluent(&mut self, scope: &Scope, a: &ast::Atom) -> Option<FluentRef> {
        let Some(f) = self.task.function_id(&a.name.text) else {
            let mut d = Diagnostic::error(
                codes::E_UNDEFINED_FUNCTION,
                format!("there is no function `{}`", a.name.text),
            )
            .with_primary(a.name.span, "undefined");
            d = match self.closest(
                self.task.functions.iter().map(|p| p.name.as_str()),
                &a.name.text,
            ) {
                Some(s) => d
                    .with_help(format!("did you mean `{s}`?"))
                    .with_fix(a.name.span, s),
                None => d.with_help("declare it in `(:functions …)`"),
            };
            self.report(d);
            return None;
        };
        if key(&a.name.text) == "total-cost" || self.in_cost {
            self.feature("action-costs", a.span);
        } else {
            self.feature("numeric-fluents", a.span);
        }
        let params = std::mem::take(&mut self.task.functions[f.index()].params);
        let args = self.args(scope, "function", &a.name, &a.args, &params, a.span);
        self.task.functions[f.index()].params = params;
        let args = args?;
        Some(FluentRef { function: f, args })
    }

    pub(crate) fn expr(&mut self, scope: &Scope, e: &ast::FExp, place: Place) -> Option<Expr> {
        Some(match e {
            ast::FExp::Number(v, _) => Expr::Number(*v),
            ast::FExp::Var(n) if key(&n.text) == "duration" && scope.lookup(&n.text).is_none() => {
                if !place.duration && !place.durative {
                    self.report(
                        Diagnostic::error(
                            codes::E_DURATION_MISUSE,
                            "`?duration` has no value here",
                        )
                        .with_primary(
                            n.span,
                            "only a durative action's `:duration` and effects know their duration",
                        ),
                    );
                    return None;
                }
                Expr::Duration
            }
            ast::FExp::Var(n) => {
                self.report(
                    Diagnostic::error(codes::E_MISPLACED, format!("`?{}` is an object variable, not a number", n.text))
                        .with_primary(n.span, "not numeric")
                        .with_help("numeric expressions use numbers, `?duration` and functions such as `(distance ?a ?b)`"),
                );
                return None;
            }
            ast::FExp::Fluent(a)
                if a.args.is_empty()
                    && key(&a.name.text) == "total-time"
                    && self.task.function_id("total-time").is_none() =>
            {
                Expr::TotalTime
            }
            ast::FExp::Fluent(a) => Expr::Fluent(self.fluent(scope, a)?),
            ast::FExp::Neg(x, _) => Expr::Neg(Box::new(self.expr(scope, x, place)?)),
            ast::FExp::Op(op, xs, _) => {
                let parts: Vec<Option<Expr>> =
                    xs.iter().map(|x| self.expr(scope, x, place)).collect();
                balanced(*op, parts.into_iter().collect::<Option<Vec<_>>>()?)?
            }
            ast::FExp::IsViolated(n, span) => {
                self.report(
                    Diagnostic::error(
                        codes::E_MISPLACED,
                        format!("`(is-violated {})` only has a meaning in `:metric`", n.text),
                    )
                    .with_primary(*span, "not in a metric"),
                );
                return None;
            }
        })
    }

    /// Flattens an effect into simple effects under their guards.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn effect(
        &mut self,
        scope: &mut Scope,
        e: &ast::Effect,
        place: Place,
        forall: &mut Vec<VarId>,
        guards: &mut Vec<Condition>,
        time: Option<TimeSpec>,
        start: &mut Vec<Effect>,
        end: &mut Vec<Effect>,
    ) {
        use ast::EffectKind as K;
        let simple = |this: &mut Lowerer,
                      kind: Option<EffectKind>,
                      start: &mut Vec<Effect>,
                      end: &mut Vec<Effect>,
                      forall: &[VarId],
                      guards: &[Condition]| {
            let Some(kind) = kind else { return };
            let effect = Effect {
                forall: forall.to_vec(),
                condition: conj(guards.to_vec()),
                kind,
            };
            match (place.durative, time) {
                (false, _) | (true, Some(TimeSpec::AtStart)) => start.push(effect),
                (true, Some(TimeSpec::AtEnd)) => end.push(effect),
                (true, _) => this.report(
                    Diagnostic::error(
                        codes::E_MISPLACED,
                        "an effect of a durative action needs a time",
                    )
                    .with_primary(e.span, "not under `at start` or `at end`")
                    .with_help("write `(at start …)` or `(at end …)` around it"),
                ),
            }
        };
        match &e.kind {
            K::And(es) => {
                for x in es {
                    self.effect(scope, x, place, forall, guards, time, start, end);
                }
            }
            K::Add(a) => {
                let k = self.changeable_atom(scope, a).map(EffectKind::Add);
                simple(self, k, start, end, forall, guards);
            }
            K::Delete(a) => {
                let k = self.changeable_atom(scope, a).map(EffectKind::Delete);
                simple(self, k, start, end, forall, guards);
            }
            K::Numeric(op, target, value) => {
                let fluent = self.fluent(scope, target);
                let value_place = Place {
                    duration: place.durative,
                    ..place
                };
                self.in_cost = fluent
                    .as_ref()
                    .is_some_and(|f| key(&self.task.function(f.function).name) == "total-cost");
                let value = self.expr(scope, value, value_place);
                self.in_cost = false;
                if let (Some(f), true) = (
                    &fluent,
                    fluent
                        .as_ref()
                        .is_some_and(|f| self.task.function(f.function).object_type.is_some()),
                ) {
                    let name = self.task.function(f.function).name.clone();
                    self.report(
                        Diagnostic::error(
                            codes::E_MISPLACED,
                            format!("`{name}` holds objects, not numbers: `{op}` cannot change it"),
                        )
                        .with_primary(target.span, "an object fluent"),
                    );
                    return;
                }
                let k = match (fluent, value) {
                    (Some(fluent), Some(value)) => Some(EffectKind::Numeric {
                        op: *op,
                        fluent,
                        value,
                    }),
                    _ => None,
                };
                simple(self, k, start, end, forall, guards);
            }
            K::Forall(vars, body) => {
                self.feature("conditional-effects", e.span);
                let ids = self.bind(scope, vars);
                forall.extend(&ids);
                self.effect(scope, body, place, forall, guards, time, start, end);
                forall.truncate(forall.len() - ids.len());
                scope.stack.truncate(scope.stack.len() - ids.len());
            }
            K::When(c, body) => {
                self.feature("conditional-effects", e.span);
                let cplace = Place {
                    timed: place.durative,
                    preference: false,
                    ..Place::default()
                };
                let Some(c) = self.cond(scope, c, cplace) else {
                    return;
                };
                guards.push(c);
                self.effect(scope, body, place, forall, guards, time, start, end);
                guards.pop();
            }
            K::Timed(t, body) => {
                if !place.durative {
                    self.report(
                        Diagnostic::error(
                            codes::E_MISPLACED,
                            format!("`{t}` only has a meaning in a durative action"),
                        )
                        .with_primary(e.span, "no time point here")
                        .with_help(
                            "effects of an instantaneous action happen at once; drop the time",
                        ),
                    );
                    return;
                }
                if *t == TimeSpec::OverAll || time.is_some() {
                    self.report(
                        Diagnostic::error(codes::E_MISPLACED, format!("`{t}` cannot be used here"))
                            .with_primary(e.span, "effects happen `at start` or `at end`, once"),
                    );
                    return;
                }
                self.effect(scope, body, place, forall, guards, Some(*t), start, end);
            }
        }
    }
}

/// `(op e1 … en)` as a balanced tree of binary operations, so that a sum of
/// ten thousand terms (a metric over many preferences) is 14 levels deep,
/// not ten thousand. Only `+` and `*` take more than two operands, and both
/// are associative.
pub(crate) fn balanced(op: BinOp, mut parts: Vec<Expr>) -> Option<Expr> {
    match parts.len() {
        0 => None,
        1 => parts.pop(),
        n => {
            let right = parts.split_off(n / 2);
            let (a, b) = (balanced(op, parts)?, balanced(op, right)?);
            Some(Expr::Op(op, Box::new(a), Box::new(b)))
        }
    }
}

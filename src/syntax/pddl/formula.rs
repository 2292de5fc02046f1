//! Reading formulas: conditions (goal descriptions), numeric expressions,
//! effects, atoms and terms. Each says, when it fails, what was expected and
//! in which construct ("as the precondition of action `move`").

use super::ast::*;
use super::reader::{Reader, compare_op, head_word, number, word};
use super::sexpr::{AtomKind, SExpr, SKind};

/// A list form split into its head word and arguments, or `()`.
pub(super) enum Form<'e> {
    /// `()`: the empty conjunction.
    Empty,
    /// `(head args…)`, the head in lower case.
    Head(String, &'e [SExpr]),
}

/// Which construct a form is read as, for the messages when it is not one.
#[derive(Clone, Copy)]
pub(super) enum FormKind {
    /// A goal description.
    Condition,
    /// An effect.
    Effect,
    /// A trajectory constraint.
    Constraint,
}

impl FormKind {
    fn example(self) -> &'static str {
        match self {
            FormKind::Condition => "a condition such as `(at ?r ?l)`",
            FormKind::Effect => "an effect such as `(at ?r ?to)`",
            FormKind::Constraint => "a constraint such as `(always (at ?r ?l))`",
        }
    }

    fn head(self) -> &'static str {
        match self {
            FormKind::Condition => "a predicate or connective name",
            FormKind::Effect => "a predicate or effect name",
            FormKind::Constraint => "a constraint name such as `always`",
        }
    }

    fn noun(self) -> &'static str {
        match self {
            FormKind::Condition => "a condition",
            FormKind::Effect => "an effect",
            FormKind::Constraint => "a constraint",
        }
    }
}

/// `start`/`end` of `(at start X)` / `(at end X)` (and not a timed literal
/// `(at 10 X)` or an atom of a predicate named `at`).
fn at_time(args: &[SExpr]) -> Option<TimeSpec> {
    if args.len() != 2 || args[1].as_list().is_none() {
        return None;
    }
    match word(&args[0]).as_deref() {
        Some("start") => Some(TimeSpec::AtStart),
        Some("end") => Some(TimeSpec::AtEnd),
        _ => None,
    }
}

/// A zero-argument atom written without brackets, as in `(increase total-cost 1)`.
fn bare_atom(text: &str, e: &SExpr) -> Atom {
    Atom {
        name: Name {
            text: text.to_string(),
            span: e.span,
        },
        args: Vec::new(),
        span: e.span,
    }
}

impl Reader {
    /// Splits a list form into head and arguments, reporting a form that is
    /// not a list or has no head word.
    pub(super) fn form<'e>(
        &mut self,
        e: &'e SExpr,
        kind: FormKind,
        context: &str,
    ) -> Option<Form<'e>> {
        let Some(items) = e.as_list() else {
            self.expected(kind.example(), e, context);
            return None;
        };
        let Some(head_expr) = items.first() else {
            return Some(Form::Empty);
        };
        let Some(head) = word(head_expr) else {
            self.expected(
                kind.head(),
                head_expr,
                &format!("at the start of {} {context}", kind.noun()),
            );
            return None;
        };
        Some(Form::Head(head, &items[1..]))
    }

    /// A goal description. `context` reads like "as the precondition of action `move`".
    pub fn gd(&mut self, e: &SExpr, context: &str) -> Option<Gd> {
        let mk = |kind| Some(Gd { kind, span: e.span });
        let Form::Head(head, args) = self.form(e, FormKind::Condition, context)? else {
            return mk(GdKind::And(Vec::new()));
        };
        match head.as_str() {
            "and" | "or" => {
                let parts: Vec<Gd> = args.iter().filter_map(|g| self.gd(g, context)).collect();
                mk(if head == "and" {
                    GdKind::And(parts)
                } else {
                    GdKind::Or(parts)
                })
            }
            "not" => {
                let inner = self.one_arg(e, args, "`(not CONDITION)`", context)?;
                mk(GdKind::Not(Box::new(self.gd(inner, context)?)))
            }
            "imply" => {
                if args.len() != 2 {
                    self.expected("`(imply CONDITION CONDITION)`", e, context);
                    return None;
                }
                let a = self.gd(&args[0], context);
                let b = self.gd(&args[1], context);
                mk(GdKind::Imply(Box::new(a?), Box::new(b?)))
            }
            "exists" | "forall" => {
                let (vars, body) = self.quantified(e, args, &head, context)?;
                let body = Box::new(self.gd(body, context)?);
                mk(if head == "exists" {
                    GdKind::Exists(vars, body)
                } else {
                    GdKind::Forall(vars, body)
                })
            }
            "preference" => {
                let (name, body) = match args {
                    [n, b] => (self.name(n, "a preference name", context), b),
                    [b] => (None, b),
                    _ => {
                        self.expected("`(preference NAME CONDITION)`", e, context);
                        return None;
                    }
                };
                mk(GdKind::Preference(name, Box::new(self.gd(body, context)?)))
            }
            "at" if at_time(args).is_some() => {
                let t = at_time(args)?;
                mk(GdKind::Timed(t, Box::new(self.gd(&args[1], context)?)))
            }
            "over" if args.len() == 2 && word(&args[0]).as_deref() == Some("all") => mk(
                GdKind::Timed(TimeSpec::OverAll, Box::new(self.gd(&args[1], context)?)),
            ),
            "within" if args.len() == 2 => {
                let Some(t) = number(&args[0]) else {
                    self.expected(
                        "a deadline in seconds",
                        &args[0],
                        "in `(within DEADLINE GOAL)`",
                    );
                    return None;
                };
                mk(GdKind::Within(t, Box::new(self.gd(&args[1], context)?)))
            }
            "=" if args.len() == 2 && args.iter().all(|a| self.is_term(a)) => {
                let a = self.term(&args[0], context)?;
                let b = self.term(&args[1], context)?;
                mk(GdKind::Equal(a, b))
            }
            "=" | "<" | "<=" | ">" | ">=" => {
                if args.len() != 2 {
                    self.expected(&format!("`({head} EXPRESSION EXPRESSION)`"), e, context);
                    return None;
                }
                let op = compare_op(&head)?;
                let a = self.fexp(&args[0], context);
                let b = self.fexp(&args[1], context);
                mk(GdKind::Compare(op, a?, b?))
            }
            _ => self.atom(e, context).map(|a| Gd {
                kind: GdKind::Atom(a),
                span: e.span,
            }),
        }
    }

    pub(super) fn is_term(&self, e: &SExpr) -> bool {
        matches!(e.as_atom(), Some((_, AtomKind::Name | AtomKind::Variable)))
            && !e
                .as_atom()
                .is_some_and(|(t, _)| t.eq_ignore_ascii_case("?duration"))
    }

    pub(super) fn one_arg<'a>(
        &mut self,
        whole: &SExpr,
        args: &'a [SExpr],
        form: &str,
        context: &str,
    ) -> Option<&'a SExpr> {
        match args {
            [one] => Some(one),
            _ => {
                self.expected(form, whole, context);
                None
            }
        }
    }

    /// `(forall (?x - t) BODY)`, and the open-block form `(forall ?x - t BODY)`.
    pub(super) fn quantified<'a>(
        &mut self,
        whole: &SExpr,
        args: &'a [SExpr],
        head: &str,
        context: &str,
    ) -> Option<(Vec<Typed>, &'a SExpr)> {
        match args {
            [vars, body] if vars.as_list().is_some() => {
                let vars = self.typed_list(
                    vars.as_list()?,
                    true,
                    &format!("in the variables of `{head}`"),
                );
                Some((vars, body))
            }
            [vars @ .., body] if !vars.is_empty() && vars.iter().all(|v| v.as_atom().is_some()) => {
                let vars = self.typed_list(vars, true, &format!("in the variables of `{head}`"));
                Some((vars, body))
            }
            _ => {
                self.expected(&format!("`({head} (?x - TYPE) BODY)`"), whole, context);
                None
            }
        }
    }

    pub(super) fn term(&mut self, e: &SExpr, context: &str) -> Option<Term> {
        match e.as_atom() {
            Some((t, AtomKind::Variable)) => Some(Term::Var(self.var_name(t, e.span))),
            Some((t, AtomKind::Name | AtomKind::Number(_))) => Some(Term::Name(Name {
                text: t.to_string(),
                span: e.span,
            })),
            _ => {
                self.expected(
                    "an object name or a variable",
                    e,
                    &format!("as an argument {context}"),
                );
                None
            }
        }
    }

    pub(super) fn atom(&mut self, e: &SExpr, context: &str) -> Option<Atom> {
        let Some(items) = e.as_list() else {
            self.expected("an atom such as `(at ?r ?l)`", e, context);
            return None;
        };
        let Some(first) = items.first() else {
            self.expected("an atom such as `(at ?r ?l)`", e, context);
            return None;
        };
        let name = self.name(first, "a predicate name", context)?;
        let mut args = Vec::new();
        let mut ok = true;
        for a in &items[1..] {
            match self.term(a, &format!("of `{}` {context}", name.text)) {
                Some(t) => args.push(t),
                None => ok = false,
            }
        }
        ok.then_some(Atom {
            name,
            args,
            span: e.span,
        })
    }

    pub fn fexp(&mut self, e: &SExpr, context: &str) -> Option<FExp> {
        match &e.kind {
            SKind::Atom { text, kind } => match kind {
                AtomKind::Number(v) => Some(FExp::Number(*v, e.span)),
                AtomKind::Variable => Some(FExp::Var(self.var_name(text, e.span))),
                AtomKind::Name => Some(FExp::Fluent(bare_atom(text, e))),
                AtomKind::Keyword => {
                    self.expected("a numeric expression", e, context);
                    None
                }
            },
            SKind::Bracket(_) => {
                self.expected("a numeric expression", e, context);
                None
            }
            SKind::List(items) => {
                let head = head_word(items);
                // `()` has no head and no arguments.
                let args = items.get(1..).unwrap_or_default();
                let op = match head.as_deref() {
                    Some("+") => Some(BinOp::Add),
                    Some("-") => Some(BinOp::Sub),
                    Some("*") => Some(BinOp::Mul),
                    Some("/") => Some(BinOp::Div),
                    _ => None,
                };
                if let Some(op) = op {
                    if op == BinOp::Sub && args.len() == 1 {
                        return Some(FExp::Neg(Box::new(self.fexp(&args[0], context)?), e.span));
                    }
                    let binary_only = matches!(op, BinOp::Sub | BinOp::Div);
                    if args.len() < 2 || (binary_only && args.len() != 2) {
                        self.expected(&format!("`({op} EXPRESSION EXPRESSION)`"), e, context);
                        return None;
                    }
                    let parts: Vec<Option<FExp>> =
                        args.iter().map(|a| self.fexp(a, context)).collect();
                    return Some(FExp::Op(
                        op,
                        parts.into_iter().collect::<Option<Vec<_>>>()?,
                        e.span,
                    ));
                }
                if head.as_deref() == Some("is-violated") {
                    let name = self.one_arg(e, args, "`(is-violated PREFERENCE)`", context)?;
                    let name = self.name(name, "a preference name", context)?;
                    return Some(FExp::IsViolated(name, e.span));
                }
                self.atom(e, context).map(FExp::Fluent)
            }
        }
    }

    pub fn effect(&mut self, e: &SExpr, context: &str) -> Option<Effect> {
        let mk = |kind| Some(Effect { kind, span: e.span });
        let Form::Head(head, args) = self.form(e, FormKind::Effect, context)? else {
            return mk(EffectKind::And(Vec::new()));
        };
        match head.as_str() {
            "and" => mk(EffectKind::And(
                args.iter()
                    .filter_map(|x| self.effect(x, context))
                    .collect(),
            )),
            "not" => {
                let inner = self.one_arg(e, args, "`(not ATOM)`", context)?;
                mk(EffectKind::Delete(
                    self.atom(inner, &format!("in a delete effect {context}"))?,
                ))
            }
            "forall" => {
                let (vars, body) = self.quantified(e, args, "forall", context)?;
                mk(EffectKind::Forall(
                    vars,
                    Box::new(self.effect(body, context)?),
                ))
            }
            "when" => {
                if args.len() != 2 {
                    self.expected("`(when CONDITION EFFECT)`", e, context);
                    return None;
                }
                let c = self.gd(&args[0], &format!("in a `when` {context}"));
                let x = self.effect(&args[1], context);
                mk(EffectKind::When(c?, Box::new(x?)))
            }
            "at" if at_time(args).is_some() => {
                let t = at_time(args)?;
                mk(EffectKind::Timed(
                    t,
                    Box::new(self.effect(&args[1], context)?),
                ))
            }
            "assign" | "increase" | "decrease" | "scale-up" | "scale-down" => {
                let op = match head.as_str() {
                    "assign" => AssignOp::Assign,
                    "increase" => AssignOp::Increase,
                    "decrease" => AssignOp::Decrease,
                    "scale-up" => AssignOp::ScaleUp,
                    _ => AssignOp::ScaleDown,
                };
                if args.len() != 2 {
                    self.expected(&format!("`({head} (FUNCTION …) EXPRESSION)`"), e, context);
                    return None;
                }
                let target = match &args[0].kind {
                    SKind::Atom {
                        kind: AtomKind::Name,
                        text,
                    } => Some(bare_atom(text, &args[0])),
                    _ => self.atom(&args[0], &format!("as the fluent `{head}` changes")),
                };
                let value = self.fexp(&args[1], context);
                mk(EffectKind::Numeric(op, target?, value?))
            }
            _ => self.atom(e, context).map(|a| Effect {
                kind: EffectKind::Add(a),
                span: e.span,
            }),
        }
    }
}

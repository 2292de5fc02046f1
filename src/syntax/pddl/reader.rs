//! S-expression tree → PDDL AST.
//!
//! Each function reads one construct and says, when it fails, what the
//! author was writing and what was expected there. The reader keeps going
//! after an error (it skips the broken construct), so one run reports every
//! mistake.

use super::ast::*;
use super::sexpr::{AtomKind, SExpr, SKind};
use crate::diag::Diagnostic;
use crate::pddl::codes;
use crate::source::{SourceId, Span};

pub(crate) struct Reader {
    pub source: SourceId,
    pub diagnostics: Vec<Diagnostic>,
}

/// The lower-case text of a name atom (also numbers, which some files use
/// as object names).
fn word(e: &SExpr) -> Option<String> {
    match e.as_atom() {
        Some((t, AtomKind::Name | AtomKind::Number(_))) => Some(t.to_ascii_lowercase()),
        _ => None,
    }
}

/// The lower-case keyword (with its `:`) of an atom.
fn keyword(e: &SExpr) -> Option<String> {
    match e.as_atom() {
        Some((t, AtomKind::Keyword)) => Some(t.to_ascii_lowercase()),
        _ => None,
    }
}

fn head_word(items: &[SExpr]) -> Option<String> {
    items.first().and_then(word)
}

fn number(e: &SExpr) -> Option<f64> {
    match e.as_atom() {
        Some((_, AtomKind::Number(v))) => Some(*v),
        _ => None,
    }
}

impl Reader {
    fn span(&self, s: Span) -> Span {
        s
    }

    fn error(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// "expected WHAT, found X" at `found`.
    fn expected(&mut self, what: &str, found: &SExpr, context: &str) {
        let mut d = Diagnostic::error(
            codes::E_UNEXPECTED,
            format!("expected {what} {context}, found {}", found.describe()),
        )
        .with_primary(found.span, format!("expected {what}"));
        if keyword(found).is_some() && context.contains("condition")
            || keyword(found).is_some() && context.contains("effect")
        {
            d = d.with_help("a `)` may be missing before this keyword");
        }
        self.error(d);
    }

    /// "expected WHAT after X" at the end of `parent`.
    fn missing(&mut self, what: &str, parent: Span, context: &str) {
        let at = Span::new(
            self.source,
            parent.end.saturating_sub(1) as usize,
            parent.end as usize,
        );
        self.error(
            Diagnostic::error(codes::E_UNEXPECTED, format!("expected {what} {context}"))
                .with_primary(at, format!("{what} is missing before this")),
        );
    }

    fn name(&mut self, e: &SExpr, what: &str, context: &str) -> Option<Name> {
        match e.as_atom() {
            Some((t, AtomKind::Name | AtomKind::Number(_))) => Some(Name {
                text: t.to_string(),
                span: e.span,
            }),
            _ => {
                self.expected(what, e, context);
                None
            }
        }
    }

    fn variable(&mut self, e: &SExpr, context: &str) -> Option<Name> {
        match e.as_atom() {
            Some((t, AtomKind::Variable)) => Some(self.var_name(t, e.span)),
            _ => {
                self.expected("a variable such as `?x`", e, context);
                None
            }
        }
    }

    fn var_name(&self, text: &str, span: Span) -> Name {
        Name {
            text: text.trim_start_matches('?').to_string(),
            span,
        }
    }

    // ---- files ------------------------------------------------------------

    pub fn file(&mut self, top: &[SExpr], whole: Span) -> Option<PddlFile> {
        let Some(first) = top.first() else {
            self.error(
                Diagnostic::error(codes::E_NOT_DEFINE, "the file holds no PDDL")
                    .with_primary(whole, "empty")
                    .with_help("a PDDL file is one `(define (domain NAME) …)` or `(define (problem NAME) …)`"),
            );
            return None;
        };
        for extra in &top[1..] {
            self.error(
                Diagnostic::error(
                    codes::E_NOT_DEFINE,
                    format!("unexpected {} after the `define`", extra.describe()),
                )
                .with_primary(extra.span, "outside the definition")
                .with_secondary(first.span, "the definition ends here")
                .with_help(
                    "everything belongs inside one `(define …)`; a `)` may close it too early",
                ),
            );
        }
        let items = match first.as_list() {
            Some(items) if head_word(items).as_deref() == Some("define") => items,
            _ => {
                self.error(
                    Diagnostic::error(codes::E_NOT_DEFINE, format!("expected `(define …)`, found {}", first.describe()))
                        .with_primary(first.span, "not a definition")
                        .with_help("a PDDL file is one `(define (domain NAME) …)` or `(define (problem NAME) …)`"),
                );
                return None;
            }
        };
        let Some(header) = items.get(1) else {
            self.missing(
                "`(domain NAME)` or `(problem NAME)`",
                first.span,
                "after `define`",
            );
            return None;
        };
        let header_items = header.as_list().unwrap_or(&[]);
        let kind = head_word(header_items);
        let name = match (kind.as_deref(), header_items.get(1)) {
            (Some("domain" | "problem"), Some(n)) => self.name(n, "a name", "in the header")?,
            _ => {
                self.expected(
                    "`(domain NAME)` or `(problem NAME)`",
                    header,
                    "after `define`",
                );
                return None;
            }
        };
        if kind.as_deref() == Some("domain") {
            Some(PddlFile::Domain(self.domain(name, &items[2..], first.span)))
        } else {
            Some(PddlFile::Problem(self.problem(
                name,
                &items[2..],
                first.span,
            )?))
        }
    }

    fn section<'a>(&mut self, e: &'a SExpr, context: &str) -> Option<(String, &'a [SExpr])> {
        match e.as_list() {
            Some(items) if items.first().and_then(keyword).is_some() => {
                Some((items.first().and_then(keyword)?, &items[1..]))
            }
            _ => {
                self.expected("a section such as `(:predicates …)`", e, context);
                None
            }
        }
    }

    fn once<T>(&mut self, slot: &mut Option<T>, value: T, key: &str, at: Span) {
        if slot.is_some() {
            self.error(
                Diagnostic::error(
                    codes::E_DUPLICATE_SECTION,
                    format!("`{key}` is given twice"),
                )
                .with_primary(at, "second one")
                .with_help("merge the two into one"),
            );
        } else {
            *slot = Some(value);
        }
    }

    fn ignored_section(&mut self, key: &str, at: Span, what: &str) {
        self.error(
            Diagnostic::warning(
                codes::W_IGNORED_SECTION,
                format!("cindy ignores the `{key}` section {what}"),
            )
            .with_primary(at, "ignored"),
        );
    }

    fn domain(&mut self, name: Name, sections: &[SExpr], span: Span) -> Domain {
        let mut d = Domain {
            source: self.source,
            name,
            requirements: Vec::new(),
            types: Vec::new(),
            constants: Vec::new(),
            predicates: Vec::new(),
            functions: Vec::new(),
            actions: Vec::new(),
            derived: Vec::new(),
            constraints: None,
            span,
        };
        for s in sections {
            let Some((key, body)) = self.section(s, "in a domain") else {
                continue;
            };
            match key.as_str() {
                ":requirements" => d.requirements.extend(self.requirements(body)),
                ":types" => d.types.extend(self.typed_list(body, false, "in `:types`")),
                ":constants" => d
                    .constants
                    .extend(self.typed_list(body, false, "in `:constants`")),
                ":predicates" => {
                    for p in body {
                        if let Some(sig) = self.signature(p, "in `:predicates`") {
                            d.predicates.push(sig);
                        }
                    }
                }
                ":functions" => d.functions.extend(self.functions(body)),
                ":action" => d.actions.extend(self.action(body, s.span, false)),
                ":durative-action" => d.actions.extend(self.action(body, s.span, true)),
                ":derived" => d.derived.extend(self.derived(body, s.span)),
                ":constraints" => {
                    d.constraints = Some(s.span);
                    self.ignored_section(
                        &key,
                        s.span,
                        "(PDDL3 trajectory constraints are not supported)",
                    );
                }
                _ => self.ignored_section(&key, s.span, "(not a domain section cindy knows)"),
            }
        }
        d
    }

    fn requirements(&mut self, body: &[SExpr]) -> Vec<Name> {
        let mut out = Vec::new();
        for r in body {
            match r.as_atom() {
                Some((t, AtomKind::Keyword)) => out.push(Name {
                    text: t.trim_start_matches(':').to_ascii_lowercase(),
                    span: r.span,
                }),
                _ => self.expected("a requirement such as `:typing`", r, "in `:requirements`"),
            }
        }
        out
    }

    /// `a b - t c ?x - (either u v)`: names (or variables) with types.
    fn typed_list(&mut self, items: &[SExpr], variables: bool, context: &str) -> Vec<Typed> {
        let mut out: Vec<Typed> = Vec::new();
        let mut pending: Vec<Name> = Vec::new();
        let mut i = 0;
        while i < items.len() {
            let e = &items[i];
            if word(e).as_deref() == Some("-") {
                let Some(ty_expr) = items.get(i + 1) else {
                    self.error(
                        Diagnostic::error(
                            codes::E_UNEXPECTED,
                            format!("expected a type after `-` {context}"),
                        )
                        .with_primary(e.span, "no type follows"),
                    );
                    break;
                };
                let ty = self.type_ref(ty_expr, context);
                if pending.is_empty() {
                    self.error(
                        Diagnostic::error(
                            codes::E_UNEXPECTED,
                            format!("`-` with nothing to type {context}"),
                        )
                        .with_primary(e.span, "no names before this `-`"),
                    );
                }
                for name in pending.drain(..) {
                    out.push(Typed {
                        name,
                        ty: ty.clone().unwrap_or(TypeRef::Object),
                    });
                }
                i += 2;
                continue;
            }
            let name = if variables {
                self.variable(e, context)
            } else {
                match e.as_atom() {
                    Some((_, AtomKind::Variable)) => {
                        self.expected("a name", e, context);
                        None
                    }
                    _ => self.name(e, "a name", context),
                }
            };
            pending.extend(name);
            i += 1;
        }
        out.extend(pending.into_iter().map(|name| Typed {
            name,
            ty: TypeRef::Object,
        }));
        out
    }

    fn type_ref(&mut self, e: &SExpr, context: &str) -> Option<TypeRef> {
        if let Some(items) = e.as_list() {
            if head_word(items).as_deref() == Some("either") {
                let names: Vec<Name> = items[1..]
                    .iter()
                    .filter_map(|t| self.name(t, "a type name", "in `(either …)`"))
                    .collect();
                return Some(TypeRef::Either(names, e.span));
            }
            self.expected("a type name or `(either …)`", e, context);
            return None;
        }
        self.name(e, "a type name", context).map(TypeRef::Named)
    }

    fn signature(&mut self, e: &SExpr, context: &str) -> Option<Signature> {
        let Some(items) = e.as_list() else {
            self.expected(
                "a declaration such as `(at ?x - locatable ?l - location)`",
                e,
                context,
            );
            return None;
        };
        let Some(first) = items.first() else {
            self.expected(
                "a declaration such as `(at ?x - locatable ?l - location)`",
                e,
                context,
            );
            return None;
        };
        let name = self.name(first, "a name", context)?;
        let params = self.typed_list(
            &items[1..],
            true,
            &format!("in the parameters of `{}`", name.text),
        );
        Some(Signature {
            name,
            params,
            span: e.span,
        })
    }

    fn functions(&mut self, body: &[SExpr]) -> Vec<FunctionDecl> {
        let mut out: Vec<FunctionDecl> = Vec::new();
        let mut pending: Vec<Signature> = Vec::new();
        let mut i = 0;
        while i < body.len() {
            let e = &body[i];
            if word(e).as_deref() == Some("-") {
                let ty = body.get(i + 1).and_then(|t| {
                    self.name(t, "a type such as `number`", "after `-` in `:functions`")
                });
                if ty.is_none() && body.get(i + 1).is_none() {
                    self.error(
                        Diagnostic::error(
                            codes::E_UNEXPECTED,
                            "expected a type such as `number` after `-` in `:functions`",
                        )
                        .with_primary(e.span, "no type follows"),
                    );
                }
                for signature in pending.drain(..) {
                    out.push(FunctionDecl {
                        signature,
                        ty: ty.clone(),
                    });
                }
                i += 2;
                continue;
            }
            pending.extend(self.signature(e, "in `:functions`"));
            i += 1;
        }
        out.extend(pending.into_iter().map(|signature| FunctionDecl {
            signature,
            ty: None,
        }));
        out
    }

    fn action(&mut self, body: &[SExpr], span: Span, durative: bool) -> Option<Action> {
        let what = if durative {
            "`:durative-action`"
        } else {
            "`:action`"
        };
        let Some(first) = body.first() else {
            self.missing("an action name", span, &format!("after {what}"));
            return None;
        };
        let name = self.name(first, "an action name", &format!("after {what}"))?;
        let ctx = format!("in action `{}`", name.text);
        let mut params = None;
        let mut pre = None;
        let mut eff = None;
        let mut dur = None;
        let mut i = 1;
        while i < body.len() {
            let key_expr = &body[i];
            let Some(key) = keyword(key_expr) else {
                self.expected("a field such as `:parameters` or `:effect`", key_expr, &ctx);
                i += 1;
                continue;
            };
            let Some(value) = body.get(i + 1).filter(|v| keyword(v).is_none()) else {
                self.error(
                    Diagnostic::error(codes::E_UNEXPECTED, format!("`{key}` has no value {ctx}"))
                        .with_primary(key_expr.span, format!("expected a value after `{key}`")),
                );
                i += 1;
                continue;
            };
            i += 2;
            match (key.as_str(), durative) {
                (":parameters", _) => {
                    let list = match value.as_list() {
                        Some(items) => self.typed_list(
                            items,
                            true,
                            &format!("in the parameters of action `{}`", name.text),
                        ),
                        None => {
                            self.expected("a parameter list such as `(?r - robot)`", value, &ctx);
                            Vec::new()
                        }
                    };
                    self.once(&mut params, list, &key, key_expr.span);
                }
                (":precondition", false) | (":condition", true) => {
                    if let Some(g) = self.gd(
                        value,
                        &format!("as the {} of action `{}`", &key[1..], name.text),
                    ) {
                        self.once(&mut pre, g, &key, key_expr.span);
                    }
                }
                (":effect", _) => {
                    if let Some(e) =
                        self.effect(value, &format!("as the effect of action `{}`", name.text))
                    {
                        self.once(&mut eff, e, &key, key_expr.span);
                    }
                }
                (":duration", true) => {
                    if let Some(d) = self.duration(value, &ctx) {
                        self.once(&mut dur, d, &key, key_expr.span);
                    }
                }
                _ => {
                    let expected = if durative {
                        "`:parameters`, `:duration`, `:condition` or `:effect`"
                    } else {
                        "`:parameters`, `:precondition` or `:effect`"
                    };
                    let mut d = Diagnostic::error(
                        codes::E_UNEXPECTED,
                        format!("`{key}` is not a field of a {what} {ctx}"),
                    )
                    .with_primary(key_expr.span, format!("expected {expected}"));
                    if key == ":precondition" || key == ":condition" || key == ":duration" {
                        d = d.with_help(if durative {
                            "durative actions write their precondition as `:condition` with `at start`, `over all` or `at end`"
                        } else {
                            "only `:durative-action` has `:duration` and `:condition`"
                        });
                    }
                    self.error(d);
                }
            }
        }
        let body = if durative {
            ActionBody::Durative {
                duration: dur,
                condition: pre,
                effect: eff,
            }
        } else {
            ActionBody::Instant {
                precondition: pre,
                effect: eff,
            }
        };
        Some(Action {
            name,
            params: params.unwrap_or_default(),
            body,
            span,
        })
    }

    fn derived(&mut self, body: &[SExpr], span: Span) -> Option<Derived> {
        let (Some(head), Some(gd)) = (body.first(), body.get(1)) else {
            self.missing("a head `(p ?x)` and a condition", span, "in `:derived`");
            return None;
        };
        let head = self.signature(head, "as the head of `:derived`")?;
        let body = self.gd(
            gd,
            &format!("as the body of derived predicate `{}`", head.name.text),
        )?;
        Some(Derived { head, body, span })
    }

    fn duration(&mut self, e: &SExpr, ctx: &str) -> Option<DurationConstraint> {
        let Some(items) = e.as_list() else {
            self.expected("a duration constraint such as `(= ?duration 5)`", e, ctx);
            return None;
        };
        match head_word(items).as_deref() {
            None if items.is_empty() => Some(DurationConstraint::And(Vec::new(), e.span)),
            Some("and") => Some(DurationConstraint::And(
                items[1..]
                    .iter()
                    .filter_map(|d| self.duration(d, ctx))
                    .collect(),
                e.span,
            )),
            Some("at")
                if items.len() == 3
                    && matches!(word(&items[1]).as_deref(), Some("start" | "end")) =>
            {
                self.duration(&items[2], ctx)
            }
            Some(op @ ("=" | "<=" | ">=" | "<" | ">")) => {
                let op = compare_op(op)?;
                if items.len() != 3 {
                    self.expected("`(= ?duration VALUE)`", e, ctx);
                    return None;
                }
                match items[1].as_atom() {
                    Some((t, AtomKind::Variable)) if t.eq_ignore_ascii_case("?duration") => {}
                    _ => {
                        self.expected(
                            "`?duration`",
                            &items[1],
                            &format!("in the duration constraint {ctx}"),
                        );
                        return None;
                    }
                }
                let value = self.fexp(&items[2], ctx)?;
                Some(DurationConstraint::Compare {
                    op,
                    value,
                    span: e.span,
                })
            }
            _ => {
                self.expected("a duration constraint such as `(= ?duration 5)`", e, ctx);
                None
            }
        }
    }

    // ---- formulas ---------------------------------------------------------

    /// A goal description. `context` reads like "as the precondition of action `move`".
    pub fn gd(&mut self, e: &SExpr, context: &str) -> Option<Gd> {
        let mk = |kind| Some(Gd { kind, span: e.span });
        let Some(items) = e.as_list() else {
            self.expected("a condition such as `(at ?r ?l)`", e, context);
            return None;
        };
        let Some(head_expr) = items.first() else {
            return mk(GdKind::And(Vec::new()));
        };
        let Some(head) = word(head_expr) else {
            self.expected(
                "a predicate or connective name",
                head_expr,
                &format!("at the start of a condition {context}"),
            );
            return None;
        };
        let args = &items[1..];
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
            "at" if args.len() == 2
                && args[1].as_list().is_some()
                && matches!(word(&args[0]).as_deref(), Some("start" | "end")) =>
            {
                let t = if word(&args[0]).as_deref() == Some("start") {
                    TimeSpec::AtStart
                } else {
                    TimeSpec::AtEnd
                };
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

    fn is_term(&self, e: &SExpr) -> bool {
        matches!(e.as_atom(), Some((_, AtomKind::Name | AtomKind::Variable)))
            && !e
                .as_atom()
                .is_some_and(|(t, _)| t.eq_ignore_ascii_case("?duration"))
    }

    fn one_arg<'a>(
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
    fn quantified<'a>(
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

    fn term(&mut self, e: &SExpr, context: &str) -> Option<Term> {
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

    fn atom(&mut self, e: &SExpr, context: &str) -> Option<Atom> {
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
                AtomKind::Name => Some(FExp::Fluent(Atom {
                    name: Name {
                        text: text.clone(),
                        span: e.span,
                    },
                    args: Vec::new(),
                    span: e.span,
                })),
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
                let args = &items[1..];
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
        let Some(items) = e.as_list() else {
            self.expected("an effect such as `(at ?r ?to)`", e, context);
            return None;
        };
        let Some(head_expr) = items.first() else {
            return mk(EffectKind::And(Vec::new()));
        };
        let Some(head) = word(head_expr) else {
            self.expected(
                "a predicate or effect name",
                head_expr,
                &format!("at the start of an effect {context}"),
            );
            return None;
        };
        let args = &items[1..];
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
            "at" if args.len() == 2
                && args[1].as_list().is_some()
                && matches!(word(&args[0]).as_deref(), Some("start" | "end")) =>
            {
                let t = if word(&args[0]).as_deref() == Some("start") {
                    TimeSpec::AtStart
                } else {
                    TimeSpec::AtEnd
                };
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
                    } => Some(Atom {
                        name: Name {
                            text: text.clone(),
                            span: args[0].span,
                        },
                        args: Vec::new(),
                        span: args[0].span,
                    }),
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

    // ---- problems ---------------------------------------------------------

    fn problem(&mut self, name: Name, sections: &[SExpr], span: Span) -> Option<Problem> {
        let mut domain = None;
        let mut p = Problem {
            source: self.source,
            name,
            domain: Name {
                text: String::new(),
                span,
            },
            requirements: Vec::new(),
            types: Vec::new(),
            objects: Vec::new(),
            init: Vec::new(),
            goals: Vec::new(),
            open: Vec::new(),
            constraints: None,
            metric: None,
            span,
        };
        let mut metric = None;
        for s in sections {
            let Some((key, body)) = self.section(s, "in a problem") else {
                continue;
            };
            match key.as_str() {
                ":domain" => match body {
                    [n] => {
                        if let Some(n) = self.name(n, "the domain's name", "in `(:domain NAME)`") {
                            self.once(&mut domain, n, &key, s.span);
                        }
                    }
                    _ => self.expected("`(:domain NAME)`", s, "in a problem"),
                },
                ":requirements" => p.requirements.extend(self.requirements(body)),
                ":types" => {
                    p.types
                        .extend(self.typed_list(body, false, "in the problem's `:types`"))
                }
                ":objects" => p
                    .objects
                    .extend(self.typed_list(body, false, "in `:objects`")),
                ":init" => {
                    for x in body {
                        p.init.extend(self.init_element(x, false));
                    }
                }
                ":goal" => p.goals.extend(self.goal_items(body, "in `:goal`")),
                ":open" => {
                    for x in body {
                        p.open.extend(self.open_goal(x));
                    }
                    if body.is_empty() {
                        self.missing(
                            "an open goal such as `(forall ?r - room (sense …))`",
                            s.span,
                            "in `:open`",
                        );
                    }
                }
                ":metric" => {
                    if let Some(m) = self.metric(body, s.span) {
                        self.once(&mut metric, m, &key, s.span);
                    }
                }
                ":constraints" => {
                    p.constraints = Some(s.span);
                    self.ignored_section(
                        &key,
                        s.span,
                        "(PDDL3 trajectory constraints are not supported)",
                    );
                }
                _ => self.ignored_section(&key, s.span, "(not a problem section cindy knows)"),
            }
        }
        p.metric = metric;
        match domain {
            Some(d) => p.domain = d,
            None => {
                self.error(
                    Diagnostic::error(
                        codes::E_UNEXPECTED,
                        format!("problem `{}` does not name its domain", p.name.text),
                    )
                    .with_primary(p.name.span, "no `(:domain NAME)` section")
                    .with_help("add `(:domain NAME)` after the problem's name"),
                );
                return None;
            }
        }
        Some(p)
    }

    fn init_element(&mut self, e: &SExpr, timed: bool) -> Option<InitElement> {
        let context = "in `:init`";
        let Some(items) = e.as_list() else {
            self.expected("a fact such as `(at cindy room1)`", e, context);
            return None;
        };
        match head_word(items).as_deref() {
            Some("=") => {
                let (Some(f), Some(v)) = (items.get(1), items.get(2)) else {
                    self.expected("`(= (FUNCTION …) NUMBER)`", e, context);
                    return None;
                };
                if items.len() != 3 {
                    self.expected("`(= (FUNCTION …) NUMBER)`", e, context);
                    return None;
                }
                let fluent = match &f.kind {
                    SKind::Atom {
                        kind: AtomKind::Name,
                        text,
                    } => Some(Atom {
                        name: Name {
                            text: text.clone(),
                            span: f.span,
                        },
                        args: Vec::new(),
                        span: f.span,
                    }),
                    _ => self.atom(f, context),
                }?;
                let Some(value) = number(v) else {
                    self.expected("a number", v, "as an initial value");
                    return None;
                };
                Some(InitElement::Value(fluent, value, e.span))
            }
            Some("not") if items.len() == 2 => {
                self.atom(&items[1], context).map(InitElement::NotFact)
            }
            Some("at") if items.len() == 3 && number(&items[1]).is_some() => {
                if timed {
                    self.expected("a fact", e, "inside a timed initial literal");
                    return None;
                }
                let t = number(&items[1])?;
                let inner = self.init_element(&items[2], true)?;
                Some(InitElement::Timed(t, Box::new(inner), e.span))
            }
            _ => self.atom(e, context).map(InitElement::Fact),
        }
    }

    /// `GD [100] - soft GD …`.
    fn goal_items(&mut self, body: &[SExpr], context: &str) -> Vec<GoalItem> {
        let mut out: Vec<GoalItem> = Vec::new();
        let mut i = 0;
        while i < body.len() {
            let e = &body[i];
            match &e.kind {
                SKind::List(_) => {
                    if let Some(formula) = self.gd(e, &format!("as a goal {context}")) {
                        out.push(GoalItem {
                            formula,
                            reward: None,
                            kind: None,
                            span: e.span,
                        });
                    }
                }
                SKind::Bracket(inner) => {
                    let reward = match inner.as_slice() {
                        [n] => number(n),
                        _ => None,
                    };
                    match (reward, out.last_mut()) {
                        (Some(r), Some(goal)) if goal.reward.is_none() => {
                            goal.reward = Some((r, e.span));
                            goal.span = goal.span.to(e.span);
                        }
                        (Some(_), _) => self.error(
                            Diagnostic::error(
                                codes::E_UNEXPECTED,
                                format!("a reward must follow a goal {context}"),
                            )
                            .with_primary(e.span, "no goal before this reward")
                            .with_help(
                                "write the reward after its goal: `(found ?mk ?r) [100] - soft`",
                            ),
                        ),
                        (None, _) => self.expected("a reward such as `[100]`", e, context),
                    }
                }
                SKind::Atom { .. } if word(e).as_deref() == Some("-") => {
                    let kind = body
                        .get(i + 1)
                        .and_then(|k| self.name(k, "`soft` or `hard`", "after `-` in a goal"));
                    match (kind, out.last_mut()) {
                        (Some(k), Some(goal))
                            if matches!(k.text.to_ascii_lowercase().as_str(), "soft" | "hard") =>
                        {
                            goal.span = goal.span.to(k.span);
                            goal.kind = Some(k);
                        }
                        (Some(k), Some(_)) => self.error(
                            Diagnostic::error(
                                codes::E_UNEXPECTED,
                                format!(
                                    "expected `soft` or `hard` after `-` in a goal, found `{}`",
                                    k.text
                                ),
                            )
                            .with_primary(k.span, "not a goal kind"),
                        ),
                        (Some(_), None) => self.error(
                            Diagnostic::error(
                                codes::E_UNEXPECTED,
                                format!("`- soft` must follow a goal {context}"),
                            )
                            .with_primary(e.span, "no goal before this"),
                        ),
                        (None, _) => {}
                    }
                    i += 2;
                    continue;
                }
                _ => self.expected("a goal formula", e, context),
            }
            i += 1;
        }
        out
    }

    fn open_goal(&mut self, e: &SExpr) -> Option<OpenGoal> {
        let context = "in `:open`";
        let Some(items) = e.as_list() else {
            self.expected("`(forall ?r - room (sense …))`", e, context);
            return None;
        };
        let (quantifier, vars, sense_expr) = match head_word(items).as_deref() {
            Some(q @ ("forall" | "exists")) => {
                let (vars, body) = self.quantified(e, &items[1..], q, context)?;
                let q = if q == "forall" {
                    Quantifier::Forall
                } else {
                    Quantifier::Exists
                };
                (Some(q), vars, body)
            }
            Some("sense") => (None, Vec::new(), e),
            _ => {
                self.expected(
                    "`(forall ?r - TYPE (sense …))` or `(exists ?r - TYPE (sense …))`",
                    e,
                    context,
                );
                return None;
            }
        };
        let sense_items = match sense_expr.as_list() {
            Some(items) if head_word(items).as_deref() == Some("sense") => &items[1..],
            _ => {
                self.expected(
                    "`(sense ?x - TYPE CLOSURE FACTS (:goal …))`",
                    sense_expr,
                    context,
                );
                return None;
            }
        };
        let split = sense_items
            .iter()
            .position(|x| x.as_atom().is_none())
            .unwrap_or(sense_items.len());
        let mut sensed = self.typed_list(
            &sense_items[..split],
            true,
            "as the sensed variable of `sense`",
        );
        if sensed.len() != 1 {
            self.error(
                Diagnostic::error(
                    codes::E_OPEN_GOAL,
                    "`sense` needs exactly one sensed variable with its type",
                )
                .with_primary(sense_expr.span, "like `(sense ?mk - medkit …)`"),
            );
            return None;
        }
        let sense = sensed.remove(0);
        let rest = &sense_items[split..];
        let (closure, facts, goal) = match rest {
            [c, f, g] => (c, Some(f), g),
            [c, g] => (c, None, g),
            _ => {
                self.error(
                    Diagnostic::error(codes::E_OPEN_GOAL, "`sense` needs a closure condition, sense facts and a `(:goal …)`")
                        .with_primary(sense_expr.span, "like `(sense ?mk - medkit (lookedfor ?mk ?r) (and (hascolor ?mk white)) (:goal (found ?mk ?r) [100] - soft))`"),
                );
                return None;
            }
        };
        let closure = self.atom(closure, "as the closure condition of `sense`");
        let facts = match facts {
            None => Vec::new(),
            Some(f) => self.fact_conjunction(f)?,
        };
        let goals = match goal.as_list() {
            Some(g) if g.first().and_then(keyword).as_deref() == Some(":goal") => {
                self.goal_items(&g[1..], "in the goal of `sense`")
            }
            _ => {
                self.expected("`(:goal …)`", goal, "as the last part of `sense`");
                return None;
            }
        };
        Some(OpenGoal {
            quantifier,
            vars,
            sense,
            closure: closure?,
            facts,
            goals,
            span: e.span,
        })
    }

    fn fact_conjunction(&mut self, e: &SExpr) -> Option<Vec<Atom>> {
        let items = e.as_list()?;
        if head_word(items).as_deref() == Some("and") || items.is_empty() {
            let atoms: Vec<Option<Atom>> = items
                .iter()
                .skip(1)
                .map(|a| self.atom(a, "in the sense facts"))
                .collect();
            atoms.into_iter().collect()
        } else {
            self.atom(e, "in the sense facts").map(|a| vec![a])
        }
    }

    fn metric(&mut self, body: &[SExpr], span: Span) -> Option<Metric> {
        let [dir, expr] = body else {
            self.missing(
                "`minimize` or `maximize` and an expression",
                span,
                "in `:metric`",
            );
            return None;
        };
        let maximize = match word(dir).as_deref() {
            Some("minimize") => false,
            Some("maximize") => true,
            _ => {
                self.expected("`minimize` or `maximize`", dir, "in `:metric`");
                return None;
            }
        };
        let expr = self.fexp(expr, "in `:metric`")?;
        Some(Metric {
            maximize,
            expr,
            span: self.span(span),
        })
    }
}

fn compare_op(s: &str) -> Option<CompareOp> {
    Some(match s {
        "=" => CompareOp::Eq,
        "<" => CompareOp::Lt,
        "<=" => CompareOp::Le,
        ">" => CompareOp::Gt,
        ">=" => CompareOp::Ge,
        _ => return None,
    })
}

//! S-expression tree → PDDL AST.
//!
//! Each function reads one construct and says, when it fails, what the
//! author was writing and what was expected there. The reader keeps going
//! after an error (it skips the broken construct), so one run reports every
//! mistake.

use super::ast::*;
use super::sexpr::{AtomKind, SExpr};
use crate::diag::Diagnostic;
use crate::pddl::codes;
use crate::source::{SourceId, Span};

pub(crate) struct Reader {
    pub source: SourceId,
    pub diagnostics: Vec<Diagnostic>,
}

/// The lower-case text of a name atom (also numbers, which some files use
/// as object names).
pub(super) fn word(e: &SExpr) -> Option<String> {
    match e.as_atom() {
        Some((t, AtomKind::Name | AtomKind::Number(_))) => Some(t.to_ascii_lowercase()),
        _ => None,
    }
}

/// The type of `?g -goods`, a typed list whose `-` touches its type: a name
/// cannot begin with `-`, so the word can only be the separator and a type
/// (as VAL and the IPC domains written for it read it).
fn glued_type(e: &SExpr) -> Option<Name> {
    let (t, AtomKind::Name) = e.as_atom()? else {
        return None;
    };
    let rest = t.strip_prefix('-')?;
    if !rest.starts_with(|c: char| c.is_ascii_alphabetic()) {
        return None;
    }
    Some(Name {
        text: rest.to_string(),
        span: Span {
            start: e.span.start + 1,
            ..e.span
        },
    })
}

/// The lower-case keyword (with its `:`) of an atom.
pub(super) fn keyword(e: &SExpr) -> Option<String> {
    match e.as_atom() {
        Some((t, AtomKind::Keyword)) => Some(t.to_ascii_lowercase()),
        _ => None,
    }
}

pub(super) fn head_word(items: &[SExpr]) -> Option<String> {
    items.first().and_then(word)
}

pub(super) fn number(e: &SExpr) -> Option<f64> {
    match e.as_atom() {
        Some((_, AtomKind::Number(v))) => Some(*v),
        _ => None,
    }
}

impl Reader {
    pub(super) fn error(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// "expected WHAT, found X" at `found`.
    pub(super) fn expected(&mut self, what: &str, found: &SExpr, context: &str) {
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
    pub(super) fn missing(&mut self, what: &str, parent: Span, context: &str) {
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

    pub(super) fn name(&mut self, e: &SExpr, what: &str, context: &str) -> Option<Name> {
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

    pub(super) fn variable(&mut self, e: &SExpr, context: &str) -> Option<Name> {
        match e.as_atom() {
            Some((t, AtomKind::Variable)) => Some(self.var_name(t, e.span)),
            _ => {
                self.expected("a variable such as `?x`", e, context);
                None
            }
        }
    }

    pub(super) fn var_name(&self, text: &str, span: Span) -> Name {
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
                    format!("found {} after the end of the `define`", extra.describe()),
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

    pub(super) fn section<'a>(
        &mut self,
        e: &'a SExpr,
        context: &str,
    ) -> Option<(String, &'a [SExpr])> {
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

    pub(super) fn once<T>(&mut self, slot: &mut Option<T>, value: T, key: &str, at: Span) {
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

    pub(super) fn ignored_section(&mut self, key: &str, at: Span, what: &str) {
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
            trajectory: Vec::new(),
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
                    let read = self.constraints(body, false);
                    d.trajectory.extend(read);
                }
                _ => self.ignored_section(&key, s.span, "(not a domain section cindy knows)"),
            }
        }
        d
    }

    pub(super) fn requirements(&mut self, body: &[SExpr]) -> Vec<Name> {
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
    pub(super) fn typed_list(
        &mut self,
        items: &[SExpr],
        variables: bool,
        context: &str,
    ) -> Vec<Typed> {
        let mut out: Vec<Typed> = Vec::new();
        let mut pending: Vec<Name> = Vec::new();
        let mut i = 0;
        while i < items.len() {
            let e = &items[i];
            if let Some(ty) = glued_type(e) {
                for name in pending.drain(..) {
                    out.push(Typed {
                        name,
                        ty: TypeRef::Named(ty.clone()),
                    });
                }
                i += 1;
                continue;
            }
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

    pub(super) fn type_ref(&mut self, e: &SExpr, context: &str) -> Option<TypeRef> {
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

    pub(super) fn duration(&mut self, e: &SExpr, ctx: &str) -> Option<DurationConstraint> {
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

    // ---- problems ---------------------------------------------------------
}

pub(super) fn compare_op(s: &str) -> Option<CompareOp> {
    Some(match s {
        "=" => CompareOp::Eq,
        "<" => CompareOp::Lt,
        "<=" => CompareOp::Le,
        ">" => CompareOp::Gt,
        ">=" => CompareOp::Ge,
        _ => return None,
    })
}

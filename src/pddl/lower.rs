//! Lowering: PDDL AST → [`Task`], resolving names and checking types.
//!
//! The domain is lowered first and on its own (so a domain gives the same
//! diagnostics whether or not a problem comes with it); the problem then adds
//! its types, objects, initial state, goals, open goals and metric. Errors
//! carry a context label ("in action `move`") pointing at the enclosing
//! construct. Lowering goes on after an error, dropping only the broken part.

use super::codes;
use super::model::*;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::pddl::ast;
use std::collections::BTreeMap;

/// Spans of declarations, for checks that report on the model.
#[derive(Clone, Debug, Default)]
pub(crate) struct SourceMap {
    /// Declaration of each predicate.
    pub predicates: Vec<Span>,
    /// Name of each action.
    pub actions: Vec<Span>,
    /// First use of each PDDL feature, by requirement name.
    pub features: BTreeMap<&'static str, Span>,
    /// Declared requirements with their spans.
    pub declared: Vec<(String, Span)>,
    /// Where the problem is (for problem-level warnings).
    pub problem: Option<Span>,
}

/// Variables in scope while lowering one construct.
#[derive(Default)]
pub(crate) struct Scope {
    /// Every variable of the scope.
    pub vars: Vec<Variable>,
    /// Names in scope, innermost last.
    pub stack: Vec<(String, VarId)>,
}

impl Scope {
    pub(crate) fn lookup(&self, name: &str) -> Option<VarId> {
        let k = key(name);
        self.stack
            .iter()
            .rev()
            .find(|(n, _)| *n == k)
            .map(|(_, v)| *v)
    }
}

/// Where a formula sits, which decides what it may contain.
#[derive(Clone, Copy, Default)]
pub(crate) struct Place {
    /// In a durative action (`?duration` allowed in effects).
    pub durative: bool,
    /// `?duration` may appear here.
    pub duration: bool,
    /// `at start` / `over all` / `at end` may appear here.
    pub timed: bool,
    /// `preference` may appear here.
    pub preference: bool,
}

pub(crate) struct Lowerer {
    pub task: Task,
    pub diagnostics: Vec<Diagnostic>,
    pub map: SourceMap,
    pub context: Vec<(String, Span)>,
    /// Lowering the amount of an `(increase (total-cost) …)`: static
    /// functions there fall under `:action-costs`.
    in_cost: bool,
}

fn tname(n: &ast::Name) -> &str {
    &n.text
}

impl Lowerer {
    pub fn new() -> Lowerer {
        Lowerer {
            task: Task::empty(),
            diagnostics: Vec::new(),
            map: SourceMap::default(),
            context: Vec::new(),
            in_cost: false,
        }
    }

    pub(crate) fn report(&mut self, mut d: Diagnostic) {
        if let Some((message, span)) = self.context.last() {
            d = d.with_secondary(*span, message.clone());
        }
        // One mistake, one diagnostic: `?a ?b - rooom` resolves the type twice.
        if !self.diagnostics.contains(&d) {
            self.diagnostics.push(d);
        }
    }

    pub(crate) fn feature(&mut self, requirement: &'static str, span: Span) {
        self.map.features.entry(requirement).or_insert(span);
    }

    // ---- types ------------------------------------------------------------

    pub(crate) fn resolve_type(&mut self, name: &ast::Name) -> Option<TypeId> {
        if let Some(t) = self.task.type_id(tname(name)) {
            return Some(t);
        }
        let mut d = Diagnostic::error(
            codes::E_UNDEFINED_TYPE,
            format!("there is no type `{}`", name.text),
        )
        .with_primary(name.span, "undefined type");
        d = match self.closest(self.task.types.iter().map(|t| t.name.as_str()), &name.text) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help("declare it in `(:types …)`"),
        };
        self.report(d);
        None
    }

    fn closest<'a>(&self, names: impl Iterator<Item = &'a str>, wanted: &str) -> Option<String> {
        let w = key(wanted);
        names
            .map(|n| (edit_distance(&key(n), &w), n))
            .filter(|(d, n)| *d <= 1.max(n.len().min(w.len()) / 3))
            .min()
            .map(|(_, n)| n.to_string())
    }

    fn resolve_type_ref(&mut self, t: &ast::TypeRef) -> Vec<TypeId> {
        match t {
            ast::TypeRef::Object => vec![TypeId(0)],
            ast::TypeRef::Named(n) => {
                if !n.text.eq_ignore_ascii_case("object") {
                    self.feature("typing", n.span);
                }
                vec![self.resolve_type(n).unwrap_or(TypeId(0))]
            }
            ast::TypeRef::Either(names, span) => {
                self.feature("typing", *span);
                let ts: Vec<TypeId> = names.iter().filter_map(|n| self.resolve_type(n)).collect();
                if ts.is_empty() { vec![TypeId(0)] } else { ts }
            }
        }
    }

    /// Declares `(:types …)` entries; parents only named as parents are
    /// declared too (as real files rely on).
    pub(crate) fn declare_types(&mut self, types: &[ast::Typed], origin: Origin) {
        for t in types {
            self.feature("typing", t.name.span);
            let lower = key(&t.name.text);
            if lower == "object" {
                continue;
            }
            if lower == "number" {
                self.report(
                    Diagnostic::error(
                        codes::E_DUPLICATE,
                        "`number` is a built-in type and cannot be declared",
                    )
                    .with_primary(t.name.span, "reserved"),
                );
                continue;
            }
            if self.task.type_id(&t.name.text).is_none() {
                let _ = self.task.add_type(&t.name.text, TypeId(0), origin);
            } else if origin == Origin::Problem
                && self
                    .task
                    .type_id(&t.name.text)
                    .is_some_and(|id| self.task.type_def(id).origin == Origin::Domain)
            {
                self.report(
                    Diagnostic::error(
                        codes::E_DUPLICATE,
                        format!("type `{}` is already declared by the domain", t.name.text),
                    )
                    .with_primary(t.name.span, "declared again")
                    .with_help("a problem may only add new types"),
                );
            }
        }
        for t in types {
            let Some(id) = self.task.type_id(&t.name.text) else {
                continue;
            };
            if id == TypeId(0) {
                continue;
            }
            let parent = match &t.ty {
                ast::TypeRef::Object => TypeId(0),
                ast::TypeRef::Named(p) => match self.task.type_id(&p.text) {
                    Some(p) => p,
                    None if key(&p.text) == "number" => continue,
                    None => match self.task.add_type(&p.text, TypeId(0), origin) {
                        Ok(p) => p,
                        Err(_) => continue,
                    },
                },
                ast::TypeRef::Either(_, span) => {
                    self.report(
                        Diagnostic::error(
                            codes::E_MISPLACED,
                            "a type's parent cannot be `(either …)`",
                        )
                        .with_primary(*span, "name one parent type"),
                    );
                    continue;
                }
            };
            if self.task.is_subtype(parent, id) {
                self.report(
                    Diagnostic::error(
                        codes::E_TYPE_CYCLE,
                        format!("type `{}` would be its own ancestor", t.name.text),
                    )
                    .with_primary(t.name.span, "this declaration closes a cycle")
                    .with_help("every type needs a chain of parents that ends at `object`"),
                );
                continue;
            }
            let current = self.task.type_def(id).parent;
            if current != Some(TypeId(0))
                && current != Some(parent)
                && current.is_some()
                && t.ty != ast::TypeRef::Object
            {
                let old = current
                    .map(|c| self.task.type_def(c).name.clone())
                    .unwrap_or_default();
                self.report(
                    Diagnostic::error(
                        codes::E_DUPLICATE,
                        format!("type `{}` is declared with two parents", t.name.text),
                    )
                    .with_primary(
                        t.name.span,
                        format!(
                            "here its parent is `{}`, elsewhere `{old}`",
                            self.task.type_def(parent).name
                        ),
                    ),
                );
                continue;
            }
            if t.ty != ast::TypeRef::Object || current.is_none() {
                self.task.set_type_parent(id, parent);
            }
        }
    }

    pub(crate) fn declare_objects(&mut self, objects: &[ast::Typed], origin: Origin) {
        for o in objects {
            let types = self.resolve_type_ref(&o.ty);
            match self.task.object_id(&o.name.text) {
                None => {
                    let id = ObjectId(self.task.objects.len() as u32);
                    let _ = self.task.add_object(&o.name.text, types[0], origin);
                    self.task.objects[id.index()].types = types;
                }
                Some(id) => {
                    let obj = &mut self.task.objects[id.index()];
                    let what = if obj.origin == Origin::Domain {
                        "constant"
                    } else {
                        "object"
                    };
                    if types.iter().all(|t| obj.types.contains(t)) {
                        let name = obj.name.clone();
                        self.report(
                            Diagnostic::warning(
                                codes::W_REDUNDANT,
                                format!("{what} `{name}` is declared twice"),
                            )
                            .with_primary(o.name.span, "declared again with the same type"),
                        );
                    } else {
                        obj.types.extend(types);
                        obj.types.sort();
                        obj.types.dedup();
                    }
                }
            }
        }
    }

    pub(crate) fn params(&mut self, typed: &[ast::Typed]) -> Vec<Param> {
        typed
            .iter()
            .map(|p| Param {
                name: p.name.text.clone(),
                types: self.resolve_type_ref(&p.ty),
            })
            .collect()
    }

    // ---- domain -----------------------------------------------------------

    pub fn domain(&mut self, d: &ast::Domain) {
        self.task.domain_name = d.name.text.clone();
        for r in &d.requirements {
            self.task.requirements.insert(r.text.clone());
            self.map.declared.push((r.text.clone(), r.span));
        }
        self.declare_types(&d.types, Origin::Domain);
        if !d.constants.is_empty() {
            self.feature("constants", d.constants[0].name.span);
        }
        self.declare_objects(&d.constants, Origin::Domain);
        for p in &d.predicates {
            let params = self.params(&p.params);
            let pred = Predicate {
                name: p.name.text.clone(),
                params,
                derived: false,
            };
            match self.task.add_predicate(pred) {
                Ok(_) => self.map.predicates.push(p.name.span),
                Err(_) => self.duplicate("predicate", &p.name),
            }
        }
        for f in &d.functions {
            let params = self.params(&f.signature.params);
            let object_type = match &f.ty {
                Some(t) if key(&t.text) != "number" => {
                    self.feature("object-fluents", t.span);
                    self.resolve_type(t)
                }
                _ => None,
            };
            let func = Function {
                name: f.signature.name.text.clone(),
                params,
                object_type,
            };
            if self.task.add_function(func).is_err() {
                self.duplicate("function", &f.signature.name);
            }
        }
        for a in &d.actions {
            self.context
                .push((format!("in action `{}`", a.name.text), a.name.span));
            if let Some(action) = self.action(a) {
                match self.task.add_action(action) {
                    Ok(()) => self.map.actions.push(a.name.span),
                    Err(_) => self.duplicate("action", &a.name),
                }
            }
            self.context.pop();
        }
        for x in &d.derived {
            self.feature("derived-predicates", x.span);
            self.context.push((
                format!("in derived predicate `{}`", x.head.name.text),
                x.head.name.span,
            ));
            if let Some(ax) = self.axiom(x) {
                self.task.predicates[ax.predicate.index()].derived = true;
                self.task.axioms.push(ax);
            }
            self.context.pop();
        }
        if let Some(c) = d.constraints {
            self.feature("constraints", c);
        }
    }

    fn duplicate(&mut self, what: &str, name: &ast::Name) {
        self.report(
            Diagnostic::error(
                codes::E_DUPLICATE,
                format!("{what} `{}` is defined twice", name.text),
            )
            .with_primary(name.span, "second definition")
            .with_help("rename one of them or delete the copy"),
        );
    }

    pub(crate) fn bind(&mut self, scope: &mut Scope, typed: &[ast::Typed]) -> Vec<VarId> {
        let mut ids = Vec::new();
        for t in typed {
            let types = self.resolve_type_ref(&t.ty);
            let id = VarId(scope.vars.len() as u32);
            scope.vars.push(Variable {
                name: t.name.text.clone(),
                types,
            });
            scope.stack.push((key(&t.name.text), id));
            ids.push(id);
        }
        ids
    }

    fn action(&mut self, a: &ast::Action) -> Option<Action> {
        let mut scope = Scope::default();
        let params = self.bind(&mut scope, &a.params);
        let body = match &a.body {
            ast::ActionBody::Instant {
                precondition,
                effect,
            } => {
                let place = Place {
                    preference: true,
                    ..Place::default()
                };
                let pre = match precondition {
                    Some(g) => self.cond(&mut scope, g, place).unwrap_or(Condition::True),
                    None => Condition::True,
                };
                let mut effects = Vec::new();
                let mut ignored = Vec::new();
                if let Some(e) = effect {
                    self.effect(
                        &mut scope,
                        e,
                        Place::default(),
                        &mut Vec::new(),
                        &mut Vec::new(),
                        None,
                        &mut effects,
                        &mut ignored,
                    );
                }
                ActionBody::Instant {
                    precondition: pre,
                    effects,
                }
            }
            ast::ActionBody::Durative {
                duration,
                condition,
                effect,
            } => {
                self.feature("durative-actions", a.name.span);
                let mut body = DurativeBody {
                    duration: Vec::new(),
                    at_start: Condition::True,
                    over_all: Condition::True,
                    at_end: Condition::True,
                    start_effects: Vec::new(),
                    end_effects: Vec::new(),
                };
                if let Some(d) = duration {
                    self.duration(&mut scope, d, &mut body.duration);
                }
                if let Some(c) = condition {
                    let mut parts: [Vec<Condition>; 3] = Default::default();
                    self.timed_condition(&mut scope, c, &mut parts);
                    let [s, o, e] = parts;
                    body.at_start = conj(s);
                    body.over_all = conj(o);
                    body.at_end = conj(e);
                }
                if let Some(e) = effect {
                    let place = Place {
                        durative: true,
                        duration: true,
                        timed: true,
                        ..Place::default()
                    };
                    let (mut start, mut end) = (Vec::new(), Vec::new());
                    self.effect(
                        &mut scope,
                        e,
                        place,
                        &mut Vec::new(),
                        &mut Vec::new(),
                        None,
                        &mut start,
                        &mut end,
                    );
                    body.start_effects = start;
                    body.end_effects = end;
                }
                ActionBody::Durative(Box::new(body))
            }
        };
        Some(Action {
            name: a.name.text.clone(),
            params,
            vars: scope.vars,
            body,
        })
    }

    fn duration(
        &mut self,
        scope: &mut Scope,
        d: &ast::DurationConstraint,
        out: &mut Vec<DurationConstraint>,
    ) {
        match d {
            ast::DurationConstraint::And(parts, _) => {
                for p in parts {
                    self.duration(scope, p, out);
                }
            }
            ast::DurationConstraint::Compare { op, value, span } => {
                if *op != CompareOp::Eq {
                    self.feature("duration-inequalities", *span);
                }
                let place = Place::default();
                if let Some(value) = self.expr(scope, value, place) {
                    out.push(DurationConstraint { op: *op, value });
                }
            }
        }
    }

    /// `:condition` of a durative action: a conjunction of timed parts.
    fn timed_condition(&mut self, scope: &mut Scope, g: &ast::Gd, parts: &mut [Vec<Condition>; 3]) {
        match &g.kind {
            ast::GdKind::And(gs) => {
                for x in gs {
                    self.timed_condition(scope, x, parts);
                }
            }
            ast::GdKind::Timed(t, inner) => {
                let place = Place {
                    preference: true,
                    ..Place::default()
                };
                if let Some(c) = self.cond(scope, inner, place) {
                    let i = match t {
                        TimeSpec::AtStart => 0,
                        TimeSpec::OverAll => 1,
                        TimeSpec::AtEnd => 2,
                    };
                    parts[i].push(c);
                }
            }
            _ => self.report(
                Diagnostic::error(
                    codes::E_MISPLACED,
                    "a durative action's condition needs a time",
                )
                .with_primary(g.span, "not under `at start`, `over all` or `at end`")
                .with_help("write `(at start …)`, `(over all …)` or `(at end …)` around it"),
            ),
        }
    }

    fn axiom(&mut self, x: &ast::Derived) -> Option<Axiom> {
        let Some(pred) = self.task.predicate_id(&x.head.name.text) else {
            self.report(
                Diagnostic::error(
                    codes::E_UNDEFINED_PREDICATE,
                    format!("derived predicate `{}` is not declared", x.head.name.text),
                )
                .with_primary(x.head.name.span, "not in `(:predicates …)`")
                .with_help("declare derived predicates in `(:predicates …)` too"),
            );
            return None;
        };
        let mut scope = Scope::default();
        let params = self.bind(&mut scope, &x.head.params);
        let want = self.task.predicate(pred).params.len();
        if want != params.len() {
            self.arity(
                "predicate",
                &x.head.name.text,
                want,
                params.len(),
                x.head.span,
            );
        }
        let body = self.cond(&mut scope, &x.body, Place::default())?;
        Some(Axiom {
            predicate: pred,
            params,
            vars: scope.vars,
            body,
        })
    }

    // ---- formulas ---------------------------------------------------------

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
                        Some(s) => d.with_help(format!("did you mean `{s}`?")),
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

    fn term_types(&self, scope: &Scope, t: Term) -> Vec<TypeId> {
        match t {
            Term::Object(o) => self.task.object(o).types.clone(),
            Term::Var(v) => scope.vars[v.index()].types.clone(),
        }
    }

    pub(crate) fn arity(&mut self, what: &str, name: &str, want: usize, got: usize, span: Span) {
        let s = |n: usize| if n == 1 { "" } else { "s" };
        self.report(
            Diagnostic::error(
                codes::E_ARITY,
                format!(
                    "{what} `{name}` takes {want} argument{}, but {got} {} given",
                    s(want),
                    if got == 1 { "is" } else { "are" }
                ),
            )
            .with_primary(span, format!("{got} argument{}", s(got))),
        );
    }

    /// Resolves arguments and checks count and types against `params`.
    fn args(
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
            let have = self.term_types(scope, *t);
            let fits = match t {
                Term::Object(o) => self.task.object_has_type(*o, &p.types),
                // A variable fits when its type and the parameter's overlap:
                // a wider variable type only restricts which bindings apply.
                Term::Var(_) => have.iter().any(|&h| {
                    p.types
                        .iter()
                        .any(|&w| self.task.is_subtype(h, w) || self.task.is_subtype(w, h))
                }),
            };
            if !fits {
                ok = false;
                let show = |ts: &[TypeId]| {
                    ts.iter()
                        .map(|t| format!("`{}`", self.task.type_def(*t).name))
                        .collect::<Vec<_>>()
                        .join(" or ")
                };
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
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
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
        let params = self.task.predicate(pred).params.clone();
        let args = self.args(scope, "predicate", &a.name, &a.args, &params, a.span)?;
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
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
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
        let params = self.task.function(f).params.clone();
        let args = self.args(scope, "function", &a.name, &a.args, &params, a.span)?;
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
                let mut parts = parts.into_iter().collect::<Option<Vec<_>>>()?.into_iter();
                let first = parts.next()?;
                parts.fold(first, |acc, x| Expr::Op(*op, Box::new(acc), Box::new(x)))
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
    fn effect(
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
                let k = self.atom(scope, a).map(EffectKind::Add);
                simple(self, k, start, end, forall, guards);
            }
            K::Delete(a) => {
                let k = self.atom(scope, a).map(EffectKind::Delete);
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

/// `(and …)` of `parts`, or the single part, or `True`.
pub(crate) fn conj(mut parts: Vec<Condition>) -> Condition {
    match parts.len() {
        0 => Condition::True,
        1 => parts.remove(0),
        _ => Condition::And(parts),
    }
}

/// `a` or `an` before a back-quoted name.
fn article(quoted: &str) -> &'static str {
    match quoted.trim_start_matches('`').chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u' | 'A' | 'E' | 'I' | 'O' | 'U') => "an",
        _ => "a",
    }
}

/// Levenshtein distance, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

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
    pub(crate) in_cost: bool,
    /// Record no features (initial values).
    pub(crate) quiet_features: bool,
    /// (code, place, message) of every diagnostic so far, to drop repeats.
    reported: std::collections::HashSet<(&'static str, Option<Span>, String)>,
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
            quiet_features: false,
            reported: Default::default(),
        }
    }

    pub(crate) fn report(&mut self, mut d: Diagnostic) {
        if let Some((message, span)) = self.context.last() {
            d = d.with_secondary(*span, message.clone());
        }
        // One mistake, one diagnostic: `?a ?b - rooom` resolves the type twice.
        let key = (d.code, d.primary_span(), d.message.clone());
        if self.reported.insert(key) {
            self.diagnostics.push(d);
        }
    }

    pub(crate) fn feature(&mut self, requirement: &'static str, span: Span) {
        if !self.quiet_features {
            self.map.features.entry(requirement).or_insert(span);
        }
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
            Some(s) => d
                .with_help(format!("did you mean `{s}`?"))
                .with_fix(name.span, s),
            None => d.with_help("declare it in `(:types …)`"),
        };
        self.report(d);
        None
    }

    pub(crate) fn closest<'a>(
        &self,
        names: impl Iterator<Item = &'a str>,
        wanted: &str,
    ) -> Option<String> {
        let w = key(wanted);
        names
            .map(|n| (edit_distance(&key(n), &w), n))
            .filter(|(d, n)| *d <= 1.max(n.len().min(w.len()) / 4))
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
            // `object`, and domain types a problem redeclared (reported above).
            if id == TypeId(0) || self.task.type_def(id).origin != origin {
                continue;
            }
            let parent = match &t.ty {
                ast::TypeRef::Object => TypeId(0),
                ast::TypeRef::Named(p) => match self.task.type_id(&p.text) {
                    Some(p) => p,
                    None if key(&p.text) == "number" => continue,
                    // A problem's new types must extend known ones.
                    None if origin != Origin::Domain => {
                        let _ = self.resolve_type(p);
                        continue;
                    }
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
                    self.report(
                        Diagnostic::error(
                            codes::E_OBJECT_FLUENT,
                            format!(
                                "function `{}` has the object type `{}`: object fluents \
                                 (PDDL 3.1) are not supported",
                                f.signature.name.text, t.text
                            ),
                        )
                        .with_primary(t.span, "functions must be of type `number`")
                        .with_help(format!(
                            "use a predicate with one more argument instead, e.g. `({} … ?v - {})`, \
                             and replace `(assign ({} …) ?v)` by deleting the old and adding the \
                             new atom",
                            f.signature.name.text, t.text, f.signature.name.text
                        )),
                    );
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
        // Mark derived predicates first, so effects on them can be refused.
        for x in &d.derived {
            if let Some(p) = self.task.predicate_id(&x.head.name.text) {
                self.task.predicates[p.index()].derived = true;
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
        self.constraints(&d.trajectory);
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
            loc: Loc::at(x.span),
        })
    }

    // ---- formulas ---------------------------------------------------------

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
pub(crate) fn article(quoted: &str) -> &'static str {
    match quoted.trim_start_matches('`').chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u' | 'A' | 'E' | 'I' | 'O' | 'U') => "an",
        _ => "a",
    }
}

/// Edit distance with adjacent transpositions (optimal string alignment),
/// for "did you mean" hints: `claer` is one edit from `clear`.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    #[test]
    fn edit_distance_counts_transpositions_once() {
        assert_eq!(super::edit_distance("claer", "clear"), 1);
        assert_eq!(super::edit_distance("rooom", "room"), 1);
        assert_eq!(super::edit_distance("widget", "gadget"), 2);
        assert_eq!(super::edit_distance("", "abc"), 3);
    }
}

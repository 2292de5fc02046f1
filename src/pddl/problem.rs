//! Lowering a problem onto a lowered domain: objects, initial state, goals
//! (hard, reward-carrying soft, preferences, deadlines), open-world
//! quantified goals and the metric.

use super::codes;
use super::lower::{Lowerer, Place, Scope, conj};
use super::model::*;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::pddl::ast;
use std::collections::BTreeMap;

impl Lowerer {
    /// Adds the problem to the task built from its domain.
    pub fn problem(&mut self, p: &ast::Problem, domain: &ast::Domain) {
        self.task.problem_name = p.name.text.clone();
        self.map.problem = Some(p.name.span);
        if key(&p.domain.text) != key(&domain.name.text) {
            self.report(
                Diagnostic::error(
                    codes::E_DOMAIN_MISMATCH,
                    format!(
                        "problem `{}` is for domain `{}`, not `{}`",
                        p.name.text, p.domain.text, domain.name.text
                    ),
                )
                .with_primary(p.domain.span, "names another domain")
                .with_secondary(domain.name.span, "the domain given")
                .with_help("check `(:domain …)`, or pass the right domain with `--domain`"),
            );
        }
        for r in &p.requirements {
            self.task.requirements.insert(r.text.clone());
            self.map.declared.push((r.text.clone(), r.span));
        }
        if !p.types.is_empty() {
            self.context.push((
                "in the problem's `:types` (a cindy extension)".into(),
                p.name.span,
            ));
            self.declare_types(&p.types, Origin::Problem);
            self.context.pop();
        }
        self.declare_objects(&p.objects, Origin::Problem);
        self.init(&p.init);
        self.context.push(("in the goal".into(), p.name.span));
        self.goals(&p.goals);
        self.context.pop();
        for o in &p.open {
            self.feature("open-world-goals", o.sense.name.span);
            self.context.push((
                format!("in the open-world goal sensing `?{}`", o.sense.name.text),
                o.sense.name.span,
            ));
            if let Some(open) = self.open_goal(o) {
                self.task.open.push(open);
            }
            self.context.pop();
        }
        self.constraints(&p.trajectory);
        if let Some(m) = &p.metric {
            self.metric(m);
        }
    }

    fn ground_atom(&mut self, a: &ast::Atom) -> Option<GroundAtom> {
        let atom = self.atom(&Scope::default(), a)?;
        Some(GroundAtom {
            predicate: atom.predicate,
            args: ground_args(&atom.args),
        })
    }

    fn init(&mut self, init: &[ast::InitElement]) {
        let mut value_spans: BTreeMap<GroundFluent, Span> = BTreeMap::new();
        let mut fact_spans: BTreeMap<GroundAtom, Span> = BTreeMap::new();
        for e in init {
            match e {
                ast::InitElement::Fact(a) => {
                    if let Some(g) = self.ground_atom(a) {
                        if self.task.predicate(g.predicate).derived {
                            self.report(
                                Diagnostic::error(
                                    codes::E_MISPLACED,
                                    format!("`{}` is a derived predicate and cannot be given in `:init`", a.name.text),
                                )
                                .with_primary(a.span, "derived from its `:derived` rule"),
                            );
                            continue;
                        }
                        if let Some(first) = fact_spans.get(&g) {
                            let first = *first;
                            self.report(
                                Diagnostic::warning(
                                    codes::W_REDUNDANT,
                                    format!(
                                        "`{}` is in `:init` twice",
                                        self.task.show_ground_atom(&g)
                                    ),
                                )
                                .with_primary(a.span, "repeated")
                                .with_secondary(first, "first here"),
                            );
                        }
                        fact_spans.entry(g.clone()).or_insert(a.span);
                        self.task.init.facts.insert(g);
                    }
                }
                ast::InitElement::NotFact(a) => {
                    // Closed world: false already; still check the atom.
                    let _ = self.ground_atom(a);
                }
                ast::InitElement::Value(f, v, span) => {
                    if let Some(g) = self.ground_fluent(f) {
                        if let Some(first) = value_spans.get(&g) {
                            let first = *first;
                            if self.task.init.values.get(&g) != Some(v) {
                                self.report(
                                    Diagnostic::error(
                                        codes::E_DUPLICATE,
                                        format!(
                                            "`{}` is given two initial values",
                                            self.task.show_ground_fluent(&g)
                                        ),
                                    )
                                    .with_primary(*span, "second value")
                                    .with_secondary(first, "first value"),
                                );
                                continue;
                            }
                        }
                        value_spans.entry(g.clone()).or_insert(*span);
                        self.task.init.values.insert(g, *v);
                    }
                }
                ast::InitElement::Timed(t, inner, span) => {
                    self.feature("timed-initial-literals", *span);
                    let event = match inner.as_ref() {
                        ast::InitElement::Fact(a) => self.ground_atom(a).map(TimedEvent::Add),
                        ast::InitElement::NotFact(a) => self.ground_atom(a).map(TimedEvent::Delete),
                        ast::InitElement::Value(f, v, _) => {
                            self.ground_fluent(f).map(|g| TimedEvent::Assign(g, *v))
                        }
                        ast::InitElement::Timed(..) => None,
                    };
                    if *t < 0.0 {
                        self.report(
                            Diagnostic::error(
                                codes::E_MISPLACED,
                                "a timed initial literal cannot happen before time 0",
                            )
                            .with_primary(*span, format!("at {t}")),
                        );
                        continue;
                    }
                    if let Some(event) = event {
                        self.task.init.timed.push(TimedLiteral {
                            time: *t,
                            event,
                            loc: Loc::at(*span),
                        });
                    }
                }
            }
        }
        self.task
            .init
            .timed
            .sort_by(|a, b| a.time.total_cmp(&b.time));
    }

    /// An initial value's fluent. Initial values are data for the functions
    /// the domain declares; how the domain uses them decides which
    /// requirement they need, so they record no feature themselves.
    fn ground_fluent(&mut self, f: &ast::Atom) -> Option<GroundFluent> {
        self.quiet_features = true;
        let r = self.fluent(&Scope::default(), f);
        self.quiet_features = false;
        let r = r?;
        Some(GroundFluent {
            function: r.function,
            args: ground_args(&r.args),
        })
    }

    fn goals(&mut self, items: &[ast::GoalItem]) {
        let mut scope = Scope::default();
        let mut hard = Vec::new();
        let mut hard_span: Option<Span> = None;
        for item in items {
            match self.goal_kind(item) {
                None => {}
                Some(None) => {
                    let before = hard.len();
                    self.hard_goal(&mut scope, &item.formula, &mut hard);
                    if hard.len() > before {
                        hard_span = Some(hard_span.map_or(item.span, |s| s.to(item.span)));
                    }
                }
                Some(Some(reward)) => {
                    if let Some(g) = self.soft_goal(&mut scope, &item.formula, reward) {
                        self.task.goals.items.push(g);
                    }
                }
            }
        }
        if !hard.is_empty() {
            self.task.goals.items.insert(
                0,
                GoalItem {
                    condition: conj(hard),
                    reward: None,
                    deadline: None,
                    loc: Loc(hard_span),
                },
            );
        }
        self.task.goals.vars = scope.vars;
    }

    /// `Some(None)` for a hard goal, `Some(Some(r))` for a soft one worth
    /// `r`, `None` (reported) when the annotation contradicts itself.
    fn goal_kind(&mut self, item: &ast::GoalItem) -> Option<Option<f64>> {
        let soft = item.kind.as_ref().map(|k| key(&k.text) == "soft");
        match (item.reward, soft) {
            (None, None | Some(false)) => Some(None),
            (Some((r, span)), None | Some(true)) => {
                self.feature("soft-goals", span);
                if !r.is_finite() || r < 0.0 {
                    self.report(
                        Diagnostic::error(
                            codes::E_MISPLACED,
                            "a reward must be a number of at least 0",
                        )
                        .with_primary(span, "negative reward"),
                    );
                    return None;
                }
                Some(Some(r))
            }
            (None, Some(true)) => {
                let at = item.kind.as_ref().map_or(item.span, |k| k.span);
                self.report(
                    Diagnostic::error(codes::E_MISPLACED, "a soft goal needs a reward")
                        .with_primary(at, "no `[REWARD]` before `- soft`")
                        .with_help("write the reward in brackets: `(found ?mk ?r) [100] - soft`"),
                );
                None
            }
            (Some((_, span)), Some(false)) => {
                self.report(
                    Diagnostic::error(codes::E_MISPLACED, "a hard goal cannot carry a reward")
                        .with_primary(span, "reward on a `- hard` goal")
                        .with_help("drop the reward, or make the goal `- soft`"),
                );
                None
            }
        }
    }

    /// Splits a hard goal's top-level conjunction into the hard condition,
    /// deadlines and preferences.
    fn hard_goal(&mut self, scope: &mut Scope, g: &ast::Gd, hard: &mut Vec<Condition>) {
        match &g.kind {
            ast::GdKind::And(gs) => {
                for x in gs {
                    self.hard_goal(scope, x, hard);
                }
            }
            ast::GdKind::Preference(..) => self.preference(scope, g, Vec::new()),
            ast::GdKind::Forall(vars, body) if contains_preference(body) => {
                self.feature("universal-preconditions", g.span);
                let ids = self.bind(scope, vars);
                self.preference(scope, body, ids.clone());
                scope.stack.truncate(scope.stack.len() - ids.len());
            }
            ast::GdKind::Within(t, body) => {
                self.feature("goal-deadlines", g.span);
                if let Some(c) = self.cond(scope, body, Place::default()) {
                    self.task.goals.items.push(GoalItem {
                        condition: c,
                        reward: None,
                        deadline: Some(*t),
                        loc: Loc::at(g.span),
                    });
                }
            }
            _ => hard.extend(self.cond(scope, g, Place::default())),
        }
    }

    fn preference(&mut self, scope: &mut Scope, g: &ast::Gd, forall: Vec<VarId>) {
        match &g.kind {
            ast::GdKind::And(gs) => {
                for x in gs {
                    self.preference(scope, x, forall.clone());
                }
            }
            ast::GdKind::Preference(name, body) => {
                self.feature("preferences", g.span);
                let Some(condition) = self.cond(scope, body, Place::default()) else {
                    return;
                };
                let name = name
                    .as_ref()
                    .map(|n| n.text.clone())
                    .unwrap_or_else(|| "anonymous".into());
                self.task.goals.preferences.push(Preference {
                    name,
                    forall,
                    condition,
                    loc: Loc::at(g.span),
                });
            }
            _ => self.report(
                Diagnostic::error(
                    codes::E_MISPLACED,
                    "this goal mixes preferences with other conditions under one `forall`",
                )
                .with_primary(g.span, "expected `(preference NAME …)`"),
            ),
        }
    }

    fn soft_goal(&mut self, scope: &mut Scope, g: &ast::Gd, reward: f64) -> Option<GoalItem> {
        let (deadline, body) = match &g.kind {
            ast::GdKind::Within(t, body) => {
                self.feature("goal-deadlines", g.span);
                (Some(*t), body.as_ref())
            }
            _ => (None, g),
        };
        let condition = self.cond(scope, body, Place::default())?;
        Some(GoalItem {
            condition,
            reward: Some(reward),
            deadline,
            loc: Loc::at(g.span),
        })
    }

    fn open_goal(&mut self, o: &ast::OpenGoal) -> Option<OpenGoal> {
        let mut scope = Scope::default();
        let quantified = self.bind(&mut scope, &o.vars);
        let sense_type = match &o.sense.ty {
            ast::TypeRef::Named(n) => self.resolve_type(n)?,
            ast::TypeRef::Object => TypeId(0),
            ast::TypeRef::Either(_, span) => {
                self.report(
                    Diagnostic::error(codes::E_OPEN_GOAL, "the sensed variable needs one type")
                        .with_primary(*span, "`(either …)` is not allowed here")
                        .with_help("runtime objects are created with this type"),
                );
                return None;
            }
        };
        let sense_ids = self.bind(&mut scope, std::slice::from_ref(&o.sense));
        let sense_var = sense_ids[0];
        let closure = self.atom(&scope, &o.closure);
        if let Some(c) = &closure
            && !c.args.contains(&Term::Var(sense_var))
        {
            self.report(
                Diagnostic::error(codes::E_OPEN_GOAL, format!("the closure condition does not mention `?{}`", o.sense.name.text))
                    .with_primary(o.closure.span, "closure condition")
                    .with_help("the closure condition says when sensing for the object is done, e.g. `(lookedfor ?mk ?r)`"),
            );
        }
        for v in &quantified {
            let used = closure
                .as_ref()
                .is_some_and(|c| c.args.contains(&Term::Var(*v)));
            if closure.is_some() && !used {
                let name = scope.vars[v.index()].name.clone();
                self.report(
                    Diagnostic::error(
                        codes::E_OPEN_GOAL,
                        format!("the closure condition does not mention the quantified `?{name}`"),
                    )
                    .with_primary(o.closure.span, "closure condition")
                    .with_help("each instance of the quantifier needs its own closure condition"),
                );
            }
        }
        let facts: Vec<Option<Atom>> = o.facts.iter().map(|f| self.atom(&scope, f)).collect();
        let mut goals = Vec::new();
        for item in &o.goals {
            let Some(kind) = self.goal_kind(item) else {
                continue;
            };
            let g = match kind {
                Some(reward) => self.soft_goal(&mut scope, &item.formula, reward),
                None => {
                    let mut hard = Vec::new();
                    self.hard_goal_plain(&mut scope, &item.formula, &mut hard);
                    Some(GoalItem {
                        condition: conj(hard),
                        reward: None,
                        deadline: None,
                        loc: Loc::at(item.span),
                    })
                }
            };
            goals.extend(g);
        }
        if o.goals.is_empty() {
            self.report(
                Diagnostic::error(codes::E_OPEN_GOAL, "the open-world goal has no goal")
                    .with_primary(o.span, "empty `(:goal)`")
                    .with_help("say what each sensed object is for, e.g. `(:goal (found ?mk ?r) [100] - soft)`"),
            );
        }
        Some(OpenGoal {
            quantifier: o.quantifier.unwrap_or(Quantifier::Forall),
            vars: scope.vars,
            quantified,
            sense_var,
            sense_type,
            closure: closure?,
            facts: facts.into_iter().collect::<Option<_>>()?,
            goals,
            loc: Loc::at(o.span),
        })
    }

    fn hard_goal_plain(&mut self, scope: &mut Scope, g: &ast::Gd, hard: &mut Vec<Condition>) {
        if let ast::GdKind::Within(..) | ast::GdKind::Preference(..) = g.kind {
            self.report(
                Diagnostic::error(
                    codes::E_MISPLACED,
                    "open-world goals take plain or soft goals",
                )
                .with_primary(g.span, "deadlines and preferences go on `:goal` goals"),
            );
            return;
        }
        hard.extend(self.cond(scope, g, Place::default()));
    }

    fn metric(&mut self, m: &ast::Metric) {
        let mut names: Vec<String> = self
            .task
            .goals
            .preferences
            .iter()
            .map(|p| key(&p.name))
            .collect();
        for a in &self.task.actions {
            collect_precondition_preferences(a, &mut names);
        }
        names.extend(
            self.task
                .constraints
                .preference_names()
                .iter()
                .map(|n| key(n)),
        );
        self.context.push(("in the metric".into(), m.span));
        let expr = self.metric_expr(&m.expr, &names);
        self.context.pop();
        let Some(expr) = expr else { return };
        let mut costs = BTreeMap::new();
        linear_preferences(&expr, if m.maximize { -1.0 } else { 1.0 }, &mut costs);
        for p in &self.task.goals.preferences {
            costs.entry(p.name.clone()).or_insert(0.0);
        }
        for name in self.task.constraints.preference_names() {
            costs.entry(name).or_insert(0.0);
        }
        self.task.preference_costs = costs;
        self.task.metric = Some(Metric {
            maximize: m.maximize,
            expr,
        });
    }

    fn metric_expr(&mut self, e: &ast::FExp, prefs: &[String]) -> Option<Expr> {
        match e {
            ast::FExp::IsViolated(n, _) => {
                if !prefs.contains(&key(&n.text)) {
                    self.report(
                        Diagnostic::error(
                            codes::E_UNKNOWN_PREFERENCE,
                            format!("no preference is called `{}`", n.text),
                        )
                        .with_primary(n.span, "unknown preference"),
                    );
                    return None;
                }
                Some(Expr::IsViolated(n.text.clone()))
            }
            ast::FExp::Neg(x, _) => Some(Expr::Neg(Box::new(self.metric_expr(x, prefs)?))),
            ast::FExp::Op(op, xs, _) => {
                let parts: Vec<Option<Expr>> =
                    xs.iter().map(|x| self.metric_expr(x, prefs)).collect();
                super::formula::balanced(*op, parts.into_iter().collect::<Option<Vec<_>>>()?)
            }
            other => self.expr(&Scope::default(), other, Place::default()),
        }
    }
}

fn ground_args(args: &[Term]) -> Vec<ObjectId> {
    args.iter()
        .filter_map(|t| match t {
            Term::Object(o) => Some(*o),
            Term::Var(_) => None,
        })
        .collect()
}

fn contains_preference(g: &ast::Gd) -> bool {
    match &g.kind {
        ast::GdKind::Preference(..) => true,
        ast::GdKind::And(gs) => gs.iter().any(contains_preference),
        _ => false,
    }
}

fn collect_precondition_preferences(a: &Action, out: &mut Vec<String>) {
    fn walk(c: &Condition, out: &mut Vec<String>) {
        match c {
            Condition::Preference(n, _) => out.push(key(n)),
            Condition::And(cs) | Condition::Or(cs) => cs.iter().for_each(|c| walk(c, out)),
            Condition::Not(c)
            | Condition::Forall(_, c)
            | Condition::Exists(_, c)
            | Condition::Timed(_, c) => walk(c, out),
            Condition::Imply(a, b) => {
                walk(a, out);
                walk(b, out);
            }
            _ => {}
        }
    }
    match &a.body {
        ActionBody::Instant { precondition, .. } => walk(precondition, out),
        ActionBody::Durative(d) => {
            walk(&d.at_start, out);
            walk(&d.over_all, out);
            walk(&d.at_end, out);
        }
    }
}

/// Adds `factor ×` the coefficient of each `(is-violated p)` in `e` to
/// `costs`, through sums, differences and products with constants.
fn linear_preferences(e: &Expr, factor: f64, costs: &mut BTreeMap<String, f64>) {
    match e {
        Expr::IsViolated(p) => *costs.entry(p.clone()).or_insert(0.0) += factor,
        Expr::Neg(x) => linear_preferences(x, -factor, costs),
        Expr::Op(BinOp::Add, a, b) => {
            linear_preferences(a, factor, costs);
            linear_preferences(b, factor, costs);
        }
        Expr::Op(BinOp::Sub, a, b) => {
            linear_preferences(a, factor, costs);
            linear_preferences(b, -factor, costs);
        }
        Expr::Op(BinOp::Mul, a, b) => match (a.as_ref(), b.as_ref()) {
            (Expr::Number(c), x) | (x, Expr::Number(c)) => linear_preferences(x, factor * c, costs),
            _ => {}
        },
        Expr::Op(BinOp::Div, a, b) => {
            if let Expr::Number(c) = b.as_ref()
                && *c != 0.0
            {
                linear_preferences(a, factor / c, costs);
            }
        }
        _ => {}
    }
}

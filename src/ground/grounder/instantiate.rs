//! Instantiation: each reached binding's ground actions, with conditions
//! in disjunctive normal form, `forall` effects expanded and durations
//! folded where static; what it looked up and missed is recorded so an
//! extension knows when to instantiate the binding again.

use super::{Binding, Gf, GroundStats, Grounder, Instance, Miss, Mode, codes};
use crate::diag::Diagnostic;
use crate::ground::expr::NumEffect;
use crate::ground::expr::UpdateOp;
use crate::ground::task::{
    ActionCall, Condition, ConditionalEffect, DurationBounds, Effect, GroundAction, Snap,
};
use crate::pddl::{
    self, Action, ActionBody, AssignOp, CompareOp, EffectKind, GroundFluent, ObjectId,
};

impl Grounder<'_> {
    /// Instantiates the reached bindings from `order[from..]`.
    pub(super) fn instantiate(
        &mut self,
        from: usize,
        _stats: &mut GroundStats,
    ) -> Result<(), Diagnostic> {
        for k in from..self.fix.order.len() {
            let (ai, args) = self.fix.order[k].clone();
            let instance = self.instantiate_one(ai, args)?;
            self.fix.instances.push(instance);
        }
        Ok(())
    }

    /// The ground actions of schema `ai` under `args`, with what their
    /// instantiation looked up and did not find.
    pub(super) fn instantiate_one(
        &mut self,
        ai: usize,
        args: Vec<ObjectId>,
    ) -> Result<Instance, Diagnostic> {
        self.recording = true;
        self.misses.clear();
        let actions = self.ground_binding(ai, &args);
        self.recording = false;
        let mut misses = std::mem::take(&mut self.misses);
        misses.sort_by_key(|m| format!("{m:?}"));
        misses.dedup();
        Ok(Instance {
            schema: ai,
            args,
            actions: actions?,
            misses,
        })
    }

    /// Puts the instances' actions into the output task, in order.
    pub(super) fn assemble(&mut self) -> Result<(), Diagnostic> {
        let total: usize = self.fix.instances.iter().map(|i| i.actions.len()).sum();
        if total > self.options.max_actions {
            return Err(Diagnostic::error(
                codes::E_TOO_LARGE,
                format!("grounding exceeds {} actions", self.options.max_actions),
            ));
        }
        self.out.actions = self
            .fix
            .instances
            .iter()
            .flat_map(|i| i.actions.iter().cloned())
            .collect();
        Ok(())
    }

    pub(super) fn ground_binding(
        &mut self,
        ai: usize,
        args: &[ObjectId],
    ) -> Result<Vec<GroundAction>, Diagnostic> {
        let task = self.task;
        let mut actions = Vec::new();
        {
            let a = &task.actions[ai];
            let mut b: Binding = vec![None; a.vars.len()];
            for (k, p) in a.params.iter().enumerate() {
                b[p.index()] = Some(args[k]);
            }
            let mut name = a.name.clone();
            for o in args {
                name.push(' ');
                name.push_str(&task.object(*o).name);
            }
            let call = Some(ActionCall {
                schema: ai as u32,
                args: args.to_vec(),
            });
            match &a.body {
                ActionBody::Instant {
                    precondition,
                    effects,
                } => {
                    let g = self.cond(precondition, &a.vars, &mut b, Mode::Exact, true);
                    let pres = self.dnf(g)?;
                    if pres.is_empty() {
                        return Ok(actions);
                    }
                    let (eff, cond_eff) = self.effects(effects, a, &mut b)?;
                    for pre in pres {
                        actions.push(GroundAction {
                            name: name.clone(),
                            call: call.clone(),
                            duration: None,
                            start: Snap {
                                pre,
                                eff: eff.clone(),
                                cond_eff: cond_eff.clone(),
                            },
                            over_all: Condition::default(),
                            end: Snap::default(),
                            cost: 0.0,
                            artificial: false,
                        });
                    }
                }
                ActionBody::Durative(d) => {
                    let gs = self.cond(&d.at_start, &a.vars, &mut b, Mode::Exact, true);
                    let go = self.cond(&d.over_all, &a.vars, &mut b, Mode::Exact, true);
                    let ge = self.cond(&d.at_end, &a.vars, &mut b, Mode::Exact, true);
                    let (s, o, e) = (self.dnf(gs)?, self.dnf(go)?, self.dnf(ge)?);
                    if s.is_empty() || o.is_empty() || e.is_empty() {
                        return Ok(actions);
                    }
                    let duration = self.duration(&d.duration, &b);
                    let (start_eff, start_cond) = self.effects(&d.start_effects, a, &mut b)?;
                    let (end_eff, end_cond) = self.effects(&d.end_effects, a, &mut b)?;
                    for sp in &s {
                        for op in &o {
                            for ep in &e {
                                actions.push(GroundAction {
                                    name: name.clone(),
                                    call: call.clone(),
                                    duration: Some(duration.clone()),
                                    start: Snap {
                                        pre: sp.clone(),
                                        eff: start_eff.clone(),
                                        cond_eff: start_cond.clone(),
                                    },
                                    over_all: op.clone(),
                                    end: Snap {
                                        pre: ep.clone(),
                                        eff: end_eff.clone(),
                                        cond_eff: end_cond.clone(),
                                    },
                                    cost: 0.0,
                                    artificial: false,
                                });
                            }
                        }
                    }
                }
            }
        }
        Ok(actions)
    }

    pub(super) fn duration(
        &mut self,
        constraints: &[pddl::DurationConstraint],
        b: &Binding,
    ) -> DurationBounds {
        let mut bounds = DurationBounds {
            min: None,
            max: None,
        };
        for c in constraints {
            let v = self.expr(&c.value, b);
            match c.op {
                CompareOp::Eq => {
                    bounds.min = Some(v.clone());
                    bounds.max = Some(v);
                }
                CompareOp::Ge | CompareOp::Gt => bounds.min = Some(v),
                CompareOp::Le | CompareOp::Lt => bounds.max = Some(v),
            }
        }
        bounds
    }

    pub(super) fn effects(
        &mut self,
        effects: &[pddl::Effect],
        a: &Action,
        b: &mut Binding,
    ) -> Result<(Effect, Vec<ConditionalEffect>), Diagnostic> {
        let mut eff = Effect::default();
        let mut conditional: Vec<ConditionalEffect> = Vec::new();
        for e in effects {
            let forall = e.forall.clone();
            let mut instances: Vec<(Gf, Effect)> = Vec::new();
            self.for_each_binding(&forall, &a.vars, b, &mut |g, b| {
                let when = g.cond(&e.condition, &a.vars, b, Mode::Exact, true);
                if when == Gf::False {
                    return;
                }
                let mut one = Effect::default();
                match &e.kind {
                    EffectKind::Add(at) => {
                        if let Some(ga) = Self::ground_atom(at, b) {
                            one.add.push(g.fact(ga));
                        }
                    }
                    EffectKind::Delete(at) => {
                        if let Some(ga) = Self::ground_atom(at, b) {
                            if g.fix.reached.contains(&ga) {
                                one.del.push(g.fact(ga));
                            } else if g.recording {
                                g.misses.push(Miss::Atom(ga));
                            }
                        }
                    }
                    EffectKind::Numeric { op, fluent, value } => {
                        let Some(args) = fluent
                            .args
                            .iter()
                            .map(|t| Self::resolve(t, b))
                            .collect::<Option<Vec<_>>>()
                        else {
                            return;
                        };
                        let id = g.fluent(GroundFluent {
                            function: fluent.function,
                            args,
                        });
                        let expr = g.expr(value, b);
                        one.num.push(NumEffect {
                            fluent: id,
                            op: update(*op),
                            expr,
                        });
                    }
                }
                if !one.is_empty() {
                    instances.push((when, one));
                }
            });
            for (when, one) in instances {
                if when == Gf::True {
                    eff.add.extend(one.add);
                    eff.del.extend(one.del);
                    eff.num.extend(one.num);
                    continue;
                }
                let alts = self.dnf(when)?;
                let numeric = !one.num.is_empty();
                for (k, w) in alts.into_iter().enumerate() {
                    if numeric && k > 0 {
                        // Two alternatives holding at once would apply a
                        // numeric update twice: keep the first only.
                        self.warn_once(
                            "a numeric conditional effect with a disjunctive condition uses only \
                             its first alternative",
                        );
                        break;
                    }
                    conditional.push(ConditionalEffect {
                        when: w,
                        effect: one.clone(),
                    });
                }
            }
        }
        eff.normalize();
        Ok((eff, conditional))
    }

    pub(super) fn warn_once(&mut self, message: &str) {
        if !self.fix.warnings.iter().any(|w| w.message == message) {
            self.fix
                .warnings
                .push(Diagnostic::warning(codes::W_IGNORED, message.to_string()));
        }
    }
}

pub(super) fn update(op: AssignOp) -> UpdateOp {
    match op {
        AssignOp::Assign => UpdateOp::Assign,
        AssignOp::Increase => UpdateOp::Increase,
        AssignOp::Decrease => UpdateOp::Decrease,
        AssignOp::ScaleUp => UpdateOp::ScaleUp,
        AssignOp::ScaleDown => UpdateOp::ScaleDown,
    }
}

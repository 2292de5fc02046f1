//! The stable text dump of a [`GroundTask`] (what `cindy ground` prints and
//! tests snapshot).

use super::expr::{Named, fmt_num};
use super::task::{Condition, Effect, GroundTask, Snap};
use std::fmt::{self, Write};

impl GroundTask {
    /// A numeric expression, condition or effect with its fluents' names.
    fn named<'a, T>(&'a self, value: &'a T) -> String
    where
        Named<'a, T>: fmt::Display,
    {
        Named {
            value,
            fluents: &self.fluents,
        }
        .to_string()
    }

    /// The names of `facts`, in order.
    fn fact_names(&self, facts: &[super::task::FactId]) -> Vec<String> {
        facts
            .iter()
            .map(|f| self.fact_name(*f).to_string())
            .collect()
    }

    fn condition_text(&self, c: &Condition) -> String {
        let mut parts: Vec<String> = Vec::new();
        parts.extend(c.pos.iter().map(|f| self.fact_name(*f).to_string()));
        parts.extend(
            c.neg
                .iter()
                .map(|f| format!("(not {})", self.fact_name(*f))),
        );
        parts.extend(c.num.iter().map(|n| self.named(n)));
        parts.join(" ")
    }

    fn effect_text(&self, e: &Effect) -> String {
        let mut parts: Vec<String> = Vec::new();
        parts.extend(
            e.del
                .iter()
                .map(|f| format!("(not {})", self.fact_name(*f))),
        );
        parts.extend(e.add.iter().map(|f| self.fact_name(*f).to_string()));
        parts.extend(e.num.iter().map(|n| self.named(n)));
        parts.join(" ")
    }

    /// The metric with fluent and soft-goal names.
    fn metric_text(&self, e: &super::task::MetricExpr) -> String {
        use super::task::MetricExpr as M;
        match e {
            M::Fluent(f) => self.fluent_name(*f).to_string(),
            M::Violated(i) => format!(
                "(is-violated {})",
                self.soft_goals.get(*i).map_or("?", |g| g.name.as_str())
            ),
            M::Add(a, b) => format!("(+ {} {})", self.metric_text(a), self.metric_text(b)),
            M::Sub(a, b) => format!("(- {} {})", self.metric_text(a), self.metric_text(b)),
            M::Mul(a, b) => format!("(* {} {})", self.metric_text(a), self.metric_text(b)),
            M::Div(a, b) => format!("(/ {} {})", self.metric_text(a), self.metric_text(b)),
            other => other.to_string(),
        }
    }

    fn write_condition(&self, out: &mut String, label: &str, c: &Condition) {
        if !c.is_empty() {
            let _ = writeln!(out, "    {label}: {}", self.condition_text(c));
        }
    }

    fn write_snap(&self, out: &mut String, when: &str, s: &Snap) {
        let label = |what: &str| format!("{when} {what}").trim_start().to_string();
        self.write_condition(out, &label("condition"), &s.pre);
        if !s.eff.is_empty() {
            let _ = writeln!(out, "    {}: {}", label("effect"), self.effect_text(&s.eff));
        }
        for ce in &s.cond_eff {
            let _ = writeln!(
                out,
                "    {}: when {} then {}",
                label("conditional effect"),
                self.condition_text(&ce.when),
                self.effect_text(&ce.effect)
            );
        }
    }

    /// The dump as a string (also available through `Display`).
    pub fn dump(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "ground task {} / {}", self.domain, self.problem);
        let _ = writeln!(
            out,
            "facts {}, fluents {}, actions {}, timed literals {}, soft goals {}",
            self.facts.len(),
            self.fluents.len(),
            self.actions.len(),
            self.timed_literals.len(),
            self.soft_goals.len()
        );
        out.push_str("init:\n");
        for f in &self.init {
            let _ = writeln!(out, "  {}", self.fact_name(*f));
        }
        for (i, v) in self.init_values.iter().enumerate() {
            let _ = writeln!(out, "  (= {} {})", self.fluents[i], fmt_num(*v));
        }
        for til in &self.timed_literals {
            let fact = self.fact_name(til.fact);
            if til.value {
                let _ = writeln!(out, "  (at {} {fact})", fmt_num(til.time));
            } else {
                let _ = writeln!(out, "  (at {} (not {fact}))", fmt_num(til.time));
            }
        }
        out.push_str("goal:\n");
        self.write_condition(&mut out, "hard", &self.goal);
        for d in &self.goal_deadlines {
            let _ = writeln!(
                out,
                "    deadline {}: {}",
                fmt_num(d.deadline),
                self.fact_name(d.fact)
            );
        }
        for g in &self.soft_goals {
            let deadline = g
                .deadline
                .map(|d| format!(" by {}", fmt_num(d)))
                .unwrap_or_default();
            self.write_condition(
                &mut out,
                &format!("soft {} [{}]{deadline}", g.name, fmt_num(g.reward)),
                &g.condition,
            );
        }
        for c in &self.constraints {
            let _ = writeln!(out, "constraint: {}", c.describe(self));
        }
        if let Some(m) = &self.metric {
            let sense = if m.minimize { "minimize" } else { "maximize" };
            let _ = writeln!(out, "metric: {sense} {}", self.metric_text(&m.expr));
        }
        out.push_str("actions:\n");
        for a in &self.actions {
            let tag = if a.artificial { " (artificial)" } else { "" };
            match &a.duration {
                Some(d) => {
                    let show = |e: &Option<super::expr::NumExpr>| {
                        e.as_ref().map_or("-".to_string(), |e| self.named(e))
                    };
                    let dur = if d.min == d.max {
                        show(&d.min)
                    } else {
                        format!("[{}, {}]", show(&d.min), show(&d.max))
                    };
                    let _ = writeln!(out, "  ({}) duration {dur}{tag}", a.name);
                    self.write_snap(&mut out, "at start", &a.start);
                    self.write_condition(&mut out, "over all", &a.over_all);
                    self.write_snap(&mut out, "at end", &a.end);
                }
                None => {
                    let _ = writeln!(out, "  ({}){tag}", a.name);
                    self.write_snap(&mut out, "", &a.start);
                }
            }
            if a.cost != 0.0 {
                let _ = writeln!(out, "    cost: {}", fmt_num(a.cost));
            }
        }
        out
    }
}

impl GroundTask {
    fn condition_json(&self, c: &Condition) -> serde_json::Value {
        let num: Vec<String> = c.num.iter().map(|n| self.named(n)).collect();
        serde_json::json!({ "pos": self.fact_names(&c.pos), "neg": self.fact_names(&c.neg), "num": num })
    }

    fn snap_json(&self, s: &Snap) -> serde_json::Value {
        let num: Vec<String> = s.eff.num.iter().map(|n| self.named(n)).collect();
        let conditional: Vec<serde_json::Value> = s
            .cond_eff
            .iter()
            .map(|ce| {
                serde_json::json!({
                    "when": self.condition_json(&ce.when),
                    "then": self.effect_text(&ce.effect),
                })
            })
            .collect();
        serde_json::json!({
            "condition": self.condition_json(&s.pre),
            "add": self.fact_names(&s.eff.add),
            "delete": self.fact_names(&s.eff.del),
            "numeric": num,
            "conditional": conditional,
        })
    }

    /// The ground task as JSON (for scripts; same content as the dump).
    pub fn to_json(&self) -> serde_json::Value {
        let show = |e: &Option<super::expr::NumExpr>| e.as_ref().map(|e| self.named(e));
        let actions: Vec<serde_json::Value> = self
            .actions
            .iter()
            .map(|a| {
                let mut v = serde_json::json!({
                    "name": a.name,
                    "artificial": a.artificial,
                    "cost": a.cost,
                });
                if let Some(obj) = v.as_object_mut() {
                    match &a.duration {
                        Some(d) => {
                            obj.insert(
                                "duration".into(),
                                serde_json::json!({ "min": show(&d.min), "max": show(&d.max) }),
                            );
                            obj.insert("at_start".into(), self.snap_json(&a.start));
                            obj.insert("over_all".into(), self.condition_json(&a.over_all));
                            obj.insert("at_end".into(), self.snap_json(&a.end));
                        }
                        None => {
                            obj.insert("effect".into(), self.snap_json(&a.start));
                        }
                    }
                }
                v
            })
            .collect();
        let init: Vec<&str> = self.init.iter().map(|f| self.fact_name(*f)).collect();
        let values: Vec<serde_json::Value> = self
            .init_values
            .iter()
            .enumerate()
            .map(|(i, v)| serde_json::json!({ "fluent": self.fluents[i], "value": fmt_num(*v) }))
            .collect();
        let soft: Vec<serde_json::Value> = self
            .soft_goals
            .iter()
            .map(|g| {
                serde_json::json!({
                    "name": g.name,
                    "reward": g.reward,
                    "deadline": g.deadline,
                    "condition": self.condition_json(&g.condition),
                })
            })
            .collect();
        let mut json = serde_json::json!({
            "domain": self.domain,
            "problem": self.problem,
            "facts": self.facts.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(),
            "fluents": self.fluents,
            "init": init,
            "init_values": values,
            "goal": self.condition_json(&self.goal),
            "soft_goals": soft,
            "metric": self.metric.as_ref().map(|m| format!(
                "{} {}", if m.minimize { "minimize" } else { "maximize" }, self.metric_text(&m.expr))),
            "actions": actions,
        });
        if !self.constraints.is_empty() {
            let constraints: Vec<String> =
                self.constraints.iter().map(|c| c.describe(self)).collect();
            json["constraints"] = serde_json::json!(constraints);
        }
        json
    }
}

impl fmt::Display for GroundTask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.dump())
    }
}

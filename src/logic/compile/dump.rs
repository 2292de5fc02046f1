//! The compiled program as text: rules as KB text (for diagnostics and
//! explanations) and the stable dump of strata, rules, plans and indexes
//! ([`Dump`], `cindy query --dump`-style output and the engine's
//! snapshots).

use super::{Arg, Compiled, Expr, MPat, Plan, Step, var_name};
use crate::logic::conf::Conf;
use crate::logic::program::{BodyLit, Pat};
use crate::logic::term::{Pred, TermStore};
use crate::syntax::kb::ast::{ArithOp, CompareOp};
use std::fmt;

pub(super) fn pat_text(store: &TermStore, rule: &crate::logic::program::Rule, p: &Pat) -> String {
    let mut s = String::new();
    write_pat(store, rule, p, &mut s);
    s
}

fn write_pat(store: &TermStore, rule: &crate::logic::program::Rule, p: &Pat, out: &mut String) {
    match p {
        Pat::Var(v) => out.push_str(var_name(rule, *v)),
        Pat::Wild => out.push('_'),
        Pat::Const(t) => out.push_str(&store.show(*t).to_string()),
        Pat::App(f, args) => {
            out.push_str(store.name(*f));
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_pat(store, rule, a, out);
            }
            out.push(')');
        }
        Pat::Arith(op, a, b) => {
            write_pat(store, rule, a, out);
            out.push_str(match op {
                ArithOp::Add => " + ",
                ArithOp::Sub => " - ",
                ArithOp::Mul => " * ",
                ArithOp::Div => " / ",
                ArithOp::Mod => " mod ",
            });
            write_pat(store, rule, b, out);
        }
        Pat::Neg(a) => {
            out.push('-');
            write_pat(store, rule, a, out);
        }
    }
}

fn cmp_text(op: CompareOp) -> &'static str {
    match op {
        CompareOp::Eq => "=",
        CompareOp::Ne => "!=",
        CompareOp::Lt => "<",
        CompareOp::Le => "<=",
        CompareOp::Gt => ">",
        CompareOp::Ge => ">=",
    }
}

pub(super) fn lit_text(
    store: &TermStore,
    rule: &crate::logic::program::Rule,
    lit: &BodyLit,
) -> String {
    match lit {
        BodyLit::Pos(p) => pat_text(store, rule, p),
        BodyLit::Neg(p) => format!("not {}", pat_text(store, rule, p)),
        BodyLit::Cmp(op, a, b) => format!(
            "{} {} {}",
            pat_text(store, rule, a),
            cmp_text(*op),
            pat_text(store, rule, b)
        ),
        BodyLit::Holds(v) => var_name(rule, *v).to_string(),
        BodyLit::Builtin(b, args) => format!(
            "{}({})",
            b.name(),
            args.iter()
                .map(|a| pat_text(store, rule, a))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The rule as KB text: `name [conf]: body => heads.`
pub fn rule_text(store: &TermStore, rule: &crate::logic::program::Rule) -> String {
    let body: Vec<String> = rule.body.iter().map(|l| lit_text(store, rule, l)).collect();
    let heads: Vec<String> = rule
        .heads
        .iter()
        .map(|h| pat_text(store, rule, h))
        .collect();
    let conf = if rule.conf == Conf::ONE {
        String::new()
    } else {
        format!(" {}", rule.conf)
    };
    format!(
        "{}{}: {} => {}.",
        rule.name,
        conf,
        body.join(", "),
        heads.join(", ")
    )
}

/// A stable text dump of the compiled program: strata, rules, plans and
/// indexes. Variables print as `V0, V1…` in plans.
pub struct Dump<'a> {
    /// The store.
    pub store: &'a TermStore,
    /// The program.
    pub compiled: &'a Compiled,
}

impl fmt::Display for Dump<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (store, c) = (self.store, self.compiled);
        let pred = |p: &Pred| format!("{}/{}", store.name(p.name), p.arity);
        for (s, rules) in c.strata.iter().enumerate() {
            let mut preds: Vec<String> = c
                .pred_stratum
                .iter()
                .filter(|(_, v)| **v == s)
                .map(|(p, _)| pred(p))
                .collect();
            preds.sort();
            writeln!(f, "stratum {s}: {}", preds.join(" "))?;
            for &r in rules {
                let rule = &c.rules[r];
                writeln!(f, "  rule {}", rule.text)?;
                writeln!(f, "    full: {}", PlanText(store, c, &rule.full))?;
                for t in &rule.triggers {
                    writeln!(
                        f,
                        "    on literal {} ({:?}): {}",
                        t.literal,
                        t.kind,
                        PlanText(store, c, &t.plan)
                    )?;
                }
                for (h, (_, plan)) in rule.rederive.iter().enumerate() {
                    writeln!(f, "    rederive head {h}: {}", PlanText(store, c, plan))?;
                }
            }
        }
        writeln!(f, "indexes:")?;
        for (i, spec) in c.indexes.iter().enumerate() {
            let paths: Vec<String> = spec
                .paths
                .iter()
                .map(|p| {
                    format!(
                        "[{}]",
                        p.iter()
                            .map(|i| i.to_string())
                            .collect::<Vec<_>>()
                            .join(".")
                    )
                })
                .collect();
            writeln!(f, "  #{i} {} on {}", pred(&spec.pred), paths.join(" "))?;
        }
        Ok(())
    }
}

struct PlanText<'a>(&'a TermStore, &'a Compiled, &'a Plan);

impl fmt::Display for PlanText<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (store, _c, plan) = (self.0, self.1, self.2);
        let steps: Vec<String> = plan
            .steps
            .iter()
            .map(|s| match s {
                Step::Trigger { pat, .. } => format!("Δ{}", mpat(store, pat)),
                Step::Scan { pat, index, .. } => match index {
                    Some((id, _)) => format!("{}@#{id}", mpat(store, pat)),
                    None => format!("{}@scan", mpat(store, pat)),
                },
                Step::Holds(v, _) => format!("holds(V{v})"),
                Step::Neg { pat, .. } => format!("not {}", mpat(store, pat)),
                Step::Filter(op, a, b) => {
                    format!("{} {} {}", expr(store, a), cmp_text(*op), expr(store, b))
                }
                Step::Unify(p, e) => format!("{} = {}", mpat(store, p), expr(store, e)),
                Step::Builtin(b, args) => format!(
                    "{}({})",
                    b.name(),
                    args.iter()
                        .map(|a| match a {
                            Arg::In(e) => expr(store, e),
                            Arg::Out(p) => mpat(store, p),
                        })
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
            .collect();
        f.write_str(&steps.join(", "))
    }
}

fn mpat(store: &TermStore, p: &MPat) -> String {
    match p {
        MPat::Bind(v) => format!("V{v}"),
        MPat::Check(v) => format!("=V{v}"),
        MPat::Wild => "_".into(),
        MPat::Const(t) => store.show(*t).to_string(),
        MPat::App(fun, args) => format!(
            "{}({})",
            store.name(*fun),
            args.iter()
                .map(|a| mpat(store, a))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn expr(store: &TermStore, e: &Expr) -> String {
    match e {
        Expr::Var(v) => format!("V{v}"),
        Expr::Const(t) if t.0 == u32::MAX => "_".into(),
        Expr::Const(t) => store.show(*t).to_string(),
        Expr::App(fun, args) => format!(
            "{}({})",
            store.name(*fun),
            args.iter()
                .map(|a| expr(store, a))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Expr::Arith(op, a, b) => format!(
            "({} {} {})",
            expr(store, a),
            match op {
                ArithOp::Add => "+",
                ArithOp::Sub => "-",
                ArithOp::Mul => "*",
                ArithOp::Div => "/",
                ArithOp::Mod => "mod",
            },
            expr(store, b)
        ),
        Expr::Neg(a) => format!("-{}", expr(store, a)),
    }
}

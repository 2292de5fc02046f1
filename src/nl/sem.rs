//! Semantic terms: the rule language's terms plus λ-abstraction, so lexical
//! entries can say how a word's meaning combines with its arguments.
//!
//! A lexicon entry's semantics is written in the rule language
//! (`lam(O, lam(S, needs(S, O)))`, `app(V, X)`); [`Sem::from_ast`] reads it
//! and [`Sem::normalise`] β-reduces combinations under a step limit, so a
//! looping entry such as `app(lam(X, app(X, X)), lam(X, app(X, X)))` is
//! reported instead of hanging. What leaves the parser is a term without
//! redexes whose free variables are renamed `X1`, `X2`… in order of
//! appearance, so dumps are stable.

use crate::syntax::kb::ast::{Term, TermKind};
use std::collections::BTreeSet;
use std::fmt;

/// A semantic term.
#[derive(Clone, Debug, PartialEq, PartialOrd)]
pub enum Sem {
    /// A constant: `cmdrZ`, `medkit`, `high`.
    Sym(String),
    /// A variable (bound by a λ or free).
    Var(String),
    /// An integer.
    Int(i64),
    /// A decimal number.
    Num(f64),
    /// A quoted string.
    Str(String),
    /// `f(t1, …, tn)`.
    App(String, Vec<Sem>),
    /// `lam(X, body)`.
    Lam(String, Box<Sem>),
    /// `app(f, x)`: applying a λ-term, reduced away by [`Sem::normalise`].
    Apply(Box<Sem>, Box<Sem>),
    /// `{a, b}`.
    Set(Vec<Sem>),
}

/// Why a term could not be normalised.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NormaliseLimit {
    /// The step limit that was reached.
    pub steps: usize,
}

impl Sem {
    /// A constant.
    pub fn sym(name: &str) -> Sem {
        Sem::Sym(name.to_string())
    }

    /// A compound term.
    pub fn app(functor: &str, args: Vec<Sem>) -> Sem {
        Sem::App(functor.to_string(), args)
    }

    /// Reads a rule-language term: `lam(X, B)` becomes a λ, `app(F, X)` an
    /// application. Returns `None` for arithmetic, which has no meaning here.
    pub fn from_ast(term: &Term) -> Option<Sem> {
        Some(match &term.kind {
            TermKind::Variable(v) => Sem::Var(v.clone()),
            TermKind::Wildcard => Sem::Var("_".into()),
            TermKind::Symbol(s) => Sem::Sym(s.clone()),
            TermKind::Integer(i) => Sem::Int(*i),
            TermKind::Decimal(d) => Sem::Num(*d),
            TermKind::String(s) => Sem::Str(s.clone()),
            TermKind::Set(items) => {
                Sem::Set(items.iter().map(Sem::from_ast).collect::<Option<_>>()?)
            }
            TermKind::Compound { functor, args } => {
                let args: Vec<Sem> = args.iter().map(Sem::from_ast).collect::<Option<_>>()?;
                match (functor.name.as_str(), args.as_slice()) {
                    ("lam", [Sem::Var(v), body]) => Sem::Lam(v.clone(), Box::new(body.clone())),
                    ("app", [f, x]) => Sem::Apply(Box::new(f.clone()), Box::new(x.clone())),
                    _ => Sem::App(functor.name.clone(), args),
                }
            }
            TermKind::Arith { .. } | TermKind::Neg(_) => return None,
        })
    }

    /// The symbol's name, when this is a constant.
    pub fn as_sym(&self) -> Option<&str> {
        match self {
            Sem::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// The functor and arguments of a compound term (a constant is a
    /// compound with no arguments).
    pub fn functor(&self) -> Option<(&str, &[Sem])> {
        match self {
            Sem::App(f, args) => Some((f, args)),
            Sem::Sym(s) => Some((s, &[])),
            _ => None,
        }
    }

    /// Replaces the placeholder `sem` (as a constant or as a functor) by a
    /// word's own meaning: families are written once with `sem` standing for
    /// the word.
    pub fn fill_placeholder(&self, word: &Sem) -> Sem {
        match self {
            Sem::Sym(s) if s == "sem" => word.clone(),
            Sem::App(f, args) => {
                let args = args.iter().map(|a| a.fill_placeholder(word)).collect();
                match (f.as_str(), word) {
                    ("sem", Sem::Sym(name)) => Sem::App(name.clone(), args),
                    ("sem", Sem::App(name, extra)) => {
                        let mut all = extra.clone();
                        all.extend(args);
                        Sem::App(name.clone(), all)
                    }
                    _ => Sem::App(f.clone(), args),
                }
            }
            Sem::Lam(v, b) => Sem::Lam(v.clone(), Box::new(b.fill_placeholder(word))),
            Sem::Apply(g, x) => Sem::Apply(
                Box::new(g.fill_placeholder(word)),
                Box::new(x.fill_placeholder(word)),
            ),
            Sem::Set(items) => Sem::Set(items.iter().map(|a| a.fill_placeholder(word)).collect()),
            other => other.clone(),
        }
    }

    /// Renames every variable apart with `suffix`, so two uses of one
    /// lexical entry never share variables.
    pub fn rename_apart(&self, suffix: u32) -> Sem {
        self.map_vars(&|v| format!("{v}_{suffix}"))
    }

    fn map_vars(&self, f: &dyn Fn(&str) -> String) -> Sem {
        match self {
            Sem::Var(v) if v == "_" => self.clone(),
            Sem::Var(v) => Sem::Var(f(v)),
            Sem::App(g, args) => Sem::App(g.clone(), args.iter().map(|a| a.map_vars(f)).collect()),
            Sem::Lam(v, b) => Sem::Lam(f(v), Box::new(b.map_vars(f))),
            Sem::Apply(g, x) => Sem::Apply(Box::new(g.map_vars(f)), Box::new(x.map_vars(f))),
            Sem::Set(items) => Sem::Set(items.iter().map(|a| a.map_vars(f)).collect()),
            other => other.clone(),
        }
    }

    /// Free variables, sorted.
    pub fn free_vars(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.collect_free(&mut Vec::new(), &mut out);
        out
    }

    fn collect_free(&self, bound: &mut Vec<String>, out: &mut BTreeSet<String>) {
        match self {
            Sem::Var(v) if !bound.contains(v) && v != "_" => {
                out.insert(v.clone());
            }
            Sem::App(_, args) | Sem::Set(args) => {
                for a in args {
                    a.collect_free(bound, out);
                }
            }
            Sem::Lam(v, b) => {
                bound.push(v.clone());
                b.collect_free(bound, out);
                bound.pop();
            }
            Sem::Apply(g, x) => {
                g.collect_free(bound, out);
                x.collect_free(bound, out);
            }
            _ => {}
        }
    }

    /// Capture-avoiding substitution of `value` (whose free variables are
    /// `value_free`) for free `var`, consuming the term.
    fn substitute(
        self,
        var: &str,
        value: &Sem,
        value_free: &BTreeSet<String>,
        fresh: &mut u32,
    ) -> Sem {
        match self {
            Sem::Var(v) if v == var => value.clone(),
            Sem::App(g, args) => Sem::App(
                g,
                args.into_iter()
                    .map(|a| a.substitute(var, value, value_free, fresh))
                    .collect(),
            ),
            Sem::Set(items) => Sem::Set(
                items
                    .into_iter()
                    .map(|a| a.substitute(var, value, value_free, fresh))
                    .collect(),
            ),
            Sem::Apply(g, x) => Sem::Apply(
                Box::new(g.substitute(var, value, value_free, fresh)),
                Box::new(x.substitute(var, value, value_free, fresh)),
            ),
            Sem::Lam(v, b) if v == var => Sem::Lam(v, b),
            Sem::Lam(v, b) => {
                if value_free.contains(&v) {
                    *fresh += 1;
                    let renamed = format!("{v}'{fresh}");
                    let renamed_var = Sem::Var(renamed.clone());
                    let renamed_free = BTreeSet::from([renamed.clone()]);
                    let body = b.substitute(&v, &renamed_var, &renamed_free, fresh);
                    Sem::Lam(
                        renamed,
                        Box::new(body.substitute(var, value, value_free, fresh)),
                    )
                } else {
                    Sem::Lam(v, Box::new(b.substitute(var, value, value_free, fresh)))
                }
            }
            other => other,
        }
    }

    /// Whether `var` occurs free.
    fn mentions(&self, var: &str) -> bool {
        match self {
            Sem::Var(v) => v == var,
            Sem::App(_, args) | Sem::Set(args) => args.iter().any(|a| a.mentions(var)),
            Sem::Lam(v, b) => v != var && b.mentions(var),
            Sem::Apply(g, x) => g.mentions(var) || x.mentions(var),
            _ => false,
        }
    }

    /// β-reduces to normal form in at most `limit` steps.
    pub fn normalise(&self, limit: usize) -> Result<Sem, NormaliseLimit> {
        self.clone().into_normal(limit)
    }

    /// β-reduces, consuming the term so unchanged subterms are moved, not
    /// copied.
    pub fn into_normal(self, limit: usize) -> Result<Sem, NormaliseLimit> {
        let mut steps = 0;
        let mut fresh = 0;
        self.reduce(&mut steps, limit, &mut fresh)
    }

    /// Whether the term has an application left to reduce.
    fn has_redex(&self) -> bool {
        match self {
            Sem::Apply(..) => true,
            Sem::App(_, args) | Sem::Set(args) => args.iter().any(Sem::has_redex),
            Sem::Lam(_, b) => b.has_redex(),
            _ => false,
        }
    }

    fn reduce(
        self,
        steps: &mut usize,
        limit: usize,
        fresh: &mut u32,
    ) -> Result<Sem, NormaliseLimit> {
        if !self.has_redex() {
            return Ok(self);
        }
        *steps += 1;
        if *steps > limit {
            return Err(NormaliseLimit { steps: limit });
        }
        Ok(match self {
            Sem::Apply(g, x) => {
                let g = g.reduce(steps, limit, fresh)?;
                let x = x.reduce(steps, limit, fresh)?;
                match g {
                    Sem::Lam(v, body) if !body.mentions(&v) => *body,
                    Sem::Lam(v, body) => {
                        let free = x.free_vars();
                        body.substitute(&v, &x, &free, fresh)
                            .reduce(steps, limit, fresh)?
                    }
                    other => Sem::Apply(Box::new(other), Box::new(x)),
                }
            }
            Sem::App(g, args) => Sem::App(
                g,
                args.into_iter()
                    .map(|a| a.reduce(steps, limit, fresh))
                    .collect::<Result<_, _>>()?,
            ),
            Sem::Set(items) => Sem::Set(
                items
                    .into_iter()
                    .map(|a| a.reduce(steps, limit, fresh))
                    .collect::<Result<_, _>>()?,
            ),
            Sem::Lam(v, b) => Sem::Lam(v, Box::new(b.reduce(steps, limit, fresh)?)),
            other => other,
        })
    }

    /// Renames variables `X1`, `X2`… in order of first appearance, so equal
    /// meanings print equally.
    pub fn canonical(&self) -> Sem {
        let mut names: Vec<String> = Vec::new();
        self.collect_order(&mut names);
        self.map_vars(&|v| {
            let i = names.iter().position(|n| n == v).map_or(0, |i| i + 1);
            format!("X{i}")
        })
    }

    fn collect_order(&self, names: &mut Vec<String>) {
        match self {
            Sem::Var(v) | Sem::Lam(v, _) if v != "_" && !names.contains(v) => {
                names.push(v.clone());
                if let Sem::Lam(_, b) = self {
                    b.collect_order(names);
                }
            }
            Sem::Lam(_, b) => b.collect_order(names),
            Sem::App(_, args) | Sem::Set(args) => args.iter().for_each(|a| a.collect_order(names)),
            Sem::Apply(g, x) => {
                g.collect_order(names);
                x.collect_order(names);
            }
            _ => {}
        }
    }

    /// Whether the term contains a λ or an unreduced application.
    pub fn has_lambda(&self) -> bool {
        match self {
            Sem::Lam(..) | Sem::Apply(..) => true,
            Sem::App(_, args) | Sem::Set(args) => args.iter().any(Sem::has_lambda),
            _ => false,
        }
    }

    /// Replaces every subterm equal to `from` by `to`.
    pub fn replace(&self, from: &Sem, to: &Sem) -> Sem {
        if self == from {
            return to.clone();
        }
        match self {
            Sem::App(g, args) => Sem::App(
                g.clone(),
                args.iter().map(|a| a.replace(from, to)).collect(),
            ),
            Sem::Set(items) => Sem::Set(items.iter().map(|a| a.replace(from, to)).collect()),
            Sem::Lam(v, b) => Sem::Lam(v.clone(), Box::new(b.replace(from, to))),
            Sem::Apply(g, x) => {
                Sem::Apply(Box::new(g.replace(from, to)), Box::new(x.replace(from, to)))
            }
            other => other.clone(),
        }
    }

    /// Depth of nesting (for limits).
    pub fn depth(&self) -> usize {
        match self {
            Sem::App(_, args) | Sem::Set(args) => {
                1 + args.iter().map(Sem::depth).max().unwrap_or(0)
            }
            Sem::Lam(_, b) => 1 + b.depth(),
            Sem::Apply(g, x) => 1 + g.depth().max(x.depth()),
            _ => 1,
        }
    }
}

impl fmt::Display for Sem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Sem::Sym(s) => write!(f, "{s}"),
            Sem::Var(v) => write!(f, "{v}"),
            Sem::Int(i) => write!(f, "{i}"),
            Sem::Num(n) => write!(f, "{n}"),
            Sem::Str(s) => write!(f, "{s:?}"),
            Sem::App(g, args) => {
                write!(f, "{g}(")?;
                write_list(f, args)?;
                write!(f, ")")
            }
            Sem::Lam(v, b) => write!(f, "lam({v}, {b})"),
            Sem::Apply(g, x) => write!(f, "app({g}, {x})"),
            Sem::Set(items) => {
                write!(f, "{{")?;
                write_list(f, items)?;
                write!(f, "}}")
            }
        }
    }
}

fn write_list(f: &mut fmt::Formatter<'_>, items: &[Sem]) -> fmt::Result {
    for (i, a) in items.iter().enumerate() {
        if i > 0 {
            write!(f, ", ")?;
        }
        write!(f, "{a}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(v: &str) -> Sem {
        Sem::Var(v.into())
    }
    fn lam(v: &str, b: Sem) -> Sem {
        Sem::Lam(v.into(), Box::new(b))
    }
    fn apply(g: Sem, x: Sem) -> Sem {
        Sem::Apply(Box::new(g), Box::new(x))
    }

    #[test]
    fn beta_reduces_a_transitive_verb() {
        let needs = lam("O", lam("S", Sem::app("needs", vec![var("S"), var("O")])));
        let vp = apply(needs, Sem::sym("medkit"));
        let s = apply(vp, Sem::sym("cmdrZ"));
        assert_eq!(
            s.normalise(100).map(|t| t.to_string()),
            Ok("needs(cmdrZ, medkit)".into())
        );
    }

    #[test]
    fn substitution_avoids_capture() {
        // (λX. λY. f(X, Y)) Y  must not capture the free Y.
        let t = apply(
            lam("X", lam("Y", Sem::app("f", vec![var("X"), var("Y")]))),
            var("Y"),
        );
        let n = t.normalise(100).map(|t| t.to_string());
        assert_eq!(n, Ok("lam(Y'1, f(Y, Y'1))".into()));
    }

    #[test]
    fn looping_terms_hit_the_limit() {
        let w = lam("X", apply(var("X"), var("X")));
        assert_eq!(
            apply(w.clone(), w).normalise(50),
            Err(NormaliseLimit { steps: 50 })
        );
    }

    #[test]
    fn placeholder_takes_the_word() {
        let family = lam("O", lam("S", Sem::app("sem", vec![var("S"), var("O")])));
        assert_eq!(
            family.fill_placeholder(&Sem::sym("needs")).to_string(),
            "lam(O, lam(S, needs(S, O)))"
        );
    }
}

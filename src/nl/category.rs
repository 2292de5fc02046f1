//! CCG categories: atoms with features (`s[dcl]`, `np`, `n`) and the two
//! slashes, parsed from the strings lexicon entries use.
//!
//! `X/Y` looks for a `Y` on its right, `X\Y` on its left; slashes associate
//! to the left, so `s\np/np` is `(s\np)/np`. A feature in upper case
//! (`s[F]`) is a variable: `(s[F]\np)/(s[F]\np)` keeps the mood of the verb
//! phrase it modifies. An atom without a feature matches any feature.

use std::collections::BTreeMap;
use std::fmt;

/// A feature on an atomic category.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Feature {
    /// No feature: matches any.
    Any,
    /// A fixed feature such as `dcl`.
    Value(String),
    /// A variable such as `F`, bound by unification.
    Var(String),
}

/// A CCG category.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Category {
    /// `s[dcl]`, `np`, `n`, `pp`…
    Atom(String, Feature),
    /// `result/argument`.
    Forward(Box<Category>, Box<Category>),
    /// `result\argument`.
    Backward(Box<Category>, Box<Category>),
}

/// Feature variable bindings made while matching.
pub type Bindings = BTreeMap<String, String>;

/// Why a category string could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CategoryError {
    /// Byte offset in the string.
    pub offset: usize,
    /// What was expected.
    pub expected: &'static str,
}

impl Category {
    /// Reads a category such as `(s[dcl]\np)/np`.
    pub fn parse(text: &str) -> Result<Category, CategoryError> {
        let mut p = CatParser {
            text: text.as_bytes(),
            pos: 0,
        };
        let cat = p.category()?;
        p.skip_ws();
        if p.pos < p.text.len() {
            return Err(p.error("`/`, `\\` or the end of the category"));
        }
        Ok(cat)
    }

    /// The base name of an atom (`s` for `s[dcl]`), `None` for functions.
    pub fn atom_base(&self) -> Option<&str> {
        match self {
            Category::Atom(b, _) => Some(b),
            _ => None,
        }
    }

    /// Unifies `self` (a pattern, e.g. the argument a functor wants) with
    /// `other` (what is there), extending `bindings`.
    pub fn unify(&self, other: &Category, bindings: &mut Bindings) -> bool {
        match (self, other) {
            (Category::Atom(a, fa), Category::Atom(b, fb)) => {
                a == b && unify_feature(fa, fb, bindings)
            }
            (Category::Forward(r1, a1), Category::Forward(r2, a2))
            | (Category::Backward(r1, a1), Category::Backward(r2, a2)) => {
                r1.unify(r2, bindings) && a1.unify(a2, bindings)
            }
            _ => false,
        }
    }

    /// Replaces bound feature variables by their values.
    pub fn substitute(&self, bindings: &Bindings) -> Category {
        match self {
            Category::Atom(b, Feature::Var(v)) => match bindings.get(v) {
                Some(value) => Category::Atom(b.clone(), Feature::Value(value.clone())),
                None => self.clone(),
            },
            Category::Atom(..) => self.clone(),
            Category::Forward(r, a) => Category::Forward(
                Box::new(r.substitute(bindings)),
                Box::new(a.substitute(bindings)),
            ),
            Category::Backward(r, a) => Category::Backward(
                Box::new(r.substitute(bindings)),
                Box::new(a.substitute(bindings)),
            ),
        }
    }

    /// Forgets unbound feature variables (they then match anything).
    pub fn ground(&self) -> Category {
        match self {
            Category::Atom(b, Feature::Var(_)) => Category::Atom(b.clone(), Feature::Any),
            Category::Atom(..) => self.clone(),
            Category::Forward(r, a) => {
                Category::Forward(Box::new(r.ground()), Box::new(a.ground()))
            }
            Category::Backward(r, a) => {
                Category::Backward(Box::new(r.ground()), Box::new(a.ground()))
            }
        }
    }

    /// Size (number of atoms), used to bound what the chart builds.
    pub fn size(&self) -> usize {
        match self {
            Category::Atom(..) => 1,
            Category::Forward(r, a) | Category::Backward(r, a) => r.size() + a.size(),
        }
    }
}

fn unify_feature(pattern: &Feature, actual: &Feature, bindings: &mut Bindings) -> bool {
    match (pattern, actual) {
        (Feature::Any, _) | (_, Feature::Any) => true,
        (Feature::Value(a), Feature::Value(b)) => a == b,
        (Feature::Var(v), Feature::Value(b)) | (Feature::Value(b), Feature::Var(v)) => {
            match bindings.get(v) {
                Some(bound) => bound == b,
                None => {
                    bindings.insert(v.clone(), b.clone());
                    true
                }
            }
        }
        (Feature::Var(_), Feature::Var(_)) => true,
    }
}

impl fmt::Display for Category {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Category::Atom(b, Feature::Any) => write!(f, "{b}"),
            Category::Atom(b, Feature::Value(v) | Feature::Var(v)) => write!(f, "{b}[{v}]"),
            Category::Forward(r, a) => {
                write_operand(f, r, false)?;
                write!(f, "/")?;
                write_operand(f, a, true)
            }
            Category::Backward(r, a) => {
                write_operand(f, r, false)?;
                write!(f, "\\")?;
                write_operand(f, a, true)
            }
        }
    }
}

/// Left operands need no brackets (slashes associate left); complex right
/// operands do.
fn write_operand(f: &mut fmt::Formatter<'_>, c: &Category, right: bool) -> fmt::Result {
    match c {
        Category::Atom(..) => write!(f, "{c}"),
        _ if right => write!(f, "({c})"),
        _ => write!(f, "{c}"),
    }
}

struct CatParser<'a> {
    text: &'a [u8],
    pos: usize,
}

impl CatParser<'_> {
    fn error(&self, expected: &'static str) -> CategoryError {
        CategoryError {
            offset: self.pos,
            expected,
        }
    }

    fn skip_ws(&mut self) {
        while self.text.get(self.pos).is_some_and(u8::is_ascii_whitespace) {
            self.pos += 1;
        }
    }

    fn category(&mut self) -> Result<Category, CategoryError> {
        let mut left = self.operand()?;
        loop {
            self.skip_ws();
            match self.text.get(self.pos) {
                Some(b'/') => {
                    self.pos += 1;
                    let right = self.operand()?;
                    left = Category::Forward(Box::new(left), Box::new(right));
                }
                Some(b'\\') => {
                    self.pos += 1;
                    let right = self.operand()?;
                    left = Category::Backward(Box::new(left), Box::new(right));
                }
                _ => return Ok(left),
            }
        }
    }

    fn operand(&mut self) -> Result<Category, CategoryError> {
        self.skip_ws();
        if self.text.get(self.pos) == Some(&b'(') {
            self.pos += 1;
            let inner = self.category()?;
            self.skip_ws();
            if self.text.get(self.pos) != Some(&b')') {
                return Err(self.error("`)`"));
            }
            self.pos += 1;
            return Ok(inner);
        }
        let base = self.name()?;
        let feature = if self.text.get(self.pos) == Some(&b'[') {
            self.pos += 1;
            let f = self.name()?;
            if self.text.get(self.pos) != Some(&b']') {
                return Err(self.error("`]`"));
            }
            self.pos += 1;
            if f.starts_with(|c: char| c.is_ascii_uppercase()) {
                Feature::Var(f)
            } else {
                Feature::Value(f)
            }
        } else {
            Feature::Any
        };
        Ok(Category::Atom(base, feature))
    }

    fn name(&mut self) -> Result<String, CategoryError> {
        let start = self.pos;
        while self
            .text
            .get(self.pos)
            .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
        {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(self.error("a category name such as `np`, or `(`"));
        }
        Ok(String::from_utf8_lossy(&self.text[start..self.pos]).into_owned())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints() {
        // Slashes associate to the left, so left operands print bare.
        let cases = [
            ("(s[dcl]\\np)/np", "s[dcl]\\np/np"),
            ("s[F]\\s[F]", "s[F]\\s[F]"),
            ("n\\n", "n\\n"),
            ("((s\\np)/pp)/np", "s\\np/pp/np"),
            ("s/(s\\np)", "s/(s\\np)"),
        ];
        for (text, printed) in cases {
            let cat = Category::parse(text).map(|c| c.to_string());
            assert_eq!(cat.as_deref(), Ok(printed));
            // What is printed reads back as the same category.
            assert_eq!(Category::parse(printed), Category::parse(text));
        }
    }

    #[test]
    fn reports_errors() {
        assert_eq!(
            Category::parse("(s\\np"),
            Err(CategoryError {
                offset: 5,
                expected: "`)`"
            })
        );
        assert!(Category::parse("s/").is_err());
        assert!(Category::parse("s np").is_err());
    }

    #[test]
    fn feature_variables_bind() {
        let pattern =
            Category::parse("s[F]\\np").unwrap_or(Category::Atom("x".into(), Feature::Any));
        let actual =
            Category::parse("s[dcl]\\np").unwrap_or(Category::Atom("y".into(), Feature::Any));
        let mut b = Bindings::new();
        assert!(pattern.unify(&actual, &mut b));
        assert_eq!(b.get("F").map(String::as_str), Some("dcl"));
    }
}

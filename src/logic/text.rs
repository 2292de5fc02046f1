//! A small reader for one term in the KB's syntax, used for query patterns
//! on the command line (`cindy why 'itk(self, G)'`) and by tests.
//!
//! It accepts constants, variables (capitalised or `_name`), `_`, integers,
//! decimals, double-quoted strings and compound terms; it produces the KB
//! AST so the same lowering handles patterns from files and from the
//! command line.

use crate::source::{SourceId, Span};
use crate::syntax::kb::ast::{ArithOp, Ident, Term, TermKind};

fn arith(op: ArithOp, lhs: Term, rhs: Term) -> Term {
    let span = lhs.span.to(rhs.span);
    Term {
        kind: TermKind::Arith {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        },
        span,
    }
}

/// Why a pattern could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextError {
    /// Byte offset of the problem.
    pub offset: usize,
    /// What was expected.
    pub message: String,
}

impl std::fmt::Display for TextError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at offset {}: {}", self.offset, self.message)
    }
}

/// Maximum nesting the reader accepts before reporting an error (instead of
/// overflowing the stack).
pub const MAX_PATTERN_DEPTH: usize = 256;

/// Reads one term from text.
pub struct PatParser<'a> {
    text: &'a str,
    pos: usize,
    source: SourceId,
}

impl<'a> PatParser<'a> {
    /// A reader over `text` (spans use `SourceId(0)`).
    pub fn new(text: &'a str) -> PatParser<'a> {
        PatParser::with_source(text, SourceId(0))
    }

    /// A reader whose spans point into `source`.
    pub fn with_source(text: &'a str, source: SourceId) -> PatParser<'a> {
        PatParser {
            text,
            pos: 0,
            source,
        }
    }

    /// Reads the whole text as one term (arithmetic allowed: `X + 1`).
    pub fn term(&mut self) -> Result<Term, TextError> {
        let t = self.sum(0)?;
        self.skip_ws();
        if self.pos < self.text.len() {
            return Err(self.error("expected the end of the pattern"));
        }
        Ok(t)
    }

    fn error(&self, message: &str) -> TextError {
        let found = self.text[self.pos..].chars().next();
        let message = match found {
            Some(c) => format!("{message}, found `{c}`"),
            None => format!("{message}, found the end of the text"),
        };
        TextError {
            offset: self.pos,
            message,
        }
    }

    fn skip_ws(&mut self) {
        while let Some(c) = self.text[self.pos..].chars().next() {
            if c.is_whitespace() {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn span(&self, start: usize) -> Span {
        Span::new(self.source, start, self.pos)
    }

    fn term_at(&mut self, depth: usize) -> Result<Term, TextError> {
        if depth > MAX_PATTERN_DEPTH {
            return Err(self.error(&format!(
                "the pattern nests deeper than {MAX_PATTERN_DEPTH} levels"
            )));
        }
        self.skip_ws();
        let start = self.pos;
        let Some(c) = self.peek() else {
            return Err(self.error("expected a term"));
        };
        if c == '"' {
            return self.string(start);
        }
        if c.is_ascii_digit() || c == '-' {
            return self.number(start);
        }
        if !(c.is_alphabetic() || c == '_') {
            return Err(self.error("expected a term (a name, variable, number or string)"));
        }
        while let Some(c) = self.peek() {
            if c.is_alphanumeric() || c == '_' {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
        let name = &self.text[start..self.pos];
        let first = name.chars().next().unwrap_or('a');
        if name == "_" {
            return Ok(Term {
                kind: TermKind::Wildcard,
                span: self.span(start),
            });
        }
        if first.is_uppercase() || first == '_' {
            return Ok(Term {
                kind: TermKind::Variable(name.to_string()),
                span: self.span(start),
            });
        }
        let ident = Ident {
            name: name.to_string(),
            span: self.span(start),
        };
        self.skip_ws();
        if self.peek() != Some('(') {
            return Ok(Term {
                kind: TermKind::Symbol(ident.name),
                span: self.span(start),
            });
        }
        self.pos += 1;
        let mut args = Vec::new();
        loop {
            args.push(self.sum(depth + 1)?);
            self.skip_ws();
            match self.peek() {
                Some(',') => self.pos += 1,
                Some(')') => {
                    self.pos += 1;
                    break;
                }
                _ => return Err(self.error("expected `,` or `)`")),
            }
        }
        Ok(Term {
            kind: TermKind::Compound {
                functor: ident,
                args,
            },
            span: self.span(start),
        })
    }

    fn sum(&mut self, depth: usize) -> Result<Term, TextError> {
        let mut lhs = self.product(depth)?;
        loop {
            self.skip_ws();
            let op = match self.peek() {
                Some('+') => ArithOp::Add,
                Some('-') => ArithOp::Sub,
                _ => return Ok(lhs),
            };
            self.pos += 1;
            let rhs = self.product(depth)?;
            lhs = arith(op, lhs, rhs);
        }
    }

    fn product(&mut self, depth: usize) -> Result<Term, TextError> {
        let mut lhs = self.term_at(depth)?;
        loop {
            self.skip_ws();
            let rest = &self.text[self.pos..];
            let (op, len) = if rest.starts_with('*') {
                (ArithOp::Mul, 1)
            } else if rest.starts_with('/') {
                (ArithOp::Div, 1)
            } else if rest.starts_with("mod ") {
                (ArithOp::Mod, 3)
            } else {
                return Ok(lhs);
            };
            self.pos += len;
            let rhs = self.term_at(depth)?;
            lhs = arith(op, lhs, rhs);
        }
    }

    fn string(&mut self, start: usize) -> Result<Term, TextError> {
        self.pos += 1;
        let mut value = String::new();
        loop {
            match self.peek() {
                None => return Err(self.error("unterminated string: expected `\"`")),
                Some('"') => {
                    self.pos += 1;
                    break;
                }
                Some('\\') => {
                    self.pos += 1;
                    let Some(c) = self.peek() else {
                        return Err(self.error("expected an escaped character"));
                    };
                    value.push(match c {
                        'n' => '\n',
                        't' => '\t',
                        other => other,
                    });
                    self.pos += c.len_utf8();
                }
                Some(c) => {
                    value.push(c);
                    self.pos += c.len_utf8();
                }
            }
        }
        Ok(Term {
            kind: TermKind::String(value),
            span: self.span(start),
        })
    }

    fn number(&mut self, start: usize) -> Result<Term, TextError> {
        if self.peek() == Some('-') {
            self.pos += 1;
        }
        let digits_start = self.pos;
        let mut seen_point = false;
        while let Some(c) = self.peek() {
            if c.is_ascii_digit() {
                self.pos += 1;
            } else if c == '.' && !seen_point {
                let next = self.text[self.pos + 1..].chars().next();
                if !next.is_some_and(|n| n.is_ascii_digit()) {
                    break;
                }
                seen_point = true;
                self.pos += 1;
            } else {
                break;
            }
        }
        if self.pos == digits_start {
            return Err(self.error("expected digits"));
        }
        let text = &self.text[start..self.pos];
        let kind = if seen_point {
            text.parse::<f64>().map(TermKind::Decimal).ok()
        } else {
            text.parse::<i64>().map(TermKind::Integer).ok()
        };
        match kind {
            Some(kind) => Ok(Term {
                kind,
                span: self.span(start),
            }),
            None => {
                self.pos = start;
                Err(self.error("number out of range"))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nested_terms_and_reports_where_it_stopped() {
        let t = PatParser::new("want(A, bel(self, goal(Z, _, -2, 0.5, \"x\")))").term();
        assert!(t.is_ok());
        let e = PatParser::new("want(A, ").term();
        assert_eq!(
            e,
            Err(TextError {
                offset: 8,
                message: "expected a term, found the end of the text".into()
            })
        );
        let e = PatParser::new("p(a) q").term();
        assert!(e.is_err_and(|e| e.offset == 5));
        let deep = "f(".repeat(300) + &")".repeat(300);
        assert!(PatParser::new(&deep).term().is_err());
    }
}

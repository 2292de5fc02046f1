//! The words of one declaration line, and the lines of a map text.

use super::{CellChar, Name, Number, OUTSIDE, WALL, codes};
use crate::diag::Diagnostic;
use crate::source::Span;

#[derive(Clone, Debug)]
pub(super) struct Word<'a> {
    pub(super) text: &'a str,
    pub(super) span: Span,
}

/// The words of one declaration line, consumed front to back.
pub(super) struct Words<'a> {
    pub(super) words: Vec<Word<'a>>,
    pub(super) next: usize,
    /// Points one past the line's end (for "expected … here").
    pub(super) end: Span,
    pub(super) line: Span,
    pub(super) keyword: &'a str,
}

pub(super) type LineResult<T> = Result<T, Box<Diagnostic>>;

impl<'a> Words<'a> {
    pub(super) fn peek(&self) -> Option<&Word<'a>> {
        self.words.get(self.next)
    }

    pub(super) fn missing(&self, what: &str, form: &str) -> Box<Diagnostic> {
        let span = self.peek().map_or(self.end, |w| w.span);
        let found = self.peek().map_or("the end of the line".to_string(), |w| {
            format!("`{}`", w.text)
        });
        Box::new(
            Diagnostic::error(
                codes::BAD_DECLARATION,
                format!("expected {what} in the `{}` declaration", self.keyword),
            )
            .with_primary(span, format!("found {found}"))
            .with_help(format!("write it as `{form}`")),
        )
    }

    pub(super) fn name(&mut self, what: &str, form: &str) -> LineResult<Name> {
        match self.peek() {
            Some(w) if is_identifier(w.text) => {
                let name = Name {
                    text: w.text.to_string(),
                    span: w.span,
                };
                self.next += 1;
                Ok(name)
            }
            _ => Err(self.missing(what, form)),
        }
    }

    /// Any one word (a file path).
    pub(super) fn path(&mut self, what: &str, form: &str) -> LineResult<Name> {
        match self.peek() {
            Some(w) => {
                let name = Name {
                    text: w.text.to_string(),
                    span: w.span,
                };
                self.next += 1;
                Ok(name)
            }
            None => Err(self.missing(what, form)),
        }
    }

    pub(super) fn keyword(&mut self, keyword: &str, form: &str) -> LineResult<()> {
        match self.peek() {
            Some(w) if w.text == keyword => {
                self.next += 1;
                Ok(())
            }
            _ => Err(self.missing(&format!("`{keyword}`"), form)),
        }
    }

    pub(super) fn optional_keyword(&mut self, keyword: &str) -> bool {
        if self.peek().is_some_and(|w| w.text == keyword) {
            self.next += 1;
            true
        } else {
            false
        }
    }

    pub(super) fn number(&mut self, what: &str, form: &str) -> LineResult<Number> {
        let Some(w) = self.peek() else {
            return Err(self.missing(what, form));
        };
        match w.text.parse::<f64>() {
            Ok(value) if value.is_finite() && value >= 0.0 => {
                let n = Number {
                    value,
                    span: w.span,
                };
                self.next += 1;
                Ok(n)
            }
            _ => Err(Box::new(
                Diagnostic::error(
                    codes::BAD_NUMBER,
                    format!("expected {what}, a number not below 0"),
                )
                .with_primary(w.span, format!("`{}` is not such a number", w.text))
                .with_help(format!("write it as `{form}`")),
            )),
        }
    }

    pub(super) fn cell_char(&mut self, form: &str) -> LineResult<CellChar> {
        let Some(w) = self.peek() else {
            return Err(self.missing("a quoted cell character such as `'a'`", form));
        };
        let inner = w.text.strip_prefix('\'').and_then(|t| t.strip_suffix('\''));
        let mut chars = inner.map(|t| t.chars());
        let ch = match chars.as_mut().map(|c| (c.next(), c.next())) {
            Some((Some(c), None)) => c,
            _ => {
                return Err(Box::new(
                    Diagnostic::error(
                        codes::BAD_CELL_CHAR,
                        "expected one character in single quotes",
                    )
                    .with_primary(w.span, "not a cell character")
                    .with_help(format!("write it as `{form}`, e.g. `'a'`")),
                ));
            }
        };
        if ch == WALL || ch == OUTSIDE || ch == '\'' {
            return Err(Box::new(
                Diagnostic::error(
                    codes::BAD_CELL_CHAR,
                    format!("the cell character {ch:?} is reserved"),
                )
                .with_primary(w.span, "reserved")
                .with_help("`#` draws walls and a space is outside; choose another character"),
            ));
        }
        let c = CellChar { ch, span: w.span };
        self.next += 1;
        Ok(c)
    }

    pub(super) fn finish(&self, form: &str) -> LineResult<()> {
        match self.peek() {
            None => Ok(()),
            Some(w) => Err(Box::new(
                Diagnostic::error(
                    codes::BAD_DECLARATION,
                    format!(
                        "unexpected `{}` in the `{}` declaration",
                        w.text, self.keyword
                    ),
                )
                .with_primary(w.span, "not expected here")
                .with_help(format!("the declaration is `{form}`")),
            )),
        }
    }
}

pub(super) fn is_identifier(text: &str) -> bool {
    let mut chars = text.chars();
    chars.next().is_some_and(|c| c.is_alphabetic())
        && chars.all(|c| c.is_alphanumeric() || c == '_' || c == '-')
}

/// Lines with their byte offsets, without the line terminator.
pub(super) struct LineIter<'a> {
    pub(super) text: &'a str,
    pub(super) pos: usize,
}

impl<'a> LineIter<'a> {
    pub(super) fn new(text: &'a str) -> Self {
        LineIter { text, pos: 0 }
    }
}

impl<'a> Iterator for LineIter<'a> {
    type Item = (usize, &'a str);

    fn next(&mut self) -> Option<(usize, &'a str)> {
        if self.pos >= self.text.len() {
            return None;
        }
        let start = self.pos;
        let rest = &self.text[start..];
        let (line, advance) = match rest.find('\n') {
            Some(i) => (&rest[..i], i + 1),
            None => (rest, rest.len()),
        };
        self.pos += advance;
        Some((start, line.trim_end_matches('\r')))
    }
}

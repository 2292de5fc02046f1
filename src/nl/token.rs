//! The tokenizer: text → words, numbers and punctuation, case kept.
//!
//! Case is kept because it carries meaning for unknown words: a capitalised
//! token after a title ("Commander Z") is guessed to be a name. Contractions
//! are split into the words they stand for ("I'll" → `I` `'ll`, "don't" →
//! `do` `n't`) so the lexicon lists `'ll` and `n't` once. Bytes the
//! tokenizer cannot read become [`TokenKind::Unknown`] tokens, never errors:
//! the parser reports them as the part it could not use.

use crate::source::{SourceId, Span};
use logos::Logos;
use std::fmt;

/// The raw lexical classes logos recognises.
#[derive(Logos, Debug, Clone, Copy, PartialEq, Eq)]
#[logos(skip r"[ \t\r\n\f]+")]
enum Raw {
    /// Letters, digits inside words, internal apostrophes and hyphens.
    #[regex(r"[\p{L}][\p{L}\p{N}]*(['’\-][\p{L}\p{N}]+)*")]
    Word,
    /// Integers and decimals.
    #[regex(r"[0-9]+(\.[0-9]+)?")]
    Number,
    /// Sentence and clause punctuation.
    #[regex(r"[.,?!;:]")]
    Punct,
}

/// What kind of token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TokenKind {
    /// A word (possibly a contraction part such as `'ll`).
    Word,
    /// A number.
    Number,
    /// Punctuation.
    Punct,
    /// Something the tokenizer could not read (kept so it can be reported).
    Unknown,
}

/// One token with its text as written and where it is.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Token {
    /// The class.
    pub kind: TokenKind,
    /// The text as written (case kept).
    pub text: String,
    /// Where it is.
    #[serde(skip)]
    pub span: Span,
}

impl Token {
    /// The lower-cased text, as the lexicon looks words up.
    pub fn lower(&self) -> String {
        self.text.to_lowercase()
    }

    /// Whether the first character is upper case (names, sentence starts).
    pub fn is_capitalised(&self) -> bool {
        self.text.chars().next().is_some_and(char::is_uppercase)
    }
}

impl fmt::Display for Token {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            TokenKind::Word => write!(f, "{}", self.text),
            TokenKind::Number => write!(f, "#{}", self.text),
            TokenKind::Punct => write!(f, "'{}'", self.text),
            TokenKind::Unknown => write!(f, "?{:?}", self.text),
        }
    }
}

/// Contraction endings split off a word, longest first.
const CONTRACTIONS: [&str; 7] = ["n't", "'ll", "'re", "'ve", "'m", "'d", "'s"];

/// Splits `text` into tokens. Never fails: unreadable bytes become
/// [`TokenKind::Unknown`] tokens.
pub fn tokenize(text: &str, source: SourceId) -> Vec<Token> {
    let mut tokens = Vec::new();
    let mut lexer = Raw::lexer(text);
    while let Some(raw) = lexer.next() {
        let range = lexer.span();
        let slice = lexer.slice();
        let span = Span::new(source, range.start, range.end);
        match raw {
            Ok(Raw::Word) => split_contraction(slice, range.start, source, &mut tokens),
            Ok(Raw::Number) => tokens.push(token(TokenKind::Number, slice, span)),
            Ok(Raw::Punct) => tokens.push(token(TokenKind::Punct, slice, span)),
            Err(()) => push_unknown(slice, span, &mut tokens),
        }
    }
    tokens
}

fn token(kind: TokenKind, text: &str, span: Span) -> Token {
    Token {
        kind,
        text: text.to_string(),
        span,
    }
}

/// Adjacent unreadable bytes are merged into one token so "§§§" is reported
/// once.
fn push_unknown(slice: &str, span: Span, tokens: &mut Vec<Token>) {
    if let Some(last) = tokens.last_mut()
        && last.kind == TokenKind::Unknown
        && last.span.end == span.start
    {
        last.text.push_str(slice);
        last.span = last.span.to(span);
        return;
    }
    tokens.push(token(TokenKind::Unknown, slice, span));
}

/// Pushes `word`, split before a contraction ending when it has one.
fn split_contraction(word: &str, start: usize, source: SourceId, tokens: &mut Vec<Token>) {
    let normalised = word.replace('’', "'");
    let lower = normalised.to_lowercase();
    for ending in CONTRACTIONS {
        if lower.len() > ending.len() && lower.ends_with(ending) {
            // `normalised` and `word` differ only in apostrophe width, so
            // count characters to find the split in the original text.
            let tail_chars = ending.chars().count();
            let head_chars = word.chars().count() - tail_chars;
            let split = word
                .char_indices()
                .nth(head_chars)
                .map_or(word.len(), |(i, _)| i);
            let (head, tail) = word.split_at(split);
            let head_span = Span::new(source, start, start + split);
            let tail_span = Span::new(source, start + split, start + word.len());
            tokens.push(token(TokenKind::Word, head, head_span));
            tokens.push(token(TokenKind::Word, &tail.replace('’', "'"), tail_span));
            return;
        }
    }
    let span = Span::new(source, start, start + word.len());
    tokens.push(token(TokenKind::Word, word, span));
}

/// A stable one-line dump of tokens for traces and snapshots.
pub fn dump(tokens: &[Token]) -> String {
    tokens
        .iter()
        .map(Token::to_string)
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dumped(text: &str) -> String {
        dump(&tokenize(text, SourceId(0)))
    }

    #[test]
    fn words_names_numbers_and_punctuation() {
        assert_eq!(
            dumped("Cindy, Commander Z needs 2 kits."),
            "Cindy ',' Commander Z needs #2 kits '.'"
        );
    }

    #[test]
    fn contractions_split() {
        assert_eq!(dumped("I'll get it"), "I 'll get it");
        assert_eq!(dumped("don't"), "do n't");
        assert_eq!(dumped("What’s that?"), "What 's that '?'");
    }

    #[test]
    fn unreadable_bytes_are_kept() {
        assert_eq!(dumped("a §§ b"), "a ?\"§§\" b");
    }
}

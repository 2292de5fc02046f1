//! KB text → [`KbFile`]: the pest grammar plus the walk that turns pest's
//! pairs into owned, spanned AST values at once.
//!
//! The text is first split into items by [`super::scan`]; each item is parsed
//! on its own, so a file with three mistakes gets three diagnostics and the
//! other items still reach the linter.
//!
//! Two parsers come from one grammar: [`FastKbParser`] (punctuation silent)
//! reads runs of items in one call; a run it rejects is read again item by
//! item by [`KbParser`] (punctuation named), whose errors name the token that
//! was expected. One walk ([`Builder`], generic over the two `Rule` enums
//! through [`Kind`]) builds the AST from either.

use super::ast::*;
use super::codes;
use super::expected::syntax_error;
use super::scan;
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use pest::Parser as _;
use pest::iterators::Pair;

mod items;
mod terms;
#[cfg(test)]
use terms::decode_escapes;

mod named {
    //! The parser whose errors name every token.
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/kb.pest"]
    #[grammar = "../grammar/kb_tokens.pest"]
    pub(crate) struct KbParser;
}

mod fast {
    //! The same grammar with silent punctuation, for runs of items.
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/kb.pest"]
    #[grammar = "../grammar/kb_tokens_fast.pest"]
    pub(crate) struct FastKbParser;
}

use fast::FastKbParser;
pub(crate) use named::{KbParser, Rule};

/// Declares [`Kind`], the grammar rules the walk looks at, and maps both
/// parsers' `Rule` enums onto it (a rule missing from either grammar does
/// not compile).
macro_rules! kinds {
    ($($rule:ident),* $(,)?) => {
        /// A grammar rule the walk distinguishes; `Other` is punctuation
        /// (named only in [`KbParser`]) and entry rules.
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        enum Kind { $($rule,)* Other }

        impl Syntax for named::Rule {
            fn kind(self) -> Kind {
                match self { $(Self::$rule => Kind::$rule,)* _ => Kind::Other }
            }
        }

        impl Syntax for fast::Rule {
            fn kind(self) -> Kind {
                match self { $(Self::$rule => Kind::$rule,)* _ => Kind::Other }
            }
        }
    };
}

/// A `Rule` enum of one of the two parsers.
trait Syntax: pest::RuleType {
    fn kind(self) -> Kind;
}

kinds!(
    include,
    declaration,
    section,
    fact,
    belief_rule,
    pragmatic,
    rule_label,
    confidence,
    number,
    body,
    heads,
    utterance,
    modifiers,
    context,
    effects,
    effect,
    negative,
    condition,
    atom,
    expr,
    group,
    compound,
    set,
    symbol,
    pred_name,
    wildcard,
    variable,
    numeral,
    string,
    string_body,
    kw_from,
    kw_retract,
    decl_sorts,
    decl_arity,
    neg,
    bin_op,
    cmp_op,
);

/// Limits for parsing one KB text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParseOptions {
    /// Deepest nesting of brackets (and of operator chains) in one item. The
    /// check runs before the recursive parser, so deeper input gets a
    /// diagnostic instead of overflowing the stack.
    pub max_depth: usize,
    /// Threads that parse runs of items at once in a large text (0: one per
    /// core). Items and diagnostics come out in text order whatever the
    /// number, so the result does not depend on it.
    pub threads: usize,
}

impl ParseOptions {
    /// The default nesting limit: far beyond any hand-written term, and safe
    /// on a 2 MiB thread stack.
    pub const DEFAULT_MAX_DEPTH: usize = 128;
}

impl Default for ParseOptions {
    fn default() -> ParseOptions {
        ParseOptions {
            max_depth: ParseOptions::DEFAULT_MAX_DEPTH,
            threads: 0,
        }
    }
}

/// Parses one KB text.
///
/// Never panics and never stops at the first mistake: every item that parses
/// is in the returned file, and every one that does not has a diagnostic.
pub fn parse(text: &str, source: SourceId, options: &ParseOptions) -> (KbFile, Vec<Diagnostic>) {
    let (chunks, mut diagnostics) = scan::split(text, source, options.max_depth);
    let blanked = scan::for_parser(text);
    let texts = Texts {
        original: text,
        parsed: &blanked,
    };
    let parseable: Vec<&scan::Chunk> = chunks
        .iter()
        .filter(|c| c.has_content && !c.broken)
        .collect();
    let runs = runs(&parseable);
    let builder = Builder {
        source,
        offset: 0,
        max_depth: options.max_depth,
    };
    let mut items = Vec::new();
    for (part_items, part_diagnostics) in parse_runs_in_parallel(&texts, &runs, &builder, options) {
        items.extend(part_items);
        diagnostics.extend(part_diagnostics);
    }
    if items.is_empty() && diagnostics.is_empty() {
        diagnostics.push(
            Diagnostic::warning(codes::EMPTY_FILE, "this file defines nothing")
                .with_primary(Span::new(source, 0, 0), "no facts, rules or declarations")
                .with_help("add items, or delete the file"),
        );
    }
    (KbFile { source, items }, diagnostics)
}

/// Below this many runs of items a text is parsed on the calling thread: a
/// thread costs more than the few items it would take over.
const PARALLEL_MIN_RUNS: usize = 256;

/// Parses `runs` split into one contiguous share per thread and returns each
/// share's items and diagnostics in text order. Runs are independent (each
/// one is a separate pest call), so splitting them changes nothing but the
/// wall time of a large file.
fn parse_runs_in_parallel(
    texts: &Texts,
    runs: &[&[&scan::Chunk]],
    builder: &Builder,
    options: &ParseOptions,
) -> Vec<(Vec<Item>, Vec<Diagnostic>)> {
    let threads = match options.threads {
        0 => crate::threads::cores(),
        n => n,
    };
    if threads < 2 || runs.len() < PARALLEL_MIN_RUNS {
        return vec![parse_share(texts, runs, builder.clone())];
    }
    let shares: Vec<_> = runs.chunks(runs.len().div_ceil(threads)).collect();
    crate::threads::map_in_order(&shares, |share| parse_share(texts, share, builder.clone()))
}

/// Parses consecutive runs: each in one fast call, or item by item (for the
/// diagnostics) when the fast parser rejects it.
fn parse_share(
    texts: &Texts,
    runs: &[&[&scan::Chunk]],
    mut builder: Builder,
) -> (Vec<Item>, Vec<Diagnostic>) {
    let mut items = Vec::new();
    let mut diagnostics = Vec::new();
    for run in runs {
        if run.len() > 1 && parse_run(texts, run, &mut builder, &mut items, &mut diagnostics) {
            continue;
        }
        for chunk in run.iter() {
            parse_chunk(texts, chunk, &mut builder, &mut items, &mut diagnostics);
        }
    }
    (items, diagnostics)
}

/// The author's text, for diagnostics, and the text pest parses (comments
/// and whitespace blanked, same offsets: see [`scan::for_parser`]).
struct Texts<'t> {
    original: &'t str,
    parsed: &'t str,
}

/// The entry rule for one chunk, chosen from what the scanner saw in it.
fn entry_rule(chunk: &scan::Chunk) -> Rule {
    if chunk.has_assign {
        Rule::pragmatic_only
    } else if chunk.has_arrow {
        Rule::rule_only
    } else {
        Rule::item_only
    }
}

/// Most items parsed in one pest call: bounds the token queue's memory (a
/// small queue stays in the cache and grows without large copies).
const RUN_LENGTH: usize = 32;

/// Splits chunks into runs of adjacent chunks of one kind (belief rules, or
/// facts and other items; pragmatic rules stay alone).
fn runs<'c>(chunks: &'c [&'c scan::Chunk]) -> Vec<&'c [&'c scan::Chunk]> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=chunks.len() {
        let split = i == chunks.len()
            || i - start == RUN_LENGTH
            || chunks[i].start != chunks[i - 1].end
            || entry_rule(chunks[i]) != entry_rule(chunks[i - 1])
            || entry_rule(chunks[i]) == Rule::pragmatic_only;
        if split {
            out.push(&chunks[start..i]);
            start = i;
        }
    }
    out
}

/// The fast path: parses a whole run in one call. Returns false (having
/// added nothing) when the run has a syntax error somewhere.
fn parse_run(
    texts: &Texts,
    run: &[&scan::Chunk],
    builder: &mut Builder,
    items: &mut Vec<Item>,
    diagnostics: &mut Vec<Diagnostic>,
) -> bool {
    let (Some(first), Some(last)) = (run.first(), run.last()) else {
        return false;
    };
    let rule = if entry_rule(first) == Rule::rule_only {
        fast::Rule::rules_only
    } else {
        fast::Rule::items_only
    };
    let Ok(pairs) = FastKbParser::parse(rule, &texts.parsed[first.start..last.end]) else {
        return false;
    };
    builder.offset = first.start;
    for pair in pairs.filter(|p| p.as_rule() != fast::Rule::EOI) {
        match builder.item(pair) {
            Ok(item) => items.push(item),
            Err(d) => diagnostics.push(d),
        }
    }
    true
}

/// Parses one chunk, reporting its syntax error if it has one.
fn parse_chunk(
    texts: &Texts,
    chunk: &scan::Chunk,
    builder: &mut Builder,
    items: &mut Vec<Item>,
    diagnostics: &mut Vec<Diagnostic>,
) {
    let slice = &texts.parsed[chunk.start..chunk.end];
    match KbParser::parse(entry_rule(chunk), slice) {
        Ok(mut pairs) => {
            builder.offset = chunk.start;
            if let Some(pair) = pairs.next() {
                match builder.item(pair) {
                    Ok(item) => items.push(item),
                    Err(d) => diagnostics.push(d),
                }
            }
        }
        Err(error) => diagnostics.push(syntax_error(
            &error,
            texts.original,
            chunk.start,
            chunk.end,
            builder.source,
        )),
    }
}

type Built<T> = Result<T, Diagnostic>;

/// A child of a node, as [`Builder::child`] reads it: a whole term (with
/// its height), or another pair.
enum Child<'i, R: Syntax> {
    Term(Term, usize),
    Pair(Pair<'i, R>),
}

/// Whether a pair of this kind begins a term's pieces: a prefix `-` or a
/// primary (a `group` is a parenthesised term of the fast parser).
fn starts_operand(kind: Kind) -> bool {
    matches!(
        kind,
        Kind::neg
            | Kind::compound
            | Kind::variable
            | Kind::numeral
            | Kind::string
            | Kind::set
            | Kind::group
    )
}

/// Words the grammar uses as keywords; never names.
const RESERVED: [&str; 8] = [
    "not", "mod", "include", "external", "from", "section", "when", "retract",
];

/// Walks the pairs of one item. `offset` is where the item starts in the
/// whole text, so spans point into the author's file.
#[derive(Clone)]
struct Builder {
    source: SourceId,
    offset: usize,
    max_depth: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_decode() {
        assert_eq!(
            decode_escapes(r#"a\"b\\\n\u{e9}"#),
            Ok("a\"b\\\né".to_string())
        );
        assert_eq!(decode_escapes(r"x\q"), Err((1, 2)));
        assert_eq!(decode_escapes(r"x\u{zz}"), Err((1, 2)));
    }

    /// Every `.kb` text under `dir`.
    fn kb_texts(dir: &std::path::Path, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for path in entries.flatten().map(|e| e.path()) {
            if path.is_dir() {
                kb_texts(&path, out);
            } else if path.extension().is_some_and(|e| e == "kb")
                && let Ok(text) = std::fs::read_to_string(&path)
            {
                out.push(text);
            }
        }
    }

    /// One parser's verdict on a text: the items built, or `None` when it
    /// rejected the text.
    type Verdict = Option<Vec<Built<Item>>>;

    /// Both parsers' verdicts on `piece` (a chunk of a blanked text).
    fn both(piece: &str) -> (Verdict, Verdict) {
        let mut builder = Builder {
            source: SourceId(0),
            offset: 0,
            max_depth: ParseOptions::DEFAULT_MAX_DEPTH,
        };
        let named = KbParser::parse(Rule::items_only, piece).ok().map(|pairs| {
            let items = pairs.filter(|p| p.as_rule() != Rule::EOI);
            items.map(|p| builder.item(p)).collect()
        });
        let fast = FastKbParser::parse(fast::Rule::items_only, piece)
            .ok()
            .map(|pairs| {
                let items = pairs.filter(|p| p.as_rule() != fast::Rule::EOI);
                items.map(|p| builder.item(p)).collect()
            });
        (named, fast)
    }

    /// The two grammars differ only in whether punctuation is named, so they
    /// must accept the same items and build the same trees: checked on every
    /// item of the shipped KB and the fixtures, and on each with any one
    /// character deleted.
    #[test]
    fn the_fast_and_the_named_parser_agree() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut texts = Vec::new();
        kb_texts(&root.join("kb"), &mut texts);
        kb_texts(&root.join("tests/fixtures/kb"), &mut texts);
        assert!(texts.len() > 20);
        let mut checked = 0;
        for text in &texts {
            let (chunks, _) = scan::split(text, SourceId(0), ParseOptions::DEFAULT_MAX_DEPTH);
            let blank = scan::for_parser(text);
            for chunk in chunks.iter().filter(|c| c.has_content && !c.broken) {
                let piece = &blank[chunk.start..chunk.end];
                let cuts = piece.char_indices().map(|(i, c)| (i, i + c.len_utf8()));
                for (a, b) in std::iter::once((0, 0)).chain(cuts) {
                    let mutated = format!("{}{}", &piece[..a], &piece[b..]);
                    let (named, fast) = both(&mutated);
                    assert_eq!(named, fast, "{mutated:?}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
    }
}

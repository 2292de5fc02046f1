//! Stable diagnostic codes of the belief engine (range E04xx): lowering a
//! KB to rules, compiling them, running into a limit, reading a query
//! pattern. Every code is in [`crate::codes`], the registry of all codes.
//! Unsafe variables and cycles through negation are the faults of
//! [`super::safety`] (`E0201`, `E0202`, `E0206`), whoever finds them; a
//! rule for a built-in is [`super::builtins::RESERVED`] (`E0213`); a bad
//! confidence is [`super::conf::OUT_OF_RANGE`] (`E0209`).
/// A fact with a variable, `_` or arithmetic in it.
pub const FACT_NOT_GROUND: &str = "E0404";
/// Arithmetic inside an atom (only `is` and comparisons compute).
pub const ARITHMETIC_IN_ATOM: &str = "E0405";
/// A rule literal that is not an atom (a body literal may also be a
/// variable), or a rule without a head.
pub const BAD_LITERAL: &str = "E0406";
/// A rule grew without bound: an engine limit (facts, term size, rounds)
/// was exceeded and the update rolled back.
pub const LIMIT: &str = "E0410";
/// A query pattern (`cindy query`, `cindy why`) that is not a term.
pub const PATTERN_NOT_TERM: &str = "E0420";

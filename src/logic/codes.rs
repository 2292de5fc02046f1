//! Stable diagnostic codes of the belief engine (range E04xx): lowering a
//! KB to rules, compiling them, running into a limit, reading a query
//! pattern. Every code is in [`crate::codes`], the registry of all codes.

/// A rule the compiler cannot run: a variable that no positive condition
/// binds (in the head, under `not`, in a comparison), or a literal that
/// never becomes evaluable in any join order.
pub const UNSAFE_RULE: &str = "E0401";
/// A predicate depends on its own negation: the rules cannot be stratified.
pub const UNSTRATIFIABLE: &str = "E0402";
/// A confidence that is not an interval inside [0, 1].
pub const BAD_CONFIDENCE: &str = "E0403";
/// A fact with a variable, `_` or arithmetic in it.
pub const FACT_NOT_GROUND: &str = "E0404";
/// Arithmetic inside an atom (only `is` and comparisons compute).
pub const ARITHMETIC_IN_ATOM: &str = "E0405";
/// A rule body literal that is neither an atom nor a variable.
pub const BAD_LITERAL: &str = "E0406";
/// A rule grew without bound: an engine limit (facts, term size, rounds)
/// was exceeded and the update rolled back.
pub const LIMIT: &str = "E0410";
/// A query pattern (`cindy query`, `cindy why`) that is not a term.
pub const PATTERN_NOT_TERM: &str = "E0420";

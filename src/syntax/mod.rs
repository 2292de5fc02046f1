//! Parsers: text → owned, spanned AST values.
//!
//! pest stops here: the generated `Rule` types never leave this module, and
//! every public value is an AST node with [`crate::source::Span`]s.
//! Parsing never panics; syntax errors come back as
//! [`crate::diag::Diagnostic`]s that speak the author's language.

pub mod kb;
pub mod pddl;
pub mod plan;

//! The rule language of knowledge bases (`kb/*.kb`, grammar `grammar/kb.pest`).
//!
//! [`parse`] turns one text into a [`ast::KbFile`] plus diagnostics;
//! [`load()`](load::load) follows `include`s through a
//! [`crate::source::FileLoader`]; [`format`] prints the canonical form that
//! `cindy fmt` writes. The language is described for authors in
//! `docs/kb-language.md`.

pub mod ast;
pub mod codes;
mod expected;
pub mod format;
pub mod load;
mod parser;
mod scan;

pub use load::{LoadOptions, LoadedFile, LoadedKb, load};
pub use parser::{ParseOptions, parse};

//! The rule language of knowledge bases (`kb/*.kb`, grammar `grammar/kb.pest`).

pub mod ast;

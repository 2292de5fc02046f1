//! PDDL AST → typed, syntax-independent planning task, with semantic checks.

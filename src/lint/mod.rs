//! Lints over knowledge bases: one file per lint, one registry table of codes.

//! Generation from templates.

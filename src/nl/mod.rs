//! Language understanding and generation: tokenizer, lexicon, chart parser,
//! references, templates.

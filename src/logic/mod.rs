//! The belief engine: interned terms, matching, join plans, semi-naive
//! forward chaining with stratified negation, confidences, truth maintenance
//! and explanations.

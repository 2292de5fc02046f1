//! The dialogue component: pragmatic rules and discourse state.

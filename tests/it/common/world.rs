//! Commands and observations written briefly, for the tests that drive a
//! `World` by hand.

use cindy::world::{Atom, Command, Observation};

/// `move cindy r1 h1` → the command.
pub fn cmd(text: &str) -> Command {
    let words: Vec<&str> = text.split_whitespace().collect();
    Command::new(words[0], &words[1..])
}

/// The observation that `(p args…)` holds.
pub fn holds(p: &str, args: &[&str]) -> Observation {
    Observation::Holds {
        atom: Atom::new(p, args),
    }
}

/// The observation that `(p args…)` does not hold.
pub fn not_holds(p: &str, args: &[&str]) -> Observation {
    Observation::NotHolds {
        atom: Atom::new(p, args),
    }
}

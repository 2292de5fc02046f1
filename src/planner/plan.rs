//! Plans: timed steps, printed in the IPC format
//! (`0.000: (move cindy r1 h1) [4.000]`).

use crate::ground::ActionId;
use std::fmt;

/// One action of a plan.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PlanStep {
    /// Start time.
    pub time: f64,
    /// The ground action's name and arguments, without parentheses.
    pub name: String,
    /// Duration for durative actions.
    pub duration: Option<f64>,
    /// The ground action, when known (plans read from files resolve it
    /// during validation).
    #[serde(skip)]
    pub action: Option<ActionId>,
}

/// A plan: steps sorted by start time.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Plan {
    /// The steps.
    pub steps: Vec<PlanStep>,
}

/// Formats a time or duration with three decimals, or more when three
/// would round the value (durations read from functions may need them).
pub fn fmt_time(v: f64) -> String {
    let three = format!("{v:.3}");
    if (three.parse::<f64>().unwrap_or(v) - v).abs() < 1e-9 {
        three
    } else {
        let s = format!("{v:.9}");
        s.trim_end_matches('0').to_string()
    }
}

impl fmt::Display for PlanStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ({})", fmt_time(self.time), self.name)?;
        if let Some(d) = self.duration {
            write!(f, " [{}]", fmt_time(d))?;
        }
        Ok(())
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for s in &self.steps {
            writeln!(f, "{s}")?;
        }
        Ok(())
    }
}

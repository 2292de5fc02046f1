//! Command-line values with a range: each flag's text becomes a typed value
//! once, in clap's value parser, so a value out of range is a usage error
//! naming the range and never reaches a conversion that would panic or a
//! loop that would not end.

use crate::world::Time;
use std::time::Duration;

/// The longest accepted `--timeout`, seconds (about 31 years): far beyond
/// any run, and a `Duration` of it cannot overflow when added to a clock.
pub const MAX_TIMEOUT_SECONDS: f64 = 1e9;

/// `--timeout S`: a wall-clock limit from 1 ms to [`MAX_TIMEOUT_SECONDS`].
pub fn parse_timeout(text: &str) -> Result<Duration, String> {
    match text.trim().parse::<f64>() {
        Ok(s) if (0.001..=MAX_TIMEOUT_SECONDS).contains(&s) => Ok(Duration::from_secs_f64(s)),
        _ => Err(format!(
            "expected a number of seconds from 0.001 to {MAX_TIMEOUT_SECONDS:.0} (about 31 years)"
        )),
    }
}

/// A step of simulated time (`cindy chat --tick`, `cindy sim
/// --render-every`): seconds, from one millisecond (simulated time is in
/// whole milliseconds) to [`Time::MAX`].
pub fn parse_time_step(text: &str) -> Result<Time, String> {
    match text.trim().parse::<f64>().map(Time::parse_seconds) {
        Ok(Ok(t)) if t > Time(0) => Ok(t),
        _ => Err(format!(
            "expected a number of seconds from 0.001 to {} (simulated time is in whole \
             milliseconds)",
            Time::MAX.0 / 1000
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timeouts_in_range_become_durations() {
        assert_eq!(parse_timeout("60"), Ok(Duration::from_secs(60)));
        assert_eq!(parse_timeout("0.001"), Ok(Duration::from_millis(1)));
        assert_eq!(parse_timeout("1e9"), Ok(Duration::from_secs(1_000_000_000)));
        for bad in [
            "0", "-1", "1e19", "1e308", "inf", "-inf", "NaN", "0.0001", "soon", "",
        ] {
            let e = parse_timeout(bad).unwrap_err();
            assert!(e.contains("0.001 to 1000000000"), "{bad}: {e}");
        }
    }

    #[test]
    fn time_steps_are_whole_milliseconds_in_range() {
        assert_eq!(parse_time_step("10"), Ok(Time::from_millis(10_000)));
        assert_eq!(parse_time_step("0.001"), Ok(Time::from_millis(1)));
        for bad in ["0.0004", "0", "-1", "1e300", "inf", "NaN", "soon"] {
            assert!(parse_time_step(bad).is_err(), "{bad}");
        }
    }
}

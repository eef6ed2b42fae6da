//! The option ranges `track` checks before it works (issue 16); the work bound of the run
//! itself is [`crate::tracking`]'s.

use super::TrackArgs;
use crate::error::CliError;

/// Checks the numeric options before anything runs: each must be in a range where the
/// simulation means something (SPEC §6 units).
pub(super) fn check_options(a: &TrackArgs) -> Result<(), CliError> {
    let ranges = [
        ("speed", a.speed, MIN_POSITIVE, MAX_SPEED, " m/s"),
        ("dt", a.dt, MIN_POSITIVE, MAX_DT, " s"),
        ("hold", a.hold, 0.0, MAX_HOLD, " s"),
        ("reach-fraction", a.reach_fraction, MIN_POSITIVE, 1.0, ""),
    ];
    for (name, v, lo, hi, unit) in ranges {
        if !(v.is_finite() && v >= lo && v <= hi) {
            let lo = if lo > 0.0 { "above 0" } else { "at least 0" };
            return Err(CliError::input(format!(
                "--{name} must be {lo} and at most {hi}{unit}, got {v}"
            )));
        }
    }
    if a.substeps == 0 {
        return Err(CliError::input("--substeps must be at least 1"));
    }
    Ok(())
}

/// Smallest positive value of a range "above 0" (the smallest normal `f64`: a subnormal
/// period or speed is not a number the simulation can use).
const MIN_POSITIVE: f64 = f64::MIN_POSITIVE;
/// Largest `--speed` (m/s): far above what the joint-rate limits let the arm follow.
const MAX_SPEED: f64 = 10.0;
/// Largest `--dt` (s).
const MAX_DT: f64 = 1.0;
/// Largest `--hold` (s).
const MAX_HOLD: f64 = 3600.0;

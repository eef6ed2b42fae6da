//! The bounds `track` checks before it works (issue 16): option ranges, then the number of
//! control periods and base integrations the run would take.

use nalgebra::Vector3;
use spacearm_core::tracking::{Segment, TrackError, TrackerConfig};

use super::{TrackArgs, core_error};
use crate::error::CliError;
use crate::limits::{MAX_TRACK_SAMPLES, MAX_TRACK_SUBSTEPS};
use crate::scene_file::SceneFile;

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

/// Refuses a run of more control periods than [`MAX_TRACK_SAMPLES`] (or base integrations
/// than [`MAX_TRACK_SUBSTEPS`]) before it starts: `--dt 1e-9` would otherwise run for hours
/// and fill the memory with samples.
pub(super) fn check_samples(
    scene: &SceneFile,
    waypoints: &[Vector3<f64>],
    config: &TrackerConfig<f64>,
    hold: f64,
) -> Result<(), CliError> {
    let fail = |e: TrackError| core_error(scene, &e);
    let mut total: u64 = 0;
    for w in waypoints.windows(2) {
        total += u64::from(
            Segment::new(w[0], w[1], config.speed)
                .map_err(fail)?
                .steps(config.dt),
        );
    }
    if let Some(goal) = waypoints.last() {
        total += u64::from(Segment::hold(*goal, hold).map_err(fail)?.steps(config.dt));
    }
    if total > MAX_TRACK_SAMPLES {
        return Err(CliError::input(format!(
            "{}: tracking its path at {} m/s in periods of {} s with a {} s hold takes {total} \
             control periods, more than the {MAX_TRACK_SAMPLES} allowed: raise --dt or --speed, \
             or shorten --hold",
            scene.path.display(),
            config.speed,
            config.dt,
            hold
        )));
    }
    let integrations = total.saturating_mul(u64::from(config.substeps));
    if integrations > MAX_TRACK_SUBSTEPS {
        return Err(CliError::input(format!(
            "{}: {total} control periods of {} base sub-steps are {integrations} integrations, \
             more than the {MAX_TRACK_SUBSTEPS} allowed: lower --substeps",
            scene.path.display(),
            config.substeps
        )));
    }
    Ok(())
}

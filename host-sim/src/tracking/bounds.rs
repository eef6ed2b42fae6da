//! The work bound a tracking run checks before it starts (issue 16): the number of control
//! periods and base integrations the run would take.

use nalgebra::Vector3;
use spacearm_core::tracking::{Segment, TrackError, TrackerConfig};

use super::core_error;
use crate::error::CliError;
use crate::limits::{MAX_TRACK_SAMPLES, MAX_TRACK_SUBSTEPS};
use crate::scene_file::SceneFile;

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

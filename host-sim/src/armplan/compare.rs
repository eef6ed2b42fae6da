//! The arm plan against the additive DP ([`super::additive`]), the shortest path (the grid
//! optimum) and the length objective's colony path, all scored on the same table and
//! predicted by the same look-ahead (docs/armplan.md).

use rayon::prelude::*;
use spacearm_core::reference::HostPath;

use super::{ArmContext, ArmPlan, additive, candidate, moves_of};
use crate::error::CliError;
use crate::planner::Prepared;

/// One row of the planners' comparison on the arm objective.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Compared {
    /// Which planner.
    pub planner: &'static str,
    /// Path length (m).
    pub length_m: f64,
    /// The colony's whole-path score beyond the length (scene units).
    pub score_extra: f64,
    /// Predicted composed rotation from the disturbance maps (deg).
    pub map_rotation_deg: f64,
    /// The arm law's look-ahead drift (deg; `None`: no clear start posture).
    pub look_ahead_drift_deg: Option<f64>,
}

/// The arm plan against the additive DP and the shortest path (the grid optimum), all on
/// the same table and look-ahead.
pub fn compare(
    p: &Prepared,
    ctx: &ArmContext<'_>,
    ap: &ArmPlan,
) -> Result<Vec<Compared>, CliError> {
    let scale = ctx.placement.scale();
    let weight = ctx.weights.attitude_per_deg * 180.0 / std::f64::consts::PI;
    let dp = additive::additive_optimum(p, &ap.table, weight, 1.0)
        .ok_or_else(|| CliError::internal("additive DP: goal unreachable"))?;
    let mut opt = Box::new(spacearm_core::reference::HostOptimum::new());
    let shortest: HostPath = opt
        .solve(&p.grid)
        .map_err(|e| CliError::input(format!("{}: {e}", p.file.path.display())))?;
    let shortest = moves_of(p, shortest.points());
    let rows = [
        ("arm planner (chosen)", ap.chosen.moves.clone()),
        ("additive DP", dp),
        ("shortest (grid optimum)", shortest),
        ("length colony", moves_of(p, &ap.length_plan.points)),
    ];
    Ok(rows
        .par_iter()
        .map(|(name, m)| {
            let c = candidate(p, &ap.table, m, false);
            Compared {
                planner: name,
                length_m: c.length * scale,
                score_extra: c.extra,
                map_rotation_deg: c.map_rotation_deg,
                look_ahead_drift_deg: ctx.world_look_ahead(p, m).map(f64::to_degrees),
            }
        })
        .collect())
}

//! The arm-aware grid data (issue 13): for every live point of a built grid, the core's
//! [`ArmPoints::at`] entry (the configuration the tracker would hold there, its reach, link
//! clearance and disturbance map, and their cost), turned into the core's [`ArmCosts`]
//! table. The firmware fills its table with the same function (docs/armplan.md).

use nalgebra::Vector3;
use rayon::prelude::*;
use spacearm_core::colony::ArmCosts;
use spacearm_core::tracking::{ArmPoint, ArmPoints, PointClass, PointWeights};

use super::ArmContext;
use crate::error::CliError;
use crate::planner::Prepared;

/// Live-point capacity of the host's arm table (the paper grid has 3,0xx live points).
pub const HOST_ARM_LIVE: usize = 16_384;

/// The host's arm table.
pub type HostArmCosts = ArmCosts<HOST_ARM_LIVE>;

/// The table and what its build found.
pub struct ArmTable {
    /// The core's table.
    pub costs: Box<HostArmCosts>,
    /// Live points whose configuration could not be solved.
    pub unreachable: u32,
    /// Live points with a positive clearance cost.
    pub penalised: u32,
    /// Build time (ms).
    pub build_ms: f64,
}

/// The core's per-point computation for the arm of `ctx` (its weights, start solution, law
/// and damping).
pub fn arm_points<'s>(
    ctx: &'s ArmContext<'_>,
) -> Result<ArmPoints<'s, 's, f64>, spacearm_core::tracking::TrackError> {
    let weights = PointWeights {
        clearance_weight: ctx.weights.clearance_weight,
        band: ctx.weights.band_m,
    };
    arm_points_weighted(ctx, weights)
}

/// [`arm_points`] with the clearance cost's `weights` given instead of the context's (the
/// core refuses bad ones).
pub fn arm_points_weighted<'s>(
    ctx: &'s ArmContext<'_>,
    weights: PointWeights<f64>,
) -> Result<ArmPoints<'s, 's, f64>, spacearm_core::tracking::TrackError> {
    ArmPoints::new_checked(
        ctx.model,
        &ctx.placement,
        &ctx.scene,
        &ctx.law,
        &ctx.config,
        ctx.q_start,
        weights,
    )
}

/// Every live point of `p`'s grid (by index, which is by rank) and its entry for the arm
/// of `ctx`: the host's table and the one the ground sends the board ([`super::ground`]).
pub fn live_entries(
    ctx: &ArmContext<'_>,
    p: &Prepared,
) -> Result<Vec<(u32, ArmPoint<f64>)>, CliError> {
    let points =
        arm_points(ctx).map_err(|e| CliError::input(format!("{}: {e}", p.file.path.display())))?;
    let live: Vec<u32> = (0..p.stats.points).filter(|&g| p.grid.is_live(g)).collect();
    Ok(live
        .par_iter()
        .map(|&g| {
            let s = p.grid.world(g);
            (g, points.at(&Vector3::new(s.x, s.y, s.z)))
        })
        .collect())
}

/// Builds the table of `p`'s grid for the arm of `ctx` (module docs).
pub fn build_table(ctx: &ArmContext<'_>, p: &Prepared) -> Result<ArmTable, CliError> {
    let t = std::time::Instant::now();
    let bad =
        |e: &dyn std::fmt::Display| CliError::input(format!("{}: {e}", p.file.path.display()));
    let w = &ctx.weights;
    let entries = live_entries(ctx, p)?;
    let mut costs = Box::new(HostArmCosts::new());
    costs
        .begin(&p.grid, w.attitude_per_deg * 180.0 / std::f64::consts::PI)
        .map_err(|e| bad(&e))?;
    let (mut unreachable, mut penalised) = (0, 0);
    for (g, d) in &entries {
        match d.class {
            PointClass::Unreachable => unreachable += 1,
            PointClass::Penalised => penalised += 1,
            PointClass::Clear => {}
        }
        costs.set(&p.grid, *g, d.map, d.cost).map_err(|e| bad(&e))?;
    }
    Ok(ArmTable {
        costs,
        unreachable,
        penalised,
        build_ms: t.elapsed().as_secs_f64() * 1e3,
    })
}

//! The arm-aware grid data (issue 13): for every live point of a built grid, the arm
//! configuration the tracker would hold there, its link clearance and its disturbance map,
//! turned into the core's [`ArmCosts`] table.
//!
//! The configuration at a point is the damped least-squares solution from the start's
//! nearest solution (base held at its initial pose, [`solve_initial`]): minimum-norm steps
//! stay on the start's branch, as the arm law does (it keeps to the branch it starts in).
//! From it:
//! - **reach**: a point the solve cannot reach (beyond reach, or stopped by a joint limit)
//!   is one the arm cannot follow the path through; its cost is [`UNREACHABLE_COST`] bands;
//! - **clearance**: the smallest link clearance of that configuration; a point whose
//!   configuration is closer than `required + band` costs `clearance_weight ·
//!   (required + band − clearance)/band` (capped at 2): the arm law would have to
//!   reconfigure there, which is what turns the base most (docs/tracking.md);
//! - **disturbance map** `D` ([`disturbance_map`]), mapped to rad per scene unit.

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use spacearm_core::colony::ArmCosts;
use spacearm_core::kinematics::{BasePose, JointVector};
use spacearm_core::tracking::arm_law::nearest_at;
use spacearm_core::tracking::{InitialConfig, disturbance_map, solve_initial};

use super::ArmContext;
use crate::error::CliError;
use crate::planner::Prepared;

/// Live-point capacity of the host's arm table (the paper grid has 3,0xx live points).
pub const HOST_ARM_LIVE: usize = 16_384;

/// The host's arm table.
pub type HostArmCosts = ArmCosts<HOST_ARM_LIVE>;

/// Cost, in clearance weights, of a point the arm's configuration cannot reach.
pub const UNREACHABLE_COST: f64 = 4.0;

/// What one live point contributes.
#[derive(Clone, Copy, Debug)]
struct PointData {
    g: u32,
    map: [f64; 9],
    clearance: Option<f64>,
}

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

/// The configuration, clearance and map of live point `g`.
fn point_data(ctx: &ArmContext<'_>, p: &Prepared, g: u32) -> PointData {
    let w = p.grid.world(g);
    let target = ctx.placement.to_inertial(&Vector3::new(w.x, w.y, w.z));
    let base = BasePose::identity();
    let solved = solve_initial(
        ctx.model,
        &base,
        &ctx.q_start,
        &target,
        &InitialConfig::reference(),
    );
    let Ok(sol) = solved else {
        return PointData {
            g,
            map: [0.0; 9],
            clearance: None,
        };
    };
    let q: JointVector<f64> = sol.q;
    let clearance = ctx
        .model
        .evaluate(&base, &q)
        .ok()
        .and_then(|ks| nearest_at(&ctx.scene, &ks))
        .map(|n| n.clearance);
    let damping = ctx.config.validate().ok();
    let d = damping.and_then(|dr| disturbance_map(ctx.model, &ctx.law, &dr, &base, &q).ok());
    // rad per metre (inertial) → rad per scene unit: δx_inertial = scale·R·δx_scene.
    let map = d.map_or([0.0; 9], |d: Matrix3<f64>| {
        let m = d * ctx.placement.rotation() * ctx.placement.scale();
        let mut out = [0.0; 9];
        for (i, o) in out.iter_mut().enumerate() {
            *o = m[(i / 3, i % 3)];
        }
        out
    });
    PointData { g, map, clearance }
}

/// Builds the table of `p`'s grid for the arm of `ctx` (module docs).
pub fn build_table(ctx: &ArmContext<'_>, p: &Prepared) -> Result<ArmTable, CliError> {
    let t = std::time::Instant::now();
    let live: Vec<u32> = (0..p.stats.points).filter(|&g| p.grid.is_live(g)).collect();
    let data: Vec<PointData> = live.par_iter().map(|&g| point_data(ctx, p, g)).collect();
    let mut costs = Box::new(HostArmCosts::new());
    let bad = |e: spacearm_core::colony::ArmCostsError| {
        CliError::input(format!("{}: {e}", p.file.path.display()))
    };
    let w = &ctx.weights;
    costs
        .begin(&p.grid, w.attitude_per_deg * 180.0 / std::f64::consts::PI)
        .map_err(bad)?;
    let (mut unreachable, mut penalised) = (0, 0);
    for d in &data {
        let cost = match d.clearance {
            None => {
                unreachable += 1;
                w.clearance_weight * UNREACHABLE_COST
            }
            Some(c) => {
                let deficit = ((ctx.required + w.band_m - c) / w.band_m).clamp(0.0, 2.0);
                if deficit > 0.0 {
                    penalised += 1;
                }
                w.clearance_weight * deficit
            }
        };
        costs.set(&p.grid, d.g, d.map, cost).map_err(bad)?;
    }
    Ok(ArmTable {
        costs,
        unreachable,
        penalised,
        build_ms: t.elapsed().as_secs_f64() * 1e3,
    })
}

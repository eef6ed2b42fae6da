//! The yardstick of the arm objective: the exact grid DP on the objective made additive.
//!
//! The colony scores a path by its length, its point costs and the angle of the *composed*
//! predicted base rotation, which is not a sum of per-move terms. Made additive — every
//! move costs its length + its point cost + weight · |θ| of its own predicted rotation
//! ([`spacearm_core::colony::ArmCosts::move_rotation`]) — the problem is a shortest path
//! on the layered grid, solved exactly plane by plane (the paths go one plane per move, so
//! one forward pass in plane order relaxes every move once). Σ|θ_k| bounds |Θ| from above
//! (the triangle inequality on rotations), so it penalises motions whose rotations would
//! cancel: the comparison in docs/armplan.md shows what the colony's whole-path score gains.

use super::HostArmCosts;
use crate::planner::Prepared;

/// The additive DP's path (moves from the start) with the arm terms (point cost and
/// weighted rotation) scaled by `arm_scale`, or `None` when the goal is unreachable.
pub fn additive_optimum(
    p: &Prepared,
    costs: &HostArmCosts,
    weight_per_rad: f64,
    arm_scale: f64,
) -> Option<Vec<u8>> {
    let grid = &p.grid;
    let frame = grid.frame()?;
    let n = frame.len() as usize;
    let mut best = vec![f64::INFINITY; n];
    let mut from: Vec<Option<(u32, u8)>> = vec![None; n];
    let start = grid.start();
    *best.get_mut(start as usize)? = 0.0;
    for plane in 0..frame.dims()[0] {
        for g in frame.plane_range(plane) {
            let here = best[g as usize];
            if !here.is_finite() {
                continue;
            }
            let mask = grid.mask(g);
            for o in 0..grid.offsets().count() {
                if mask >> o & 1 == 0 {
                    continue;
                }
                let t = grid.target(g, o);
                let th = costs.move_rotation(grid, g, o as u8);
                let rot = th.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>().sqrt();
                let arm = costs.point_cost(grid, t) + weight_per_rad * rot;
                let c = here + grid.offsets().exact(o) + arm_scale * arm;
                if let Some(b) = best.get_mut(t as usize) {
                    if c < *b {
                        *b = c;
                        from[t as usize] = Some((g, o as u8));
                    }
                }
            }
        }
    }
    let mut moves = Vec::new();
    let mut at = grid.goal();
    while at != start {
        let (prev, o) = (*from.get(at as usize)?)?;
        moves.push(o);
        at = prev;
    }
    moves.reverse();
    Some(moves)
}

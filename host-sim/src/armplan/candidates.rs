//! The candidate paths the tracker checks: one path's figures from the arm table, the list
//! of distinct paths met, and the moves of a path given by its points.

use super::HostArmCosts;
use crate::planner::Prepared;

/// One candidate path.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Moves from the start.
    pub moves: Vec<u8>,
    /// Exact length (scene units).
    pub length: f64,
    /// Arm score beyond the length ([`spacearm_core::colony::ArmCosts::extra`]).
    pub extra: f64,
    /// Predicted composed base rotation from the disturbance maps (deg).
    pub map_rotation_deg: f64,
    /// The look-ahead's predicted final drift (deg), when checked and feasible.
    pub look_ahead_deg: Option<f64>,
    /// The final drift (deg) of the tracker at the tracking period from the look-ahead's
    /// start posture, when checked and clear.
    pub tracked_deg: Option<f64>,
    /// Whether this is the length objective's own path.
    pub is_length_plan: bool,
    /// Whether this is the shortest path (the grid optimum).
    pub is_shortest: bool,
}

/// Appends the paths of `more` not yet in `met`.
pub(super) fn push_distinct(met: &mut Vec<Vec<u8>>, more: impl IntoIterator<Item = Vec<u8>>) {
    for c in more {
        if !met.contains(&c) {
            met.push(c);
        }
    }
}

/// Orders optional drifts, none last.
pub(super) trait OptCmp {
    fn total_cmp_opt(&self, other: &Self) -> std::cmp::Ordering;
}

impl OptCmp for Option<f64> {
    fn total_cmp_opt(&self, other: &Self) -> std::cmp::Ordering {
        self.unwrap_or(f64::INFINITY)
            .total_cmp(&other.unwrap_or(f64::INFINITY))
    }
}

/// The figures of the path `moves` (not yet checked by the look-ahead or the tracker).
pub(super) fn candidate(
    p: &Prepared,
    costs: &HostArmCosts,
    moves: &[u8],
    is_length_plan: bool,
) -> Candidate {
    let length = spacearm_core::path::exact_length(&p.grid, moves);
    let q = costs.rotation(&p.grid, moves);
    Candidate {
        moves: moves.to_vec(),
        length,
        extra: costs.extra(&p.grid, moves),
        map_rotation_deg: f64::from(spacearm_core::colony::rotation_angle(&q)).to_degrees(),
        look_ahead_deg: None,
        tracked_deg: None,
        is_length_plan,
        is_shortest: false,
    }
}

/// The offsets of a path given by its points.
pub(super) fn moves_of(p: &Prepared, points: &[u32]) -> Vec<u8> {
    points
        .windows(2)
        .filter_map(|w| {
            (0..p.grid.offsets().count())
                .find(|&o| p.grid.target(w[0], o) == w[1] && p.grid.mask(w[0]) >> o & 1 == 1)
                .map(|o| o as u8)
        })
        .collect()
}

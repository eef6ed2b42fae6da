//! The exact grid optimum: dynamic programming over the planes (SPEC §2).
//!
//! The grid is a layered DAG (every move goes from plane i to plane i+1), so the shortest
//! valid path is one backward sweep: the cost-to-goal of a live point is the minimum over
//! its feasible moves of the move's exact length plus the target's cost. O(live × window),
//! no recursion, no priority queue. It is the yardstick for every colony and a planner in
//! its own right. [`TimedOptimum`] is its counterpart in time, against moving obstacles.

mod timed;
#[cfg(test)]
mod timed_tests;

pub use timed::TimedOptimum;

mod corridors;

pub use corridors::{CorridorConfig, Corridors, MAX_VIA};

use crate::frame::Frame;
use crate::grid::Grid;
use crate::path::GridPath;
use core::fmt;
use heapless::Vec;

/// Why no optimum was produced.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimumError {
    /// The grid has not been built.
    GridNotBuilt,
    /// No valid path exists.
    Unreachable,
    /// The path has more points than the capacity `M` of the result.
    PathTooLong,
    /// The scratch is too small: a [`GridOptimum`]'s or [`Corridors`]' for the grid's
    /// points, a [`TimedOptimum`]'s for the live points × the horizon.
    ScratchTooSmall,
    /// A timed origin is not a live point (or is the goal).
    Origin,
}

impl fmt::Display for OptimumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptimumError::GridNotBuilt => write!(f, "the grid has not been built"),
            OptimumError::Unreachable => write!(f, "the goal is unreachable from the start"),
            OptimumError::PathTooLong => write!(f, "the path exceeds the result capacity"),
            OptimumError::ScratchTooSmall => {
                write!(f, "the scratch is too small for the grid or the horizon")
            }
            OptimumError::Origin => write!(f, "the origin is not a live point"),
        }
    }
}

impl core::error::Error for OptimumError {}

/// Scratch storage for the sweep: a cost and a choice per grid point (capacity `N`, the
/// grid's point capacity `P`). Indexed by the dense point itself, not by its live rank: the
/// sweep then reads a move's target cost with one load instead of a rank (a popcount) per
/// move, which was a third of the sweep's instructions; the cost is `N − L` unused entries.
#[derive(Clone, Debug)]
pub struct GridOptimum<const N: usize> {
    cost: [f64; N],
    choice: [u8; N],
}

impl<const N: usize> GridOptimum<N> {
    /// Empty scratch; `const` so it can be a `static`.
    pub const fn new() -> Self {
        GridOptimum {
            cost: [0.0; N],
            choice: [0; N],
        }
    }

    /// The shortest valid path of `grid` (ties: the lowest offset at each point).
    /// [`OptimumError::ScratchTooSmall`] when the grid has more than `N` points.
    pub fn solve<
        const P: usize,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
        const M: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Result<GridPath<M>, OptimumError> {
        let frame = *grid.frame().ok_or(OptimumError::GridNotBuilt)?;
        let planes = frame.dims()[0];
        self.sweep(grid, &frame)?;
        let start = grid.start();
        if !grid.is_live(start) {
            return Err(OptimumError::Unreachable);
        }
        let mut moves: Vec<u8, M> = Vec::new();
        let mut at = start;
        for _ in 1..planes {
            let o = self.choice.get(at as usize).copied().unwrap_or(0);
            moves.push(o).map_err(|_| OptimumError::PathTooLong)?;
            at = grid.target(at, usize::from(o));
            if !grid.is_live(at) {
                return Err(OptimumError::Unreachable);
            }
        }
        GridPath::from_moves(grid, &moves).ok_or(OptimumError::PathTooLong)
    }

    /// The backward sweep: the cost to the goal and the best move of every live point
    /// (infinite cost at every other point of the frame).
    fn sweep<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        frame: &Frame,
    ) -> Result<(), OptimumError> {
        let points = self
            .cost
            .get_mut(..frame.len() as usize)
            .ok_or(OptimumError::ScratchTooSmall)?;
        points.iter_mut().for_each(|c| *c = f64::INFINITY);
        let goal = grid.goal();
        for i in (0..frame.dims()[0]).rev() {
            for g in frame.plane_range(i) {
                if !grid.is_live(g) {
                    continue;
                }
                let (c, o) = if g == goal {
                    (0.0, 0)
                } else {
                    self.best_move(grid, g)
                };
                if let (Some(cs), Some(ch)) = (
                    self.cost.get_mut(g as usize),
                    self.choice.get_mut(g as usize),
                ) {
                    *cs = c;
                    *ch = o;
                }
            }
        }
        Ok(())
    }

    /// Cheapest feasible move from live `g` (strictly smaller wins, so ties keep the lowest
    /// offset). Infinite cost when the point has no move, which a live point never has; a
    /// target that is not live costs infinity (the sweep's initial value), so it never wins.
    #[inline]
    fn best_move<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
        &self,
        grid: &Grid<P, L, W, S, B>,
        g: u32,
    ) -> (f64, u8) {
        let mut best = (f64::INFINITY, 0u8);
        grid.for_each_move(g, |o| {
            let t = grid.target(g, o);
            let c = grid.offsets().exact(o)
                + self.cost.get(t as usize).copied().unwrap_or(f64::INFINITY);
            if c < best.0 {
                best = (c, o as u8);
            }
        });
        best
    }
}

impl<const N: usize> Default for GridOptimum<N> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Heuristic;
    use crate::reference::testing::{open_grid, open_params};
    use crate::reference::{SmallGrid, SmallOptimum, SmallPath};

    extern crate std;
    use std::boxed::Box;

    fn open_scene(start: [f64; 3], goal: [f64; 3]) -> Box<SmallGrid> {
        open_grid(
            open_params([6.0, 4.0, 4.0], [1, 1], start, goal),
            Heuristic::Ratio,
        )
    }

    #[test]
    fn open_space_optimum_is_straight_or_shortest_staircase() {
        let mut dp = Box::new(SmallOptimum::new());
        let g = open_scene([0., 2., 2.], [6., 2., 2.]);
        let p: SmallPath = dp.solve(&g).unwrap();
        assert_eq!(p.length(), 6.0);
        // Gaining 2 rows and 1 column over 6 moves (window 1): one (1,1,1) move, one (1,1,0)
        // and four straight, sqrt 3 + sqrt 2 + 4 = 7.146, beats 2·sqrt 2 + sqrt 2 + 3 = 7.243.
        let g = open_scene([0., 0., 0.], [6., 2., 1.]);
        let p: SmallPath = dp.solve(&g).unwrap();
        let want = 3.0_f64.sqrt() + 2.0_f64.sqrt() + 4.0;
        assert!((p.length() - want).abs() < 1e-12, "{}", p.length());
    }

    #[test]
    fn scratch_is_reusable_across_grids() {
        let mut dp = Box::new(SmallOptimum::new());
        let a = open_scene([0., 0., 0.], [6., 3., 3.]);
        let b = open_scene([0., 2., 2.], [6., 2., 2.]);
        let first: SmallPath = dp.solve(&a).unwrap();
        let _: SmallPath = dp.solve(&b).unwrap();
        let again: SmallPath = dp.solve(&a).unwrap();
        assert_eq!(first, again);
        assert_eq!(first.length(), 6.0 * 1.0 + 3.0 * (3.0_f64.sqrt() - 1.0));
    }

    #[test]
    fn path_capacity_is_checked() {
        let g = open_scene([0., 0., 0.], [6., 0., 0.]);
        let mut dp = Box::new(SmallOptimum::new());
        assert_eq!(
            dp.solve::<_, _, _, _, _, 6>(&g).err(),
            Some(OptimumError::PathTooLong)
        );
        assert!(dp.solve::<_, _, _, _, _, 7>(&g).is_ok());
    }
}

//! Distinct corridors of the grid (issue 19): the best path through every live point, and
//! the best paths of the few corridors that are locally best, as starts for the smoother.
//!
//! The smoother keeps the corridor (homotopy class) of its input, and the shortest grid path
//! is not always in the corridor of the shortest smooth path. One backward sweep (the DP's
//! cost-to-goal `G`) and one forward sweep (cost-from-start `F`) give, for every live point
//! `g`, the length `F(g) + G(g)` of the best path through it. In a plane, the points where
//! that length is least within a neighbourhood are the corridors' *via points*: one per way
//! through the plane (left of an obstacle, right of it, over it). The best path through each,
//! kept when it is at least `apart` cells from every path kept before it at some plane, is
//! one candidate per corridor: the k best distinct DP paths. O(live × window) per sweep, no
//! recursion, every loop bounded by the grid.
//!
//! This file holds the two sweeps and what they answer for one point (through-length, path
//! through it, the optimum's path); `via.rs` picks the via points and the distinct corridors
//! from those answers.

use super::{GridOptimum, OptimumError};
use crate::grid::Grid;
use crate::path::GridPath;
use heapless::Vec;

#[cfg(test)]
mod tests;
mod via;

pub use via::{CorridorConfig, MAX_VIA};

/// Scratch of the forward sweep over `N` grid points (the grid's point capacity, indexed by
/// the point as a [`GridOptimum`] is); the backward sweep is a [`GridOptimum`]'s.
/// [`Corridors::sweep`] runs both and returns a [`Swept`] that borrows the grid and both
/// scratches, so its answers always belong together.
#[derive(Clone, Debug)]
pub struct Corridors<const N: usize> {
    from_start: [f64; N],
    /// The offset of the last move of the best path from the start to each point.
    pred: [u8; N],
}

/// Both sweeps of one grid: through-lengths, paths through points, corridors.
#[derive(Clone, Copy, Debug)]
pub struct Swept<
    'a,
    const N: usize,
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
> {
    grid: &'a Grid<P, L, W, S, B>,
    to_goal: &'a GridOptimum<N>,
    fw: &'a Corridors<N>,
    optimum: f64,
}

impl<const N: usize> Corridors<N> {
    /// Empty scratch; `const` so it can be a `static`.
    pub const fn new() -> Self {
        Corridors {
            from_start: [0.0; N],
            pred: [0; N],
        }
    }

    /// The backward sweep into `dp` and the forward sweep into `self`.
    /// [`OptimumError::ScratchTooSmall`] when the grid has more than `N` points.
    pub fn sweep<
        'a,
        const P: usize,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &'a mut self,
        dp: &'a mut GridOptimum<N>,
        grid: &'a Grid<P, L, W, S, B>,
    ) -> Result<Swept<'a, N, P, L, W, S, B>, OptimumError> {
        let frame = *grid.frame().ok_or(OptimumError::GridNotBuilt)?;
        dp.sweep(grid, &frame)?;
        // Only the frame's entries: a host-sized scratch is mostly never touched.
        self.from_start
            .get_mut(..frame.len() as usize)
            .ok_or(OptimumError::ScratchTooSmall)?
            .iter_mut()
            .for_each(|c| *c = f64::INFINITY);
        let start = grid.start();
        if !grid.is_live(start) {
            return Err(OptimumError::Unreachable);
        }
        if let Some(c) = self.from_start.get_mut(start as usize) {
            *c = 0.0;
        }
        for i in 0..frame.dims()[0].saturating_sub(1) {
            for g in frame.plane_range(i) {
                self.relax_from(grid, g);
            }
        }
        let mut swept = Swept {
            grid,
            to_goal: dp,
            fw: self,
            optimum: f64::INFINITY,
        };
        swept.optimum = swept.through(grid.start()).unwrap_or(f64::INFINITY);
        if !swept.optimum.is_finite() {
            return Err(OptimumError::Unreachable);
        }
        Ok(swept)
    }

    /// Forward relaxation of every move out of live `g` (strictly shorter wins, so ties keep
    /// the lowest source index, then the lowest offset). Only live points are reached: the
    /// start is live and a move's target is skipped unless it is.
    #[inline]
    fn relax_from<
        const P: usize,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        g: u32,
    ) {
        let here = self
            .from_start
            .get(g as usize)
            .copied()
            .unwrap_or(f64::INFINITY);
        if !here.is_finite() {
            return;
        }
        grid.for_each_move(g, |o| {
            let t = grid.target(g, o);
            if !grid.is_live(t) {
                return;
            }
            let c = here + grid.offsets().exact(o);
            if let (Some(f), Some(p)) = (
                self.from_start.get_mut(t as usize),
                self.pred.get_mut(t as usize),
            ) {
                if c < *f {
                    *f = c;
                    *p = o as u8;
                }
            }
        });
    }
}

impl<const N: usize> Default for Corridors<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Swept<'_, N, P, L, W, S, B>
{
    /// The grid optimum's length.
    pub fn optimum(&self) -> f64 {
        self.optimum
    }

    /// The grid optimum's path from these sweeps: [`GridOptimum::solve`]'s path (the
    /// backward sweep's choices from the start), without a third sweep for it.
    pub fn optimum_path<const M: usize>(&self) -> Result<GridPath<M>, OptimumError> {
        let moves = self.path_through::<M>(self.grid.start())?;
        GridPath::from_moves(self.grid, &moves).ok_or(OptimumError::PathTooLong)
    }

    /// Length of the best valid path through grid point `g` (`None` if `g` is not live).
    pub fn through(&self, g: u32) -> Option<f64> {
        if !self.grid.is_live(g) {
            return None;
        }
        let i = g as usize;
        Some(self.fw.from_start.get(i)? + self.to_goal.cost.get(i)?)
    }

    /// The moves of the best path through live `g`: start to `g` by the forward sweep's
    /// choices, `g` to the goal by the backward sweep's.
    pub fn path_through<const M: usize>(&self, g: u32) -> Result<Vec<u8, M>, OptimumError> {
        let grid = self.grid;
        let frame = grid.frame().ok_or(OptimumError::GridNotBuilt)?;
        let moves = frame.dims()[0].saturating_sub(1) as usize;
        let plane = frame.coord(g)[0] as usize;
        let mut out: Vec<u8, M> = Vec::new();
        out.resize(moves, 0)
            .map_err(|_| OptimumError::PathTooLong)?;
        let mut at = g;
        for m in (0..plane.min(moves)).rev() {
            if !grid.is_live(at) {
                return Err(OptimumError::Unreachable);
            }
            let o = self.fw.pred.get(at as usize).copied().unwrap_or(0);
            if let Some(slot) = out.get_mut(m) {
                *slot = o;
            }
            at = at.wrapping_add_signed(grid.offsets().delta(usize::from(o)).wrapping_neg());
        }
        if at != grid.start() {
            return Err(OptimumError::Unreachable);
        }
        at = g;
        for m in plane..moves {
            if !grid.is_live(at) {
                return Err(OptimumError::Unreachable);
            }
            let o = self.to_goal.choice.get(at as usize).copied().unwrap_or(0);
            if let Some(slot) = out.get_mut(m) {
                *slot = o;
            }
            at = grid.target(at, usize::from(o));
        }
        if at != grid.goal() {
            return Err(OptimumError::Unreachable);
        }
        Ok(out)
    }
}

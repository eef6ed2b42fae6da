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

use super::{GridOptimum, OptimumError};
use crate::grid::Grid;
use crate::path::GridPath;
use heapless::Vec;

/// Via points examined per call of [`Corridors::distinct`] (the shortest first).
pub const MAX_VIA: usize = 96;

/// Scratch of the forward sweep over `N` grid points (the grid's point capacity, indexed by
/// the point as a [`GridOptimum`] is); the backward sweep is a [`GridOptimum`]'s. [`Corridors::sweep`] runs both and returns a [`Swept`]
/// that borrows the grid and both scratches, so its answers always belong together.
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

/// How [`Corridors::distinct`] picks corridors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CorridorConfig {
    /// A via point's through-length is the least of its plane within this Chebyshev radius
    /// (cross-section cells).
    pub radius: u32,
    /// Only via points whose through-length is at most `(1 + slack)` × the optimum.
    pub slack: f64,
    /// A kept path is at least this many cells (Chebyshev, in the cross-section) from every
    /// earlier kept path at some plane.
    pub apart: u32,
}

impl CorridorConfig {
    /// The project's default (measured on the random tuning scenes, README).
    pub const fn new() -> Self {
        CorridorConfig {
            radius: 1,
            slack: 0.06,
            apart: 3,
        }
    }
}

impl Default for CorridorConfig {
    fn default() -> Self {
        Self::new()
    }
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

    /// The via points: live points of the interior planes whose through-length is within
    /// `config.slack` of the optimum and the least within `config.radius` of them in their
    /// plane (ties to the lowest index), the shortest [`MAX_VIA`] by through-length (ties:
    /// lowest index).
    pub fn via_points(&self, config: &CorridorConfig) -> Vec<(f64, u32), MAX_VIA> {
        let grid = self.grid;
        let mut out: Vec<(f64, u32), MAX_VIA> = Vec::new();
        let Some(frame) = grid.frame() else {
            return out;
        };
        let limit = self.optimum * (1.0 + config.slack);
        for i in 1..frame.dims()[0].saturating_sub(1) {
            for g in frame.plane_range(i) {
                let Some(t) = self.through(g).filter(|t| *t <= limit) else {
                    continue;
                };
                if !self.least_near(g, t, config.radius) {
                    continue;
                }
                let pos = out.iter().position(|(u, _)| t < *u).unwrap_or(out.len());
                if pos < MAX_VIA {
                    if out.is_full() {
                        out.pop();
                    }
                    let _ = out.insert(pos, (t, g));
                }
            }
        }
        out
    }

    /// Whether no live point of `g`'s plane within `radius` cells is strictly shorter
    /// through, or as short with a lower index.
    fn least_near(&self, g: u32, t: f64, radius: u32) -> bool {
        let Some(frame) = self.grid.frame() else {
            return false;
        };
        let [i, row, col] = frame.coord(g);
        let r = radius as i64;
        for dr in -r..=r {
            for dc in -r..=r {
                let (Ok(rr), Ok(cc)) = (
                    u32::try_from(row as i64 + dr),
                    u32::try_from(col as i64 + dc),
                ) else {
                    continue;
                };
                let Some(h) = frame.index([i, rr, cc]) else {
                    continue;
                };
                if h == g {
                    continue;
                }
                if let Some(u) = self.through(h) {
                    if u < t || (u == t && h < g) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Up to `K` distinct corridors' best paths (moves), shortest first: the best path
    /// through each via point, kept when it is at least `config.apart` cells from every path
    /// kept before it at some plane. The first is a grid optimum.
    pub fn distinct<const K: usize, const M: usize>(
        &self,
        config: &CorridorConfig,
    ) -> Vec<Vec<u8, M>, K> {
        let mut kept: Vec<Vec<u8, M>, K> = Vec::new();
        for (_, g) in self.via_points(config) {
            if kept.is_full() {
                break;
            }
            let Ok(path) = self.path_through::<M>(g) else {
                continue;
            };
            if kept
                .iter()
                .all(|k| farthest_apart(self.grid, k, &path) >= config.apart)
            {
                let _ = kept.push(path);
            }
        }
        kept
    }
}

/// The largest cross-section Chebyshev distance, in cells, between two move sequences'
/// points on the same plane.
fn farthest_apart<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    grid: &Grid<P, L, W, S, B>,
    a: &[u8],
    b: &[u8],
) -> u32 {
    let (mut pa, mut pb) = (grid.start(), grid.start());
    let mut far = 0;
    for (oa, ob) in a.iter().zip(b) {
        pa = grid.target(pa, usize::from(*oa));
        pb = grid.target(pb, usize::from(*ob));
        let (ca, cb) = (grid.coord(pa), grid.coord(pb));
        far = far.max(ca[1].abs_diff(cb[1]).max(ca[2].abs_diff(cb[2])));
    }
    far
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Heuristic;
    use crate::path::exact_length;
    use crate::reference::{
        SMALL_MOVES, SMALL_POINTS, SmallGrid, SmallOptimum, SmallPath, paper_scene,
    };

    extern crate std;
    use std::boxed::Box;

    #[test]
    fn through_lengths_paths_and_corridors_agree_with_the_optimum() {
        let mut g = Box::new(SmallGrid::new());
        g.build(&paper_scene().unwrap(), Heuristic::Ratio).unwrap();
        let mut solo = Box::new(SmallOptimum::new());
        let best: SmallPath = solo.solve(&g).unwrap();
        let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
        let mut fw = Box::new(Corridors::new());
        let swept = fw.sweep(&mut dp, &g).unwrap();
        // The swept scratch gives the optimum's own path, bit for bit.
        let again: SmallPath = swept.optimum_path().unwrap();
        assert_eq!(again.points(), best.points());
        assert_eq!(again.length().to_bits(), best.length().to_bits());
        // The sweep adds from the goal back, a path's length from the start on.
        assert!((swept.optimum() - best.length()).abs() <= 1e-12 * best.length());
        // Every point of the optimum is passed by a path of the optimum's length, and the
        // best path through any live point has the length the sweeps say.
        for &p in best.points() {
            let t = swept.through(p).unwrap();
            assert!((t - best.length()).abs() <= 1e-12 * t, "{t}");
        }
        let frame = *g.frame().unwrap();
        for p in frame.plane_range(9).step_by(7) {
            let Some(t) = swept.through(p) else { continue };
            let moves = swept.path_through::<SMALL_MOVES>(p).unwrap();
            let path: SmallPath = GridPath::from_moves(&g, &moves).unwrap();
            assert!(path.points().contains(&p));
            assert!((exact_length(&g, &moves) - t).abs() <= 1e-12 * t);
            assert!(t >= best.length() * (1.0 - 1e-12));
        }
        let kept = swept.distinct::<6, SMALL_MOVES>(&CorridorConfig::new());
        assert!(
            kept.len() >= 2,
            "the paper scene has more than one corridor"
        );
        assert_eq!(kept[0].as_slice(), &best_moves(&g, &best)[..]);
        for (i, a) in kept.iter().enumerate() {
            let l = exact_length(&g, a);
            assert!(l <= best.length() * 1.06 + 1e-9);
            for b in &kept[..i] {
                assert!(farthest_apart(&g, a, b) >= 3);
            }
        }
    }

    fn best_moves(g: &SmallGrid, p: &SmallPath) -> std::vec::Vec<u8> {
        p.points()
            .windows(2)
            .map(|w| {
                (0..g.offsets().count())
                    .find(|&o| g.target(w[0], o) == w[1])
                    .unwrap() as u8
            })
            .collect()
    }
}

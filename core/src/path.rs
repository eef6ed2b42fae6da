//! Paths on the grid, their exact length and their stable hash (SPEC §5).
//!
//! A colony stores paths as one offset index per move (a byte each); this module turns
//! them into dense point indices, world points and the digest that the simulator and the
//! firmware both print.

use crate::grid::Grid;
use core::hash::Hasher;
use heapless::Vec;

/// A start-to-goal path: one dense grid index per plane, and its exact length.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath<const N: usize> {
    points: Vec<u32, N>,
    length: f64,
}

impl<const N: usize> GridPath<N> {
    /// Walks `moves` (offset indices) from the grid's start. `None` when a move is not a
    /// feasible one or the path does not end at the goal: callers can never hand out an
    /// invalid path by accident.
    pub fn from_moves<const P: usize, const L: usize, const W: usize>(
        grid: &Grid<P, L, W>,
        moves: &[u8],
    ) -> Option<Self> {
        let mut points: Vec<u32, N> = Vec::new();
        let mut at = grid.start();
        points.push(at).ok()?;
        for &o in moves {
            if grid.mask(at) & (1u64 << (o & 63)) == 0 || usize::from(o) >= 64 {
                return None;
            }
            at = grid.target(at, usize::from(o));
            points.push(at).ok()?;
        }
        if at != grid.goal() {
            return None;
        }
        Some(GridPath {
            points,
            length: exact_length(grid, moves),
        })
    }

    /// Dense grid indices, start first, goal last.
    pub fn points(&self) -> &[u32] {
        &self.points
    }

    /// Euclidean length: the sum of the exact move lengths, in path order.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The stable digest of SPEC §5: 64-bit FNV-1a over, for every point in order, its
    /// plane, row and column as little-endian `u32`, then the length's IEEE-754 bits as a
    /// little-endian `u64`. Printed as 16 lowercase hex digits.
    pub fn hash<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
    ) -> u64 {
        let mut h = fnv::FnvHasher::default();
        for &g in &self.points {
            for c in grid.coord(g) {
                h.write(&c.to_le_bytes());
            }
        }
        h.write(&self.length.to_bits().to_le_bytes());
        h.finish()
    }
}

/// Exact length of a move sequence: a left fold of per-offset lengths (no square roots).
pub fn exact_length<const P: usize, const L: usize, const W: usize>(
    grid: &Grid<P, L, W>,
    moves: &[u8],
) -> f64 {
    moves
        .iter()
        .fold(0.0, |acc, &o| acc + grid.offsets().exact(usize::from(o)))
}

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
    pub fn from_moves<
        const P: usize,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        grid: &Grid<P, L, W, S, B>,
        moves: &[u8],
    ) -> Option<Self> {
        let mut points: Vec<u32, N> = Vec::new();
        let mut at = grid.start();
        points.push(at).ok()?;
        for &o in moves {
            if !grid.has_move(at, usize::from(o)) {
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
    pub fn hash<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
        &self,
        grid: &Grid<P, L, W, S, B>,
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
pub fn exact_length<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    grid: &Grid<P, L, W, S, B>,
    moves: &[u8],
) -> f64 {
    moves
        .iter()
        .fold(0.0, |acc, &o| acc + grid.offsets().exact(usize::from(o)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Heuristic;
    use crate::reference::testing::paper_grid;
    use crate::reference::{SmallGrid, SmallPath};

    extern crate std;

    /// A path along the grid's own feasible moves: `first` from the start, then the lowest
    /// set bit each time (live points always have one).
    fn greedy(g: &SmallGrid, first: Option<u8>) -> std::vec::Vec<u8> {
        let mut at = g.start();
        let mut moves = std::vec::Vec::new();
        while at != g.goal() {
            let o = match (moves.is_empty(), first) {
                (true, Some(o)) => usize::from(o),
                _ => g.mask(at).trailing_zeros() as usize,
            };
            assert!(g.mask(at) & (1 << o) != 0, "infeasible move");
            moves.push(o as u8);
            at = g.target(at, o);
        }
        moves
    }

    fn lowest_moves(g: &SmallGrid) -> Option<std::vec::Vec<u8>> {
        Some(greedy(g, None))
    }

    #[test]
    fn from_moves_accepts_feasible_paths_and_rejects_others() {
        let g = paper_grid(Heuristic::Ratio);
        let moves = lowest_moves(&g).unwrap();
        assert_eq!(moves.len(), 20);
        let p = SmallPath::from_moves(&g, &moves).unwrap();
        assert_eq!(p.points().len(), 21);
        assert_eq!((p.points()[0], p.points()[20]), (g.start(), g.goal()));
        let sum: f64 = moves
            .iter()
            .map(|&o| g.offsets().exact(usize::from(o)))
            .sum();
        assert_eq!(p.length(), sum);
        // Too short: does not end at the goal.
        assert!(SmallPath::from_moves(&g, &moves[..19]).is_none());
        // An offset outside every mask.
        let mut bad = moves.clone();
        bad[0] = 63;
        assert!(SmallPath::from_moves(&g, &bad).is_none());
        // An infeasible offset from the start: one whose bit is clear.
        let m = g.mask(g.start());
        if let Some(o) = (0..g.offsets().count()).find(|o| m & (1 << o) == 0) {
            bad[0] = o as u8;
            assert!(SmallPath::from_moves(&g, &bad).is_none());
        }
        // A capacity too small for the path.
        assert!(GridPath::<20>::from_moves(&g, &moves).is_none());
    }

    #[test]
    fn hash_is_fnv1a_of_coordinates_then_length_bits() {
        let g = paper_grid(Heuristic::Ratio);
        let p = SmallPath::from_moves(&g, &lowest_moves(&g).unwrap()).unwrap();
        // FNV-1a 64, written out here rather than taken from the fnv crate.
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for b in bytes {
                h ^= u64::from(*b);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        for &pt in p.points() {
            for c in g.coord(pt) {
                eat(&c.to_le_bytes());
            }
        }
        eat(&p.length().to_bits().to_le_bytes());
        assert_eq!(p.hash(&g), h);
        // The hash sees every point: a path that differs in its first move hashes differently.
        let m = g.mask(g.start());
        let second = (0..64u8).filter(|o| m & (1u64 << o) != 0).nth(1).unwrap();
        let q = SmallPath::from_moves(&g, &greedy(&g, Some(second))).unwrap();
        assert_ne!(q.points(), p.points());
        assert_ne!(q.hash(&g), p.hash(&g));
    }
}

//! Using the population: smooth the best few distinct grid paths and keep the shortest.
//!
//! Smoothing is local: it keeps the corridor of its input. The colony's ants (and the grid
//! optimum) offer paths in several corridors, and the shortest grid path is not always in
//! the corridor of the shortest smoothed path. [`smooth_best_of`] ranks candidate move
//! sequences by exact grid length, drops duplicates, smooths the `K` shortest and returns
//! the shortest result (ties: the better-ranked input).

use super::{SmoothConfig, SmoothError, Smoothed, smooth};
use crate::grid::Grid;
use crate::path::exact_length;
use crate::scene::Scene;
use heapless::Vec;

/// World points of a move sequence walked from the grid's start (no feasibility check:
/// [`smooth`] checks the geometry itself and refuses an invalid path).
pub fn world_points<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
    const N: usize,
>(
    grid: &Grid<P, L, W, S, B>,
    moves: &[u8],
) -> Result<Vec<[f64; 3], N>, SmoothError> {
    let mut out: Vec<[f64; 3], N> = Vec::new();
    let mut at = grid.start();
    let w = grid.world(at);
    out.push([w.x, w.y, w.z])
        .map_err(|_| SmoothError::TooManyPoints)?;
    for &o in moves {
        at = grid.target(at, usize::from(o));
        let w = grid.world(at);
        out.push([w.x, w.y, w.z])
            .map_err(|_| SmoothError::TooManyPoints)?;
    }
    Ok(out)
}

/// Smooths the `K` shortest distinct move sequences among `candidates` (each walked from
/// the grid's start) and returns the shortest smoothed path with the rank (0-based, in
/// grid-length order) of the input it came from.
///
/// Sequences that are not valid grid paths (not ending at the goal, or blocked) are skipped;
/// when none is left the first error is returned ([`SmoothError::TooFewPoints`] for an
/// empty candidate list).
pub fn smooth_best_of<
    'm,
    const O: usize,
    const V: usize,
    const F: usize,
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
    const N: usize,
    const K: usize,
>(
    scene: &Scene<O, V, F>,
    grid: &Grid<P, L, W, S, B>,
    candidates: impl Iterator<Item = &'m [u8]>,
    config: &SmoothConfig,
) -> Result<(Smoothed<N>, usize), SmoothError> {
    // The K shortest distinct sequences, sorted by exact length (stable: earlier first).
    let mut top: Vec<(f64, &'m [u8]), K> = Vec::new();
    for moves in candidates {
        let len = exact_length(grid, moves);
        if top.iter().any(|(_, m)| *m == moves) {
            continue;
        }
        let pos = top.iter().position(|(l, _)| len < *l).unwrap_or(top.len());
        if pos >= K {
            continue;
        }
        if top.is_full() {
            top.pop();
        }
        let _ = top.insert(pos, (len, moves));
    }
    let mut best: Option<(Smoothed<N>, usize)> = None;
    let mut first_err = SmoothError::TooFewPoints;
    for (rank, (_, moves)) in top.iter().enumerate() {
        let pts = match world_points::<P, L, W, S, B, N>(grid, moves) {
            Ok(p) => p,
            Err(e) => {
                first_err = if rank == 0 { e } else { first_err };
                continue;
            }
        };
        let goal = grid.world(grid.goal());
        if pts.last() != Some(&[goal.x, goal.y, goal.z]) {
            continue;
        }
        match smooth::<O, V, F, N>(scene, &pts, config) {
            Ok(s) => {
                let better = best.as_ref().is_none_or(|(b, _)| s.length() < b.length());
                if better {
                    best = Some((s, rank));
                }
            }
            Err(e) => {
                first_err = if rank == 0 { e } else { first_err };
            }
        }
    }
    best.ok_or(first_err)
}

/// [`smooth_best_of`] with screening, for many candidates within the time of a few: every
/// candidate (up to `K`, shortest grid length first) is smoothed with `screen` rounds only,
/// and the shortest of those results is smoothed on with the remaining `config.rounds −
/// screen` rounds (from where it stands: the smoother takes any valid path). Returns it with
/// the rank of its input. With `screen >= config.rounds` this is [`smooth_best_of`].
pub fn smooth_screened<
    'm,
    const O: usize,
    const V: usize,
    const F: usize,
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
    const N: usize,
    const K: usize,
>(
    scene: &Scene<O, V, F>,
    grid: &Grid<P, L, W, S, B>,
    candidates: impl Iterator<Item = &'m [u8]>,
    config: &SmoothConfig,
    screen: u8,
) -> Result<(Smoothed<N>, usize), SmoothError> {
    let quick = SmoothConfig {
        rounds: screen.min(config.rounds),
        ..*config
    };
    let (best, rank) =
        smooth_best_of::<O, V, F, P, L, W, S, B, N, K>(scene, grid, candidates, &quick)?;
    let rest = SmoothConfig {
        rounds: config.rounds.saturating_sub(quick.rounds),
        ..*config
    };
    if rest.rounds == 0 {
        return Ok((best, rank));
    }
    let done = smooth::<O, V, F, N>(scene, best.points(), &rest)?;
    Ok((done, rank))
}

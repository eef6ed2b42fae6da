//! Running colonies and collecting everything a test compares.

use crate::P3;
use crate::bridge::world_points;
use spacearm_core::colony::{Colony, ColonyConfig, ColonyError, Kernel};
use spacearm_core::reference::{
    SMALL_ANTS, SMALL_ITERATIONS, SMALL_MOVES, SMALL_POINTS, SmallGrid, SmallPath,
};

/// A colony on [`SmallGrid`] with kernel `K`.
pub type SmallColonyOf<K> = Colony<K, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;

/// Everything observable about one finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Offset index of every move.
    pub moves: Vec<u8>,
    /// Best exact length.
    pub length: f64,
    /// Iteration of the best.
    pub iteration: u32,
    /// Best length after every iteration.
    pub history: Vec<f64>,
    /// The best path's world points.
    pub points: Vec<P3>,
    /// The best path's length as a `GridPath` reports it.
    pub path_length: f64,
    /// SPEC §5 hash of the best path.
    pub hash: u64,
}

impl Outcome {
    /// The outcome with every float replaced by its bits, for bit-exact comparison.
    pub fn bits(&self) -> (Vec<u8>, u64, u32, Vec<u64>, u64) {
        (
            self.moves.clone(),
            self.length.to_bits(),
            self.iteration,
            self.history.iter().map(|h| h.to_bits()).collect(),
            self.hash,
        )
    }
}

/// Reads the outcome of a finished (or partly run) colony.
pub fn outcome<K: Kernel>(c: &SmallColonyOf<K>, grid: &SmallGrid) -> Outcome {
    let best = c
        .best()
        .expect("a run of at least one iteration has a best path");
    let path: SmallPath = c
        .best_path(grid)
        .expect("the best path is a feasible grid path");
    Outcome {
        moves: best.moves.to_vec(),
        length: best.length,
        iteration: best.iteration,
        history: c.history().to_vec(),
        points: world_points(grid, &path),
        path_length: path.length(),
        hash: path.hash(grid),
    }
}

/// One complete run with `run`.
pub fn run<K: Kernel>(
    grid: &SmallGrid,
    cfg: &ColonyConfig,
    seed: u64,
) -> Result<Outcome, ColonyError> {
    let mut c: Box<SmallColonyOf<K>> = Box::new(Colony::new());
    c.start(grid, cfg, seed)?;
    c.run(grid)?;
    Ok(outcome(&c, grid))
}

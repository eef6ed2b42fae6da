//! What a colony reports: why it cannot go on, what a step did, and the best path so far.

use super::ConfigError;
use core::fmt;

/// Why a colony cannot start or continue.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColonyError {
    /// The grid has not been built.
    GridNotBuilt,
    /// No valid path from start to goal exists on this grid.
    Unreachable,
    /// The grid was rebuilt since [`Colony::start`](super::Colony::start).
    GridChanged,
    /// [`Colony::step`](super::Colony::step) before [`Colony::start`](super::Colony::start).
    NotStarted,
    /// A parameter is out of range.
    Config(ConfigError),
    /// More ants than the capacity `A`.
    TooManyAnts,
    /// More iterations than the capacity `I`.
    TooManyIterations,
    /// More moves per path than the capacity `N`, or more points than `P`.
    GridTooLarge,
    /// An internal invariant failed (a live point without a feasible move). Never expected;
    /// reported rather than panicking.
    Stuck,
    /// A timed run's origin is not a live point of the grid, is the goal, or leaves more
    /// moves than the capacity `N`.
    Origin,
    /// The moving-obstacle test is not timed for this grid (its offsets differ).
    NotTimed,
    /// A timed run's hold settings are out of range.
    Holds,
}

impl fmt::Display for ColonyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ColonyError::GridNotBuilt => write!(f, "the grid has not been built"),
            ColonyError::Unreachable => write!(f, "the goal is unreachable from the start"),
            ColonyError::GridChanged => write!(f, "the grid was rebuilt during the run"),
            ColonyError::NotStarted => write!(f, "the colony has not been started"),
            ColonyError::Config(e) => write!(f, "bad colony parameter: {e}"),
            ColonyError::TooManyAnts => write!(f, "more ants than the colony capacity"),
            ColonyError::TooManyIterations => write!(f, "more iterations than the capacity"),
            ColonyError::GridTooLarge => write!(f, "the grid exceeds the colony capacity"),
            ColonyError::Stuck => write!(f, "internal error: an ant found no feasible move"),
            ColonyError::Origin => write!(f, "the timed run's origin is not a live point"),
            ColonyError::NotTimed => write!(f, "the moving obstacles are not timed for this grid"),
            ColonyError::Holds => write!(f, "hold_share must be in [0, 1]"),
        }
    }
}

impl core::error::Error for ColonyError {}

/// What one [`Colony::step`](super::Colony::step) did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Iterations completed so far.
    pub iteration: u32,
    /// True when the configured number of iterations is done.
    pub done: bool,
    /// Exact length of the best path so far.
    pub best_length: f64,
}

/// The best path found so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Best<'a> {
    /// Offset index of every move, start to goal.
    pub moves: &'a [u8],
    /// Exact length.
    pub length: f64,
    /// Iteration (0-based) in which it was found.
    pub iteration: u32,
}

//! Why a grid could not be built: one variant per capacity or scene check, each naming the
//! limit it met, so a caller can report the number, not only the kind.

use core::fmt;

use super::DETOUR_LAMBDA_MAX;
use crate::scene::SceneError;

/// Why a grid could not be built.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridError {
    /// The scene's grid has more points than the capacity `P`.
    TooManyPoints {
        /// Points the scene needs.
        needed: u32,
        /// Capacity of this grid type.
        capacity: u32,
    },
    /// More live points than the capacity `L`.
    TooManyLivePoints {
        /// Live points the scene has.
        needed: u32,
        /// Capacity of this grid type.
        capacity: u32,
    },
    /// The window has more offsets than this grid type's mask holds.
    TooManyOffsets {
        /// Offsets of the scene's window, `(2a+1)·(2b+1)`.
        needed: u32,
        /// Capacity of this grid type.
        capacity: u32,
    },
    /// The scene's frame could not be made.
    Scene(SceneError),
    /// The [`Heuristic::Detour`] sharpness is not in (0, [`DETOUR_LAMBDA_MAX`]].
    Lambda,
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::TooManyPoints { needed, capacity } => write!(
                f,
                "grid too large: {needed} points, capacity {capacity} (coarser spacing or smaller bounds)"
            ),
            GridError::TooManyLivePoints { needed, capacity } => write!(
                f,
                "grid too large: {needed} live points, capacity {capacity}"
            ),
            GridError::TooManyOffsets { needed, capacity } => write!(
                f,
                "window too wide: {needed} offsets, capacity {capacity} (the move-mask width)"
            ),
            GridError::Scene(e) => write!(f, "{e}"),
            GridError::Lambda => write!(f, "detour sharpness must be in (0, {DETOUR_LAMBDA_MAX}]"),
        }
    }
}

impl core::error::Error for GridError {}

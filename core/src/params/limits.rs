//! Limits every layer checks against, defined once.

/// Default obstacle capacity of a [`crate::scene::Scene`].
pub const MAX_OBSTACLES: usize = 16;

/// Smallest spacing of a grid, in scene tolerances (`Aabb::tolerance`, 1e-9 of one plus the
/// bounds' longest side): closer grid points could not be told apart.
pub const MIN_SPACING_TOLERANCES: f64 = 10.0;

/// Most offsets the narrow grid's window may have, `(2a+1)·(2b+1)`: the width of its stored
/// move mask (7 bytes), the firmware's. A wide grid holds more (`Grid::MAX_OFFSETS`).
pub const MAX_OFFSETS: usize = 56;

/// Most offsets any scene's window may have: a path stores each move as a byte, so every
/// grid type numbers its offsets below 256. Which grid type holds a window is the grid's
/// check (`GridError::TooManyOffsets`).
pub const MAX_WINDOW_OFFSETS: usize = 255;

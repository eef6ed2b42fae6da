//! Limits every layer checks against, defined once.

/// Default obstacle capacity of a [`crate::scene::Scene`].
pub const MAX_OBSTACLES: usize = 16;

/// Smallest spacing of a grid, in scene tolerances (`Aabb::tolerance`, 1e-9 of one plus the
/// bounds' longest side): closer grid points could not be told apart.
pub const MIN_SPACING_TOLERANCES: f64 = 10.0;

/// Most offsets a window may have, `(2a+1)·(2b+1)`: the width of a grid's stored move mask
/// (7 bytes).
pub const MAX_OFFSETS: usize = 56;

//! Why a scene was refused, and which field of the scene file it is about.

use crate::frame::FrameError;
use crate::geometry::HullError;
use crate::params::{MAX_OBSTACLES, MAX_WINDOW_OFFSETS};
use core::fmt;

/// Which scene field an error is about; lets a file loader point at the right line.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneField {
    /// `grid.bounds`.
    Bounds,
    /// `grid.spacing`.
    Spacing,
    /// `grid.window`.
    Window,
    /// `grid.clearance`.
    Clearance,
    /// `grid.start`.
    Start,
    /// `grid.goal`.
    Goal,
    /// `obstacle[i]`.
    Obstacle(u8),
}

impl fmt::Display for SceneField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneField::Bounds => write!(f, "grid.bounds"),
            SceneField::Spacing => write!(f, "grid.spacing"),
            SceneField::Window => write!(f, "grid.window"),
            SceneField::Clearance => write!(f, "grid.clearance"),
            SceneField::Start => write!(f, "grid.start"),
            SceneField::Goal => write!(f, "grid.goal"),
            SceneField::Obstacle(i) => write!(f, "obstacle[{i}]"),
        }
    }
}

/// Why a scene was refused.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneError {
    /// A number is NaN or infinite.
    NonFinite(SceneField),
    /// A number is beyond [`crate::geometry::MAX_COORDINATE`] in magnitude, where the scene's arithmetic
    /// overflows or loses its tolerances.
    OutOfRange(SceneField),
    /// A spacing is below [`crate::params::MIN_SPACING_TOLERANCES`] scene tolerances: the grid could not
    /// tell neighbouring points apart.
    SpacingBelowResolution,
    /// The main axis holds a single plane (frame `"x"`).
    SinglePlane,
    /// `bounds.min` is not strictly below `bounds.max` on some axis.
    InvertedBounds,
    /// A spacing is not strictly positive.
    BadSpacing,
    /// A window component is zero: every component must allow at least one step.
    EmptyWindow,
    /// The window has more offsets than a path can number ([`MAX_WINDOW_OFFSETS`]).
    WindowTooLarge,
    /// Clearance is negative.
    NegativeClearance,
    /// Start lies outside the world bounds.
    StartOutOfBounds,
    /// Goal lies outside the world bounds.
    GoalOutOfBounds,
    /// Start and goal coincide.
    StartIsGoal,
    /// Start is not on plane 0 / a grid point (frame `"x"`).
    StartOffGrid,
    /// Goal is not on the last plane / a grid point (frame `"x"`).
    GoalOffGrid,
    /// Start lies inside (or on) the given inflated obstacle.
    StartInObstacle(u8),
    /// Goal lies inside (or on) the given inflated obstacle.
    GoalInObstacle(u8),
    /// More obstacles than the scene's capacity.
    TooManyObstacles,
    /// The given obstacle's vertex list is degenerate.
    Obstacle(u8, HullError),
    /// The grid would have more than 2³² points: no capacity could hold it.
    GridTooLarge,
}

impl SceneError {
    /// The field the error is about, for pointing at a line of a scene file.
    pub fn field(&self) -> SceneField {
        use SceneError::*;
        match *self {
            NonFinite(f) | OutOfRange(f) => f,
            SpacingBelowResolution | SinglePlane => SceneField::Spacing,
            InvertedBounds => SceneField::Bounds,
            BadSpacing => SceneField::Spacing,
            EmptyWindow | WindowTooLarge => SceneField::Window,
            NegativeClearance => SceneField::Clearance,
            StartOutOfBounds | StartIsGoal | StartOffGrid | StartInObstacle(_) => SceneField::Start,
            GoalOutOfBounds | GoalOffGrid | GoalInObstacle(_) => SceneField::Goal,
            TooManyObstacles => SceneField::Obstacle(MAX_OBSTACLES as u8),
            GridTooLarge => SceneField::Spacing,
            Obstacle(i, _) => SceneField::Obstacle(i),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use SceneError::*;
        match self {
            NonFinite(field) => write!(f, "{field}: a number is NaN or infinite"),
            // The bounds as text, not formatted floats: float formatting would add kilobytes
            // to the flight image (tests/tests/scene_errors.rs checks the text).
            OutOfRange(field) => write!(
                f,
                "{field}: a number is beyond ±1e12, where the scene's arithmetic loses its \
                 precision"
            ),
            SpacingBelowResolution => write!(
                f,
                "grid.spacing: below the scene's resolution, 10 times its tolerance of 1e-9 × \
                 (1 + the bounds' largest side): grid points that close cannot be told apart"
            ),
            SinglePlane => write!(f, "{}", FrameError::SinglePlane),
            InvertedBounds => write!(f, "grid.bounds: min must be below max on every axis"),
            BadSpacing => write!(f, "grid.spacing: every spacing must be positive"),
            EmptyWindow => write!(f, "grid.window: the window is empty (a component is 0)"),
            WindowTooLarge => write!(
                f,
                "grid.window: (2a+1)*(2b+1) must be at most {MAX_WINDOW_OFFSETS} offsets (a byte per move)"
            ),
            NegativeClearance => write!(f, "grid.clearance: must not be negative"),
            StartOutOfBounds => write!(f, "grid.start: outside the world bounds"),
            GoalOutOfBounds => write!(f, "grid.goal: outside the world bounds"),
            StartIsGoal => write!(
                f,
                "grid.start: equals the goal (within the scene tolerance, 1e-9 × (1 + the \
                 bounds' largest side))"
            ),
            StartOffGrid => write!(f, "{}", FrameError::StartOffGrid),
            GoalOffGrid => write!(f, "{}", FrameError::GoalOffGrid),
            StartInObstacle(i) => write!(f, "grid.start: inside inflated obstacle[{i}]"),
            GoalInObstacle(i) => write!(f, "grid.goal: inside inflated obstacle[{i}]"),
            TooManyObstacles => write!(f, "obstacle: more than the scene capacity"),
            Obstacle(i, e) => write!(f, "obstacle[{i}]: {e}"),
            GridTooLarge => write!(f, "{}", FrameError::GridTooLarge),
        }
    }
}

impl core::error::Error for SceneError {}

impl From<FrameError> for SceneError {
    fn from(e: FrameError) -> SceneError {
        match e {
            FrameError::StartOffGrid => SceneError::StartOffGrid,
            FrameError::GoalOffGrid => SceneError::GoalOffGrid,
            FrameError::GridTooLarge => SceneError::GridTooLarge,
            FrameError::SinglePlane => SceneError::SinglePlane,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_error_points_at_its_field() {
        use SceneError::*;
        let cases = [
            (NonFinite(SceneField::Goal), SceneField::Goal),
            (InvertedBounds, SceneField::Bounds),
            (BadSpacing, SceneField::Spacing),
            (EmptyWindow, SceneField::Window),
            (WindowTooLarge, SceneField::Window),
            (NegativeClearance, SceneField::Clearance),
            (StartOutOfBounds, SceneField::Start),
            (StartOffGrid, SceneField::Start),
            (StartInObstacle(2), SceneField::Start),
            (StartIsGoal, SceneField::Start),
            (GoalOffGrid, SceneField::Goal),
            (GoalInObstacle(1), SceneField::Goal),
            (Obstacle(4, HullError::Coplanar), SceneField::Obstacle(4)),
        ];
        for (e, f) in cases {
            assert_eq!(e.field(), f, "{e:?}");
        }
    }
}

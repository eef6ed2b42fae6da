//! Motion layer: moving obstacles and the timing of a plan (SPEC §8).
//!
//! Static obstacles stay in the static grid, built once. A moving obstacle is tested when a
//! plan is made, against its *predicted* motion: from the latest update, a translation at
//! the velocity the update reported ([`Movers::predict`]). A plan's time runs on a grid of
//! buckets ([`Timing`]): every departure is at a bucket boundary, every move takes the quintic
//! law's `T = 1.875·L/v` and rests to the next boundary, and a plan may hold at a waypoint for
//! whole buckets ([`TimedPlan`]).
//!
//! The test ([`Dynamic`], implemented by [`Movers`]) is conservative: in the obstacle's frame
//! the end-effector's relative motion during a move from `a` to `b` over `[t0, t1]` lies in
//! the parallelogram `{a + s·(b − a) − w·t : s ∈ [0, 1], t ∈ [t0, t1]}`; tested on four time
//! slices of the quintic law (each slice's progress range against its time range), each
//! against the inflated obstacle exactly, by clipping the parameter rectangle with the face
//! planes (`sweep`). A hold at `p` over `[t0, t1]` is the segment `p − w·[t0, t1]`. The unit
//! test `conservative_against_dense_sampling` (in `movers_tests.rs`) checks it against
//! dense sampling of the true motion. `f32` certificates with a proven error bound answer
//! most units first, without changing a verdict (`fast`).
//!
//! [`Track`] is an obstacle's true motion, velocity changes included (what the simulator and
//! a scripted ground station move it by); the planner learns of a change only through the
//! next update.

mod fast;
#[cfg(test)]
mod fast_tests;
mod movers;
#[cfg(test)]
mod movers_tests;
mod plan;
mod sweep;
mod timing;
mod track;

pub use movers::{MoverState, Movers, Shape};
pub use plan::{TimedPlan, Waypoint};
pub use timing::{BUCKETS_PER_STEP, Timing};
pub use track::{Change, MAX_CHANGES, Track};

use crate::grid::Grid;
use core::fmt;

/// Which moves and holds are safe against the moving obstacles: the hook the timed colony
/// and the time-expanded optimum call at every decision.
pub trait Dynamic {
    /// The bucket timing of the grid's moves.
    fn timing(&self) -> &Timing;

    /// Whether any moving obstacle is known (when not, every move is safe at every time).
    fn is_active(&self) -> bool;

    /// The bits of `mask` (moves from `at`) whose unit is safe when it departs at bucket `k`:
    /// the move and the rest after it up to bucket `k + n(o)`.
    fn safe_moves<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        at: u32,
        k: u32,
        mask: u64,
    ) -> u64;

    /// Whether resting at `at` from bucket `k0` to bucket `k1` is safe.
    fn hold_is_safe<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        at: u32,
        k0: u32,
        k1: u32,
    ) -> bool;
}

/// Why moving-obstacle input was refused.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionError {
    /// `[motion] speed` is not finite and positive.
    BadSpeed,
    /// `[replan] period` is not finite and positive.
    BadPeriod,
    /// `[replan] surprise` is not finite and at least 0.
    BadSurprise,
    /// A velocity or displacement is NaN or infinite.
    NonFiniteVelocity,
    /// Change `i` has a time that is not finite or before 0.
    ChangeTime(u8),
    /// Change `i` is not after the change before it.
    ChangeBackwards(u8),
    /// More changes than [`MAX_CHANGES`].
    TooManyChanges,
    /// More moving obstacles than the capacity.
    TooManyMovers,
    /// A moving obstacle has more faces than the capacity.
    TooManyFaces,
    /// An update has a state count different from the moving obstacles'.
    StateCount,
    /// An update's time is not finite or before 0.
    BadTime,
    /// The grid is not built, or the movers were not bound to it.
    NotBound,
    /// Moving obstacle `i` contains the start at `t = 0`.
    StartInside(u8),
}

impl fmt::Display for MotionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MotionError::BadSpeed => write!(f, "motion.speed: must be finite and positive"),
            MotionError::BadPeriod => write!(f, "replan.period: must be finite and positive"),
            MotionError::BadSurprise => {
                write!(f, "replan.surprise: must be finite and not negative")
            }
            MotionError::NonFiniteVelocity => write!(f, "a velocity is NaN or infinite"),
            MotionError::ChangeTime(i) => {
                write!(f, "changes[{i}].at: must be finite and not before 0")
            }
            MotionError::ChangeBackwards(i) => write!(
                f,
                "changes[{i}].at: goes backwards (change times must increase)"
            ),
            MotionError::TooManyChanges => write!(f, "more than {MAX_CHANGES} changes"),
            MotionError::TooManyMovers => write!(f, "more moving obstacles than the capacity"),
            MotionError::TooManyFaces => {
                write!(f, "a moving obstacle has more faces than the capacity")
            }
            MotionError::StateCount => {
                write!(f, "an update must give one state per moving obstacle")
            }
            MotionError::BadTime => write!(f, "an update time must be finite and not negative"),
            MotionError::NotBound => {
                write!(f, "the moving obstacles are not bound to a built grid")
            }
            MotionError::StartInside(i) => {
                write!(f, "moving obstacle {i} contains the start at t = 0")
            }
        }
    }
}

impl core::error::Error for MotionError {}

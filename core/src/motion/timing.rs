//! When a plan is where: the quintic law's move durations on a grid of time buckets.
//!
//! Every departure of a moving plan is on the bucket grid `k·Δ` with
//! `Δ = (1.875·h0/v) / 16` (`h0` the plane spacing, `v` the `[motion] speed`): a straight
//! move of one plane spacing takes exactly 16 buckets. A move of offset `o` departs at `k·Δ`,
//! arrives at `k·Δ + T(o)` (`T = 1.875·L/v`, the quintic law) and rests until the next
//! boundary, `(k + n(o))·Δ` with `n(o) = ⌈T(o)/Δ⌉`: so a plan's time is an integer, each move
//! a table entry, and the time-expanded optimum (`optimum::timed`) is an exact dynamic
//! programme over (point, bucket). The price is the rest to the next boundary, below 1/16 of
//! a straight move's time per waypoint.

use super::MotionError;
use crate::grid::{Offsets, SLOTS};
use crate::law;

/// Buckets per straight move of one plane spacing.
pub const BUCKETS_PER_STEP: u32 = 16;

/// The move durations of one grid at one speed, in seconds and in buckets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    quantum: f64,
    speed: f64,
    buckets: [u16; SLOTS],
    longest: u16,
    count: u8,
}

impl Timing {
    /// No offsets, Δ = 0: the state before a grid is timed.
    pub const fn new() -> Self {
        Timing {
            quantum: 0.0,
            speed: 0.0,
            buckets: [0; SLOTS],
            longest: 0,
            count: 0,
        }
    }

    /// The timing of a built grid's `offsets` (main-axis spacing `h0`) at `speed`.
    pub fn of(offsets: &Offsets, h0: f64, speed: f64) -> Result<Timing, MotionError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(MotionError::BadSpeed);
        }
        let quantum = law::duration(h0, speed) / f64::from(BUCKETS_PER_STEP);
        if !(quantum.is_finite() && quantum > 0.0) || offsets.count() == 0 {
            return Err(MotionError::BadSpeed);
        }
        let mut t = Timing {
            quantum,
            speed,
            buckets: [0; SLOTS],
            longest: 0,
            count: offsets.count() as u8,
        };
        for o in 0..offsets.count() {
            let d = law::duration(offsets.exact(o), speed);
            let mut n = libm::ceil(d / quantum);
            // The smallest n with n·Δ >= T(o) as the plan computes them, whatever the rounding.
            while n * quantum < d {
                n += 1.0;
            }
            if !(n >= 1.0 && n <= f64::from(u16::MAX)) {
                return Err(MotionError::BadSpeed);
            }
            if let Some(b) = t.buckets.get_mut(o) {
                *b = n as u16;
            }
            t.longest = t.longest.max(n as u16);
        }
        Ok(t)
    }

    /// Δ, seconds per bucket.
    #[inline]
    pub fn quantum(&self) -> f64 {
        self.quantum
    }

    /// The `[motion] speed` (scene units per second).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// `n(o)`: buckets from departure to the first boundary at or after arrival.
    #[inline]
    pub fn buckets(&self, o: usize) -> u32 {
        u32::from(self.buckets.get(o & (SLOTS - 1)).copied().unwrap_or(0))
    }

    /// The largest `n(o)`.
    #[inline]
    pub fn longest(&self) -> u32 {
        u32::from(self.longest)
    }

    /// Number of offsets timed.
    pub fn count(&self) -> usize {
        usize::from(self.count)
    }

    /// Time of bucket `k`, `k·Δ`.
    #[inline]
    pub fn at(&self, k: u32) -> f64 {
        f64::from(k) * self.quantum
    }

    /// `T(o)`: the quintic law's duration of offset `o`'s move.
    #[inline]
    pub fn duration(&self, offsets: &Offsets, o: usize) -> f64 {
        law::duration(offsets.exact(o), self.speed)
    }

    /// The first bucket at or after time `t` (0 for `t <= 0`, saturating).
    pub fn bucket_at_or_after(&self, t: f64) -> u32 {
        if t.is_nan() || t <= 0.0 || self.quantum <= 0.0 {
            return 0;
        }
        let mut k = libm::ceil(t / self.quantum);
        if k >= f64::from(u32::MAX) {
            return u32::MAX;
        }
        while k > 0.0 && (k - 1.0) * self.quantum >= t {
            k -= 1.0;
        }
        while k * self.quantum < t {
            k += 1.0;
        }
        k as u32
    }
}

impl Default for Timing {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Heuristic;
    use crate::reference::{SmallGrid, paper_scene};

    extern crate std;
    use std::boxed::Box;

    #[test]
    fn a_straight_move_is_sixteen_buckets_and_every_move_arrives_before_its_boundary() {
        let mut g = Box::new(SmallGrid::new());
        g.build(&paper_scene().unwrap(), Heuristic::Ratio).unwrap();
        for speed in [1.0, 0.7, 2.5, 1e-3] {
            let t = Timing::of(g.offsets(), 1.0, speed).unwrap();
            let straight = (0..g.offsets().count())
                .find(|&o| g.offsets().step(o) == (0, 0))
                .unwrap();
            assert_eq!(t.buckets(straight), 16);
            for o in 0..g.offsets().count() {
                let d = t.duration(g.offsets(), o);
                let n = f64::from(t.buckets(o));
                assert!(n * t.quantum() >= d, "arrives before its boundary");
                assert!((n - 1.0) * t.quantum() < d, "the first such boundary");
            }
            // sqrt(1 + 9 + 9) = 4.36 spacings: 70 buckets.
            assert_eq!(t.longest(), 70);
        }
        assert_eq!(
            Timing::of(g.offsets(), 1.0, 0.0),
            Err(MotionError::BadSpeed)
        );
        assert_eq!(
            Timing::of(g.offsets(), 1.0, f64::NAN),
            Err(MotionError::BadSpeed)
        );
    }

    #[test]
    fn bucket_at_or_after_is_the_ceiling_on_the_grid() {
        let mut g = Box::new(SmallGrid::new());
        g.build(&paper_scene().unwrap(), Heuristic::Ratio).unwrap();
        let t = Timing::of(g.offsets(), 1.0, 1.0).unwrap();
        assert_eq!(t.bucket_at_or_after(-1.0), 0);
        assert_eq!(t.bucket_at_or_after(0.0), 0);
        for k in [1u32, 7, 16, 1000] {
            assert_eq!(t.bucket_at_or_after(t.at(k)), k);
            assert_eq!(t.bucket_at_or_after(t.at(k) + 1e-9), k + 1);
            assert_eq!(t.bucket_at_or_after(t.at(k) - 1e-9), k);
        }
    }
}

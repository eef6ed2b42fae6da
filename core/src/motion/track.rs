//! The true motion of one obstacle (SPEC §8): a translation with the velocity in force,
//! starting at its place of `t = 0` and changing velocity at given times.
//!
//! The simulator and the scripted ground stations move the obstacles by this; the planner
//! never reads it, it only gets the place and velocity of each update (`Movers::predict`).

use super::MotionError;
use crate::geometry::is_finite3;
use heapless::Vec;

/// Most velocity changes of one obstacle.
pub const MAX_CHANGES: usize = 8;

/// One velocity change: from time `at` on, the obstacle moves with `velocity`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Change {
    /// Time of the change (s).
    pub at: f64,
    /// Velocity from then on (scene units per second).
    pub velocity: [f64; 3],
}

/// An obstacle's motion: its velocity at `t = 0` and its changes, in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    velocity: [f64; 3],
    changes: Vec<Change, MAX_CHANGES>,
}

impl Track {
    /// Standing still.
    pub const fn still() -> Self {
        Track {
            velocity: [0.0; 3],
            changes: Vec::new(),
        }
    }

    /// A checked track: every number finite, change times at or after 0 and strictly
    /// increasing (a change that goes backwards is an error, never reordered).
    pub fn new_checked(velocity: [f64; 3], changes: &[Change]) -> Result<Self, MotionError> {
        if !is_finite3(&velocity) {
            return Err(MotionError::NonFiniteVelocity);
        }
        let mut out = Vec::new();
        let mut last = f64::NEG_INFINITY;
        for (i, c) in changes.iter().enumerate() {
            let idx = u8::try_from(i).unwrap_or(u8::MAX);
            if !c.at.is_finite() || c.at < 0.0 {
                return Err(MotionError::ChangeTime(idx));
            }
            if c.at <= last {
                return Err(MotionError::ChangeBackwards(idx));
            }
            if !is_finite3(&c.velocity) {
                return Err(MotionError::NonFiniteVelocity);
            }
            out.push(*c).map_err(|_| MotionError::TooManyChanges)?;
            last = c.at;
        }
        Ok(Track {
            velocity,
            changes: out,
        })
    }

    /// The velocity at `t = 0`.
    pub fn initial_velocity(&self) -> [f64; 3] {
        self.velocity
    }

    /// The changes, in time order.
    pub fn changes(&self) -> &[Change] {
        &self.changes
    }

    /// Whether the obstacle ever moves.
    pub fn moves(&self) -> bool {
        self.velocity != [0.0; 3] || self.changes.iter().any(|c| c.velocity != [0.0; 3])
    }

    /// The velocity in force at time `t` (a change at `t` is in force at `t`).
    pub fn velocity_at(&self, t: f64) -> [f64; 3] {
        let mut v = self.velocity;
        for c in &self.changes {
            if c.at <= t {
                v = c.velocity;
            }
        }
        v
    }

    /// The displacement from the place of `t = 0` at time `t >= 0`: the pieces of constant
    /// velocity summed in time order (the same bits wherever it is computed).
    pub fn displacement_at(&self, t: f64) -> [f64; 3] {
        let mut d = [0.0; 3];
        let (mut from, mut v) = (0.0_f64, self.velocity);
        for c in &self.changes {
            if c.at >= t {
                break;
            }
            add_scaled(&mut d, &v, c.at - from);
            from = c.at;
            v = c.velocity;
        }
        if t > from {
            add_scaled(&mut d, &v, t - from);
        }
        d
    }
}

fn add_scaled(d: &mut [f64; 3], v: &[f64; 3], dt: f64) {
    for (x, y) in d.iter_mut().zip(v) {
        *x += y * dt;
    }
}

impl Default for Track {
    fn default() -> Self {
        Self::still()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn change(at: f64, v: [f64; 3]) -> Change {
        Change { at, velocity: v }
    }

    #[test]
    fn displacement_integrates_the_velocity_in_force() {
        let t = Track::new_checked(
            [1.0, 0.0, 0.0],
            &[change(2.0, [0.0, 1.0, 0.0]), change(5.0, [0.0, 0.0, -1.0])],
        )
        .unwrap();
        assert_eq!(t.displacement_at(0.0), [0.0; 3]);
        assert_eq!(t.displacement_at(1.0), [1.0, 0.0, 0.0]);
        assert_eq!(t.displacement_at(2.0), [2.0, 0.0, 0.0]);
        assert_eq!(t.displacement_at(4.0), [2.0, 2.0, 0.0]);
        assert_eq!(t.displacement_at(7.0), [2.0, 3.0, -2.0]);
        assert_eq!(t.velocity_at(1.9), [1.0, 0.0, 0.0]);
        assert_eq!(t.velocity_at(2.0), [0.0, 1.0, 0.0]);
        assert_eq!(t.velocity_at(9.0), [0.0, 0.0, -1.0]);
        assert!(t.moves() && !Track::still().moves());
    }

    #[test]
    fn bad_tracks_are_refused_with_the_change_that_is_wrong() {
        let v = [0.1, 0.0, 0.0];
        assert_eq!(
            Track::new_checked([f64::NAN, 0.0, 0.0], &[]),
            Err(MotionError::NonFiniteVelocity)
        );
        assert_eq!(
            Track::new_checked(v, &[change(1.0, v), change(1.0, v)]),
            Err(MotionError::ChangeBackwards(1))
        );
        assert_eq!(
            Track::new_checked(v, &[change(3.0, v), change(2.0, v)]),
            Err(MotionError::ChangeBackwards(1))
        );
        assert_eq!(
            Track::new_checked(v, &[change(-1.0, v)]),
            Err(MotionError::ChangeTime(0))
        );
        assert_eq!(
            Track::new_checked(v, &[change(f64::INFINITY, v)]),
            Err(MotionError::ChangeTime(0))
        );
        assert_eq!(
            Track::new_checked(v, &[change(1.0, [0.0, f64::INFINITY, 0.0])]),
            Err(MotionError::NonFiniteVelocity)
        );
        let many: std::vec::Vec<Change> = (0..=MAX_CHANGES).map(|i| change(i as f64, v)).collect();
        assert_eq!(
            Track::new_checked(v, &many),
            Err(MotionError::TooManyChanges)
        );
    }

    extern crate std;
}

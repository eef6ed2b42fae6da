//! The Cartesian reference of one path segment: a straight line, rest to rest.
//!
//! Position `a + (b − a)·s(τ)`, `τ = t/T` clamped to `[0, 1]`, with the quintic time law
//! `s = 10τ³ − 15τ⁴ + 6τ⁵` (zero velocity and acceleration at both ends). Its speed peaks at
//! `τ = 1/2` with `1.875·|b − a|/T`, so `T = 1.875·|b − a|/v_max` bounds the reference speed
//! by `v_max` exactly. Stopping at every waypoint is what lets a polyline with corners be
//! followed exactly with bounded acceleration.

use nalgebra::{RealField, Vector3};

use super::{TrackError, to_f64};
use crate::kinematics::c;
use crate::law::{PEAK, quintic, quintic_rate};

/// One straight segment with its time law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment<T: nalgebra::Scalar> {
    from: Vector3<T>,
    to: Vector3<T>,
    duration: T,
}

impl<T: RealField + Copy> Segment<T> {
    /// From `from` to `to` at peak speed `speed` (m/s, finite and positive).
    pub fn new(from: Vector3<T>, to: Vector3<T>, speed: T) -> Result<Self, TrackError> {
        if !(speed.is_finite() && speed > T::zero()) {
            return Err(TrackError::BadConfig("speed"));
        }
        if !(from.iter().all(|x| x.is_finite()) && to.iter().all(|x| x.is_finite())) {
            return Err(TrackError::BadConfig("segment end points"));
        }
        let duration = c::<T>(PEAK) * (to - from).norm() / speed;
        Ok(Self { from, to, duration })
    }

    /// Holding still at `at` for `duration` seconds.
    pub fn hold(at: Vector3<T>, duration: T) -> Result<Self, TrackError> {
        if !(duration.is_finite() && duration >= T::zero()) {
            return Err(TrackError::BadConfig("hold duration"));
        }
        if !at.iter().all(|x| x.is_finite()) {
            return Err(TrackError::BadConfig("hold point"));
        }
        Ok(Self {
            from: at,
            to: at,
            duration,
        })
    }

    /// Start point.
    pub fn from(&self) -> Vector3<T> {
        self.from
    }

    /// End point.
    pub fn to(&self) -> Vector3<T> {
        self.to
    }

    /// Duration (s).
    pub fn duration(&self) -> T {
        self.duration
    }

    fn tau(&self, t: T) -> T {
        if self.duration > T::zero() {
            (t / self.duration).max(T::zero()).min(T::one())
        } else {
            T::one()
        }
    }

    /// Reference position at time `t` after the segment's start.
    pub fn position(&self, t: T) -> Vector3<T> {
        self.from + (self.to - self.from) * quintic(self.tau(t))
    }

    /// Reference velocity at time `t` after the segment's start.
    pub fn velocity(&self, t: T) -> Vector3<T> {
        if self.duration <= T::zero() {
            return Vector3::zeros();
        }
        (self.to - self.from) * (quintic_rate(self.tau(t)) / self.duration)
    }

    /// Control periods of length `dt` needed to reach the end: `ceil(T/dt)`, saturated at
    /// `u32::MAX` (0 for an invalid `dt`).
    pub fn steps(&self, dt: T) -> u32 {
        if !(dt.is_finite() && dt > T::zero()) {
            return 0;
        }
        let n = libm::ceil(to_f64(self.duration / dt));
        if n.is_nan() || n <= 0.0 {
            0
        } else if n >= f64::from(u32::MAX) {
            u32::MAX
        } else {
            n as u32
        }
    }
}

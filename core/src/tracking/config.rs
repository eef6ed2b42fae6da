//! Settings of the tracking loop ([`super::Tracker`]), validated once.

use nalgebra::RealField;

use super::TrackError;
use crate::kinematics::{DampingRule, JOINTS, c};

/// Manipulability threshold `w0` of the reference damping (m³).
pub const REFERENCE_W0: f64 = 0.05;
/// Damping at a singularity `λ_max` of the reference damping (m).
pub const REFERENCE_LAMBDA_MAX: f64 = 0.05;

/// Settings of the tracking loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerConfig<T> {
    /// Control period (s).
    pub dt: T,
    /// RKMK4 sub-steps of the base per period (>= 1).
    pub substeps: u8,
    /// Peak end-effector reference speed (m/s).
    pub speed: T,
    /// Position feedback gain `K` (1/s); `K·dt` must lie in `(0, 1]`.
    pub gain: T,
    /// Nakamura–Hanafusa threshold `w0` on the manipulability of J*'s position rows (m³).
    pub damping_w0: T,
    /// Damping `λ_max` at a singularity (m).
    pub damping_lambda_max: T,
    /// Joint-rate limits (rad/s).
    pub rate_limits: [T; JOINTS],
    /// Distance the angle guard keeps from every joint limit (rad).
    pub limit_guard: T,
    /// Margin below which the limit repulsion acts (rad).
    pub limit_zone: T,
    /// Gain of the null-space pull toward the initial posture (1/s).
    pub posture_gain: T,
    /// Position error that aborts tracking (m).
    pub abort_error: T,
}

impl<T: RealField + Copy> TrackerConfig<T> {
    /// The project's values (docs/tracking.md): 100 Hz control, 1 RKMK4 base sub-step, 5 cm/s peak
    /// speed, `K = 20/s`, damping `w0 = 0.05 m³`, `λ_max = 0.05 m`, 0.1 rad/s on every
    /// joint, guard 2°, repulsion zone 15°, posture gain 0.1/s, abort at 5 cm.
    pub fn reference() -> Self {
        Self {
            dt: c(0.01),
            substeps: 1,
            speed: c(0.05),
            gain: c(20.0),
            damping_w0: c(REFERENCE_W0),
            damping_lambda_max: c(REFERENCE_LAMBDA_MAX),
            rate_limits: [c(0.1); JOINTS],
            limit_guard: c(2f64.to_radians()),
            limit_zone: c(15f64.to_radians()),
            posture_gain: c(0.1),
            abort_error: c(0.05),
        }
    }

    /// Checks every setting (the error names the first bad one) and returns the damping rule.
    pub fn validate(&self) -> Result<DampingRule<T>, TrackError> {
        let pos = |x: T| x.is_finite() && x > T::zero();
        let nonneg = |x: T| x.is_finite() && x >= T::zero();
        if !pos(self.dt) {
            return Err(TrackError::BadConfig("dt"));
        }
        if self.substeps == 0 {
            return Err(TrackError::BadConfig("substeps"));
        }
        if !pos(self.speed) {
            return Err(TrackError::BadConfig("speed"));
        }
        if !(pos(self.gain) && self.gain * self.dt <= T::one()) {
            return Err(TrackError::BadConfig("gain (0 < gain·dt <= 1)"));
        }
        if !self.rate_limits.iter().all(|&r| pos(r)) {
            return Err(TrackError::BadConfig("rate_limits"));
        }
        if !(nonneg(self.limit_guard) && nonneg(self.limit_zone)) {
            return Err(TrackError::BadConfig("limit_guard/limit_zone"));
        }
        if !nonneg(self.posture_gain) {
            return Err(TrackError::BadConfig("posture_gain"));
        }
        if !pos(self.abort_error) {
            return Err(TrackError::BadConfig("abort_error"));
        }
        DampingRule::new(self.damping_w0, self.damping_lambda_max)
            .map_err(|_| TrackError::BadConfig("damping_w0/damping_lambda_max"))
    }
}

//! The initial joint configuration: damped least squares from a home pose to the start point,
//! with the base **held** at its initial pose.
//!
//! How the arm got to the start point is not simulated: tracking begins at rest, with zero
//! momentum, in the configuration found here. The solve therefore uses the fixed-base
//! Jacobian Jm of the end-effector position (the base does not move during it) and iterates
//! `q ← clamp(q + J⁺·e)`, with `e` the position error limited to `max_step` metres and `J⁺`
//! the damped inverse of [`super::position_dls`] (no secondary task: each step is the
//! minimum-norm change, so the result stays close to the home pose). Every iterate is
//! clamped to the limits shrunk by `guard`. It stops when `|e| <= tolerance` or after
//! `max_iterations` (then [`TrackError::InitialSolve`]).

use nalgebra::{RealField, Vector3};

use super::{TrackError, position_dls, position_rows, to_f32};
use crate::kinematics::{BasePose, DampingRule, JointVector, Model, c};

/// Settings of [`solve_initial`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialConfig<T> {
    /// Damping threshold `w0` on the manipulability of Jm's position rows (m³).
    pub damping_w0: T,
    /// Damping at a singularity `λ_max` (m).
    pub damping_lambda_max: T,
    /// Largest position correction per iteration (m).
    pub max_step: T,
    /// Convergence threshold on the position error (m).
    pub tolerance: T,
    /// Iteration cap.
    pub max_iterations: u16,
    /// Distance kept from every joint limit (rad).
    pub guard: T,
}

impl<T: RealField + Copy> InitialConfig<T> {
    /// The project's values: `max_step` 0.1 m, tolerance 1e-10 m, 200 iterations, guard 2°,
    /// damping as in [`super::TrackerConfig::reference`].
    pub fn reference() -> Self {
        Self {
            damping_w0: c(super::tracker::REFERENCE_W0),
            damping_lambda_max: c(super::tracker::REFERENCE_LAMBDA_MAX),
            max_step: c(0.1),
            tolerance: c(1e-10),
            max_iterations: 200,
            guard: c(2f64.to_radians()),
        }
    }
}

/// What [`solve_initial`] found.
#[derive(Clone, Copy, Debug)]
pub struct InitialSolution<T: nalgebra::Scalar> {
    /// Joint angles (rad).
    pub q: JointVector<T>,
    /// Iterations used.
    pub iterations: u16,
    /// Final position error (m).
    pub residual: T,
}

/// Solves for joint angles that put the end-effector at `target` with the base at `base`,
/// starting from `home`.
pub fn solve_initial<T: RealField + Copy>(
    model: &Model<T>,
    base: &BasePose<T>,
    home: &JointVector<T>,
    target: &Vector3<T>,
    cfg: &InitialConfig<T>,
) -> Result<InitialSolution<T>, TrackError> {
    let ok = |x: T| x.is_finite() && x > T::zero();
    let damping = DampingRule::new(cfg.damping_w0, cfg.damping_lambda_max)
        .map_err(|_| TrackError::BadConfig("initial damping"))?;
    if !(ok(cfg.max_step) && ok(cfg.tolerance)) {
        return Err(TrackError::BadConfig("initial max_step/tolerance"));
    }
    if !(cfg.guard.is_finite() && cfg.guard >= T::zero()) {
        return Err(TrackError::BadConfig("initial guard"));
    }
    if !(home.iter().all(|x| x.is_finite()) && target.iter().all(|x| x.is_finite())) {
        return Err(TrackError::BadConfig("home pose or start point"));
    }
    let limits = &model.params().limits;
    let clamp = |q: &mut JointVector<T>| {
        for (qi, l) in q.iter_mut().zip(limits.iter()) {
            *qi = qi.max(l.lower + cfg.guard).min(l.upper - cfg.guard);
        }
    };
    let mut q = *home;
    clamp(&mut q);
    let zero = JointVector::zeros();
    let mut residual = T::zero();
    for it in 0..=cfg.max_iterations {
        let fk = model.forward(base, &q);
        let e = target - fk.end_effector.position;
        residual = e.norm();
        if residual <= cfg.tolerance {
            return Ok(InitialSolution {
                q,
                iterations: it,
                residual,
            });
        }
        if it == cfg.max_iterations {
            break;
        }
        let step = if residual > cfg.max_step {
            e * (cfg.max_step / residual)
        } else {
            e
        };
        let j = position_rows(&fk.end_effector_jacobian());
        let s = position_dls(&j, &step, &zero, &damping)?;
        q += s.qdot;
        clamp(&mut q);
    }
    Err(TrackError::InitialSolve {
        residual: to_f32(residual),
    })
}

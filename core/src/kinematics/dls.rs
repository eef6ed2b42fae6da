//! Damped least-squares inverse of a 6×7 Jacobian (for tracking with J*).
//!
//! `q̇ = Jᵀ·(J·Jᵀ + λ²·E)⁻¹·ẋ`, solved with [`Cholesky`] on the 6×6 SPD system.
//!
//! # Damping rule (Nakamura & Hanafusa, 1986)
//! With the manipulability `w = sqrt(det(J·Jᵀ))` (Yoshikawa),
//! `λ² = 0` for `w >= w0` and `λ² = λ_max²·(1 − w/w0)²` below it: exact least squares away
//! from singularities, damping that rises smoothly (C¹ at `w0`) to `λ_max²` at a singularity.
//! If `J·Jᵀ` does not even factor, `w` is taken as 0.
//!
//! Bounds: with `λ > 0`, `|q̇| <= |ẋ| / (2λ)`; with `λ = 0`, `det(J·Jᵀ) >= w0²` bounds the
//! smallest singular value below by `w0 / σ_max⁵`. A non-finite input or result is an error,
//! so the output is never NaN.

use core::fmt;

use nalgebra::RealField;

use super::cholesky::Cholesky;
use super::{Jacobian, JointVector, Matrix6, Vector6};

/// Why a damped least-squares step failed.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DlsError {
    /// Jacobian or target velocity contains NaN or infinity.
    NonFiniteInput,
    /// `w0` or `λ_max` is not finite and positive.
    BadParameters,
    /// The damped system did not factor (cannot happen for finite input and `λ_max` above
    /// rounding level; reported rather than assumed).
    Singular,
}

impl fmt::Display for DlsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFiniteInput => f.write_str("non-finite Jacobian or target velocity"),
            Self::BadParameters => f.write_str("damping parameters must be finite and positive"),
            Self::Singular => f.write_str("damped system is singular"),
        }
    }
}

impl core::error::Error for DlsError {}

/// Nakamura–Hanafusa damping: threshold `w0` on manipulability, maximal damping `λ_max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampingRule<T> {
    w0: T,
    lambda_max: T,
}

impl<T: RealField + Copy> DampingRule<T> {
    /// A rule with manipulability threshold `w0` and damping `lambda_max` at a singularity
    /// (both in the Jacobian's units).
    pub fn new(w0: T, lambda_max: T) -> Result<Self, DlsError> {
        let ok = |x: T| x.is_finite() && x > T::zero();
        if ok(w0) && ok(lambda_max) {
            Ok(Self { w0, lambda_max })
        } else {
            Err(DlsError::BadParameters)
        }
    }

    /// Manipulability threshold.
    pub fn w0(&self) -> T {
        self.w0
    }

    /// Damping at a singularity.
    pub fn lambda_max(&self) -> T {
        self.lambda_max
    }

    /// `λ²` for manipulability `w`.
    pub fn damping_squared(&self, w: T) -> T {
        if w >= self.w0 {
            return T::zero();
        }
        let s = T::one() - w.max(T::zero()) / self.w0;
        self.lambda_max * self.lambda_max * s * s
    }
}

/// Result of [`damped_least_squares`].
#[derive(Clone, Copy, Debug)]
pub struct DlsSolution<T: nalgebra::Scalar> {
    /// Joint rates.
    pub qdot: JointVector<T>,
    /// Damping used.
    pub lambda_squared: T,
    /// Manipulability `sqrt(det(J·Jᵀ))` (0 when `J·Jᵀ` did not factor).
    pub manipulability: T,
}

/// Joint rates that best produce `xdot` through `j`, damped by `rule`.
pub fn damped_least_squares<T: RealField + Copy>(
    j: &Jacobian<T>,
    xdot: &Vector6<T>,
    rule: &DampingRule<T>,
) -> Result<DlsSolution<T>, DlsError> {
    if !(j.iter().all(|x| x.is_finite()) && xdot.iter().all(|x| x.is_finite())) {
        return Err(DlsError::NonFiniteInput);
    }
    let jjt: Matrix6<T> = j * j.transpose();
    let plain = Cholesky::new(&jjt).ok();
    let w = plain.map_or(T::zero(), |c| c.sqrt_determinant());
    let lambda_squared = rule.damping_squared(w);
    let chol = match plain {
        Some(c) if lambda_squared == T::zero() => c,
        // w < w0 here (a failed factor means w = 0), so λ² > 0.
        _ => Cholesky::new(&(jjt + Matrix6::identity() * lambda_squared))
            .map_err(|_| DlsError::Singular)?,
    };
    let qdot = j.transpose() * chol.solve_vector(xdot);
    if qdot.iter().all(|x| x.is_finite()) {
        Ok(DlsSolution {
            qdot,
            lambda_squared,
            manipulability: w,
        })
    } else {
        Err(DlsError::Singular)
    }
}

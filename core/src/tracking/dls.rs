//! Position-only damped least squares with a null-space secondary task.
//!
//! `q̇ = J⁺·ẋ + (E − J⁺·J)·z` with the damped inverse `J⁺ = Jᵀ·(J·Jᵀ + λ²·E)⁻¹` of the 3×7
//! position rows `J` of J*, computed with one 3×3 Cholesky solve as
//! `q̇ = z + Jᵀ·(J·Jᵀ + λ²E)⁻¹·(ẋ − J·z)`. The damping `λ²` follows the same
//! Nakamura–Hanafusa rule as [`crate::kinematics::damped_least_squares`], on the
//! manipulability `w = sqrt(det(J·Jᵀ))` of the position block (m³): zero for `w >= w0`,
//! rising to `λ_max²` at a singularity. With `λ > 0` the task part obeys
//! `|J⁺·v| <= |v|/(2λ)`, so the rates stay bounded through a singular configuration.

use nalgebra::{Matrix3, RealField, Vector3};

use super::PositionJacobian;
use crate::kinematics::{Cholesky, DampingRule, DlsError, JointVector};

/// Result of [`position_dls`].
#[derive(Clone, Copy, Debug)]
pub struct PositionStep<T: nalgebra::Scalar> {
    /// Joint rates (rad/s).
    pub qdot: JointVector<T>,
    /// Damping used.
    pub lambda_squared: T,
    /// Manipulability of the position block (0 when `J·Jᵀ` did not factor).
    pub manipulability: T,
}

/// Joint rates for end-effector velocity `xdot` through the position Jacobian `j`, with the
/// secondary joint rates `z` projected into the (damped) null space.
pub fn position_dls<T: RealField + Copy>(
    j: &PositionJacobian<T>,
    xdot: &Vector3<T>,
    z: &JointVector<T>,
    rule: &DampingRule<T>,
) -> Result<PositionStep<T>, DlsError> {
    let finite = |x: &T| x.is_finite();
    if !(j.iter().all(finite) && xdot.iter().all(finite) && z.iter().all(finite)) {
        return Err(DlsError::NonFiniteInput);
    }
    let jjt: Matrix3<T> = j * j.transpose();
    let plain = Cholesky::new(&jjt).ok();
    let w = plain.map_or(T::zero(), |c| c.sqrt_determinant());
    let lambda_squared = rule.damping_squared(w);
    let chol = match plain {
        Some(c) if lambda_squared == T::zero() => c,
        _ => Cholesky::new(&(jjt + Matrix3::identity() * lambda_squared))
            .map_err(|_| DlsError::Singular)?,
    };
    let residual = xdot - j * z;
    let qdot = z + j.transpose() * chol.solve_vector(&residual);
    if qdot.iter().all(finite) {
        Ok(PositionStep {
            qdot,
            lambda_squared,
            manipulability: w,
        })
    } else {
        Err(DlsError::Singular)
    }
}

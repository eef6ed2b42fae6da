//! An orthonormal basis of the null space of the 3×7 position task.
//!
//! Householder QR of `Jᵀ` (7×3): `Jᵀ = Q·R` with `Q = H₁·H₂·H₃` orthogonal; the last four
//! columns of `Q` are orthogonal to the column space of `Jᵀ`, i.e. they span the joint-rate
//! directions that do not move the end-effector (`J·N = 0` when `J` has rank 3). The arm law
//! writes every joint rate as `q̇ = q̇_task + N·y`, so nothing it adds through `y` disturbs
//! the position task. The basis is not continuous in `J` (a reflection's sign may flip), but
//! the law's problem in `y` is invariant under an orthogonal change of basis, so its result is.
//!
//! Three reflections, fixed sizes, no square root of a negative number, no division by a
//! zero norm (a zero column is skipped: `J` is then rank-deficient and the task damped).

use nalgebra::{RealField, SMatrix, SVector};

use super::PositionJacobian;
use crate::kinematics::{JOINTS, el};

/// Dimension of the null space of a rank-3 position task.
pub const NULL_DIM: usize = JOINTS - 3;

/// 7×4 orthonormal null-space basis.
pub type NullBasis<T> = SMatrix<T, JOINTS, NULL_DIM>;

/// The basis of the module docs for the position Jacobian `j`.
pub fn null_basis<T: RealField + Copy>(j: &PositionJacobian<T>) -> NullBasis<T> {
    let mut r: SMatrix<T, JOINTS, 3> = j.transpose();
    let mut q = SMatrix::<T, JOINTS, JOINTS>::identity();
    for k in 0..3 {
        let v0 =
            SVector::<T, JOINTS>::from_fn(|i, _| if i >= k { el(&r, i, k) } else { T::zero() });
        let mut v = v0;
        let norm = v.norm();
        if norm <= T::zero() || !norm.is_finite() {
            continue;
        }
        let x0 = el(&r, k, k);
        let alpha = if x0 >= T::zero() { -norm } else { norm };
        set_v(&mut v, k, x0 - alpha);
        let vv = v.norm_squared();
        if vv <= T::zero() {
            continue;
        }
        let two = T::one() + T::one();
        // R ← H·R and Q ← Q·H with H = E − 2·v·vᵀ/(vᵀv).
        let vr = v.transpose() * r;
        r -= v * vr * (two / vv);
        let qv = q * v;
        q -= qv * v.transpose() * (two / vv);
    }
    NullBasis::from_fn(|i, c| el(&q, i, 3 + c))
}

fn set_v<T: RealField + Copy>(v: &mut SVector<T, JOINTS>, i: usize, x: T) {
    if let Some(e) = v.get_mut(i) {
        *e = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal_and_annihilated_by_the_task() {
        let j = PositionJacobian::<f64>::from_fn(|r, c| ((r * 7 + c) as f64 * 0.37).sin());
        let n = null_basis(&j);
        assert!((n.transpose() * n - SMatrix::<f64, 4, 4>::identity()).amax() < 1e-14);
        assert!((j * n).amax() < 1e-14);
    }
}

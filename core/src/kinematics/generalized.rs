//! The Generalized Jacobian J* (paper eq. 1) and the base twist induced by the joints.
//!
//! With zero initial momentum, `Hb·[v_b; ω_b] + Hbm·q̇ = 0` gives the base twist
//! `[v_b; ω_b] = −Hb⁻¹·Hbm·q̇`, and the end-effector twist `Jb·[v_b; ω_b] + Jm·q̇` becomes
//! `J*·q̇` with `J* = Jm − Jb·Hb⁻¹·Hbm`. `Hb⁻¹·Hbm` is computed by solving `Hb·X = Hbm`
//! through [`Cholesky`], never by forming an inverse.

use core::fmt;

use nalgebra::{Matrix3, RealField};

use super::cholesky::{Cholesky, CholeskyError};
use super::{BasePose, ForwardKinematics, Jacobian, JointVector, Matrix6, Model, set_el};

/// Why J* could not be evaluated.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KinematicsError {
    /// Base pose or joint angles contain NaN or infinity.
    NonFiniteInput,
    /// Hb could not be factored (only possible for degenerate or absurdly scaled models).
    BaseInertia(CholeskyError),
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFiniteInput => f.write_str("non-finite base pose or joint angle"),
            Self::BaseInertia(e) => write!(f, "Hb cannot be factored: {e}"),
        }
    }
}

impl core::error::Error for KinematicsError {}

/// Everything eq. (1) needs at one state, in the inertial frame.
#[derive(Clone, Copy, Debug)]
pub struct KinematicState<T: nalgebra::Scalar> {
    /// Forward kinematics of every frame.
    pub fk: ForwardKinematics<T>,
    /// Fixed-base end-effector Jacobian.
    pub jm: Jacobian<T>,
    /// `[[E, −[r_e − r_b]×], [0, E]]`: end-effector twist from base twist.
    pub jb: Matrix6<T>,
    /// Locked-system inertia (momentum about the base CoM).
    pub hb: Matrix6<T>,
    /// Joint-to-momentum coupling.
    pub hbm: Jacobian<T>,
    /// Generalized Jacobian `Jm − Jb·Hb⁻¹·Hbm`.
    pub jstar: Jacobian<T>,
    /// `−Hb⁻¹·Hbm`: base twist per unit joint rate.
    pub base_twist_per_qdot: Jacobian<T>,
}

/// `[[E, −[r]×], [0, E]]` for the lever arm `r = r_e − r_b`.
fn base_jacobian<T: RealField + Copy>(r: &nalgebra::Vector3<T>) -> Matrix6<T> {
    let mut jb = Matrix6::<T>::identity();
    let s: Matrix3<T> = -r.cross_matrix();
    for (i, row) in s.row_iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            set_el(&mut jb, i, 3 + j, *v);
        }
    }
    jb
}

impl<T: RealField + Copy> Model<T> {
    /// Forward kinematics, Jm, Jb, Hb, Hbm, J* and the induced base twist at `(base, q)`.
    pub fn evaluate(
        &self,
        base: &BasePose<T>,
        q: &JointVector<T>,
    ) -> Result<KinematicState<T>, KinematicsError> {
        let quat = base.orientation.as_ref().coords;
        let finite = |x: &T| x.is_finite();
        if !(q.iter().all(finite) && base.position.iter().all(finite) && quat.iter().all(finite)) {
            return Err(KinematicsError::NonFiniteInput);
        }
        let fk = self.forward(base, q);
        let jm = fk.end_effector_jacobian();
        let mm = self.momentum_matrices(&fk);
        let chol = Cholesky::new(&mm.hb).map_err(KinematicsError::BaseInertia)?;
        let base_twist_per_qdot = -chol.solve(&mm.hbm);
        let jb = base_jacobian(&(fk.end_effector.position - fk.base.position));
        let jstar = jm + jb * base_twist_per_qdot;
        Ok(KinematicState {
            fk,
            jm,
            jb,
            hb: mm.hb,
            hbm: mm.hbm,
            jstar,
            base_twist_per_qdot,
        })
    }

    /// Only J* (same work as [`Model::evaluate`], smaller result).
    pub fn generalized_jacobian(
        &self,
        base: &BasePose<T>,
        q: &JointVector<T>,
    ) -> Result<Jacobian<T>, KinematicsError> {
        self.evaluate(base, q).map(|s| s.jstar)
    }
}

//! Free-floating kinematics of the 7-DOF S-R-S space manipulator (paper eq. 1, SPEC §6–7).
//!
//! # Model and frames
//! - The paper's Table 1 is read as **standard** DH; the [`Model`] stores the equivalent
//!   **modified** (Craig) rows of SPEC §7, `T_{i-1,i} = RotX(alpha_{i-1})·TransX(a_{i-1})·
//!   RotZ(q_i + theta_offset_i)·TransZ(d_i)`, and [`dh`] converts between the two forms.
//!   Link frame `i` therefore has its z axis on joint `i` and its origin on that axis.
//! - The base frame has its origin at the base centre of mass; arm frame 0 sits at
//!   `base_to_joint1` in it. The base pose is the base CoM position plus a unit quaternion
//!   (Hamilton, scalar first, body-to-inertial).
//! - Every vector and matrix this module returns is expressed in the inertial frame. Twists are
//!   ordered `[linear; angular]`; `v_b` is the velocity of the base centre of mass.
//!
//! # Collision shapes
//! [`shapes`] holds each body's collision shape (a box for the base, a capsule per link, in
//! the link frames), validated apart from the mass model; the tracker's clearance checks
//! place them with [`ArmShapes::place`].
//!
//! # Momentum point
//! Hb and Hbm give `[P; L_b] = Hb·[v_b; ω_b] + Hbm·q̇`, where `L_b` is the angular momentum
//! **about the base centre of mass**. With that point, Hb is the locked-system inertia seen
//! from the base, hence symmetric positive-definite, and is solved by [`cholesky`]. Since
//! `L_b = L_O − r_b × P`, the pair `P = 0, L_b = 0` is the same condition as zero momentum
//! about any fixed point or about the system CoM, so J* does not depend on this choice.
//!
//! # Panic freedom
//! Fixed-size nalgebra types only, no heap, no recursion, loops bounded by the joint count.
//! Element access goes through iterators or `get`, and failures (non-finite input, a matrix
//! that is not positive-definite) are returned as small `Copy` errors.

pub mod cholesky;
pub mod dh;
pub mod dls;
pub mod forward;
pub mod generalized;
pub mod jacobian;
pub mod model;
pub mod momentum;
pub mod shapes;
pub mod validate;

pub use cholesky::{Cholesky, CholeskyError};
pub use dh::{
    DhConversionError, DhRow, StandardDhRow, modified_from_standard, standard_from_modified,
};
pub use dls::{DampingRule, DlsError, DlsSolution, damped_least_squares};
pub use forward::{BasePose, ForwardKinematics, Frame};
pub use generalized::{KinematicState, KinematicsError};
pub use model::{BaseInertia, JointLimit, LinkInertia, Model, ModelParams, Mount};
pub use momentum::MomentumMatrices;
pub use shapes::{ArmShapes, BaseBox, LinkCapsule, PlacedShapes, ShapeError};
pub use validate::{
    Body, MASS_RANGE, MAX_ANGLE, MAX_INERTIA, MAX_LENGTH, MIN_BASE_INERTIA, ModelError, Part,
};

/// Largest inertial coordinate a position (of the base, of a placed scene's origin) may have
/// (m). J* does not depend on where the base is; measured against the base at the origin it
/// differs by 7e-11 at 1e6 m, 5e-8 at 1e9 m and 1e-4 at 1e12 m, and at 1e300 m the
/// end-effector's offset of about a metre is lost entirely.
pub const MAX_INERTIAL_POSITION: f64 = 1e6;

/// Number of joints (and of links) of the arm.
pub const JOINTS: usize = 7;

/// Joint-space vector (angles in rad, or rates in rad/s).
pub type JointVector<T> = nalgebra::SVector<T, JOINTS>;
/// 6×7 matrix mapping joint rates to a twist `[linear; angular]`.
pub type Jacobian<T> = nalgebra::SMatrix<T, 6, JOINTS>;
/// 6×6 matrix on twists.
pub type Matrix6<T> = nalgebra::SMatrix<T, 6, 6>;
/// Twist or momentum `[linear; angular]`.
pub type Vector6<T> = nalgebra::SVector<T, 6>;

/// Reads one element, returning zero when out of range. Every caller indexes inside the
/// const dimensions, so the fallback is unreachable; it exists so that no panic branch does.
#[inline(always)]
pub(crate) fn el<T: nalgebra::RealField + Copy, const R: usize, const C: usize>(
    m: &nalgebra::SMatrix<T, R, C>,
    i: usize,
    j: usize,
) -> T {
    m.get((i, j)).copied().unwrap_or_else(T::zero)
}

/// Writes one element; out-of-range writes are ignored (unreachable, see [`el`]).
#[inline(always)]
pub(crate) fn set_el<T: nalgebra::RealField + Copy, const R: usize, const C: usize>(
    m: &mut nalgebra::SMatrix<T, R, C>,
    i: usize,
    j: usize,
    v: T,
) {
    if let Some(x) = m.get_mut((i, j)) {
        *x = v;
    }
}

/// Converts an `f64` constant into the working scalar.
#[inline(always)]
pub(crate) fn c<T: nalgebra::RealField>(x: f64) -> T {
    nalgebra::convert(x)
}

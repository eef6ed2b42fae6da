//! Why a model is rejected and the checks that reject it: the bodies and parts an error
//! names, the ranges a model must keep, and the inertia and range tests that
//! [`Model::new_checked`](super::Model::new_checked) runs once so that every later evaluation
//! can assume a physical model.

use core::fmt;

use nalgebra::{Matrix3, RealField, Vector3};

use super::c;
use super::model::ModelParams;

/// A body of the system, for error reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    /// The base (B0).
    Base,
    /// Link 1..=7.
    Link(u8),
}

/// A part of [`ModelParams`], for error reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// DH row of joint 1..=7.
    Dh(u8),
    /// The mount pose.
    Mount,
    /// A body's mass properties.
    Body(Body),
    /// The tool point.
    Tool,
    /// Limits of joint 1..=7.
    Limit(u8),
}

/// Why a model was rejected.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// NaN or infinity somewhere in the part.
    NonFinite(Part),
    /// Mass is zero or negative.
    NonPositiveMass(Body),
    /// Inertia tensor is not symmetric.
    InertiaNotSymmetric(Body),
    /// Inertia has a negative principal moment or breaks the triangle inequality
    /// (`I_1 <= I_2 + I_3`), so no mass distribution has it.
    InertiaNotPhysical(Body),
    /// Base inertia is singular: the base needs a positive-definite inertia for Hb to be SPD.
    BaseInertiaSingular,
    /// Mount rotation is not orthonormal with determinant +1.
    MountNotRotation,
    /// Joint limits are not `lower < upper`.
    BadJointLimits(u8),
    /// A length of the part is beyond [`MAX_LENGTH`].
    LengthOutOfRange(Part),
    /// An angle of the part is beyond [`MAX_ANGLE`].
    AngleOutOfRange(Part),
    /// The body's mass is outside [`MASS_RANGE`].
    MassOutOfRange(Body),
    /// An inertia entry of the body is beyond [`MAX_INERTIA`], or (the base) a diagonal
    /// entry is below [`MIN_BASE_INERTIA`].
    InertiaOutOfRange(Body),
}

/// Largest length of a model (m): DH `a` and `d`, the mount position, link centres of mass
/// and the tool. Beyond it the arm is not an arm, and near `1e308` the forward kinematics
/// overflows (`model` then printed the model and `track` blamed the scene file).
pub const MAX_LENGTH: f64 = 1e3;
/// Largest angle of a model (rad): DH `alpha` and offsets, joint limits (159 turns).
pub const MAX_ANGLE: f64 = 1e3;
/// Range of every mass (kg): no subnormal body; the top leaves room for the limit case of a
/// base so heavy that J* becomes Jm (1e12 kg in `tests/tests/kinematics.rs`).
pub const MASS_RANGE: [f64; 2] = [1e-6, 1e15];
/// Largest inertia entry (kg·m²): the largest mass at the largest length.
pub const MAX_INERTIA: f64 = 1e21;
/// Smallest diagonal entry of the base inertia (kg·m²): Hb must stay well conditioned.
pub const MIN_BASE_INERTIA: f64 = 1e-9;

impl fmt::Display for Body {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Base => f.write_str("base"),
            Self::Link(i) => write!(f, "link {i}"),
        }
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Dh(i) => write!(f, "DH row {i}"),
            Self::Mount => f.write_str("base_to_joint1"),
            Self::Body(b) => write!(f, "{b}"),
            Self::Tool => f.write_str("tool"),
            Self::Limit(i) => write!(f, "limits of joint {i}"),
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(p) => write!(f, "non-finite number in {p}"),
            Self::NonPositiveMass(b) => write!(f, "mass of {b} must be positive"),
            Self::InertiaNotSymmetric(b) => write!(f, "inertia of {b} is not symmetric"),
            Self::InertiaNotPhysical(b) => write!(
                f,
                "inertia of {b} is not physical (negative moment or triangle inequality broken)"
            ),
            Self::BaseInertiaSingular => f.write_str("base inertia is not positive-definite"),
            Self::MountNotRotation => f.write_str("base_to_joint1 rotation is not a rotation"),
            Self::BadJointLimits(i) => write!(f, "joint {i} limits need lower < upper"),
            // The bounds as text, not formatted floats: float formatting would add kilobytes
            // to the flight image (tests/tests/kinematics.rs checks the text).
            Self::LengthOutOfRange(p) => write!(f, "a length in {p} is beyond ±1e3 m"),
            Self::AngleOutOfRange(p) => write!(f, "an angle in {p} is beyond ±1e3 rad"),
            Self::MassOutOfRange(b) => write!(f, "mass of {b} must be within [1e-6, 1e15] kg"),
            Self::InertiaOutOfRange(b) => write!(
                f,
                "inertia of {b} needs entries within ±1e21 kg·m² (and, for the base, diagonal \
                 entries of at least 1e-9)"
            ),
        }
    }
}

impl core::error::Error for ModelError {}

pub(super) fn finite_mat<T: RealField + Copy>(m: &Matrix3<T>) -> bool {
    m.iter().all(|x| x.is_finite())
}

pub(super) fn finite_vec<T: RealField + Copy>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Relative tolerance for validation: loose enough for values typed with a few digits or
/// cast to `f32`, tight enough to catch real mistakes.
pub(super) fn tol<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt() * c(10.0)
}

/// Checks symmetry and realisability. A tensor is realisable iff its second-moment matrix
/// `S = tr(I)/2·E − I = ∫ r rᵀ dm` is positive semi-definite: that one test covers both
/// non-negative principal moments and the triangle inequality, in any frame.
pub(super) fn check_inertia<T: RealField + Copy>(
    i: &Matrix3<T>,
    body: Body,
) -> Result<(), ModelError> {
    if !finite_mat(i) {
        return Err(ModelError::NonFinite(Part::Body(body)));
    }
    let scale = i.iter().fold(T::zero(), |m, x| m.max(x.abs()));
    let eps = tol::<T>() * scale;
    if (i - i.transpose()).iter().any(|x| x.abs() > eps) {
        return Err(ModelError::InertiaNotSymmetric(body));
    }
    let s = Matrix3::identity() * (i.trace() * c(0.5)) - i;
    // PSD <=> every principal minor >= 0 (all of them, not only the leading ones).
    let m = |r: usize, k: usize| super::el(&s, r, k);
    let diag_ok = (0..3).all(|k| m(k, k) >= -eps);
    let pairs = [(0, 1), (0, 2), (1, 2)];
    let minors_ok = pairs
        .iter()
        .all(|&(a, b)| m(a, a) * m(b, b) - m(a, b) * m(b, a) >= -eps * scale);
    let det_ok = s.determinant() >= -eps * scale * scale;
    if diag_ok && minors_ok && det_ok {
        Ok(())
    } else {
        Err(ModelError::InertiaNotPhysical(body))
    }
}

/// The ranges of a model whose other checks passed (issue 16): lengths, angles, masses and
/// inertias where the kinematics means something and cannot overflow.
pub(super) fn check_ranges<T: RealField + Copy>(p: &ModelParams<T>) -> Result<(), ModelError> {
    let within = |x: T, limit: f64| x.abs() <= c(limit);
    let lengths = |v: &Vector3<T>| v.iter().all(|x| within(*x, MAX_LENGTH));
    for (row, n) in p.dh.iter().zip(1u8..) {
        if !(within(row.a, MAX_LENGTH) && within(row.d, MAX_LENGTH)) {
            return Err(ModelError::LengthOutOfRange(Part::Dh(n)));
        }
        if !(within(row.alpha, MAX_ANGLE) && within(row.theta_offset, MAX_ANGLE)) {
            return Err(ModelError::AngleOutOfRange(Part::Dh(n)));
        }
    }
    if !lengths(&p.base_to_joint1.position) {
        return Err(ModelError::LengthOutOfRange(Part::Mount));
    }
    if !lengths(&p.tool) {
        return Err(ModelError::LengthOutOfRange(Part::Tool));
    }
    for (lim, n) in p.limits.iter().zip(1u8..) {
        if !(within(lim.lower, MAX_ANGLE) && within(lim.upper, MAX_ANGLE)) {
            return Err(ModelError::AngleOutOfRange(Part::Limit(n)));
        }
    }
    let bodies = core::iter::once((Body::Base, p.base.mass, &p.base.inertia)).chain(
        p.links
            .iter()
            .zip(1u8..)
            .map(|(l, n)| (Body::Link(n), l.mass, &l.inertia)),
    );
    for (body, mass, inertia) in bodies {
        if !(mass >= c(MASS_RANGE[0]) && mass <= c(MASS_RANGE[1])) {
            return Err(ModelError::MassOutOfRange(body));
        }
        let base_ok =
            body != Body::Base || inertia.diagonal().iter().all(|x| *x >= c(MIN_BASE_INERTIA));
        if !(base_ok && inertia.iter().all(|x| within(*x, MAX_INERTIA))) {
            return Err(ModelError::InertiaOutOfRange(body));
        }
    }
    for (link, n) in p.links.iter().zip(1u8..) {
        if !lengths(&link.com) {
            return Err(ModelError::LengthOutOfRange(Part::Body(Body::Link(n))));
        }
    }
    Ok(())
}

//! The manipulator model: plain parameters, validated once by [`Model::new_checked`].
//!
//! The core has no file I/O: the host reads `models/srs7.toml` and fills [`ModelParams`].
//! Validation happens here, once, so that every later evaluation can assume finite numbers,
//! positive masses, physically realisable inertias and a proper mount rotation.

use core::fmt;

use nalgebra::{Matrix3, RealField, Vector3};

use super::cholesky::Cholesky;
use super::dh::DhRow;
use super::{JOINTS, c};

/// Mass properties of the base; its frame origin is the base centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseInertia<T> {
    /// Mass (kg).
    pub mass: T,
    /// Inertia tensor about the base CoM, in the base frame (kg·m²).
    pub inertia: Matrix3<T>,
}

/// Mass properties of one link, in its modified-DH link frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkInertia<T> {
    /// Mass (kg).
    pub mass: T,
    /// Centre of mass in link frame `i` (m).
    pub com: Vector3<T>,
    /// Inertia tensor about the link CoM, in link frame `i` (kg·m²).
    pub inertia: Matrix3<T>,
}

/// Pose of arm frame 0 in the base frame (measured from the base CoM).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mount<T> {
    /// Position of frame 0's origin (m).
    pub position: Vector3<T>,
    /// Rotation from frame 0 to the base frame (proper orthonormal).
    pub rotation: Matrix3<T>,
}

/// Joint travel (rad); the kinematics ignores it, trackers and planners use it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimit<T> {
    /// Lowest allowed angle (rad).
    pub lower: T,
    /// Highest allowed angle (rad).
    pub upper: T,
}

/// Everything that defines the arm, as plain data (SI units, modified DH).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelParams<T> {
    /// Modified-DH rows, joint 1 first.
    pub dh: [DhRow<T>; JOINTS],
    /// Pose of arm frame 0 in the base frame.
    pub base_to_joint1: Mount<T>,
    /// Base mass properties.
    pub base: BaseInertia<T>,
    /// Link mass properties, link 1 first.
    pub links: [LinkInertia<T>; JOINTS],
    /// End-effector point in link frame 7 (m).
    pub tool: Vector3<T>,
    /// Joint limits, joint 1 first.
    pub limits: [JointLimit<T>; JOINTS],
}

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

/// A validated model with its derived constants.
#[derive(Clone, Copy, Debug)]
pub struct Model<T> {
    params: ModelParams<T>,
    pub(crate) sin_alpha: [T; JOINTS],
    pub(crate) cos_alpha: [T; JOINTS],
    pub(crate) total_mass: T,
}

fn finite_mat<T: RealField + Copy>(m: &Matrix3<T>) -> bool {
    m.iter().all(|x| x.is_finite())
}

fn finite_vec<T: RealField + Copy>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Relative tolerance for validation: loose enough for values typed with a few digits or
/// cast to `f32`, tight enough to catch real mistakes.
fn tol<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt() * c(10.0)
}

/// Checks symmetry and realisability. A tensor is realisable iff its second-moment matrix
/// `S = tr(I)/2·E − I = ∫ r rᵀ dm` is positive semi-definite: that one test covers both
/// non-negative principal moments and the triangle inequality, in any frame.
fn check_inertia<T: RealField + Copy>(i: &Matrix3<T>, body: Body) -> Result<(), ModelError> {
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
fn check_ranges<T: RealField + Copy>(p: &ModelParams<T>) -> Result<(), ModelError> {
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

impl<T: RealField + Copy> Model<T> {
    /// Validates `params` and precomputes what every evaluation needs.
    ///
    /// Links may have a singular inertia (Table 2 gives zeros for B7: a point mass); the
    /// base may not, because Hb must stay positive-definite.
    pub fn new_checked(params: ModelParams<T>) -> Result<Self, ModelError> {
        for (row, n) in params.dh.iter().zip(1u8..) {
            if ![row.alpha, row.a, row.d, row.theta_offset]
                .iter()
                .all(|x| x.is_finite())
            {
                return Err(ModelError::NonFinite(Part::Dh(n)));
            }
        }
        let m = &params.base_to_joint1;
        if !finite_vec(&m.position) || !finite_mat(&m.rotation) {
            return Err(ModelError::NonFinite(Part::Mount));
        }
        let orth = m.rotation.transpose() * m.rotation - Matrix3::identity();
        if orth.iter().any(|x| x.abs() > tol()) || m.rotation.determinant() <= T::zero() {
            return Err(ModelError::MountNotRotation);
        }
        if !params.base.mass.is_finite() {
            return Err(ModelError::NonFinite(Part::Body(Body::Base)));
        }
        if params.base.mass <= T::zero() {
            return Err(ModelError::NonPositiveMass(Body::Base));
        }
        check_inertia(&params.base.inertia, Body::Base)?;
        // The realisability test allows a flat body; the base must be strictly PD.
        let base_sym: Matrix3<T> =
            (params.base.inertia + params.base.inertia.transpose()) * c::<T>(0.5);
        if Cholesky::new(&base_sym).is_err() {
            return Err(ModelError::BaseInertiaSingular);
        }
        for (link, n) in params.links.iter().zip(1u8..) {
            let body = Body::Link(n);
            if !link.mass.is_finite() || !finite_vec(&link.com) {
                return Err(ModelError::NonFinite(Part::Body(body)));
            }
            if link.mass <= T::zero() {
                return Err(ModelError::NonPositiveMass(body));
            }
            check_inertia(&link.inertia, body)?;
        }
        if !finite_vec(&params.tool) {
            return Err(ModelError::NonFinite(Part::Tool));
        }
        for (lim, n) in params.limits.iter().zip(1u8..) {
            if !lim.lower.is_finite() || !lim.upper.is_finite() {
                return Err(ModelError::NonFinite(Part::Limit(n)));
            }
            if lim.lower >= lim.upper {
                return Err(ModelError::BadJointLimits(n));
            }
        }
        check_ranges(&params)?;
        let sin_alpha = params.dh.map(|r| r.alpha.sin());
        let cos_alpha = params.dh.map(|r| r.alpha.cos());
        let total_mass = params
            .links
            .iter()
            .fold(params.base.mass, |s, l| s + l.mass);
        Ok(Self {
            params,
            sin_alpha,
            cos_alpha,
            total_mass,
        })
    }

    /// The validated parameters.
    pub fn params(&self) -> &ModelParams<T> {
        &self.params
    }

    /// Mass of the whole system, base plus links (kg).
    pub fn total_mass(&self) -> T {
        self.total_mass
    }

    /// The same model in another scalar type (e.g. the host's `f64` model for an `f32`
    /// target), validated again in that type.
    pub fn cast<U: RealField + Copy>(&self) -> Result<Model<U>, ModelError> {
        Model::new_checked(self.params.cast())
    }
}

impl<T: RealField + Copy> ModelParams<T> {
    /// Converts every number to another scalar type through `f64` (no validation; a value
    /// `f64` cannot hold becomes NaN, which [`Model::new_checked`] then rejects).
    pub fn cast<U: RealField + Copy>(&self) -> ModelParams<U> {
        let cv = |x: T| -> U {
            nalgebra::convert(nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN))
        };
        ModelParams {
            dh: self.dh.map(|r| DhRow {
                alpha: cv(r.alpha),
                a: cv(r.a),
                d: cv(r.d),
                theta_offset: cv(r.theta_offset),
            }),
            base_to_joint1: Mount {
                position: self.base_to_joint1.position.map(cv),
                rotation: self.base_to_joint1.rotation.map(cv),
            },
            base: BaseInertia {
                mass: cv(self.base.mass),
                inertia: self.base.inertia.map(cv),
            },
            links: self.links.map(|l| LinkInertia {
                mass: cv(l.mass),
                com: l.com.map(cv),
                inertia: l.inertia.map(cv),
            }),
            tool: self.tool.map(cv),
            limits: self.limits.map(|l| JointLimit {
                lower: cv(l.lower),
                upper: cv(l.upper),
            }),
        }
    }
}

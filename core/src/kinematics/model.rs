//! The manipulator model: plain parameters, validated once by [`Model::new_checked`].
//!
//! The core has no file I/O: the host reads `models/srs7.toml` and fills [`ModelParams`].
//! Validation happens here, once, so that every later evaluation can assume finite numbers,
//! positive masses, physically realisable inertias and a proper mount rotation. The errors,
//! the ranges and the inertia and range checks are `validate.rs`.

use nalgebra::{Matrix3, RealField, Vector3};

use super::cholesky::Cholesky;
use super::dh::DhRow;
use super::validate::{check_inertia, check_ranges, finite_mat, finite_vec, tol};
use super::{Body, JOINTS, ModelError, Part, c};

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

/// A validated model with its derived constants.
#[derive(Clone, Copy, Debug)]
pub struct Model<T> {
    params: ModelParams<T>,
    pub(crate) sin_alpha: [T; JOINTS],
    pub(crate) cos_alpha: [T; JOINTS],
    pub(crate) total_mass: T,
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

//! Placing a scene in the arm's workspace, and the reach check.
//!
//! A scene point `p` (scene units) is at `origin + scale · R · p` in the inertial frame
//! ([`Placement`]). The arm can only follow waypoints that lie within its reach from the
//! shoulder; [`check_reach`] refuses a path whose waypoint is farther than a fraction of the
//! reach bound from the shoulder at the initial base pose.
//!
//! # Reach bound
//! The shoulder is the origin of link frame 1, which is fixed on the base (it does not move
//! with `q1`). Every later frame origin is at most `|a_{i-1}| + |d_i|` from the previous one,
//! and the tool point is `|tool|` from frame 7, so no configuration puts the end-effector
//! farther than `Σ_{i=2..7} (|a_{i-1}| + |d_i|) + |tool|` from the shoulder (triangle
//! inequality). For the S-R-S arm that is `d3 + d5 + d7 = 3.16 m`, reached only by the
//! stretched, singular arm: hence a fraction below 1.
//!
//! Because the base floats, the shoulder moves while the arm tracks (about a tenth of the arm's
//! own centre-of-mass motion for the reference model); the fraction must leave room for that.

use nalgebra::{Matrix3, RealField, Vector3};

use super::{TrackError, to_f32};
use crate::kinematics::{BasePose, JointVector, MAX_INERTIAL_POSITION, Model, c};

/// Range of a placement's scale (m per scene unit): no subnormal or overflowing scale; a
/// scene's coordinates are at most `1e12` ([`crate::geometry::MAX_COORDINATE`]).
pub const SCALE_RANGE: [f64; 2] = [1e-12, 1e12];

/// Scale and pose of a scene in the inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement<T: nalgebra::Scalar> {
    scale: T,
    origin: Vector3<T>,
    rotation: Matrix3<T>,
}

impl<T: RealField + Copy> Placement<T> {
    /// A placement with `scale` metres per scene unit (in [`SCALE_RANGE`]), the scene origin
    /// at `origin` (m, inertial, within [`MAX_INERTIAL_POSITION`]) and the scene axes rotated
    /// by `rotation` (scene to inertial, proper orthonormal within `1e-6`).
    pub fn new_checked(
        scale: T,
        origin: Vector3<T>,
        rotation: Matrix3<T>,
    ) -> Result<Self, TrackError> {
        let [lo, hi] = SCALE_RANGE;
        if !(scale >= c(lo) && scale <= c(hi)) {
            return Err(TrackError::BadPlacement(
                "scale (within [1e-12, 1e12] m per unit)",
            ));
        }
        let far = c::<T>(MAX_INERTIAL_POSITION);
        if !origin.iter().all(|x| x.is_finite() && x.abs() <= far) {
            return Err(TrackError::BadPlacement("origin (within ±1e6 m)"));
        }
        if !rotation.iter().all(|x| x.is_finite()) {
            return Err(TrackError::BadPlacement("rotation"));
        }
        let orth = rotation.transpose() * rotation - Matrix3::identity();
        let tol = c::<T>(1e-6);
        if orth.iter().any(|x| x.abs() > tol) || rotation.determinant() <= T::zero() {
            return Err(TrackError::BadPlacement("rotation"));
        }
        Ok(Self {
            scale,
            origin,
            rotation,
        })
    }

    /// Metres per scene unit.
    pub fn scale(&self) -> T {
        self.scale
    }

    /// Inertial position of the scene origin (m).
    pub fn origin(&self) -> Vector3<T> {
        self.origin
    }

    /// Rotation from scene axes to inertial axes.
    pub fn rotation(&self) -> Matrix3<T> {
        self.rotation
    }

    /// The inertial position (m) of scene point `p`.
    pub fn to_inertial(&self, p: &Vector3<T>) -> Vector3<T> {
        self.origin + self.rotation * p * self.scale
    }
}

/// Upper bound on the end-effector's distance from the shoulder (m), see the module docs.
pub fn reach_bound<T: RealField + Copy>(model: &Model<T>) -> T {
    let p = model.params();
    let links =
        p.dh.iter()
            .skip(1)
            .fold(T::zero(), |s, r| s + r.a.abs() + r.d.abs());
    links + p.tool.norm()
}

/// The shoulder (origin of link frame 1) in the inertial frame for base pose `base`.
pub fn shoulder<T: RealField + Copy>(model: &Model<T>, base: &BasePose<T>) -> Vector3<T> {
    let fk = model.forward(base, &JointVector::zeros());
    fk.links.first().map_or(fk.frame0.position, |f| f.position)
}

/// What [`check_reach`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachReport<T> {
    /// Reach bound (m).
    pub reach: T,
    /// Largest waypoint distance from the shoulder (m).
    pub max_distance: T,
    /// Smallest waypoint distance from the shoulder (m).
    pub min_distance: T,
    /// Index of the farthest waypoint.
    pub farthest: u16,
}

/// Checks that every waypoint is finite and at most `fraction · reach` from the shoulder at
/// base pose `base`. `fraction` must be in `(0, 1]`.
pub fn check_reach<T: RealField + Copy>(
    model: &Model<T>,
    base: &BasePose<T>,
    waypoints: &[Vector3<T>],
    fraction: T,
) -> Result<ReachReport<T>, TrackError> {
    if !(fraction.is_finite() && fraction > T::zero() && fraction <= T::one()) {
        return Err(TrackError::BadConfig("reach_fraction"));
    }
    if waypoints.len() > usize::from(u16::MAX) {
        return Err(TrackError::BadConfig("waypoints (at most 65535)"));
    }
    let reach = reach_bound(model);
    let limit = reach * fraction;
    let s = shoulder(model, base);
    let mut report = ReachReport {
        reach,
        max_distance: T::zero(),
        min_distance: T::max_value().unwrap_or_else(T::one),
        farthest: 0,
    };
    for (p, i) in waypoints.iter().zip(0u16..) {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(TrackError::NonFiniteWaypoint(i));
        }
        let d = (p - s).norm();
        if d > limit {
            return Err(TrackError::BeyondReach {
                waypoint: i,
                distance: to_f32(d),
                limit: to_f32(limit),
            });
        }
        if d > report.max_distance {
            report.max_distance = d;
            report.farthest = i;
        }
        report.min_distance = report.min_distance.min(d);
    }
    Ok(report)
}

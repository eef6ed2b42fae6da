//! Collision shapes of the bodies: a box for the base, a capsule along every link.
//!
//! The paper gives no link geometry; the model file chooses it (`models/srs7.toml`, CHOICE
//! comments) and the host fills [`ArmShapes`]. Every capsule is given by the two ends of its
//! axis in its own link frame (the modified-DH frame of [`super::Model::forward`]) and a
//! radius; the base box by its centre and half-extents in the base frame (axes of the base
//! frame). [`ArmShapes::place`] puts them in the inertial frame for one state, as plain point
//! sets the GJK distance of [`crate::geometry::capsule`] takes.
//!
//! The shapes are kept apart from [`super::ModelParams`]: the mass model alone decides the
//! motion, so a change of link geometry can never change a trajectory that ignores obstacles.

use core::fmt;

use nalgebra::{RealField, Vector3};

use super::validate::Body;
use super::{ForwardKinematics, JOINTS};
use crate::geometry::Capsule;

/// A link's capsule: axis ends in link frame `i` (m) and radius (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkCapsule<T> {
    /// First axis end, link frame.
    pub from: Vector3<T>,
    /// Second axis end, link frame.
    pub to: Vector3<T>,
    /// Radius (m), positive.
    pub radius: T,
}

/// The base's box: centre and half-extents along the base axes (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseBox<T> {
    /// Centre in the base frame.
    pub center: Vector3<T>,
    /// Half-extents along the base frame's x, y, z, positive.
    pub half_extents: Vector3<T>,
}

/// Why a set of shapes was rejected.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeError {
    /// NaN or infinity in a body's shape.
    NonFinite(Body),
    /// A link radius or a base half-extent is zero or negative.
    NonPositiveSize(Body),
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(b) => write!(f, "non-finite number in the collision shape of {b}"),
            Self::NonPositiveSize(Body::Base) => {
                f.write_str("collision box of the base needs positive half-extents")
            }
            Self::NonPositiveSize(b) => write!(f, "collision radius of {b} must be positive"),
        }
    }
}

impl core::error::Error for ShapeError {}

/// Validated shapes of the base and the seven links.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmShapes<T> {
    base: BaseBox<T>,
    links: [LinkCapsule<T>; JOINTS],
}

/// The shapes at one state, in the inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedShapes<T: nalgebra::Scalar> {
    /// The base box's eight corners.
    pub base: [Vector3<T>; 8],
    /// Link capsules, link 1 first.
    pub links: [Capsule<T>; JOINTS],
}

fn finite3<T: RealField + Copy>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl<T: RealField + Copy> ArmShapes<T> {
    /// Checks that every number is finite, every radius and half-extent positive.
    pub fn new_checked(
        base: BaseBox<T>,
        links: [LinkCapsule<T>; JOINTS],
    ) -> Result<Self, ShapeError> {
        if !(finite3(&base.center) && finite3(&base.half_extents)) {
            return Err(ShapeError::NonFinite(Body::Base));
        }
        if base.half_extents.iter().any(|&h| h <= T::zero()) {
            return Err(ShapeError::NonPositiveSize(Body::Base));
        }
        for (l, n) in links.iter().zip(1u8..) {
            if !(finite3(&l.from) && finite3(&l.to) && l.radius.is_finite()) {
                return Err(ShapeError::NonFinite(Body::Link(n)));
            }
            if l.radius <= T::zero() {
                return Err(ShapeError::NonPositiveSize(Body::Link(n)));
            }
        }
        Ok(Self { base, links })
    }

    /// The base box.
    pub fn base(&self) -> &BaseBox<T> {
        &self.base
    }

    /// The link capsules, link 1 first.
    pub fn links(&self) -> &[LinkCapsule<T>; JOINTS] {
        &self.links
    }

    /// The largest link radius (m).
    pub fn max_radius(&self) -> T {
        self.links.iter().fold(T::zero(), |m, l| m.max(l.radius))
    }

    /// Every shape in the inertial frame for the state `fk`.
    pub fn place(&self, fk: &ForwardKinematics<T>) -> PlacedShapes<T> {
        let mut base = [Vector3::zeros(); 8];
        let h = self.base.half_extents;
        for (corner, i) in base.iter_mut().zip(0u8..) {
            let pick = |bit: u8, e: T| if i & bit == 0 { -e } else { e };
            let local = self.base.center + Vector3::new(pick(1, h.x), pick(2, h.y), pick(4, h.z));
            *corner = fk.base.transform_point(&local);
        }
        let mut links = [Capsule {
            a: Vector3::zeros(),
            b: Vector3::zeros(),
            radius: T::zero(),
        }; JOINTS];
        for ((dst, s), f) in links.iter_mut().zip(self.links.iter()).zip(fk.links.iter()) {
            *dst = Capsule {
                a: f.transform_point(&s.from),
                b: f.transform_point(&s.to),
                radius: s.radius,
            };
        }
        PlacedShapes { base, links }
    }

    /// The same shapes in another scalar type (validated again).
    pub fn cast<U: RealField + Copy>(&self) -> Result<ArmShapes<U>, ShapeError> {
        let cv = |x: T| -> U {
            nalgebra::convert(nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN))
        };
        ArmShapes::new_checked(
            BaseBox {
                center: self.base.center.map(cv),
                half_extents: self.base.half_extents.map(cv),
            },
            self.links.map(|l| LinkCapsule {
                from: l.from.map(cv),
                to: l.to.map(cv),
                radius: cv(l.radius),
            }),
        )
    }
}

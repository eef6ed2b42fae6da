//! Geometry layer: convex obstacles as face planes, boxes, and the exact segment test; the
//! capsule-versus-hull distance of the arm's links.
//!
//! The obstacle tests are `f64`: they run once per scene (grid build), never in the colony's
//! hot loop, and exactness matters more than speed because one wrong segment verdict changes
//! the grid optimum. [`filter`] decides most of them in `f32` with a proven error bound (an
//! `f32` verdict is given only when it equals the `f64` one), so that a Cortex-M4F's
//! single-precision FPU does the bulk of a grid build. [`capsule`] (GJK distance) is generic
//! over the scalar because the tracker runs it every control period in its working precision.

mod aabb;
pub mod capsule;
pub mod filter;
mod hull;
mod polyhedron;
mod simplex;
mod solid;

pub use aabb::Aabb;
pub use capsule::{Capsule, CapsuleDistance, ClosestPoints, hull_distance};
pub use hull::{HullError, MAX_FACES, MAX_VERTICES, MIN_EXTENT, faces_for};
pub use polyhedron::{ConvexPolyhedron, Plane};
pub use solid::Solid;

/// Largest coordinate magnitude the geometry takes (scene units). Below it no product the
/// geometry forms (a squared norm, a cross product of differences, a tolerance) can overflow
/// `f64` or lose the small distances the tolerances of the scene (`1e-9` of its extent) and
/// of a hull (`1e-9` of its extent, at least `1e-12`) are made of; near `1e154` a cross
/// product overflows, and coordinates of `1e300` used to be refused as "coplanar".
pub const MAX_COORDINATE: f64 = 1e12;

/// True when every component is finite and within [`MAX_COORDINATE`] in magnitude.
#[inline]
pub fn in_range3(p: &[f64; 3]) -> bool {
    p.iter().all(|c| c.abs() <= MAX_COORDINATE)
}

/// A point or vector in the scene's world frame.
pub type Vec3 = nalgebra::Vector3<f64>;

/// Converts a plain triple to a [`Vec3`].
#[inline]
pub fn vec3(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

/// True when all three components are finite.
#[inline]
pub fn is_finite3(p: &[f64; 3]) -> bool {
    p.iter().all(|c| c.is_finite())
}

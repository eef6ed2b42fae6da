//! Geometry layer: convex obstacles as face planes, boxes, and the exact segment test; the
//! capsule-versus-hull distance of the arm's links.
//!
//! Everything here is `f64`: it runs once per scene (grid build), never in the colony's hot
//! loop, and exactness matters more than speed because one wrong segment verdict changes the
//! grid optimum. The exception is [`capsule`] (GJK distance), generic over the scalar because
//! the tracker runs it every control period in its working precision.

mod aabb;
pub mod capsule;
mod hull;
mod polyhedron;
mod simplex;

pub use aabb::Aabb;
pub use capsule::{Capsule, CapsuleDistance, ClosestPoints, hull_distance};
pub use hull::{HullError, MAX_FACES, MAX_VERTICES};
pub use polyhedron::{ConvexPolyhedron, Plane};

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

//! Link clearance: every body's shape against every obstacle, and how fast each gap closes.
//!
//! An [`ArmScene`] holds what the whole-arm checks need beside the model: the bodies' shapes
//! ([`ArmShapes`]), the obstacles as vertex sets in the inertial frame ([`Obstacle`],
//! caller-owned) and the clearance every body must keep. [`ArmScene::proximities`] measures
//! each (body, obstacle) pair with the GJK distance of [`crate::geometry::capsule`] (the
//! base as its box's eight corners, a link as its capsule); [`ArmScene::nearest`] keeps
//! the smallest.
//!
//! The rate at which a gap closes comes from the witness point `p` on the body: with the
//! obstacle fixed and `n` the unit normal from the obstacle to `p`, `ḋ = nᵀ·v_p`, and `v_p`
//! follows from the joint rates through the free-floating Jacobian of that point,
//! `J*_p = Jm_p + [E, −[p − r_b]×]·(−Hb⁻¹·Hbm)` (position rows; only the base-twist part for
//! the base). [`gap_rate_row`] returns `nᵀ·J*_p`, the row the arm law constrains.

use core::fmt;

use heapless::Vec;
use nalgebra::{RealField, SMatrix, Vector3};

use super::TrackError;
use crate::geometry::{MAX_VERTICES, hull_distance};
use crate::kinematics::{ArmShapes, Body, JOINTS, KinematicState, PlacedShapes, el};

/// Most obstacles an [`ArmScene`] takes (the scene's capacity).
pub const MAX_OBSTACLES: usize = crate::params::MAX_OBSTACLES;
/// Bodies checked: the base and the seven links.
pub const BODIES: usize = JOINTS + 1;

/// A convex obstacle as its vertices in the inertial frame (the hull is implied).
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle<T: nalgebra::Scalar> {
    vertices: Vec<Vector3<T>, MAX_VERTICES>,
}

impl<T: RealField + Copy> Obstacle<T> {
    /// An obstacle from 1..=[`MAX_VERTICES`] finite points; `None` otherwise.
    pub fn new_checked(points: &[Vector3<T>]) -> Option<Self> {
        if points.is_empty() || !points.iter().all(|p| p.iter().all(|x| x.is_finite())) {
            return None;
        }
        let vertices = Vec::from_slice(points).ok()?;
        Some(Self { vertices })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Vector3<T>] {
        &self.vertices
    }
}

/// One body's distance to one obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Proximity<T: nalgebra::Scalar> {
    /// The body.
    pub body: Body,
    /// Index of the obstacle (0-based, scene order).
    pub obstacle: u8,
    /// Surface-to-surface distance (m): negative when they overlap.
    pub clearance: T,
    /// Witness point on the body's axis (capsule) or surface (base), inertial.
    pub on_body: Vector3<T>,
    /// Witness point on the obstacle, inertial.
    pub on_obstacle: Vector3<T>,
}

/// The smallest clearance at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest<T> {
    /// Clearance (m).
    pub clearance: T,
    /// The body.
    pub body: Body,
    /// The obstacle (0-based).
    pub obstacle: u8,
}

impl fmt::Display for Nearest<f64> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} is {:.4} m from obstacle {}",
            self.body,
            self.clearance,
            self.obstacle + 1
        )
    }
}

/// Shapes, obstacles and the required clearance: the whole-arm part of a tracking problem.
#[derive(Clone, Copy, Debug)]
pub struct ArmScene<'a, T: RealField + Copy> {
    shapes: &'a ArmShapes<T>,
    obstacles: &'a [Obstacle<T>],
    required: T,
}

impl<'a, T: RealField + Copy> ArmScene<'a, T> {
    /// `required` (m) is the clearance every body must keep (finite, non-negative); at most
    /// [`MAX_OBSTACLES`] obstacles.
    pub fn new_checked(
        shapes: &'a ArmShapes<T>,
        obstacles: &'a [Obstacle<T>],
        required: T,
    ) -> Result<Self, TrackError> {
        if !(required.is_finite() && required >= T::zero()) {
            return Err(TrackError::BadConfig("required clearance"));
        }
        if obstacles.len() > MAX_OBSTACLES {
            return Err(TrackError::BadConfig("obstacles (too many)"));
        }
        Ok(Self {
            shapes,
            obstacles,
            required,
        })
    }

    /// The shapes.
    pub fn shapes(&self) -> &ArmShapes<T> {
        self.shapes
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle<T>] {
        self.obstacles
    }

    /// The clearance every body must keep (m).
    pub fn required(&self) -> T {
        self.required
    }

    /// Calls `each` with every (body, obstacle) pair's proximity at the placed shapes.
    pub fn proximities(&self, placed: &PlacedShapes<T>, mut each: impl FnMut(Proximity<T>)) {
        for (o, k) in self.obstacles.iter().zip(0u8..) {
            if let Some(c) = hull_distance(&placed.base, o.vertices()) {
                each(Proximity {
                    body: Body::Base,
                    obstacle: k,
                    clearance: c.distance,
                    on_body: c.on_a,
                    on_obstacle: c.on_b,
                });
            }
            for (cap, n) in placed.links.iter().zip(1u8..) {
                if let Some(c) = cap.distance_to_hull(o.vertices()) {
                    each(Proximity {
                        body: Body::Link(n),
                        obstacle: k,
                        clearance: c.clearance,
                        on_body: c.on_axis,
                        on_obstacle: c.on_obstacle,
                    });
                }
            }
        }
    }

    /// The smallest clearance over every pair (`None` without obstacles).
    pub fn nearest(&self, placed: &PlacedShapes<T>) -> Option<Nearest<T>> {
        let mut best: Option<Nearest<T>> = None;
        self.proximities(placed, |p| {
            if best.is_none_or(|b| p.clearance < b.clearance) {
                best = Some(Nearest {
                    clearance: p.clearance,
                    body: p.body,
                    obstacle: p.obstacle,
                });
            }
        });
        best
    }
}

/// `nᵀ·J*_p`: the rate (m/s per unit joint rate) at which the gap of `p` grows, with `n`
/// the unit normal from the obstacle witness to the body witness. `None` when the two
/// witnesses coincide (no normal: the pair already touches).
pub fn gap_rate_row<T: RealField + Copy>(
    ks: &KinematicState<T>,
    p: &Proximity<T>,
) -> Option<SMatrix<T, 1, JOINTS>> {
    let d = p.on_body - p.on_obstacle;
    let len = d.norm();
    if !(len > T::zero() && len.is_finite()) {
        return None;
    }
    let n = d / len;
    let g = &ks.base_twist_per_qdot;
    let lever = p.on_body - ks.fk.base.position;
    let fixed = match p.body {
        Body::Link(k) => Some(ks.fk.point_jacobian(&p.on_body, usize::from(k))),
        Body::Base => None,
    };
    let mut row = SMatrix::<T, 1, JOINTS>::zeros();
    for (k, r) in row.iter_mut().enumerate() {
        let vb = Vector3::new(el(g, 0, k), el(g, 1, k), el(g, 2, k));
        let wb = Vector3::new(el(g, 3, k), el(g, 4, k), el(g, 5, k));
        let mut v = vb + wb.cross(&lever);
        if let Some(j) = &fixed {
            v += Vector3::new(el(j, 0, k), el(j, 1, k), el(j, 2, k));
        }
        *r = n.dot(&v);
    }
    Some(row)
}

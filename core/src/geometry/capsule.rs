//! Distance between a capsule (or any convex point set) and a convex obstacle: GJK.
//!
//! The arm's links are capsules (a segment swept by a sphere) and the obstacles are convex
//! hulls of at most [`super::MAX_VERTICES`] vertices, so the clearance of a link is the
//! distance between its axis segment and the hull, minus the radius. That distance is the
//! distance of the origin to the Minkowski difference `A − B` of the two point sets, which
//! the Gilbert–Johnson–Keerthi algorithm (1988) finds by walking a simplex of support
//! points `w = s_A(−v) − s_B(v)` toward the origin:
//!
//! - the closest point of the current simplex (point, segment, triangle or tetrahedron) to
//!   the origin comes from the Voronoi-region tests of Ericson, *Real-Time Collision
//!   Detection* §5.1.5–5.1.6, which also drop the vertices that do not support it;
//! - it stops when the support point cannot bring the estimate closer (`|v|² − v·w` within a
//!   relative and an absolute tolerance), when the support point is already in the simplex,
//!   when the estimate stops decreasing (rounding), when the simplex encloses the origin
//!   (the sets intersect) or after [`MAX_ITERATIONS`]. For polytopes GJK terminates after
//!   finitely many steps in exact arithmetic; the cap only bounds the work.
//!
//! Unlike the rest of this module this file is generic over `T: RealField + Copy`, because
//! the tracker calls it every control period in the working precision (`f64` on the host,
//! `f32` on the target). No heap, no panics, no recursion; a degenerate simplex (collinear
//! triangle, flat tetrahedron) falls back to its lower-dimensional faces.
//!
//! An overlapping pair reports distance 0 (and a capsule clearance of `−radius`), not the
//! penetration depth: the tracker treats any overlap as a failure, so the depth is not needed.

use nalgebra::{RealField, Vector3};

use super::simplex::{Simplex, Vert, reduce};

/// Most GJK iterations (each adds one support point).
pub const MAX_ITERATIONS: u8 = 64;

/// A segment `a`–`b` swept by a sphere of radius `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule<T: nalgebra::Scalar> {
    /// First end of the axis.
    pub a: Vector3<T>,
    /// Second end of the axis (may equal `a`: a sphere).
    pub b: Vector3<T>,
    /// Radius (m), non-negative.
    pub radius: T,
}

/// The closest points of two convex hulls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoints<T: nalgebra::Scalar> {
    /// Distance between the hulls (0 when they intersect).
    pub distance: T,
    /// Closest point of the first hull.
    pub on_a: Vector3<T>,
    /// Closest point of the second hull.
    pub on_b: Vector3<T>,
    /// Barycentric weight of each first-hull vertex index `i` summed over the simplex:
    /// for a segment `[a, b]`, the parameter of `on_a` along it.
    pub t: T,
    /// True when the hulls intersect (or touch within rounding).
    pub intersecting: bool,
    /// Iterations used.
    pub iterations: u8,
}

/// A capsule's clearance from a convex obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapsuleDistance<T: nalgebra::Scalar> {
    /// Surface-to-surface distance: axis distance minus the radius (negative when they
    /// overlap; `−radius` once the axis itself touches the obstacle).
    pub clearance: T,
    /// Distance from the axis segment to the obstacle.
    pub axis_distance: T,
    /// Closest point on the axis.
    pub on_axis: Vector3<T>,
    /// Closest point on the obstacle.
    pub on_obstacle: Vector3<T>,
    /// Parameter of `on_axis` along the axis, `a` = 0, `b` = 1.
    pub t: T,
}

/// Index and value of the point of `set` farthest along `dir`.
fn support<T: RealField + Copy>(set: &[Vector3<T>], dir: &Vector3<T>) -> (u8, Vector3<T>) {
    let mut best = (0u8, set.first().copied().unwrap_or_else(Vector3::zeros));
    let mut best_dot = best.1.dot(dir);
    for (p, i) in set.iter().zip(0u8..).skip(1) {
        let d = p.dot(dir);
        if d > best_dot {
            best_dot = d;
            best = (i, *p);
        }
    }
    best
}

fn vert<T: RealField + Copy>(a: &[Vector3<T>], b: &[Vector3<T>], v: &Vector3<T>) -> Vert<T> {
    let (ia, pa) = support(a, &(-v));
    let (ib, pb) = support(b, v);
    Vert { w: pa - pb, ia, ib }
}

fn finite_set<T: RealField + Copy>(s: &[Vector3<T>]) -> bool {
    !s.is_empty() && s.len() <= 255 && s.iter().all(|p| p.iter().all(|x| x.is_finite()))
}

fn witness<T: RealField + Copy>(
    s: &Simplex<T>,
    a: &[Vector3<T>],
    b: &[Vector3<T>],
) -> (Vector3<T>, Vector3<T>, T) {
    let mut pa = Vector3::zeros();
    let mut pb = Vector3::zeros();
    let mut t = T::zero();
    for (v, &l) in s.v.iter().zip(s.l.iter()).take(s.n) {
        let va = a
            .get(usize::from(v.ia))
            .copied()
            .unwrap_or_else(Vector3::zeros);
        let vb = b
            .get(usize::from(v.ib))
            .copied()
            .unwrap_or_else(Vector3::zeros);
        pa += va * l;
        pb += vb * l;
        t += l * nalgebra::convert::<f64, T>(f64::from(v.ia));
    }
    (pa, pb, t)
}

/// Distance and closest points between the convex hulls of `a` and `b` (each 1..=255
/// finite points; duplicates and degenerate sets such as a single point are fine).
/// `None` for an empty, oversized or non-finite set.
pub fn hull_distance<T: RealField + Copy>(
    a: &[Vector3<T>],
    b: &[Vector3<T>],
) -> Option<ClosestPoints<T>> {
    if !(finite_set(a) && finite_set(b)) {
        return None;
    }
    let eps = T::default_epsilon();
    let rel = eps * nalgebra::convert::<f64, T>(64.0);
    let a0 = a.first().copied().unwrap_or_else(Vector3::zeros);
    let b0 = b.first().copied().unwrap_or_else(Vector3::zeros);
    let mut s = Simplex::one(Vert {
        w: a0 - b0,
        ia: 0,
        ib: 0,
    });
    let mut v = s.point();
    let mut scale = v.norm_squared();
    let mut intersecting = false;
    let mut iterations = 0u8;
    for it in 1..=MAX_ITERATIONS {
        iterations = it;
        let vv = v.norm_squared();
        let abs = scale * eps * nalgebra::convert::<f64, T>(16.0);
        if vv <= abs {
            intersecting = true;
            break;
        }
        let w = vert(a, b, &v);
        scale = scale.max(w.w.norm_squared());
        if vv - v.dot(&w.w) <= rel * vv + abs || s.contains(w.ia, w.ib) {
            break;
        }
        let mut grown = s;
        grown.push(w);
        let Some(next) = reduce(&grown) else {
            intersecting = true;
            break;
        };
        let nv = next.point();
        if nv.norm_squared() >= vv {
            break; // no progress: rounding has taken over
        }
        s = next;
        v = nv;
    }
    let (on_a, on_b, t) = witness(&s, a, b);
    Some(ClosestPoints {
        distance: if intersecting { T::zero() } else { v.norm() },
        on_a,
        on_b,
        t,
        intersecting,
        iterations,
    })
}

impl<T: RealField + Copy> Capsule<T> {
    /// Clearance of this capsule from the convex hull of `vertices`; `None` for a bad
    /// vertex set or a non-finite capsule.
    pub fn distance_to_hull(&self, vertices: &[Vector3<T>]) -> Option<CapsuleDistance<T>> {
        if !(self.radius.is_finite() && self.radius >= T::zero()) {
            return None;
        }
        let axis = [self.a, self.b];
        let c = hull_distance(&axis, vertices)?;
        Some(CapsuleDistance {
            clearance: c.distance - self.radius,
            axis_distance: c.distance,
            on_axis: c.on_a,
            on_obstacle: c.on_b,
            t: c.t,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(lo: f64, hi: f64) -> [Vector3<f64>; 8] {
        let mut v = [Vector3::zeros(); 8];
        for (i, p) in v.iter_mut().enumerate() {
            let pick = |bit: usize| if i & bit == 0 { lo } else { hi };
            *p = Vector3::new(pick(1), pick(2), pick(4));
        }
        v
    }

    #[test]
    fn segment_above_a_face_and_past_an_edge() {
        let c = cube(0.0, 1.0);
        let cap = Capsule {
            a: Vector3::new(0.2, 0.3, 2.0),
            b: Vector3::new(0.8, 0.6, 2.0),
            radius: 0.25,
        };
        let d = cap.distance_to_hull(&c).unwrap();
        assert!((d.axis_distance - 1.0).abs() < 1e-12, "{d:?}");
        assert!((d.clearance - 0.75).abs() < 1e-12);
        // Past the edge x = 1, z = 1 diagonally.
        let cap = Capsule {
            a: Vector3::new(2.0, -1.0, 2.0),
            b: Vector3::new(2.0, 2.0, 2.0),
            radius: 0.0,
        };
        let d = cap.distance_to_hull(&c).unwrap();
        assert!((d.axis_distance - 2f64.sqrt()).abs() < 1e-12, "{d:?}");
        assert!((d.on_obstacle.x - 1.0).abs() < 1e-12 && (d.on_obstacle.z - 1.0).abs() < 1e-12);
    }

    #[test]
    fn crossing_and_touching_segments_intersect() {
        let c = cube(0.0, 1.0);
        let through = [Vector3::new(-1.0, 0.5, 0.5), Vector3::new(2.0, 0.5, 0.5)];
        let d = hull_distance(&through, &c).unwrap();
        assert!(d.intersecting && d.distance == 0.0);
        let touching = [Vector3::new(1.0, -1.0, 0.5), Vector3::new(1.0, 2.0, 0.5)];
        let d = hull_distance(&touching, &c).unwrap();
        assert!(d.distance < 1e-12, "{d:?}");
    }

    #[test]
    fn zero_length_segment_is_a_sphere() {
        let c = cube(0.0, 1.0);
        let p = Vector3::new(2.0, 2.0, 2.0);
        let cap = Capsule {
            a: p,
            b: p,
            radius: 0.1,
        };
        let d = cap.distance_to_hull(&c).unwrap();
        assert!((d.axis_distance - 3f64.sqrt()).abs() < 1e-12);
        assert!(hull_distance::<f64>(&[], &c).is_none());
        let nan = [Vector3::new(f64::NAN, 0.0, 0.0)];
        assert!(hull_distance(&nan, &c).is_none());
    }

    #[test]
    fn runs_in_f32() {
        let c = cube(0.0, 1.0).map(|v| v.cast::<f32>());
        let cap = Capsule {
            a: Vector3::new(0.2f32, 0.3, 2.0),
            b: Vector3::new(0.8f32, 0.6, 2.5),
            radius: 0.1,
        };
        let d = cap.distance_to_hull(&c).unwrap();
        assert!((d.axis_distance - 1.0).abs() < 1e-5, "{d:?}");
        assert!(d.t.abs() < 1e-5);
    }
}

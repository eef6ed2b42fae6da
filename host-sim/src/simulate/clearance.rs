//! The clearance of an executed motion: the least distance from the end-effector to any
//! obstacle (its hull, not inflated) where that obstacle truly is, sampled along the quintic
//! law between the executed waypoints.
//!
//! The distance from a point outside a convex hull to the hull is the least distance to one
//! of the triangles its vertices span: the hull's boundary is made of such triangles, and
//! each lies inside the hull. A point inside (or on) the hull is at distance 0.

use nalgebra::Vector3;
use spacearm_core::geometry::{ConvexPolyhedron, Vec3, vec3};
use spacearm_core::law::quintic;
use spacearm_core::motion::Track;

/// An obstacle as the clearance sees it: its hull at `t = 0` and its true motion.
pub struct Body<'a> {
    /// The hull at `t = 0` (not inflated).
    pub shape: &'a ConvexPolyhedron,
    /// Its motion (`Track::still()` for a static obstacle).
    pub track: &'a Track,
    /// Its index in the scene file.
    pub index: usize,
}

/// One executed waypoint: arrival and departure times and the point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Executed {
    /// Arrival (s).
    pub arrive: f64,
    /// Departure (s).
    pub depart: f64,
    /// World point.
    pub point: [f64; 3],
}

/// The least clearance found and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    /// Least distance (scene units); infinite when the scene has no obstacle.
    pub distance: f64,
    /// Its time (s).
    pub at: f64,
    /// Its obstacle's file index.
    pub obstacle: Option<usize>,
    /// Samples taken.
    pub samples: usize,
}

/// Seconds between samples (at most; each hold and move has at least 50).
pub const SAMPLE_STEP: f64 = 0.01;

/// The least clearance along `executed` against `bodies`, sampled at most [`SAMPLE_STEP`]
/// apart (and at every waypoint).
pub fn least_clearance(executed: &[Executed], bodies: &[Body<'_>]) -> Clearance {
    let mut best = Clearance {
        distance: f64::INFINITY,
        at: 0.0,
        obstacle: None,
        samples: 0,
    };
    let mut look = |p: Vec3, t: f64| {
        best.samples += 1;
        for b in bodies {
            let d = distance(b.shape, &(p - vec3(b.track.displacement_at(t))));
            if d < best.distance {
                best = Clearance {
                    distance: d,
                    at: t,
                    obstacle: Some(b.index),
                    samples: best.samples,
                };
            }
        }
    };
    for (i, w) in executed.iter().enumerate() {
        let a = vec3(w.point);
        sample(w.arrive, w.depart, |t, _| look(a, t));
        if let Some(next) = executed.get(i + 1) {
            let b = vec3(next.point);
            let dur = next.arrive - w.depart;
            sample(w.depart, next.arrive, |t, f| {
                let s = if dur > 0.0 { quintic(f) } else { 1.0 };
                look(a + (b - a) * s, t);
            });
        }
    }
    best
}

/// Calls `f(t, fraction)` at evenly spaced times from `t0` to `t1`, both included.
fn sample(t0: f64, t1: f64, mut f: impl FnMut(f64, f64)) {
    let span = (t1 - t0).max(0.0);
    let n = ((span / SAMPLE_STEP).ceil() as usize).max(50);
    for i in 0..=n {
        let frac = i as f64 / n as f64;
        f(t0 + span * frac, frac);
    }
}

/// Distance from `p` to the hull of `shape` (0 inside or on it).
pub fn distance(shape: &ConvexPolyhedron, p: &Vec3) -> f64 {
    if shape.contains(p) {
        return 0.0;
    }
    let v = shape.vertices();
    let mut best = f64::INFINITY;
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            for k in j + 1..v.len() {
                best = best.min((closest_on_triangle(p, &v[i], &v[j], &v[k]) - p).norm());
            }
        }
    }
    best
}

/// The point of triangle `abc` closest to `p` (Ericson, Real-Time Collision Detection, 5.1.5).
fn closest_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> Vector3<f64> {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.abs() <= f64::MIN_POSITIVE {
        // A degenerate (collinear) triangle: its vertices are tested as the others'.
        return *a;
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> ConvexPolyhedron {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|i| {
                [
                    f64::from(i & 1),
                    f64::from((i >> 1) & 1),
                    f64::from((i >> 2) & 1),
                ]
            })
            .collect();
        ConvexPolyhedron::from_vertices(&v).unwrap()
    }

    #[test]
    fn distances_to_a_cube_are_to_its_faces_edges_and_corners() {
        let c = cube();
        assert_eq!(distance(&c, &vec3([0.5, 0.5, 0.5])), 0.0);
        assert!((distance(&c, &vec3([2.0, 0.5, 0.5])) - 1.0).abs() < 1e-12);
        assert!((distance(&c, &vec3([2.0, 2.0, 0.5])) - 2f64.sqrt()).abs() < 1e-12);
        assert!((distance(&c, &vec3([-1.0, -1.0, -1.0])) - 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_least_clearance_follows_the_obstacle() {
        let c = cube();
        // The cube moves +x at 1/s; a point held at x = 5 is closest when the motion ends.
        let track = Track::new_checked([1.0, 0.0, 0.0], &[]).unwrap();
        let bodies = [Body {
            shape: &c,
            track: &track,
            index: 3,
        }];
        let at = |t| Executed {
            arrive: t,
            depart: t,
            point: [5.0, 0.5, 0.5],
        };
        let mut hold = at(0.0);
        hold.depart = 2.0;
        let r = least_clearance(&[hold], &bodies);
        assert!((r.distance - 2.0).abs() < 1e-12 && r.at == 2.0 && r.obstacle == Some(3));
        let _ = at(0.0);
    }
}

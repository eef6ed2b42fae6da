//! The exact test of a swept parameter rectangle against a convex solid.
//!
//! In the frame of an obstacle translating with velocity `w`, a point moving on the straight
//! segment `a + s·u` is at `a + s·u − w·τ` at relative time `τ`. Over a time slice
//! `τ ∈ [τ0, τ1]` during which the progress stays in `[s0, s1]`, every place it can be lies in
//! the planar set `{a + s·u − w·τ : (s, τ) ∈ [s0, s1] × [τ0, τ1]}` (a parallelogram, or a
//! segment, or a point). Each face `n·x <= d + m` of the solid (`m` an extra margin) is the
//! half-plane `(n·u)·s − (n·w)·τ <= d + m − n·a` of the parameter rectangle, so the set
//! meets the solid iff the rectangle clipped by every face's half-plane is not empty: a
//! Sutherland–Hodgman clip in two dimensions, closed (a boundary touch is a hit), exact up to
//! rounding like the static segment test. One face that the whole rectangle lies outside of
//! separates them at once; that decides most tests.

use crate::geometry::{MAX_FACES, Plane, Vec3};
use heapless::Vec;

/// Vertices a clipped rectangle can have: 4 corners, one more per face at most.
const MAX_POLY: usize = MAX_FACES + 4;

/// One face as a half-plane of the parameter rectangle: `alpha·s + beta·τ <= gamma`.
#[derive(Clone, Copy)]
struct HalfPlane {
    alpha: f64,
    beta: f64,
    gamma: f64,
}

impl HalfPlane {
    #[inline]
    fn value(&self, p: [f64; 2]) -> f64 {
        self.alpha * p[0] + self.beta * p[1]
    }
}

/// A rectangle of the parameter plane: progress `s` and relative time `τ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    /// `[s0, s1]`, `s0 <= s1`.
    pub s: [f64; 2],
    /// `[τ0, τ1]`, `τ0 <= τ1`.
    pub tau: [f64; 2],
}

/// Does `{a + s·u − w·τ : (s, τ) ∈ rect}` touch the solid `{x : n·x <= d + margin}` of
/// `faces`? `faces` must be the solid's every face (a solid without faces contains
/// everything, so every test hits).
pub(crate) fn rect_hits(
    faces: &[Plane],
    w: &Vec3,
    a: &Vec3,
    u: &Vec3,
    rect: Rect,
    margin: f64,
) -> bool {
    let mut planes: Vec<HalfPlane, MAX_FACES> = Vec::new();
    let mut inside = true;
    for f in faces {
        let h = HalfPlane {
            alpha: f.normal.dot(u),
            beta: -f.normal.dot(w),
            gamma: f.offset + margin - f.normal.dot(a),
        };
        let lo = h.alpha * pick(h.alpha, rect.s, false) + h.beta * pick(h.beta, rect.tau, false);
        if lo > h.gamma {
            return false; // the whole rectangle is outside this face
        }
        let hi = h.alpha * pick(h.alpha, rect.s, true) + h.beta * pick(h.beta, rect.tau, true);
        if hi > h.gamma {
            inside = false;
            if planes.push(h).is_err() {
                // More faces than a hull has: refuse to decide "clear".
                return true;
            }
        }
    }
    inside || !clipped_is_empty(&planes, rect)
}

/// The end of `range` that minimises (`max`: maximises) `coef·x`.
#[inline]
fn pick(coef: f64, range: [f64; 2], max: bool) -> f64 {
    if (coef >= 0.0) != max {
        range[0]
    } else {
        range[1]
    }
}

/// Whether the rectangle clipped by every half-plane is empty (Sutherland–Hodgman).
fn clipped_is_empty(planes: &[HalfPlane], rect: Rect) -> bool {
    let [s0, s1] = rect.s;
    let [t0, t1] = rect.tau;
    let mut poly: Vec<[f64; 2], MAX_POLY> = Vec::new();
    for p in [[s0, t0], [s1, t0], [s1, t1], [s0, t1]] {
        let _ = poly.push(p);
    }
    let mut next: Vec<[f64; 2], MAX_POLY> = Vec::new();
    for h in planes {
        next.clear();
        let n = poly.len();
        for i in 0..n {
            let (Some(&p), Some(&q)) = (poly.get(i), poly.get((i + 1) % n)) else {
                continue;
            };
            let (fp, fq) = (h.value(p) - h.gamma, h.value(q) - h.gamma);
            if fp <= 0.0 {
                let _ = next.push(p);
            }
            if (fp <= 0.0) != (fq <= 0.0) {
                // The edge crosses the line: its crossing point (fp != fq here).
                let l = fp / (fp - fq);
                let _ = next.push([p[0] + l * (q[0] - p[0]), p[1] + l * (q[1] - p[1])]);
            }
        }
        core::mem::swap(&mut poly, &mut next);
        if poly.is_empty() {
            return true;
        }
    }
    poly.is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{ConvexPolyhedron, vec3};

    extern crate std;

    fn cube() -> ConvexPolyhedron {
        let mut v = std::vec::Vec::new();
        for i in 0..8 {
            v.push([
                f64::from(i & 1),
                f64::from((i >> 1) & 1),
                f64::from((i >> 2) & 1),
            ]);
        }
        ConvexPolyhedron::from_vertices(&v).unwrap()
    }

    fn rect(s: [f64; 2], tau: [f64; 2]) -> Rect {
        Rect { s, tau }
    }

    #[test]
    fn a_still_segment_is_the_static_segment_test() {
        let c = cube();
        let w = Vec3::zeros();
        for (a, b) in [
            ([-1.0, 0.5, 0.5], [2.0, 0.5, 0.5]),
            ([-1.0, 2.0, 0.5], [2.0, 2.0, 0.5]),
            ([1.0, -1.0, 0.5], [1.0, 2.0, 0.5]),
            ([1.0001, -1.0, 0.5], [1.0001, 2.0, 0.5]),
            ([-1.0, -1.0, -1.0], [-0.5, -0.5, -0.5]),
        ] {
            let (a, b) = (vec3(a), vec3(b));
            let hit = rect_hits(
                c.faces(),
                &w,
                &a,
                &(b - a),
                rect([0.0, 1.0], [0.0, 5.0]),
                0.0,
            );
            assert_eq!(hit, c.intersects_segment(&a, &b), "{a:?} {b:?}");
        }
    }

    #[test]
    fn a_point_waiting_for_a_passing_cube_is_hit_only_while_it_passes() {
        let c = cube();
        // The cube moves +x at 1 unit/s; a point at x = 3 is covered for τ in [2, 3].
        let w = vec3([1.0, 0.0, 0.0]);
        let p = vec3([3.0, 0.5, 0.5]);
        let zero = Vec3::zeros();
        let hold =
            |t0: f64, t1: f64| rect_hits(c.faces(), &w, &p, &zero, rect([0.0, 0.0], [t0, t1]), 0.0);
        assert!(!hold(0.0, 1.9));
        assert!(hold(0.0, 2.0), "touching at τ = 2 counts");
        assert!(hold(2.5, 2.6));
        assert!(!hold(3.01, 9.0));
        // A margin of 0.5 makes it wider by 0.5 on both sides.
        let held =
            |t0: f64, t1: f64| rect_hits(c.faces(), &w, &p, &zero, rect([0.0, 0.0], [t0, t1]), 0.5);
        assert!(held(0.0, 1.6) && held(3.4, 9.0) && !held(3.6, 9.0));
    }

    #[test]
    fn a_crossing_that_the_parallelogram_catches_but_no_end_point_does() {
        // A segment across the cube's path: both ends clear at every time, the middle is hit
        // while the cube passes.
        let c = cube();
        let w = vec3([0.0, 1.0, 0.0]);
        let (a, b) = (vec3([-1.0, 3.0, 0.5]), vec3([2.0, 3.0, 0.5]));
        let u = b - a;
        let hits = |s: [f64; 2], t: [f64; 2]| rect_hits(c.faces(), &w, &a, &u, rect(s, t), 0.0);
        assert!(hits([0.0, 1.0], [0.0, 5.0]));
        assert!(!hits([0.0, 1.0], [0.0, 1.9]));
        // Only the first third of the segment (x < 0): never inside.
        assert!(!hits([0.0, 0.3], [0.0, 5.0]));
    }
}

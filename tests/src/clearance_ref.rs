//! An independent distance between a segment (a capsule's axis) and a convex hull, by a
//! different algorithm from the core's GJK:
//!
//! - outside the hull, the distance of a point is the smallest distance to any triangle of
//!   three hull vertices (every face is covered by such triangles, and every such triangle
//!   lies in the hull, so the minimum is exact); a point-to-triangle distance projects onto
//!   the triangle's plane and falls back to the three edges when the projection is outside;
//! - inside, the signed distance is the largest signed face distance (negative): the faces
//!   come from [`crate::Hull`] (the checker's own hull, built by vertex sets);
//! - along a segment the signed distance is convex, so a golden-section search over the
//!   segment's parameter finds its minimum (80 steps: the parameter to 1e-16).
//!
//! [`SegmentHull::capsule_clearance`] is that minimum minus the radius. A cheap bounding-sphere
//! test skips pairs that are clearly farther than a threshold (`far_enough`).

use nalgebra::Vector3;

use crate::Hull;

type V = Vector3<f64>;

/// Distance from `p` to segment `a`–`b`.
pub fn point_segment(p: &V, a: &V, b: &V) -> f64 {
    let ab = b - a;
    let den = ab.norm_squared();
    let t = if den > 0.0 {
        ((p - a).dot(&ab) / den).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
}

/// Distance from `p` to triangle `abc`.
pub fn point_triangle(p: &V, a: &V, b: &V, c: &V) -> f64 {
    let n = (b - a).cross(&(c - a));
    let nn = n.norm_squared();
    let edges = || {
        point_segment(p, a, b)
            .min(point_segment(p, b, c))
            .min(point_segment(p, c, a))
    };
    if nn <= 1e-30 {
        return edges();
    }
    let proj = p - n * (n.dot(&(p - a)) / nn);
    // Inside when the projection is on the inner side of all three edges.
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(u, v)| (*v - *u).cross(&(proj - *u)).dot(&n) >= 0.0);
    if inside { (p - proj).norm() } else { edges() }
}

/// A hull for the reference distance: its vertices, faces and bounding sphere.
#[derive(Clone, Debug)]
pub struct SegmentHull {
    verts: Vec<V>,
    hull: Hull,
    centre: V,
    radius: f64,
}

impl SegmentHull {
    /// The hull of `verts` (at least four, not flat).
    pub fn new(verts: &[V]) -> SegmentHull {
        let raw: Vec<[f64; 3]> = verts.iter().map(|v| [v.x, v.y, v.z]).collect();
        let hull = Hull::new(&raw, 0.0).expect("a solid hull");
        let centre = verts.iter().sum::<V>() / verts.len() as f64;
        let radius = verts
            .iter()
            .map(|v| (v - centre).norm())
            .fold(0.0, f64::max);
        SegmentHull {
            verts: verts.to_vec(),
            hull,
            centre,
            radius,
        }
    }

    /// Signed distance of `p`: positive outside, the (negative) depth inside.
    pub fn signed_distance(&self, p: &V) -> f64 {
        let worst = self
            .hull
            .faces
            .iter()
            .map(|f| f.n[0] * p.x + f.n[1] * p.y + f.n[2] * p.z - f.d)
            .fold(f64::NEG_INFINITY, f64::max);
        if worst <= 0.0 {
            return worst;
        }
        let v = &self.verts;
        let mut best = f64::INFINITY;
        for i in 0..v.len() {
            for j in i + 1..v.len() {
                for k in j + 1..v.len() {
                    best = best.min(point_triangle(p, &v[i], &v[j], &v[k]));
                }
            }
        }
        best
    }

    /// Smallest signed distance over segment `a`–`b` (golden-section search).
    pub fn segment_distance(&self, a: &V, b: &V) -> f64 {
        let f = |t: f64| self.signed_distance(&(a + (b - a) * t));
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let mut x1 = hi - g * (hi - lo);
        let mut x2 = lo + g * (hi - lo);
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..80 {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2);
            }
        }
        f1.min(f2).min(f(0.0)).min(f(1.0))
    }

    /// True when the segment is certainly farther than `d` (bounding sphere).
    pub fn far_enough(&self, a: &V, b: &V, d: f64) -> bool {
        point_segment(&self.centre, a, b) - self.radius > d
    }

    /// Capsule clearance: segment distance minus radius (negative when overlapping).
    pub fn capsule_clearance(&self, a: &V, b: &V, r: f64) -> f64 {
        self.segment_distance(a, b) - r
    }

    /// Lower bound of the distance from the hull to the convex hull of `points` (the base
    /// box): the largest gap along any face normal of this hull (a separating plane; every
    /// point of the other hull is at least that far beyond the face's plane).
    pub fn points_distance_lower(&self, points: &[V]) -> f64 {
        self.hull
            .faces
            .iter()
            .map(|f| {
                points
                    .iter()
                    .map(|p| f.n[0] * p.x + f.n[1] * p.y + f.n[2] * p.z - f.d)
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

//! Edge sliding: put a waypoint on the obstacle edge it wraps around, at the best place.
//!
//! A shortest path among convex polyhedra bends only on their edges (and, inside a box, on
//! the lines where an obstacle face meets a bound face). A waypoint pulled toward its chord
//! stops as soon as one of its segments touches an obstacle, short of that edge; this step
//! lets it slide there. For waypoint `x` between `a` and `b`, every line where two planes
//! meet — two face planes of one inflated obstacle (pushed out by twice the checker's
//! margin), or one such face and one bound face (pulled in by the margin) — that passes
//! within `radius` of `x` is a candidate. On the line, `|a p| + |p b|` is minimised in
//! closed form by unfolding: with `a`, `b` at axial coordinates `sa`, `sb` and distances
//! `ra`, `rb` from the line, the minimiser is `sa + (sb − sa)·ra / (ra + rb)`. The shortest
//! candidate whose two segments pass the checker wins.

use super::Checker;
use crate::geometry::Vec3;

/// A plane `n · p = c` with unit `n`.
#[derive(Clone, Copy)]
struct Pl {
    n: Vec3,
    c: f64,
}

/// The best valid edge position for `x` and its `|a y| + |y b|`, if it is shorter than
/// the current `|a x| + |x b|`.
pub(super) fn edge_step<const O: usize, const V: usize, const F: usize>(
    checker: &Checker<'_, O, V, F>,
    a: &Vec3,
    x: &Vec3,
    b: &Vec3,
    radius: f64,
) -> Option<(Vec3, f64)> {
    if radius <= 0.0 {
        return None;
    }
    let m = checker.margin;
    let bounds = checker.scene.bounds();
    let boxes = [
        Pl {
            n: Vec3::new(1.0, 0.0, 0.0),
            c: bounds.max.x - m,
        },
        Pl {
            n: Vec3::new(-1.0, 0.0, 0.0),
            c: -bounds.min.x - m,
        },
        Pl {
            n: Vec3::new(0.0, 1.0, 0.0),
            c: bounds.max.y - m,
        },
        Pl {
            n: Vec3::new(0.0, -1.0, 0.0),
            c: -bounds.min.y - m,
        },
        Pl {
            n: Vec3::new(0.0, 0.0, 1.0),
            c: bounds.max.z - m,
        },
        Pl {
            n: Vec3::new(0.0, 0.0, -1.0),
            c: -bounds.min.z - m,
        },
    ];
    let mut best: Option<(Vec3, f64)> = None;
    let mut best_f = (x - a).norm() + (b - x).norm();
    let mut offer = |p: &Pl, q: &Pl| {
        if let Some(y) = line_optimum(p, q, a, x, b, radius) {
            let f = (y - a).norm() + (b - y).norm();
            if f < best_f
                && checker.point_ok(&y)
                && checker.segment_ok(a, &y)
                && checker.segment_ok(&y, b)
            {
                best_f = f;
                best = Some((y, f));
            }
        }
    };
    for o in checker.scene.obstacles() {
        let bx = o.inflated.bounds();
        let near = x.x >= bx.min.x - radius
            && x.y >= bx.min.y - radius
            && x.z >= bx.min.z - radius
            && x.x <= bx.max.x + radius
            && x.y <= bx.max.y + radius
            && x.z <= bx.max.z + radius;
        if !near {
            continue;
        }
        let faces = o.inflated.faces();
        for (i, fi) in faces.iter().enumerate() {
            let pi = Pl {
                n: fi.normal,
                c: fi.offset + 2.0 * m,
            };
            // Only planes x is near: the edge it wraps around is close to both.
            if libm::fabs(pi.n.dot(x) - pi.c) > radius {
                continue;
            }
            for fj in faces.iter().skip(i + 1) {
                let pj = Pl {
                    n: fj.normal,
                    c: fj.offset + 2.0 * m,
                };
                offer(&pi, &pj);
            }
            for bp in &boxes {
                offer(&pi, bp);
            }
        }
    }
    best
}

/// The point of line `{p : p.n·p = p.c, q.n·p = q.c}` minimising `|a y| + |y b|`, when the
/// line exists and passes within `radius` of `x`.
fn line_optimum(p: &Pl, q: &Pl, a: &Vec3, x: &Vec3, b: &Vec3, radius: f64) -> Option<Vec3> {
    let e = p.n.cross(&q.n);
    let e2 = e.norm_squared();
    if e2.is_nan() || e2 <= 1e-12 {
        return None; // parallel planes
    }
    // Closest point of the line to x: x + α p.n + β q.n on both planes.
    let g = p.n.dot(&q.n);
    let det = 1.0 - g * g;
    let r1 = p.c - p.n.dot(x);
    let r2 = q.c - q.n.dot(x);
    let alpha = (r1 - g * r2) / det;
    let beta = (r2 - g * r1) / det;
    let shift = p.n * alpha + q.n * beta;
    let off = shift.norm();
    if off.is_nan() || off > radius {
        return None;
    }
    let p0 = x + shift;
    let e = e / libm::sqrt(e2);
    let (da, db) = (a - p0, b - p0);
    let (sa, sb) = (da.dot(&e), db.dot(&e));
    let ra = (da - e * sa).norm();
    let rb = (db - e * sb).norm();
    let s = if ra + rb > 0.0 {
        sa + (sb - sa) * ra / (ra + rb)
    } else {
        0.0
    };
    let y = p0 + e * s;
    y.iter().all(|c| c.is_finite()).then_some(y)
}

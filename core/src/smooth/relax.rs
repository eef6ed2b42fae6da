//! Continuous relaxation: densify the waypoints, then pull each one toward its chord.

use super::Checker;
use crate::geometry::Vec3;
use heapless::Vec;

/// Splits every segment longer than `max_segment` into equal parts, as far as the capacity
/// allows (segments are visited start to goal). A split point is only inserted when both
/// parts pass the checker.
pub(super) fn densify<const O: usize, const V: usize, const F: usize, const N: usize>(
    checker: &Checker<'_, O, V, F>,
    pts: &mut Vec<Vec3, N>,
    max_segment: f64,
) {
    let mut out: Vec<Vec3, N> = Vec::new();
    let n = pts.len();
    for i in 0..n {
        let Some(&a) = pts.get(i) else { return };
        // Room left for this point, the ones after it and any new ones.
        if out.push(a).is_err() {
            return;
        }
        let Some(&b) = pts.get(i + 1) else { break };
        let len = (b - a).norm();
        let spare = N.saturating_sub(out.len() + (n - i - 1));
        let parts = libm::ceil(len / max_segment);
        let parts = if parts.is_finite() && parts >= 1.0 {
            (parts as usize).min(spare + 1)
        } else {
            1
        };
        let mut prev = a;
        for k in 1..parts {
            let t = k as f64 / parts as f64;
            let p = a + (b - a) * t;
            if checker.point_ok(&p) && checker.segment_ok(&prev, &p) && checker.segment_ok(&p, &b) {
                if out.push(p).is_err() {
                    break;
                }
                prev = p;
            }
        }
    }
    *pts = out;
}

/// `sweeps` Gauss–Seidel sweeps over the interior waypoints. Each waypoint `x` between `a`
/// and `b` tries `x + s·(t − x)` for `s = 1, 1/2, …, 2^-bisections`, where `t` is its
/// projection onto the segment `a b`, and takes the first step that keeps both segments
/// valid, stays inside the bounds and strictly shortens `|a x| + |x b|`. A sweep that
/// moves nothing ends the relaxation early.
pub(super) fn relax<const O: usize, const V: usize, const F: usize, const N: usize>(
    checker: &Checker<'_, O, V, F>,
    pts: &mut Vec<Vec3, N>,
    sweeps: u16,
    bisections: u8,
    radius: f64,
) {
    let n = pts.len();
    if n < 3 {
        return;
    }
    for _ in 0..sweeps {
        let mut moved = false;
        for i in 1..n - 1 {
            let (Some(&a), Some(&x), Some(&b)) = (pts.get(i - 1), pts.get(i), pts.get(i + 1))
            else {
                return;
            };
            let chord = if radius > 0.0 {
                None
            } else {
                best_step(checker, &a, &x, &b, bisections)
            };
            let edge = super::edges::edge_step(checker, &a, &x, &b, radius);
            let y = match (chord, edge) {
                (Some(c), Some(e)) => Some(if e.1 < c.1 { e } else { c }),
                (Some(c), None) => Some(c),
                (None, Some(e)) => Some(e),
                (None, None) => None,
            };
            if let Some((y, f)) = y {
                let before = (x - a).norm() + (b - x).norm();
                if let Some(slot) = pts.get_mut(i) {
                    *slot = y;
                    // Progress below 1e-9 of the pair's length does not keep sweeping.
                    moved |= f < before - 1e-9 * before;
                }
            }
        }
        if !moved {
            break;
        }
    }
}

fn best_step<const O: usize, const V: usize, const F: usize>(
    checker: &Checker<'_, O, V, F>,
    a: &Vec3,
    x: &Vec3,
    b: &Vec3,
    bisections: u8,
) -> Option<(Vec3, f64)> {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let u = if l2 > 0.0 {
        ((x - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let t = a + ab * u;
    let before = (x - a).norm() + (b - x).norm();
    let mut s = 1.0;
    for _ in 0..=bisections {
        let y = x + (t - x) * s;
        let after = (y - a).norm() + (b - y).norm();
        if after < before
            && checker.point_ok(&y)
            && checker.segment_ok(a, &y)
            && checker.segment_ok(&y, b)
        {
            return Some((y, after));
        }
        s *= 0.5;
    }
    None
}

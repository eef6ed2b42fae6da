//! The independent check of an executed motion: its own point-to-polytope distance, its own
//! quintic law and its own model of the obstacles' true motion ([`Mover::displacement`]),
//! sampled over the whole motion, holds included.

use super::{Mover, Scenario};
use crate::{Hull, P3, Verdict, dist};

/// The distance from `p` to the convex hull `h` of `verts` (0 inside): the least of the
/// distances to each face plane whose foot lies in the hull (the foot is then on the face)
/// and to every segment between two vertices of one face (the face's edges among them; its
/// diagonals lie inside the face and are never nearer than the face's boundary).
pub fn distance(h: &Hull, verts: &[P3], p: P3) -> f64 {
    let eps = 1e-9;
    if h.point(p, eps) == Verdict::Hit {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (f, &on) in h.faces.iter().zip(&h.face_vertices) {
        let s = f.n[0] * p[0] + f.n[1] * p[1] + f.n[2] * p[2] - f.d;
        let foot = [p[0] - s * f.n[0], p[1] - s * f.n[1], p[2] - s * f.n[2]];
        if h.point(foot, 1e-7) != Verdict::Clear {
            best = best.min(s.abs());
        }
        let idx: Vec<usize> = (0..verts.len()).filter(|i| on >> i & 1 == 1).collect();
        for (k, &i) in idx.iter().enumerate() {
            for &j in &idx[k + 1..] {
                best = best.min(segment_distance(p, verts[i], verts[j]));
            }
        }
    }
    best
}

fn segment_distance(p: P3, a: P3, b: P3) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let t = ((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2).clamp(0.0, 1.0);
    dist(p, [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]])
}

/// The rest-to-rest quintic law, typed in from the tracking docs: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.
fn quintic(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// What [`check`] found.
#[derive(Clone, Copy, Debug)]
pub struct Checked {
    /// The least distance to any obstacle over the motion.
    pub min_distance: f64,
    /// Its time.
    pub at: f64,
    /// Samples taken.
    pub samples: usize,
}

/// Checks an executed motion `[[t_arrive, t_depart, x, y, z], …]` of scenario `s`: the
/// times are ordered, every move takes 1.875·L/v, the first point is the start and the last
/// is at time `end`; returns the least distance from the end-effector to every obstacle,
/// sampled every `step` seconds (and at every waypoint) over `[0, end]`.
pub fn check(s: &Scenario, executed: &[[f64; 5]], step: f64) -> Result<Checked, String> {
    let first = executed.first().ok_or("executed is empty")?;
    if dist([first[2], first[3], first[4]], s.start) > 1e-9 || first[0] != 0.0 {
        return Err(format!(
            "executed does not begin at the start at t = 0: {first:?}"
        ));
    }
    for w in executed.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a[0] <= a[1] && a[1] <= b[0]) {
            return Err(format!("times out of order: {a:?} then {b:?}"));
        }
        let l = dist([a[2], a[3], a[4]], [b[2], b[3], b[4]]);
        let want = 1.875 * l / s.speed;
        if ((b[0] - a[1]) - want).abs() > 1e-9 * (1.0 + want) {
            return Err(format!(
                "move {a:?} -> {b:?} takes {} s, the quintic law {want} s",
                b[0] - a[1]
            ));
        }
    }
    let bodies: Vec<(Hull, &[P3], Option<&Mover>)> = s
        .statics
        .iter()
        .map(|o| (o.as_slice(), None))
        .chain(s.movers.iter().map(|m| (m.vertices.as_slice(), Some(m))))
        .map(|(v, m)| Hull::new(v, 0.0).map(|h| (h, v, m)))
        .collect::<Result<_, _>>()
        .map_err(|e| format!("hull: {e:?}"))?;
    let mut out = Checked {
        min_distance: f64::INFINITY,
        at: 0.0,
        samples: 0,
    };
    let mut look = |p: P3, t: f64| {
        out.samples += 1;
        for (h, verts, m) in &bodies {
            // In the obstacle's frame: the point moved back by the obstacle's displacement.
            let d = m.map_or([0.0; 3], |m| m.displacement(t));
            let q = [p[0] - d[0], p[1] - d[1], p[2] - d[2]];
            let r = distance(h, verts, q);
            if r < out.min_distance {
                out.min_distance = r;
                out.at = t;
            }
        }
    };
    for (i, w) in executed.iter().enumerate() {
        let p = [w[2], w[3], w[4]];
        // The hold at this waypoint.
        let n = ((w[1] - w[0]) / step).ceil().max(1.0) as usize;
        for k in 0..=n {
            look(p, w[0] + (w[1] - w[0]) * k as f64 / n as f64);
        }
        // The move to the next.
        let Some(b) = executed.get(i + 1) else { break };
        let q = [b[2], b[3], b[4]];
        let dur = b[0] - w[1];
        let n = (dur / step).ceil().max(1.0) as usize;
        for k in 1..n {
            let tau = k as f64 / n as f64;
            let f = quintic(tau);
            let x = [
                p[0] + f * (q[0] - p[0]),
                p[1] + f * (q[1] - p[1]),
                p[2] + f * (q[2] - p[2]),
            ];
            look(x, w[1] + tau * dur);
        }
    }
    Ok(out)
}

//! Hulls from raw vertex lists and the exact, three-valued segment clip (the checker's own
//! geometry, SPEC §2).

use crate::{P3, add, cross, dist, dot, norm, scale, sub};
use std::collections::BTreeSet;

/// Three-valued geometric verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Clearly free: more than `eps` away from every inflated obstacle.
    Clear,
    /// Clearly inside / intersecting: by more than `eps`.
    Hit,
    /// Within `eps` of an inflated boundary.
    Ambiguous,
}

impl Verdict {
    pub(crate) fn worst(self, other: Verdict) -> Verdict {
        use Verdict::*;
        match (self, other) {
            (Hit, _) | (_, Hit) => Hit,
            (Ambiguous, _) | (_, Ambiguous) => Ambiguous,
            _ => Clear,
        }
    }
}

/// A half-space `n · p <= d` (unit `n`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSpace {
    /// Outward unit normal.
    pub n: P3,
    /// Offset.
    pub d: f64,
}

/// The convex hull of a vertex list as half-spaces, already inflated.
#[derive(Clone, Debug)]
pub struct Hull {
    /// Faces of the hull, each pushed out by the clearance.
    pub faces: Vec<HalfSpace>,
    /// For each face, the bitmask of input vertices lying on it.
    pub face_vertices: Vec<u32>,
}

/// Why the checker refuses a vertex list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HullFault {
    /// Fewer than 4 vertices.
    TooFew,
    /// More than 32 vertices (the bitmask width).
    TooMany,
    /// NaN or infinite coordinate.
    NonFinite,
    /// Two vertices coincide.
    Duplicate,
    /// No volume.
    Flat,
}

impl Hull {
    /// Hull of `verts` with every face pushed out by `clearance`.
    ///
    /// For each triple of vertices, the unnormalised normal `m = (b − a) × (c − a)` gives the
    /// orientation `m · (v − a)` of every vertex; the triple spans a face when no vertex is
    /// strictly on one of the two sides (relative tolerance on `|m|·extent`). Faces are
    /// deduplicated by their vertex set, and the outward unit normal is `±m/|m|`.
    pub fn new(verts: &[P3], clearance: f64) -> Result<Hull, HullFault> {
        if verts.len() < 4 {
            return Err(HullFault::TooFew);
        }
        if verts.len() > 32 {
            return Err(HullFault::TooMany);
        }
        if verts.iter().flatten().any(|c| !c.is_finite()) {
            return Err(HullFault::NonFinite);
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for v in verts {
            for a in 0..3 {
                lo[a] = lo[a].min(v[a]);
                hi[a] = hi[a].max(v[a]);
            }
        }
        let extent = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        for (i, a) in verts.iter().enumerate() {
            if verts[..i].iter().any(|b| dist(*a, *b) <= 1e-9 * extent) {
                return Err(HullFault::Duplicate);
            }
        }
        let n = verts.len();
        let mut seen: BTreeSet<u32> = BTreeSet::new();
        let mut faces = Vec::new();
        let mut face_vertices = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let a = verts[i];
                    let m = cross(sub(verts[j], a), sub(verts[k], a));
                    let mlen = norm(m);
                    if mlen <= 1e-12 * extent * extent {
                        continue;
                    }
                    let tol = 1e-9 * mlen * extent;
                    let (mut pos, mut neg, mut on) = (false, false, 0u32);
                    for (q, v) in verts.iter().enumerate() {
                        let s = dot(m, sub(*v, a));
                        if s > tol {
                            pos = true;
                        } else if s < -tol {
                            neg = true;
                        } else {
                            on |= 1 << q;
                        }
                    }
                    if pos && neg {
                        continue;
                    }
                    if !pos && !neg {
                        return Err(HullFault::Flat);
                    }
                    if !seen.insert(on) {
                        continue;
                    }
                    // Outward: away from the side where the other vertices are.
                    let unit = scale(m, if pos { -1.0 / mlen } else { 1.0 / mlen });
                    faces.push(HalfSpace {
                        n: unit,
                        d: dot(unit, a) + clearance,
                    });
                    face_vertices.push(on);
                }
            }
        }
        if faces.len() < 4 {
            return Err(HullFault::Flat);
        }
        Ok(Hull {
            faces,
            face_vertices,
        })
    }

    /// Closed containment of a point in the inflated hull, with margin `eps`.
    pub fn point(&self, p: P3, eps: f64) -> Verdict {
        let worst = self
            .faces
            .iter()
            .map(|f| dot(f.n, p) - f.d)
            .fold(f64::NEG_INFINITY, f64::max);
        if worst < -eps {
            Verdict::Hit
        } else if worst > eps {
            Verdict::Clear
        } else {
            Verdict::Ambiguous
        }
    }

    /// Does the closed segment `a`–`b` meet the inflated hull grown by `grow` (negative to
    /// shrink)? Exact parameter-interval clipping.
    fn clip(&self, a: P3, b: P3, grow: f64) -> bool {
        let dir = sub(b, a);
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for f in &self.faces {
            // n·(a + t·dir) <= d + grow  <=>  t·(n·dir) <= d + grow − n·a
            let rhs = f.d + grow - dot(f.n, a);
            let rate = dot(f.n, dir);
            if rate > 0.0 {
                hi = hi.min(rhs / rate);
            } else if rate < 0.0 {
                lo = lo.max(rhs / rate);
            } else if rhs < 0.0 {
                return false;
            }
            if lo > hi {
                return false;
            }
        }
        true
    }

    /// Segment verdict with margin `eps`: [`Verdict::Hit`] when the segment meets the hull
    /// shrunk by `eps`, [`Verdict::Clear`] when it misses the hull grown by `eps`.
    ///
    /// Unless one face plane separates both end points from the hull, also samples 257
    /// points along the segment; a sample strictly inside the shrunk hull
    /// while the clip says the segment misses the grown hull is a contradiction and panics.
    pub fn segment(&self, a: P3, b: P3, eps: f64) -> Verdict {
        // Both ends clearly outside one face plane: the whole segment is (exactly) outside.
        if self
            .faces
            .iter()
            .any(|f| dot(f.n, a) - f.d > eps && dot(f.n, b) - f.d > eps)
        {
            return Verdict::Clear;
        }
        let hit_inner = self.clip(a, b, -eps);
        let hit_outer = self.clip(a, b, eps);
        let sampled_inside = (0..=256).any(|s| {
            let t = f64::from(s) / 256.0;
            self.point(add(a, scale(sub(b, a), t)), eps) == Verdict::Hit
        });
        assert!(
            hit_outer || !sampled_inside,
            "checker inconsistency: clip says clear, sampling found a point inside ({a:?} -> {b:?})"
        );
        assert!(
            hit_outer || !hit_inner,
            "checker inconsistency: shrunk hull hit but grown hull missed"
        );
        if hit_inner || sampled_inside {
            Verdict::Hit
        } else if hit_outer {
            Verdict::Ambiguous
        } else {
            Verdict::Clear
        }
    }
}

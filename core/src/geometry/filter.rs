//! Filtered predicates: `f32` certificates for the exact `f64` tests of a [`Solid`], so that a
//! grid build does its bulk work in single precision (one instruction each on a Cortex-M4F's
//! FPU, against tens for soft `f64`) and keeps every verdict of the exact test.
//!
//! A certificate answers [`Certain::Yes`] or [`Certain::No`] only when the exact `f64` test
//! ([`Solid::contains`], [`Solid::intersects_segment`]) gives that same answer, and
//! [`Certain::Unsure`] otherwise; the caller then runs the exact test. The filter never
//! decides a case the exact test could decide the other way, so the grid is bit-identical.
//!
//! # Why the verdicts agree
//!
//! Read every `f64` number (face normals `n`, offsets `d`, point coordinates `p`, box corners)
//! as an exact real. A face's *value* at a point is `v = n·p − d` (positive outside), and
//! along a segment `a + t(b − a)` it is the line `A + t(B − A)` between its values at the
//! ends. Let `φ(t)` be the largest face value at `t`: the closed segment touches the solid iff
//! `φ(t) <= 0` for some `t` in `[0, 1]`.
//!
//! 1. **The `f64` test is exact up to `E64`.** Cyrus–Beck computes `num = d − n·a`,
//!    `den = n·(b − a)` with errors below `ε = 2^-50 (M + D)` (`M` bounds coordinates, `D`
//!    offsets), then `t = num/den` with one rounding. If it answers *hit*, its final `t0`
//!    (in `[0, 1]`) lies at or past every entering face's computed `t` and at or before every
//!    exiting face's, and every parallel face has `num >= 0`; substituting, each face's value
//!    at `t0` is at most `|num|·2^-53 + ε`, so `φ(t0) <= E64`. Conversely, if
//!    `φ(t) < −E64` for a `t` in `[0, 1]` whose point lies in the solid's box, every entering
//!    face's computed `t` is at most `t` and every exiting face's at least `t` (the rounding
//!    of one division is below the margin), so the clip never empties, and the box pre-test
//!    passes (the box of the segment's ends contains that point): *hit*. So: `min φ > E64`
//!    forces *clear*, and a point with `φ < −E64` inside the box forces *hit*. For a point,
//!    `max v > E64` forces *outside* and `max v < −E64` *inside* (one rounding per value).
//! 2. **`f32` values are within `e` of the exact ones.** Coordinates computed in `f32` from
//!    rounded inputs are within `δp = 7·2^-24 M` of the `f64` ones (five roundings of terms
//!    bounded by `M`); a face value computed in `f32` from rounded `n`, `d` is within
//!    `2^-24 (21 M + 5 D)` of the exact value, and its interpolation at `t` adds at most
//!    `2^-24 (9 M + 5 D)`. [`Margins::new`] takes `e = 2^-24 (64 M + 16 D) + E64`: more than
//!    twice the sum.
//! 3. **Certificates.** *Clear* (segment): a cover of `[0, 1]` by intervals, each with one
//!    face whose `f32` value exceeds `e` at both ends (one interval: one face above `e` at
//!    both ends of the segment, the commonest case, tried first); by linearity the exact value of that
//!    face exceeds `E64` on the whole interval, so `min φ > E64`. Or the segment's box is
//!    apart from the solid's box by more than the coordinate error: the exact pre-test then
//!    fails too. *Hit*: one `t` whose `f32` values are all below `−e` and whose `f32` point
//!    lies inside the box by more than the coordinate error. *Outside* / *inside* (point):
//!    some `f32` value above `e` / every value below `−e`.
//!
//! The cover is found greedily (from `t`, the face above `e` that stays above it longest, up
//! to where it crosses), and every breakpoint is checked by evaluating the face there, so the
//! search's own rounding never matters: only the evaluated values do.
//! `grid/build/probe_tests.rs` compares every point and move verdict of the grid build with
//! the exact test on random cluttered scenes (faces through grid points among them) and
//! counts the cases left to it.

use super::{Aabb, Solid};

/// What a certificate says about an exact test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Certain {
    /// The exact test answers `true`.
    Yes,
    /// The exact test answers `false`.
    No,
    /// Too close to call in `f32`: run the exact test.
    Unsure,
}

/// The error margins of one scene's `f32` computations (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margins {
    /// Face values and their interpolations: `e`.
    pub value: f32,
    /// Point coordinates and box corners.
    pub coord: f32,
}

/// `2^-24`, the unit roundoff of `f32`.
const U32: f64 = 1.0 / 16_777_216.0;
/// Covers the `f64` test's own error `E64` (module docs).
const U64_SLACK: f64 = 1.0 / 1_099_511_627_776.0;

impl Margins {
    /// Margins for points whose coordinates, and every term of the formula that computes
    /// them, are at most `m` in magnitude (also bounding every box corner), and face offsets
    /// at most `d` in magnitude. `None` when the margins would not be finite `f32`.
    pub fn new(m: f64, d: f64) -> Option<Margins> {
        let (m, d) = (m.abs(), d.abs());
        let value = U32 * (64.0 * m + 16.0 * d) + U64_SLACK * (m + d);
        let coord = U32 * 32.0 * m + U64_SLACK * m;
        let ok = |x: f64| x.is_finite() && x < 1e30;
        (ok(value) && ok(coord)).then_some(Margins {
            value: value as f32,
            coord: coord as f32,
        })
    }
}

/// A point in `f32`.
pub type P32 = [f32; 3];

/// One solid's faces (normal and offset, rounded to `f32`) and box, for the certificates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidF32<const F: usize> {
    planes: [[f32; 4]; F],
    faces: u8,
    lo: P32,
    hi: P32,
}

impl<const F: usize> SolidF32<F> {
    /// No faces and an empty box (all zero bits: a `static` holding it lands in `.bss`).
    pub const EMPTY: Self = SolidF32 {
        planes: [[0.0; 4]; F],
        faces: 0,
        lo: [0.0; 3],
        hi: [0.0; 3],
    };

    /// The `f32` image of `solid` (at most `F` faces: a solid of a larger capacity keeps its
    /// first `F`, which a caller must not let happen; the scene and the grid share `F`).
    pub fn of<const G: usize>(solid: &Solid<G>) -> Self {
        let mut s = Self::EMPTY;
        for (slot, f) in s.planes.iter_mut().zip(solid.faces()) {
            *slot = [
                f.normal.x as f32,
                f.normal.y as f32,
                f.normal.z as f32,
                f.offset as f32,
            ];
            s.faces += 1;
        }
        let b: &Aabb = solid.bounds();
        s.lo = [b.min.x as f32, b.min.y as f32, b.min.z as f32];
        s.hi = [b.max.x as f32, b.max.y as f32, b.max.z as f32];
        s
    }

    /// The face planes in use.
    fn planes(&self) -> &[[f32; 4]] {
        self.planes.get(..usize::from(self.faces)).unwrap_or(&[])
    }

    /// Face values at `p` (positive outside), into `out`; returns how many.
    #[inline]
    pub fn values(&self, p: &P32, out: &mut [f32; F]) -> usize {
        let mut n = 0;
        for (v, q) in out.iter_mut().zip(self.planes()) {
            *v = value(q, p);
            n += 1;
        }
        n
    }

    /// Whether the box of points `lo..=hi` may meet the solid's box: `false` only when some
    /// axis separates them by more than the coordinate margin, so that the exact box
    /// pre-test of every segment inside `lo..=hi` fails.
    #[inline]
    pub fn box_may_overlap(&self, lo: &P32, hi: &P32, m: &Margins) -> bool {
        (0..3).all(|k| {
            let (a, b) = (at(lo, k), at(hi, k));
            a <= at(&self.hi, k) + m.coord && b >= at(&self.lo, k) - m.coord
        })
    }

    /// Is point `p` inside the solid ([`Solid::contains`])?
    #[inline(never)] // once per point and obstacle: one copy (flash on the boards)
    pub fn contains(&self, p: &P32, m: &Margins) -> Certain {
        let mut all_inside = true;
        for q in self.planes() {
            let v = value(q, p);
            if v > m.value {
                return Certain::No;
            }
            all_inside &= v < -m.value;
        }
        if all_inside {
            Certain::Yes
        } else {
            Certain::Unsure
        }
    }

    /// Does the closed segment `a`–`b` touch the solid ([`Solid::intersects_segment`])?
    /// `va` holds the face values at `a` ([`SolidF32::values`]).
    pub fn touches(&self, a: &P32, va: &[f32; F], b: &P32, m: &Margins) -> Certain {
        let lo = [min32(a[0], b[0]), min32(a[1], b[1]), min32(a[2], b[2])];
        let hi = [max32(a[0], b[0]), max32(a[1], b[1]), max32(a[2], b[2])];
        if !self.box_may_overlap(&lo, &hi, m) {
            return Certain::No;
        }
        // The face values at `b`, stopping at the first face above `e` at both ends: the
        // commonest certificate of a clear move (one piece of the cover of step 3), found
        // before the other faces are evaluated.
        let mut vb = [0.0f32; F];
        let mut n = 0;
        for ((slot, q), &x) in vb.iter_mut().zip(self.planes()).zip(va.iter()) {
            *slot = value(q, b);
            if above(x, m.value) && above(*slot, m.value) {
                return Certain::No;
            }
            n += 1;
        }
        let (va, vb) = (va.get(..n).unwrap_or(&[]), vb.get(..n).unwrap_or(&[]));
        if covered(va, vb, m.value) {
            return Certain::No;
        }
        match witness(va, vb, m.value) {
            Some(t) if self.holds(a, b, t, m) => Certain::Yes,
            _ => Certain::Unsure,
        }
    }

    /// Whether the point at `t` of `a`–`b` is inside the box by more than the margin.
    fn holds(&self, a: &P32, b: &P32, t: f32, m: &Margins) -> bool {
        (0..3).all(|k| {
            let w = lerp(at(a, k), at(b, k), t);
            w > at(&self.lo, k) + m.coord && w < at(&self.hi, k) - m.coord
        })
    }
}

/// The smaller of `a` and `b` (`a` when `b` is NaN), by one comparison: `f32::min` is a
/// library call (`fminf`) on a Cortex-M4F, whose FPU has no minimum instruction.
#[inline(always)]
pub fn min32(a: f32, b: f32) -> f32 {
    if b < a { b } else { a }
}

/// The larger of `a` and `b` (`a` when `b` is NaN); see [`min32`].
#[inline(always)]
pub fn max32(a: f32, b: f32) -> f32 {
    if b > a { b } else { a }
}

#[inline(always)]
fn at(p: &[f32], k: usize) -> f32 {
    p.get(k).copied().unwrap_or(0.0)
}

/// `n·p − d` in `f32`, in a fixed order (Rust never fuses or reorders it).
#[inline(always)]
fn value(q: &[f32; 4], p: &P32) -> f32 {
    q[0] * p[0] + q[1] * p[1] + q[2] * p[2] - q[3]
}

/// `a + t·(b − a)` in `f32`.
#[inline(always)]
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + t * (b - a)
}

/// `x > e`, false for NaN: a NaN value never certifies anything.
#[inline(always)]
fn above(x: f32, e: f32) -> bool {
    x > e
}

/// Whether the faces' values `va` (at `t = 0`) and `vb` (at `t = 1`) cover `[0, 1]`: pieces
/// on each of which one face's evaluated value exceeds `e` at both ends (module docs).
fn covered(va: &[f32], vb: &[f32], e: f32) -> bool {
    let mut t = 0.0f32;
    // Each piece ends where a face crosses `e` and the next starts with another face, so no
    // face is used twice: at most one piece per face.
    for _ in 0..va.len() {
        let mut best: Option<(f32, f32, f32)> = None; // (reach, A, B) of the face
        for (&a, &b) in va.iter().zip(vb) {
            if !above(lerp(a, b, t), e) {
                continue;
            }
            if lerp(a, b, 1.0) > e {
                return true;
            }
            // Above `e` at `t`, not at 1: it crosses `e` at `s` in (t, 1).
            let s = (a - e) / (a - b);
            if best.is_none_or(|(r, _, _)| s > r) {
                best = Some((s, a, b));
            }
        }
        let Some((s, a, b)) = best else { return false };
        // Step to just before the crossing and check the face is still above `e` there.
        let mut next = s - (s - t) * (1.0 / 1024.0);
        if !above(lerp(a, b, next), e) {
            next = t + (s - t) * 0.5;
        }
        if !(next > t && above(lerp(a, b, next), e)) {
            return false;
        }
        t = next;
    }
    false
}

/// A `t` in `[0, 1]` where every face's evaluated value is below `−e`, if an `f32` clip
/// finds one (its middle).
fn witness(va: &[f32], vb: &[f32], e: f32) -> Option<f32> {
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (&a, &b) in va.iter().zip(vb) {
        match (a >= 0.0, b >= 0.0) {
            (true, true) => return None,
            (false, false) => {}
            // Outside at the start: inside after the crossing.
            (true, false) => t0 = max32(t0, a / (a - b)),
            // Outside at the end: inside before the crossing.
            (false, true) => t1 = min32(t1, a / (a - b)),
        }
    }
    if !above(t1, t0) {
        return None;
    }
    let t = 0.5 * (t0 + t1);
    let inside = va.iter().zip(vb).all(|(&a, &b)| lerp(a, b, t) < -e);
    (inside && (0.0..=1.0).contains(&t)).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_face_separating_both_ends_covers_the_segment() {
        assert!(covered(&[1.0, -5.0], &[2.0, -5.0], 0.1));
        // Outside face 0 at the start, face 1 at the end, and both outside in the middle.
        assert!(covered(&[1.0, -1.0], &[-0.5, 3.0], 0.1));
        // Both cross zero at t = 0.5: the segment passes through their edge.
        assert!(!covered(&[1.0, -1.0], &[-1.0, 1.0], 0.1));
        // Both faces dip below e in the middle: the solid's corner is touched.
        assert!(!covered(&[0.2, -1.0], &[-1.0, 0.2], 0.1));
        // Nowhere outside.
        assert!(!covered(&[-1.0, -1.0], &[-1.0, -1.0], 0.1));
    }

    #[test]
    fn a_witness_is_inside_every_face() {
        let t = witness(&[1.0, -1.0], &[-1.0, 1.0], 0.1);
        assert!(t.is_none(), "{t:?}: the faces are never both negative");
        let t = witness(&[1.0, -3.0], &[-3.0, 1.0], 0.1).unwrap();
        assert!((t - 0.5).abs() < 1e-6);
        assert_eq!(witness(&[0.0, -1.0], &[0.0, -1.0], 0.1), None);
    }

    #[test]
    fn margins_grow_with_the_magnitudes() {
        let small = Margins::new(10.0, 10.0).unwrap();
        let large = Margins::new(1000.0, 10.0).unwrap();
        assert!(small.value > 0.0 && large.value > small.value);
        assert!(small.coord > 0.0 && large.coord > small.coord);
        assert!(Margins::new(f64::INFINITY, 1.0).is_none());
    }
}

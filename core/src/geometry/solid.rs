//! A closed convex solid as face planes and a bounding box: what planning tests against (an
//! obstacle's inflated hull needs no vertices), with the exact closed segment test.

use super::{Aabb, Plane, Vec3};
use heapless::Vec;

/// The intersection of at most `F` half-spaces `normal · p <= offset`, with a box containing
/// it.
///
/// Invariants (established by [`super::ConvexPolyhedron`], which builds every solid): at
/// least four faces with finite unit normals, a finite box that contains the solid; or no
/// faces and an empty box (the state before a build).
#[derive(Clone, Debug, PartialEq)]
pub struct Solid<const F: usize> {
    faces: Vec<Plane, F>,
    bounds: Aabb,
}

impl<const F: usize> Solid<F> {
    /// A solid with no faces (it contains every point) and an empty box.
    pub const fn empty() -> Self {
        Solid {
            faces: Vec::new(),
            bounds: Aabb::empty(),
        }
    }

    /// The faces and the box, to be built in place (by the hull).
    pub(super) fn parts_mut(&mut self) -> (&mut Vec<Plane, F>, &mut Aabb) {
        (&mut self.faces, &mut self.bounds)
    }

    /// The face planes.
    pub fn faces(&self) -> &[Plane] {
        &self.faces
    }

    /// A box containing the solid.
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// Pushes every face out by `clearance`, in place (SPEC §2: `d <- d + clearance`).
    /// Pushing planes out grows sharp corners further than `clearance`, so the box is
    /// recomputed from the vertices of the grown solid (intersections of face triples). A
    /// `clearance` that is not finite and positive leaves the solid unchanged.
    /// Never inlined, for the same reason as [`super::ConvexPolyhedron::rebuild`].
    #[inline(never)]
    pub fn inflate(&mut self, clearance: f64) {
        if !(clearance.is_finite() && clearance > 0.0) {
            return;
        }
        self.faces.iter_mut().for_each(|f| f.offset += clearance);
        let grown = Aabb {
            min: self.bounds.min - Vec3::repeat(clearance * 1e3),
            max: self.bounds.max + Vec3::repeat(clearance * 1e3),
        };
        self.bounds = self.corner_bounds().unwrap_or(grown);
    }

    /// Closed containment: a point on the boundary is inside.
    pub fn contains(&self, p: &Vec3) -> bool {
        self.faces.iter().all(|f| f.signed_distance(p) <= 0.0)
    }

    /// Exact closed test: does segment `a`–`b` touch the solid? (Cyrus–Beck clipping after a
    /// box pre-test.)
    pub fn intersects_segment(&self, a: &Vec3, b: &Vec3) -> bool {
        if !self.bounds.overlaps_segment(a, b) {
            return false;
        }
        self.clip::<false>(a, &(b - a), 0.0)
    }

    /// The clip of [`Solid::intersects_segment`] against the solid grown by `margin` (face
    /// offsets `d + margin`), for the segment from `a` along `dir`, with no box pre-test
    /// (the caller's: the smoother tests a grown box).
    #[inline(always)]
    pub fn touches_grown_segment(&self, a: &Vec3, dir: &Vec3, margin: f64) -> bool {
        self.clip::<true>(a, dir, margin)
    }

    /// Cyrus–Beck: whether some `t` in `[0, 1]` has `a + t·dir` on the inner side of every
    /// face plane, the offsets grown by `margin` when `GROWN` (a constant, so the grid build's
    /// test adds nothing). `geometry::filter` proves how far from the solid this `f64`
    /// verdict can be wrong.
    #[inline(always)]
    fn clip<const GROWN: bool>(&self, a: &Vec3, dir: &Vec3, margin: f64) -> bool {
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for f in self.faces.iter() {
            let offset = if GROWN { f.offset + margin } else { f.offset };
            let num = offset - f.normal.dot(a);
            let den = f.normal.dot(dir);
            if den == 0.0 {
                if num < 0.0 {
                    return false; // parallel to the face and outside it
                }
                continue;
            }
            let t = num / den;
            if den > 0.0 {
                t1 = t1.min(t);
            } else {
                t0 = t0.max(t);
            }
            if t0 > t1 {
                return false;
            }
        }
        true
    }

    /// Bounding box of the vertices of the half-space intersection.
    fn corner_bounds(&self) -> Option<Aabb> {
        let mut b = Aabb::empty();
        let n = self.faces.len();
        let tol = self.bounds.tolerance();
        for i in 0..n {
            for j in (i + 1)..n {
                for k in (j + 1)..n {
                    if let Some(p) = self.corner(i, j, k) {
                        if self.faces.iter().all(|f| f.signed_distance(&p) <= tol) {
                            b.grow(&p);
                        }
                    }
                }
            }
        }
        (b.min.x <= b.max.x).then_some(Aabb {
            min: b.min - Vec3::repeat(tol),
            max: b.max + Vec3::repeat(tol),
        })
    }

    /// Intersection point of three face planes, if they are independent.
    fn corner(&self, i: usize, j: usize, k: usize) -> Option<Vec3> {
        let (a, b, c) = (self.faces.get(i)?, self.faces.get(j)?, self.faces.get(k)?);
        let bc = b.normal.cross(&c.normal);
        let det = a.normal.dot(&bc);
        if det.abs() < 1e-12 {
            return None;
        }
        let p = (bc * a.offset
            + c.normal.cross(&a.normal) * b.offset
            + a.normal.cross(&b.normal) * c.offset)
            / det;
        p.iter().all(|x| x.is_finite()).then_some(p)
    }
}

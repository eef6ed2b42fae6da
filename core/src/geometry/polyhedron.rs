//! Convex polyhedra as intersections of half-spaces, and the exact closed segment test.

use super::hull::{HullError, MAX_FACES, MAX_VERTICES, hull_into};
use super::{Aabb, Vec3};
use heapless::Vec;

/// A half-space `normal · p <= offset` with a unit outward normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Outward unit normal.
    pub normal: Vec3,
    /// Offset along the normal.
    pub offset: f64,
}

impl Plane {
    /// Positive outside, zero on the plane, negative inside.
    #[inline]
    pub fn signed_distance(&self, p: &Vec3) -> f64 {
        self.normal.dot(p) - self.offset
    }

    pub(super) fn flipped(self) -> Plane {
        Plane {
            normal: -self.normal,
            offset: -self.offset,
        }
    }
}

/// A closed convex polyhedron: the convex hull of its vertices, optionally inflated.
///
/// Invariants (established by [`ConvexPolyhedron::from_vertices`]): at least four faces with
/// finite unit normals, a finite bounding box that contains the whole solid.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolyhedron {
    vertices: Vec<Vec3, MAX_VERTICES>,
    faces: Vec<Plane, MAX_FACES>,
    bounds: Aabb,
}

impl ConvexPolyhedron {
    /// A solid with no faces (it contains every point); the state before [`Self::rebuild`].
    pub const fn empty() -> Self {
        ConvexPolyhedron {
            vertices: Vec::new(),
            faces: Vec::new(),
            bounds: Aabb::empty(),
        }
    }

    /// The convex hull of `vertices`; degenerate input is an error, never a silent skip.
    pub fn from_vertices(vertices: &[[f64; 3]]) -> Result<Self, HullError> {
        let mut p = Self::empty();
        p.rebuild(vertices)?;
        Ok(p)
    }

    /// Replaces this solid, in place, by the convex hull of `vertices`. On error the solid
    /// is left empty.
    pub fn rebuild(&mut self, vertices: &[[f64; 3]]) -> Result<(), HullError> {
        let built = hull_into(vertices, &mut self.vertices, &mut self.faces);
        if let Err(e) = built {
            self.vertices.clear();
            self.faces.clear();
            self.bounds = Aabb::empty();
            return Err(e);
        }
        let mut bounds = Aabb::empty();
        self.vertices.iter().for_each(|v| bounds.grow(v));
        self.bounds = bounds;
        Ok(())
    }

    /// This solid with every face pushed out by `clearance` (SPEC §2: `d <- d + clearance`).
    pub fn inflated(&self, clearance: f64) -> Self {
        let mut out = self.clone();
        out.inflate(clearance);
        out
    }

    /// Pushes every face out by `clearance`, in place. Pushing planes out grows sharp
    /// corners further than `clearance`, so the bounding box is recomputed from the vertices
    /// of the inflated solid (intersections of face triples). A `clearance` that is not
    /// finite and positive leaves the solid unchanged.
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

    /// The original vertices (before any inflation).
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The face planes.
    pub fn faces(&self) -> &[Plane] {
        &self.faces
    }

    /// A box containing the solid.
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// Closed containment: a point on the boundary is inside.
    pub fn contains(&self, p: &Vec3) -> bool {
        self.faces.iter().all(|f| f.signed_distance(p) <= 0.0)
    }

    /// Exact closed test: does segment `a`–`b` touch the solid? (Cyrus–Beck clipping.)
    pub fn intersects_segment(&self, a: &Vec3, b: &Vec3) -> bool {
        if !self.bounds.overlaps_segment(a, b) {
            return false;
        }
        self.clip::<false>(a, &(b - a), 0.0)
    }

    /// The clip of [`ConvexPolyhedron::intersects_segment`] against the solid grown by
    /// `margin` (face offsets `d + margin`), for the segment from `a` along `dir`, with no
    /// box pre-test (the caller's: the smoother tests a grown box).
    #[inline(always)]
    pub fn touches_grown_segment(&self, a: &Vec3, dir: &Vec3, margin: f64) -> bool {
        self.clip::<true>(a, dir, margin)
    }

    /// Cyrus–Beck: whether some `t` in `[0, 1]` has `a + t·dir` on the inner side of every
    /// face plane, the offsets grown by `margin` when `GROWN` (a constant, so the grid build's
    /// test adds nothing).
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

    /// Bounding box of the vertices of the (possibly inflated) half-space intersection.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::vec3;

    /// The paper's first obstacle.
    const FRUSTUM: [[f64; 3]; 8] = crate::reference::PAPER_OBSTACLES[0];

    #[test]
    fn frustum_has_six_faces() {
        let p = ConvexPolyhedron::from_vertices(&FRUSTUM).unwrap();
        assert_eq!(p.faces().len(), 6);
        assert!(p.contains(&vec3([6., 6., 2.])));
        assert!(!p.contains(&vec3([4.5, 4.5, 3.9])));
    }

    #[test]
    fn segment_cutting_a_corner_between_free_points_is_rejected() {
        let p = ConvexPolyhedron::from_vertices(&FRUSTUM)
            .unwrap()
            .inflated(0.3);
        // A grid move from plane x = 3 to plane x = 4 (three rows down), near the base corner.
        let a = vec3([3.0, 6.0, 1.0]);
        let b = vec3([4.0, 3.0, 1.0]);
        assert!(
            !p.contains(&a) && !p.contains(&b),
            "both end points are free"
        );
        assert!(
            p.contains(&vec3([3.75, 3.75, 1.0])),
            "the segment passes through here"
        );
        assert!(p.intersects_segment(&a, &b));
        assert!(p.intersects_segment(&b, &a));
        // One row further out the same move clears the corner.
        assert!(!p.intersects_segment(&vec3([3.0, 5.0, 1.0]), &vec3([4.0, 2.0, 1.0])));
        assert!(!p.intersects_segment(&vec3([1.0, 1.0, 5.0]), &vec3([10.0, 1.0, 5.0])));
    }

    #[test]
    fn touching_the_boundary_counts_as_a_hit() {
        let cube = [
            [0., 0., 0.],
            [1., 0., 0.],
            [0., 1., 0.],
            [1., 1., 0.],
            [0., 0., 1.],
            [1., 0., 1.],
            [0., 1., 1.],
            [1., 1., 1.],
        ];
        let p = ConvexPolyhedron::from_vertices(&cube).unwrap();
        assert!(p.intersects_segment(&vec3([1.0, -1.0, 0.5]), &vec3([1.0, 2.0, 0.5])));
        assert!(!p.intersects_segment(&vec3([1.0001, -1.0, 0.5]), &vec3([1.0001, 2.0, 0.5])));
        assert!(p.contains(&vec3([1.0, 1.0, 1.0])));
    }

    #[test]
    fn inflated_bounds_cover_sharp_corners() {
        let tet = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.]];
        let p = ConvexPolyhedron::from_vertices(&tet).unwrap().inflated(0.1);
        // The corner at the origin moves to (-0.1,-0.1,-0.1); the slanted face moves out too.
        let corner = vec3([-0.1, -0.1, -0.1]);
        assert!(p.contains(&corner));
        assert!(p.bounds().contains(&corner, 0.0));
        let far = 1.0 + 0.1 * 3f64.sqrt();
        assert!((p.bounds().max.x - (far + 0.2)).abs() < 1e-6);
    }

    #[test]
    fn degenerate_input_is_a_typed_error() {
        use HullError::*;
        let flat = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [1., 1., 0.]];
        assert_eq!(ConvexPolyhedron::from_vertices(&flat), Err(Coplanar));
        assert_eq!(
            ConvexPolyhedron::from_vertices(&flat[..3]),
            Err(TooFewVertices)
        );
        let dup = [
            [0., 0., 0.],
            [1., 0., 0.],
            [0., 1., 0.],
            [0., 0., 1.],
            [1., 0., 0.],
        ];
        assert_eq!(
            ConvexPolyhedron::from_vertices(&dup),
            Err(DuplicateVertex(4))
        );
        let nan = [[0., 0., 0.], [1., 0., 0.], [0., f64::NAN, 0.], [0., 0., 1.]];
        assert_eq!(ConvexPolyhedron::from_vertices(&nan), Err(NonFinite));
        let line = [[0., 0., 0.], [1., 0., 0.], [2., 0., 0.], [3., 0., 0.]];
        assert_eq!(ConvexPolyhedron::from_vertices(&line), Err(Coplanar));
        let many = [[0.0; 3]; 17];
        assert_eq!(ConvexPolyhedron::from_vertices(&many), Err(TooManyVertices));
    }

    #[test]
    fn huge_and_tiny_vertex_sets_are_refused_for_what_they_are() {
        use HullError::*;
        let tet = |s: f64, o: f64| [[o, o, o], [o + s, o, o], [o, o + s, o], [o, o, o + s]];
        // Before: "all vertices are coplanar" (the cross products overflowed) and "vertex 1
        // duplicates an earlier vertex" (every vertex within the 1e-12 floor).
        assert_eq!(
            ConvexPolyhedron::from_vertices(&tet(2e300, -1e300)),
            Err(OutOfRange)
        );
        assert_eq!(
            ConvexPolyhedron::from_vertices(&tet(1.0, 2e12)),
            Err(OutOfRange)
        );
        assert_eq!(
            ConvexPolyhedron::from_vertices(&tet(1e-14, 5.0)),
            Err(TooSmall)
        );
        // At the bounds: a tetrahedron of side 1e-9, and one reaching 1e12.
        assert!(ConvexPolyhedron::from_vertices(&tet(1e-9, 0.0)).is_ok());
        assert!(ConvexPolyhedron::from_vertices(&tet(1e11, 9e11)).is_ok());
    }
}

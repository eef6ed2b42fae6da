//! Convex polyhedra: a vertex set, its hull's face planes and box ([`Solid`]).

use super::hull::{HullError, MAX_FACES, MAX_VERTICES, hull_into};
use super::{Aabb, Solid, Vec3};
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

/// A closed convex polyhedron of at most `V` vertices and `F` faces: the convex hull of its
/// vertices, optionally inflated. The defaults are the host's capacities; a firmware sizes
/// them to what it uploads (`F` = [`super::faces_for`]`(V)` always suffices).
///
/// Invariants (established by [`ConvexPolyhedron::from_vertices`]): at least four faces with
/// finite unit normals, a finite bounding box that contains the whole solid.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolyhedron<const V: usize = MAX_VERTICES, const F: usize = MAX_FACES> {
    vertices: Vec<Vec3, V>,
    solid: Solid<F>,
}

impl<const V: usize, const F: usize> ConvexPolyhedron<V, F> {
    /// A solid with no faces (it contains every point); the state before [`Self::rebuild`].
    pub const fn empty() -> Self {
        ConvexPolyhedron {
            vertices: Vec::new(),
            solid: Solid::empty(),
        }
    }

    /// The convex hull of `vertices` at this type's capacities (see
    /// [`ConvexPolyhedron::from_vertices`] for the default ones).
    pub fn hull_of(vertices: &[[f64; 3]]) -> Result<Self, HullError> {
        let mut p = Self::empty();
        p.rebuild(vertices)?;
        Ok(p)
    }

    /// Replaces this solid, in place, by the convex hull of `vertices`. On error the solid
    /// is left empty.
    /// Never inlined: every scene of the same vertex and face capacities (a firmware's
    /// one-obstacle probe and its full scene) shares one copy of the hull code.
    #[inline(never)]
    pub fn rebuild(&mut self, vertices: &[[f64; 3]]) -> Result<(), HullError> {
        let (faces, bounds) = self.solid.parts_mut();
        let built = hull_into(vertices, &mut self.vertices, faces);
        if let Err(e) = built {
            self.vertices.clear();
            faces.clear();
            *bounds = Aabb::empty();
            return Err(e);
        }
        let mut b = Aabb::empty();
        self.vertices.iter().for_each(|v| b.grow(v));
        *bounds = b;
        Ok(())
    }

    /// This solid with every face pushed out by `clearance` (SPEC §2: `d <- d + clearance`).
    pub fn inflated(&self, clearance: f64) -> Self {
        let mut out = self.clone();
        out.solid.inflate(clearance);
        out
    }

    /// The original vertices (before any inflation).
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The hull as a solid (faces and box).
    pub fn solid(&self) -> &Solid<F> {
        &self.solid
    }

    /// The face planes.
    pub fn faces(&self) -> &[Plane] {
        self.solid.faces()
    }

    /// A box containing the solid.
    pub fn bounds(&self) -> &Aabb {
        self.solid.bounds()
    }

    /// Closed containment: a point on the boundary is inside.
    pub fn contains(&self, p: &Vec3) -> bool {
        self.solid.contains(p)
    }

    /// Exact closed test: does segment `a`–`b` touch the solid? (Cyrus–Beck clipping.)
    pub fn intersects_segment(&self, a: &Vec3, b: &Vec3) -> bool {
        self.solid.intersects_segment(a, b)
    }
}

impl ConvexPolyhedron {
    /// The convex hull of `vertices` at the default capacities; degenerate input is an
    /// error, never a silent skip.
    pub fn from_vertices(vertices: &[[f64; 3]]) -> Result<Self, HullError> {
        Self::hull_of(vertices)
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
        assert_eq!(ConvexPolyhedron::<8, 12>::hull_of(&flat), Err(Coplanar));
        assert_eq!(
            ConvexPolyhedron::<8, 12>::hull_of(&flat[..3]),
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
        assert_eq!(
            ConvexPolyhedron::<16, 28>::hull_of(&many),
            Err(TooManyVertices(16))
        );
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

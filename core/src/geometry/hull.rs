//! Face planes of the convex hull of a small vertex set.
//!
//! With at most [`MAX_VERTICES`] vertices a brute-force hull is the simplest thing that is
//! obviously right and obviously bounded: every vertex triple spans a candidate plane, and the
//! plane is a face when every vertex lies on one side of it. That is O(V⁴) = 65 536 dot
//! products at most, once per obstacle. The capacities are the caller's (`V` vertices, `F`
//! faces): a hull of `V` vertices has at most `2V − 4` faces ([`faces_for`], Euler), which is
//! what a firmware sizes its obstacles by.

use super::{Plane, Vec3, vec3};
use core::fmt;
use heapless::Vec;

/// Most vertices an obstacle may have.
pub const MAX_VERTICES: usize = 16;
/// Most faces a hull of [`MAX_VERTICES`] vertices can have (Euler: 2V − 4).
pub const MAX_FACES: usize = faces_for(MAX_VERTICES);
/// Smallest extent of an obstacle's vertices: a thousand times the hull's absolute
/// tolerance floor (`1e-12`), below which distinct vertices would count as duplicates.
pub const MIN_EXTENT: f64 = 1e-9;

/// Most faces a convex hull of `vertices` points can have: `2V − 4` (Euler's formula with
/// every face a triangle; coplanar vertices only merge faces). At least 4.
pub const fn faces_for(vertices: usize) -> usize {
    if vertices < 4 { 4 } else { 2 * vertices - 4 }
}

/// Why a vertex list is not a usable convex obstacle.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HullError {
    /// Fewer than 4 vertices cannot enclose a volume.
    TooFewVertices,
    /// More vertices than the obstacle capacity (given).
    TooManyVertices(u8),
    /// A coordinate is NaN or infinite.
    NonFinite,
    /// A coordinate is beyond [`super::MAX_COORDINATE`] in magnitude.
    OutOfRange,
    /// The vertices span less than [`MIN_EXTENT`]: below the hull's resolution, where every
    /// vertex would be a "duplicate" of the first.
    TooSmall,
    /// Two vertices coincide (within the tolerance); the index is the later one.
    DuplicateVertex(u8),
    /// All vertices lie in one plane (or on one line): the hull has no volume.
    Coplanar,
    /// Rounding produced more candidate faces than a convex hull can have.
    TooManyFaces,
}

impl fmt::Display for HullError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HullError::TooFewVertices => write!(f, "fewer than 4 vertices"),
            HullError::TooManyVertices(n) => write!(f, "more than {n} vertices (the capacity)"),
            HullError::NonFinite => write!(f, "a vertex coordinate is NaN or infinite"),
            // The bounds as text, not formatted floats: float formatting would add kilobytes
            // to the flight image (tests/tests/scene_errors.rs checks the text).
            HullError::OutOfRange => write!(
                f,
                "a vertex coordinate is beyond ±1e12, where the hull arithmetic loses its precision"
            ),
            HullError::TooSmall => write!(
                f,
                "the vertices span less than 1e-9: too small for the hull's resolution"
            ),
            HullError::DuplicateVertex(i) => write!(f, "vertex {i} duplicates an earlier vertex"),
            HullError::Coplanar => write!(f, "all vertices are coplanar: no volume"),
            HullError::TooManyFaces => write!(f, "more faces than a convex hull can have"),
        }
    }
}

impl core::error::Error for HullError {}

/// Builds the hull of `input` into `vertices` and `faces` (cleared first): validates, then
/// collects the distinct supporting planes. Writing into caller storage keeps the ~1.3 KB of
/// a hull off the stack, which matters on a microcontroller.
pub(super) fn hull_into<const V: usize, const F: usize>(
    input: &[[f64; 3]],
    vertices: &mut Vec<Vec3, V>,
    faces: &mut Vec<Plane, F>,
) -> Result<(), HullError> {
    faces.clear();
    let tol = checked_vertices(input, vertices)?;
    let mut spans_volume = false;
    let n = vertices.len();
    for i in 0..n {
        for j in (i + 1)..n {
            for k in (j + 1)..n {
                let Some(plane) = triple_plane(vertices, [i, j, k]) else {
                    continue;
                };
                match side_of_all(&plane, vertices, tol) {
                    Side::Mixed => spans_volume = true,
                    Side::Inside => {
                        spans_volume |= !plane_is_flat(&plane, vertices, tol);
                        push_unique(faces, plane, tol)?;
                    }
                    Side::Outside => {
                        spans_volume |= !plane_is_flat(&plane, vertices, tol);
                        push_unique(faces, plane.flipped(), tol)?;
                    }
                }
            }
        }
    }
    if !spans_volume || faces.len() < 4 {
        return Err(HullError::Coplanar);
    }
    Ok(())
}

/// Copies and checks the vertices; returns the hull's tolerance.
fn checked_vertices<const V: usize>(
    input: &[[f64; 3]],
    out: &mut Vec<Vec3, V>,
) -> Result<f64, HullError> {
    out.clear();
    let too_many = HullError::TooManyVertices(u8::try_from(V).unwrap_or(u8::MAX));
    if input.len() < 4 {
        return Err(HullError::TooFewVertices);
    }
    if input.len() > V {
        return Err(too_many);
    }
    if !input.iter().all(super::is_finite3) {
        return Err(HullError::NonFinite);
    }
    if !input.iter().all(super::in_range3) {
        return Err(HullError::OutOfRange);
    }
    for p in input {
        // Cannot fail: input.len() <= V was checked above.
        out.push(vec3(*p)).map_err(|_| too_many)?;
    }
    let mut b = super::Aabb::empty();
    out.iter().for_each(|v| b.grow(v));
    let extent = b.extent();
    if extent < MIN_EXTENT {
        return Err(HullError::TooSmall);
    }
    // Absolute tolerance: 1e-9 of the vertex set's extent (at least 1e-12).
    let tol = (extent * 1e-9).max(1e-12);
    for (i, a) in out.iter().enumerate() {
        if out.iter().take(i).any(|b| (a - b).norm() <= tol) {
            return Err(HullError::DuplicateVertex(i as u8));
        }
    }
    Ok(tol)
}

fn triple_plane(v: &[Vec3], idx: [usize; 3]) -> Option<Plane> {
    let a = v.get(idx[0])?;
    let b = v.get(idx[1])?;
    let c = v.get(idx[2])?;
    let n = (b - a).cross(&(c - a));
    let len = n.norm();
    let scale = (b - a).norm() * (c - a).norm();
    if len <= 1e-12 * scale {
        return None; // collinear triple
    }
    let normal = n / len;
    Some(Plane {
        normal,
        offset: normal.dot(a),
    })
}

enum Side {
    Inside,
    Outside,
    Mixed,
}

fn side_of_all(plane: &Plane, v: &[Vec3], tol: f64) -> Side {
    let mut above = false;
    let mut below = false;
    for p in v {
        let s = plane.signed_distance(p);
        above |= s > tol;
        below |= s < -tol;
    }
    match (above, below) {
        (false, _) => Side::Inside,
        (true, false) => Side::Outside,
        (true, true) => Side::Mixed,
    }
}

/// True when every vertex lies on the plane: the set is flat.
fn plane_is_flat(plane: &Plane, v: &[Vec3], tol: f64) -> bool {
    v.iter().all(|p| plane.signed_distance(p).abs() <= tol)
}

fn push_unique<const F: usize>(
    faces: &mut Vec<Plane, F>,
    p: Plane,
    tol: f64,
) -> Result<(), HullError> {
    let dup = faces
        .iter()
        .any(|f| f.normal.dot(&p.normal) > 1.0 - 1e-9 && (f.offset - p.offset).abs() <= tol);
    if dup {
        return Ok(());
    }
    faces.push(p).map_err(|_| HullError::TooManyFaces)
}

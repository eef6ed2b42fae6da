//! Axis-aligned boxes: the world bounds and the cheap pre-test before the exact segment test.

use super::Vec3;

/// A closed axis-aligned box `min <= p <= max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lowest corner.
    pub min: Vec3,
    /// Highest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box with corners `min` and `max`.
    pub fn spanning(min: [f64; 3], max: [f64; 3]) -> Self {
        Aabb {
            min: super::vec3(min),
            max: super::vec3(max),
        }
    }

    /// The empty box (`min > max`), the neutral element of [`Aabb::grow`].
    pub const fn empty() -> Self {
        Aabb {
            min: Vec3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
            max: Vec3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
        }
    }

    /// Extends the box to contain `p`.
    pub fn grow(&mut self, p: &Vec3) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }

    /// Closed containment with a tolerance `tol` on every side.
    pub fn contains(&self, p: &Vec3, tol: f64) -> bool {
        p.x >= self.min.x - tol
            && p.y >= self.min.y - tol
            && p.z >= self.min.z - tol
            && p.x <= self.max.x + tol
            && p.y <= self.max.y + tol
            && p.z <= self.max.z + tol
    }

    /// Closed overlap test with the box spanned by segment `a`–`b`.
    pub fn overlaps_segment(&self, a: &Vec3, b: &Vec3) -> bool {
        let lo = a.inf(b);
        let hi = a.sup(b);
        lo.x <= self.max.x
            && lo.y <= self.max.y
            && lo.z <= self.max.z
            && hi.x >= self.min.x
            && hi.y >= self.min.y
            && hi.z >= self.min.z
    }

    /// Length of the longest edge; the scale for relative tolerances.
    #[inline]
    pub fn extent(&self) -> f64 {
        let d = self.max - self.min;
        d.x.max(d.y).max(d.z)
    }

    /// Absolute tolerance for "on the surface" and "inside" of things this box bounds:
    /// 1e-9 of one plus its longest edge.
    #[inline]
    pub fn tolerance(&self) -> f64 {
        1e-9 * (1.0 + self.extent())
    }
}

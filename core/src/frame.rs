//! Grid frame: where grid point (i, j, k) is in the world, for both main-axis choices.
//!
//! `i` counts planes along the main axis (0 = the start's plane), `j` and `k` count rows and
//! columns of the cross-section. For `"x"` the frame is the world frame with origin at
//! `bounds.min`. For `"start-goal"` (the paper's eq. 2) the main axis is the unit vector S→G;
//! the second axis is the world axis least aligned with S→G (ties to x, then y), made
//! orthogonal to S→G by one Gram–Schmidt step and normalised; the third is their cross
//! product, so the frame is right-handed. The cross-section is centred on the S→G line.

use crate::geometry::{Aabb, Vec3, vec3};
use crate::params::{MainAxis, SceneParams};
use core::fmt;

/// Why the numbers of a scene make no grid frame (reported by the scene layer as the
/// [`crate::scene::SceneError`] of the same name).
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// Start is not on plane 0 / a grid point (frame `"x"`).
    StartOffGrid,
    /// Goal is not on the last plane / a grid point (frame `"x"`).
    GoalOffGrid,
    /// The grid would have more than 2³² points: no capacity could hold it.
    GridTooLarge,
    /// The main axis holds a single plane (frame `"x"`): the start and the goal need a plane
    /// each.
    SinglePlane,
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FrameError::StartOffGrid => "grid.start: not a grid point of plane 0",
            FrameError::GoalOffGrid => "grid.goal: not a grid point of the last plane",
            FrameError::GridTooLarge => "grid.spacing: the grid would exceed 2^32 points",
            FrameError::SinglePlane => {
                "grid.spacing: the main axis holds a single plane; the start and the goal need \
                 a plane each"
            }
        })
    }
}

impl core::error::Error for FrameError {}

/// Grid coordinates of one point: plane, row, column.
pub type GridCoord = [u32; 3];

/// The map between grid coordinates and world points, plus the grid's extent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    origin: Vec3,
    axes: [Vec3; 3],
    step: [f64; 3],
    centre: [f64; 2],
    dims: [u32; 3],
    start: GridCoord,
    goal: GridCoord,
    /// 1 for frame `"x"`: unit world axes, no centring ([`Frame::world`]'s short form). A
    /// `u8`, not a `bool`: a `bool` would give `Option<Frame>` a niche, and `None` a non-zero
    /// byte, moving a firmware's whole planner `static` from `.bss` into flash-backed `.data`.
    aligned: u8,
}

impl Frame {
    /// The frame of a scene's numbers (`scene.params()` of a validated scene, which always
    /// has one); fails when start or goal are not grid points of frame `"x"`, or when the
    /// grid would be too large for any capacity. The numbers must be finite with a positive
    /// spacing, as [`crate::scene::Scene::new_checked`] ensures before it calls this.
    pub fn new(p: &SceneParams) -> Result<Frame, FrameError> {
        // No world box held here across the match: it would sit in this function's stack
        // frame (48 B more on the target's deepest path, `scripts/fw-stack.sh`).
        match p.main_axis {
            MainAxis::X => x_frame(p),
            MainAxis::StartGoal => start_goal_frame(p),
        }
    }

    /// Number of planes, rows and columns.
    pub fn dims(&self) -> [u32; 3] {
        self.dims
    }

    /// Total number of grid points (fits `u32` by construction).
    pub fn len(&self) -> u32 {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Never true: a frame has at least two planes.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Spacing along the main axis, then the two cross-section spacings (world units).
    pub fn step(&self) -> [f64; 3] {
        self.step
    }

    /// Grid coordinates of the start point.
    pub fn start(&self) -> GridCoord {
        self.start
    }

    /// Grid coordinates of the goal point.
    pub fn goal(&self) -> GridCoord {
        self.goal
    }

    /// The three unit axes of the frame in world coordinates.
    pub fn axes(&self) -> [Vec3; 3] {
        self.axes
    }

    /// Whether the frame is the world frame shifted (frame `"x"`): axes the world's, no
    /// centring. Then a world coordinate depends on one grid index only (the others add
    /// exact zeros), which lets a grid build test bounds per axis.
    pub fn is_world_aligned(&self) -> bool {
        self.axes == [Vec3::x(), Vec3::y(), Vec3::z()] && self.centre == [0.0, 0.0]
    }

    /// World point of grid coordinates `c` (which need not be inside the grid).
    ///
    /// On frame `"x"` the general formula `((o + u·e0) + v·e1) + w·e2` has axes of exact ones
    /// and zeros and offsets `u, v, w >= 0`: its products are the offsets themselves and
    /// `+0`, and `s + (+0)` is `s` except that it turns `−0` into `+0`. So each coordinate is
    /// `(o + 0) + its own offset`, bit for bit, in three additions instead of twelve
    /// operations (soft `f64` on a Cortex-M; unit test `the_short_form_is_the_general_one`).
    pub fn world(&self, c: GridCoord) -> Vec3 {
        if self.aligned == 1 {
            let [i, j, k] = c;
            let (u, v, w) = (
                f64::from(i) * self.step[0],
                f64::from(j) * self.step[1],
                f64::from(k) * self.step[2],
            );
            let o = &self.origin;
            return Vec3::new((o.x + u) + 0.0, (o.y + 0.0) + v, (o.z + 0.0) + w);
        }
        self.world_general(c)
    }

    /// [`Frame::world`] by the general formula.
    fn world_general(&self, c: GridCoord) -> Vec3 {
        let u = f64::from(c[0]) * self.step[0];
        let v = (f64::from(c[1]) - self.centre[0]) * self.step[1];
        let w = (f64::from(c[2]) - self.centre[1]) * self.step[2];
        self.origin + self.axes[0] * u + self.axes[1] * v + self.axes[2] * w
    }

    /// Dense index `(i·rows + j)·cols + k` of in-range coordinates.
    pub fn index(&self, c: GridCoord) -> Option<u32> {
        let [p, r, q] = self.dims;
        (c[0] < p && c[1] < r && c[2] < q).then(|| (c[0] * r + c[1]) * q + c[2])
    }

    /// Dense indices of plane `i`: planes are contiguous in the dense order.
    pub fn plane_range(&self, i: u32) -> core::ops::Range<u32> {
        let [_, r, c] = self.dims;
        i * r * c..(i + 1) * r * c
    }

    /// Grid coordinates of a dense index.
    pub fn coord(&self, index: u32) -> GridCoord {
        // Every dimension is at least 1 and their product fits `u32` (`check_total`), so the
        // `max(1)`s never change a value: they only let the compiler drop the
        // division-by-zero panic branches (the link-time proof, `scripts/panic-check.sh`).
        let [_, r, q] = self.dims;
        let (r, q) = (r.max(1), q.max(1));
        [index / r.wrapping_mul(q).max(1), (index / q) % r, index % q]
    }
}

fn x_frame(p: &SceneParams) -> Result<Frame, FrameError> {
    let tol = Aabb::spanning(p.bounds_min, p.bounds_max).tolerance();
    let min = p.bounds_min;
    let count = |(lo, hi, h): (f64, f64, f64)| -> Result<u32, FrameError> {
        let steps = libm::floor((hi - lo) / h + 1e-9);
        if steps >= f64::from(u32::MAX / 4) {
            return Err(FrameError::GridTooLarge);
        }
        Ok(steps as u32 + 1)
    };
    let (lo, hi, h) = (min, p.bounds_max, p.spacing);
    let dims = [
        count((lo[0], hi[0], h[0]))?,
        count((lo[1], hi[1], h[1]))?,
        count((lo[2], hi[2], h[2]))?,
    ];
    check_total(dims)?;
    if dims[0] < 2 {
        return Err(FrameError::SinglePlane);
    }
    // Grid index of coordinate `x` on an axis starting at `lo` with step `h` and `n` points;
    // `fixed` forces the index (the start's and the goal's plane).
    let snap = |x: f64, lo: f64, h: f64, n: u32, fixed: Option<u32>| -> Option<u32> {
        let idx = fixed.map_or_else(|| libm::round((x - lo) / h), f64::from);
        let inside = idx >= 0.0 && idx < f64::from(n);
        (inside && libm::fabs(lo + idx * h - x) <= tol).then_some(idx as u32)
    };
    let on_grid = |q: [f64; 3], plane: u32| -> Option<GridCoord> {
        let [n0, n1, n2] = dims;
        let [h0, h1, h2] = p.spacing;
        Some([
            snap(q[0], min[0], h0, n0, Some(plane))?,
            snap(q[1], min[1], h1, n1, None)?,
            snap(q[2], min[2], h2, n2, None)?,
        ])
    };
    let start = on_grid(p.start, 0).ok_or(FrameError::StartOffGrid)?;
    let goal = on_grid(p.goal, dims[0] - 1).ok_or(FrameError::GoalOffGrid)?;
    Ok(Frame {
        origin: vec3(min),
        axes: [Vec3::x(), Vec3::y(), Vec3::z()],
        step: p.spacing,
        centre: [0.0, 0.0],
        dims,
        start,
        goal,
        aligned: 1,
    })
}

fn start_goal_frame(p: &SceneParams) -> Result<Frame, FrameError> {
    let (lo, hi) = (&p.bounds_min, &p.bounds_max);
    let s = vec3(p.start);
    let sg = vec3(p.goal) - s;
    let dist = sg.norm();
    let e0 = sg / dist;
    let e1 = cross_axis(&e0);
    let e2 = e0.cross(&e1);
    let ratio = dist / p.spacing[0];
    let near = libm::round(ratio);
    let n = if libm::fabs(ratio - near) <= 1e-9 * ratio.max(1.0) {
        near
    } else {
        libm::ceil(ratio)
    }
    .max(1.0);
    if n >= f64::from(u32::MAX / 4) {
        return Err(FrameError::GridTooLarge);
    }
    let mut half = [0.0_f64; 2];
    for corner in 0..8u8 {
        let c = Vec3::new(
            if corner & 1 == 0 { lo[0] } else { hi[0] },
            if corner & 2 == 0 { lo[1] } else { hi[1] },
            if corner & 4 == 0 { lo[2] } else { hi[2] },
        ) - s;
        half[0] = half[0].max(libm::fabs(c.dot(&e1)) / p.spacing[1]);
        half[1] = half[1].max(libm::fabs(c.dot(&e2)) / p.spacing[2]);
    }
    let half = [libm::ceil(half[0] - 1e-9), libm::ceil(half[1] - 1e-9)];
    if half.iter().any(|h| *h >= f64::from(u32::MAX / 8)) {
        return Err(FrameError::GridTooLarge);
    }
    let (hj, hk) = (half[0] as u32, half[1] as u32);
    let dims = [n as u32 + 1, 2 * hj + 1, 2 * hk + 1];
    check_total(dims)?;
    Ok(Frame {
        origin: s,
        axes: [e0, e1, e2],
        step: [dist / n, p.spacing[1], p.spacing[2]],
        centre: [f64::from(hj), f64::from(hk)],
        dims,
        start: [0, hj, hk],
        goal: [n as u32, hj, hk],
        aligned: 0,
    })
}

/// The world axis least aligned with `e0` (ties to the lower axis), orthogonalised.
fn cross_axis(e0: &Vec3) -> Vec3 {
    let comps = [libm::fabs(e0.x), libm::fabs(e0.y), libm::fabs(e0.z)];
    let (mut best, mut least) = (0, f64::INFINITY);
    for (i, c) in comps.iter().enumerate() {
        if *c < least {
            (best, least) = (i, *c);
        }
    }
    let a = match best {
        0 => Vec3::x(),
        1 => Vec3::y(),
        _ => Vec3::z(),
    };
    let v = a - e0 * a.dot(e0);
    v / v.norm()
}

fn check_total(dims: [u32; 3]) -> Result<(), FrameError> {
    // Each dimension is below 2^30, so the product can pass 2^64: saturate rather than
    // overflow (a panic in debug builds, a wrapped and possibly accepted total in release).
    let total = u64::from(dims[0])
        .saturating_mul(u64::from(dims[1]))
        .saturating_mul(u64::from(dims[2]));
    if total > u64::from(u32::MAX) {
        return Err(FrameError::GridTooLarge);
    }
    Ok(())
}

#[cfg(test)]
mod tests;

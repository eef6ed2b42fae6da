//! Raw scenes and the lattice of grid planes and window steps, from SPEC §2 and the frame
//! rule of `core/src/frame.rs`.

use crate::{P3, add, cross, dot, norm, scale, sub};

/// The main-axis choice of SPEC §2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Planes `x = const`.
    X,
    /// Planes perpendicular to S→G.
    StartGoal,
}

/// A scene as raw numbers (SPEC §1), independent of the core's types.
#[derive(Clone, Debug, PartialEq)]
pub struct RawScene {
    /// Main axis.
    pub axis: Axis,
    /// World box, lowest corner.
    pub min: P3,
    /// World box, highest corner.
    pub max: P3,
    /// Main-axis spacing, then the two cross-section spacings.
    pub spacing: P3,
    /// Max grid steps per plane in the two cross-section axes.
    pub window: [u16; 2],
    /// Clearance.
    pub clearance: f64,
    /// Start.
    pub start: P3,
    /// Goal.
    pub goal: P3,
    /// Obstacle vertex lists.
    pub obstacles: Vec<Vec<P3>>,
}

impl RawScene {
    /// The vertex lists as the slices `Scene::new_checked` takes.
    pub fn obstacle_slices(&self) -> Vec<&[P3]> {
        self.obstacles.iter().map(|o| o.as_slice()).collect()
    }
}

/// Plane positions and cross-section lattice of a scene, recomputed from SPEC §2.
#[derive(Clone, Copy, Debug)]
pub struct Lattice {
    /// World position of lattice coordinate (0, 0, 0).
    pub origin: P3,
    /// Unit axes: main, then the two cross-section axes.
    pub axes: [P3; 3],
    /// Distance between planes, then cross-section spacings.
    pub step: P3,
    /// Index of the last plane (the goal's); there are `planes + 1` planes.
    pub last_plane: u32,
}

impl Lattice {
    /// The lattice of `s`.
    pub fn new(s: &RawScene) -> Lattice {
        match s.axis {
            Axis::X => {
                let n = ((s.max[0] - s.min[0]) / s.spacing[0] + 1e-9).floor();
                Lattice {
                    origin: s.min,
                    axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    step: s.spacing,
                    last_plane: n as u32,
                }
            }
            Axis::StartGoal => {
                let sg = sub(s.goal, s.start);
                let len = norm(sg);
                let e0 = scale(sg, 1.0 / len);
                let comps = [e0[0].abs(), e0[1].abs(), e0[2].abs()];
                let mut pick = 0;
                for a in 1..3 {
                    if comps[a] < comps[pick] {
                        pick = a;
                    }
                }
                let mut w = [0.0; 3];
                w[pick] = 1.0;
                let v = sub(w, scale(e0, dot(w, e0)));
                let e1 = scale(v, 1.0 / norm(v));
                let e2 = cross(e0, e1);
                let ratio = len / s.spacing[0];
                let n = if (ratio - ratio.round()).abs() <= 1e-9 * ratio.max(1.0) {
                    ratio.round()
                } else {
                    ratio.ceil()
                }
                .max(1.0);
                Lattice {
                    origin: s.start,
                    axes: [e0, e1, e2],
                    step: [len / n, s.spacing[1], s.spacing[2]],
                    last_plane: n as u32,
                }
            }
        }
    }

    /// World point of lattice coordinates (plane, row, column); rows and columns may be
    /// negative (start-goal lattices are centred on S).
    pub fn world(&self, i: u32, j: i64, k: i64) -> P3 {
        let u = scale(self.axes[0], f64::from(i) * self.step[0]);
        let v = scale(self.axes[1], j as f64 * self.step[1]);
        let w = scale(self.axes[2], k as f64 * self.step[2]);
        add(add(self.origin, u), add(v, w))
    }

    /// Lattice coordinates of a world point (rounded), and the largest deviation from the
    /// rounded coordinates in world units.
    pub fn locate(&self, p: P3) -> ([f64; 3], f64) {
        let r = sub(p, self.origin);
        let exact: [f64; 3] = core::array::from_fn(|a| dot(r, self.axes[a]) / self.step[a]);
        let c = exact.map(f64::round);
        let dev = (0..3)
            .map(|a| (exact[a] - c[a]).abs() * self.step[a])
            .fold(0.0, f64::max);
        (c, dev)
    }
}

/// The paper scene's numbers, typed in again from SPEC §1 (not taken from the core).
pub fn paper_raw() -> RawScene {
    RawScene {
        axis: Axis::X,
        min: [1.0, 0.0, 1.0],
        max: [21.0, 20.0, 11.0],
        spacing: [1.0, 1.0, 1.0],
        window: [3, 3],
        clearance: 0.3,
        start: [1.0, 4.0, 2.0],
        goal: [21.0, 14.0, 1.0],
        obstacles: vec![
            vec![
                [4., 4., 1.],
                [4., 8., 1.],
                [8., 4., 1.],
                [8., 8., 1.],
                [5., 5., 4.],
                [7., 5., 4.],
                [5., 7., 4.],
                [7., 7., 4.],
            ],
            vec![
                [10., 8., 1.25],
                [10., 12., 1.25],
                [14., 8., 1.25],
                [14., 12., 1.25],
                [11., 9., 5.],
                [11., 11., 5.],
                [13., 9., 5.],
                [13., 11., 5.],
            ],
            vec![
                [16., 12., 1.5],
                [16., 16., 1.5],
                [20., 12., 1.5],
                [20., 16., 1.5],
                [17., 13., 6.],
                [17., 15., 6.],
                [19., 13., 6.],
                [19., 15., 6.],
            ],
        ],
    }
}

/// The paper's obstacles on a coarse start-goal frame (spacing 2.5, window 2) that fits the
/// core's `SmallGrid`.
pub fn coarse_start_goal() -> RawScene {
    RawScene {
        axis: Axis::StartGoal,
        spacing: [2.5, 2.5, 2.5],
        window: [2, 2],
        ..paper_raw()
    }
}

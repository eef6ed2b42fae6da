//! Independent checkers shared by the cross-crate tests.
//!
//! Nothing here uses the planner's grid, masks, frame or `geometry` module: the checker takes
//! the raw numbers of a scene (bounds, spacing, window, clearance, start, goal, obstacle
//! vertex lists) and plain `[f64; 3]` points, and recomputes everything from SPEC §2:
//!
//! - **hulls** ([`Hull`]): face planes found by grouping vertices by the supporting plane they
//!   lie on (a face is identified by the *set* of vertices on it, not by comparing normals),
//!   with orientation determinants computed without normalisation, then inflated by the
//!   clearance (`d <- d + clearance`);
//! - **segments** ([`Hull::segment`]): an exact closed-interval clip of the parameter range
//!   `[0, 1]` by every inflated half-space, cross-checked by dense sampling (a sample found
//!   strictly inside while the clip says "clear" is a checker bug and panics);
//! - **frames** ([`Lattice`]): the plane positions, lattice coordinates and window steps of
//!   both main-axis choices, from SPEC §2 and the frame rule documented in `core/src/frame.rs`
//!   (second axis = the world axis least aligned with S→G, ties to the lower axis,
//!   Gram–Schmidt; third = first × second);
//! - **paths** ([`Checker::check_path`]): start, goal, one point per plane, window, bounds,
//!   obstacle clearance and length;
//! - **graphs** ([`Checker::graph`]): every grid point and valid move, enumerated from
//!   scratch, with reachability, the shortest path by its own plane sweep, and brute-force
//!   enumeration of every path for tiny grids.
//!
//! Every geometric verdict is three-valued ([`Verdict`]): a point or segment within `eps` of
//! an inflated boundary is [`Verdict::Ambiguous`], since the planner's own rounding may put it
//! on either side. Path checks accept ambiguous moves (they touch an obstacle to within
//! 1e-9 of the scene size); graph answers are computed both ways so that a test can tell a
//! real disagreement from a boundary case.

pub mod arm_ref;
pub mod arm_run;
pub mod clearance_ref;
pub mod cli;
pub mod evaluate;
pub mod frames;
pub mod fuzz;
pub mod kinematics_ref;
pub mod moving;
pub mod qemu;
pub mod scene_sets;
pub mod scenes;

use std::collections::BTreeSet;

/// Runs `f` on a rayon pool whose threads have room for the host-sized grid, optimum and
/// colony (each 0.3–0.6 MB, which a debug build moves through the stack).
pub fn on_big_stacks<T: Send>(f: impl FnOnce() -> T + Send) -> Result<T, String> {
    rayon::ThreadPoolBuilder::new()
        .stack_size(64 << 20)
        .build()
        .map(|pool| pool.install(f))
        .map_err(|e| e.to_string())
}

/// A point or vector.
pub type P3 = [f64; 3];

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: P3, b: P3) -> P3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: P3, s: f64) -> P3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: P3) -> f64 {
    dot(a, a).sqrt()
}
/// Euclidean distance between two points.
pub fn dist(a: P3, b: P3) -> f64 {
    norm(sub(a, b))
}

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
    fn worst(self, other: Verdict) -> Verdict {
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

/// Why a path is invalid.
#[derive(Clone, Debug, PartialEq)]
pub enum PathFault {
    /// Too few points, or not one per plane.
    PointCount {
        /// Points in the path.
        got: usize,
        /// Planes of the grid.
        want: usize,
    },
    /// The first point is not the start.
    NotAtStart,
    /// The last point is not the goal.
    NotAtGoal,
    /// Point `i` is not on plane `i` or not a lattice point.
    OffLattice(usize),
    /// Point `i` is outside the world bounds.
    OutOfBounds(usize),
    /// Move `i` → `i+1` leaves the window.
    OutsideWindow(usize),
    /// Move `i` → `i+1` meets inflated obstacle `o`.
    Collision(usize, usize),
    /// The reported length is not the sum of the segment lengths.
    Length {
        /// Reported.
        reported: f64,
        /// Recomputed.
        actual: f64,
    },
}

/// One point of the checker's grid: lattice coordinates.
pub type Node = (u32, i64, i64);

/// The independent checker of one scene.
#[derive(Clone, Debug)]
pub struct Checker {
    /// The raw scene.
    pub scene: RawScene,
    /// Its lattice.
    pub lattice: Lattice,
    /// Inflated obstacle hulls.
    pub hulls: Vec<Hull>,
    /// Margin of the three-valued verdicts.
    pub eps: f64,
    /// Tolerance of "on a grid point" and "inside the bounds".
    pub tol: f64,
}

impl Checker {
    /// Builds the checker; fails when an obstacle is degenerate.
    pub fn new(scene: &RawScene) -> Result<Checker, HullFault> {
        let hulls = scene
            .obstacles
            .iter()
            .map(|o| Hull::new(o, scene.clearance))
            .collect::<Result<Vec<_>, _>>()?;
        let extent = (0..3)
            .map(|a| scene.max[a] - scene.min[a])
            .fold(0.0, f64::max);
        Ok(Checker {
            lattice: Lattice::new(scene),
            scene: scene.clone(),
            hulls,
            eps: 1e-9 * (1.0 + extent),
            tol: 1e-9 * (1.0 + extent),
        })
    }

    /// Inside the world box (inclusive, with tolerance).
    pub fn in_bounds(&self, p: P3) -> bool {
        (0..3).all(|a| p[a] >= self.scene.min[a] - self.tol && p[a] <= self.scene.max[a] + self.tol)
    }

    /// Verdict for a point against every inflated obstacle.
    pub fn point(&self, p: P3) -> Verdict {
        self.hulls
            .iter()
            .fold(Verdict::Clear, |v, h| v.worst(h.point(p, self.eps)))
    }

    /// Verdict for a closed segment against every inflated obstacle, and the first obstacle
    /// it clearly hits.
    pub fn segment(&self, a: P3, b: P3) -> (Verdict, Option<usize>) {
        let mut v = Verdict::Clear;
        for (i, h) in self.hulls.iter().enumerate() {
            match h.segment(a, b, self.eps) {
                Verdict::Hit => return (Verdict::Hit, Some(i)),
                other => v = v.worst(other),
            }
        }
        (v, None)
    }

    /// Checks a path of world points and its reported length against SPEC §2. Moves that
    /// touch an inflated boundary to within `eps` are accepted (see the module docs);
    /// returns how many such moves there were.
    pub fn check_path(&self, pts: &[P3], reported_len: f64) -> Result<usize, PathFault> {
        let want = self.lattice.last_plane as usize + 1;
        if pts.len() != want {
            return Err(PathFault::PointCount {
                got: pts.len(),
                want,
            });
        }
        if dist(pts[0], self.scene.start) > self.tol {
            return Err(PathFault::NotAtStart);
        }
        if dist(pts[want - 1], self.scene.goal) > self.tol {
            return Err(PathFault::NotAtGoal);
        }
        let mut coords = Vec::with_capacity(want);
        for (i, p) in pts.iter().enumerate() {
            let (c, dev) = self.lattice.locate(*p);
            if dev > self.tol || c[0] != i as f64 {
                return Err(PathFault::OffLattice(i));
            }
            if !self.in_bounds(*p) {
                return Err(PathFault::OutOfBounds(i));
            }
            coords.push(c);
        }
        let mut ambiguous = 0;
        let mut total = 0.0;
        for i in 0..want - 1 {
            let (a, b) = (coords[i], coords[i + 1]);
            for ax in 0..2 {
                if (b[ax + 1] - a[ax + 1]).abs() > f64::from(self.scene.window[ax]) {
                    return Err(PathFault::OutsideWindow(i));
                }
            }
            match self.segment(pts[i], pts[i + 1]) {
                (Verdict::Hit, o) => return Err(PathFault::Collision(i, o.unwrap_or(0))),
                (Verdict::Ambiguous, _) => ambiguous += 1,
                (Verdict::Clear, _) => {}
            }
            total += dist(pts[i], pts[i + 1]);
        }
        if (total - reported_len).abs() > 1e-9 * total.max(1.0) {
            return Err(PathFault::Length {
                reported: reported_len,
                actual: total,
            });
        }
        Ok(ambiguous)
    }

    /// Checks an off-grid waypoint path (a smoothed path): it starts at the start, ends at the
    /// goal, every waypoint is inside the bounds and every segment is clearly free (a smoothed
    /// path keeps a margin far above `eps`, so no touch is accepted); `reported_len` is its
    /// length. Returns the index of the first bad segment or point as a fault.
    pub fn check_polyline(&self, pts: &[P3], reported_len: f64) -> Result<(), PathFault> {
        if pts.len() < 2 {
            return Err(PathFault::PointCount {
                got: pts.len(),
                want: 2,
            });
        }
        if dist(pts[0], self.scene.start) > self.tol {
            return Err(PathFault::NotAtStart);
        }
        if dist(pts[pts.len() - 1], self.scene.goal) > self.tol {
            return Err(PathFault::NotAtGoal);
        }
        if let Some(i) = pts.iter().position(|p| !self.in_bounds(*p)) {
            return Err(PathFault::OutOfBounds(i));
        }
        let mut total = 0.0;
        for (i, w) in pts.windows(2).enumerate() {
            if let (v, o) = self.segment(w[0], w[1])
                && v != Verdict::Clear
            {
                return Err(PathFault::Collision(i, o.unwrap_or(usize::MAX)));
            }
            total += dist(w[0], w[1]);
        }
        if (total - reported_len).abs() > 1e-9 * total.max(1.0) {
            return Err(PathFault::Length {
                reported: reported_len,
                actual: total,
            });
        }
        Ok(())
    }

    /// Rows (or columns, `axis` = 1 or 2) of the lattice that can hold in-bounds points.
    fn span(&self, axis: usize) -> (i64, i64) {
        match self.scene.axis {
            Axis::X => {
                let n = ((self.scene.max[axis] - self.scene.min[axis]) / self.scene.spacing[axis]
                    + 1e-9)
                    .floor() as i64;
                (0, n)
            }
            Axis::StartGoal => {
                let diag = norm(sub(self.scene.max, self.scene.min));
                let h = (diag / self.scene.spacing[axis]).ceil() as i64 + 1;
                (-h, h)
            }
        }
    }

    /// Number of offset sequences [`brute_force`] enumerates: window offsets ^ moves.
    pub fn brute_force_size(&self) -> f64 {
        let offsets = (2.0 * f64::from(self.scene.window[0]) + 1.0)
            * (2.0 * f64::from(self.scene.window[1]) + 1.0);
        offsets.powi(self.lattice.last_plane as i32)
    }

    /// Enumerates the whole layered graph: every in-bounds lattice point and every window
    /// move between them, each move with its verdict.
    pub fn graph(&self) -> Graph {
        let (j0, j1) = self.span(1);
        let (k0, k1) = self.span(2);
        let planes = self.lattice.last_plane + 1;
        let mut nodes = Vec::new();
        for i in 0..planes {
            for j in j0..=j1 {
                for k in k0..=k1 {
                    let p = self.lattice.world(i, j, k);
                    if self.in_bounds(p) {
                        nodes.push((i, j, k));
                    }
                }
            }
        }
        let index: std::collections::BTreeMap<Node, usize> =
            nodes.iter().enumerate().map(|(n, c)| (*c, n)).collect();
        let (wa, wb) = (
            i64::from(self.scene.window[0]),
            i64::from(self.scene.window[1]),
        );
        let mut moves = vec![Vec::new(); nodes.len()];
        for (n, &(i, j, k)) in nodes.iter().enumerate() {
            if i + 1 >= planes {
                continue;
            }
            let a = self.lattice.world(i, j, k);
            for dj in -wa..=wa {
                for dk in -wb..=wb {
                    let Some(&t) = index.get(&(i + 1, j + dj, k + dk)) else {
                        continue;
                    };
                    let b = self.lattice.world(i + 1, j + dj, k + dk);
                    let (v, _) = self.segment(a, b);
                    if v != Verdict::Hit {
                        moves[n].push((t, v, dist(a, b)));
                    }
                }
            }
        }
        let find = |p: P3| {
            let (c, _) = self.lattice.locate(p);
            index.get(&(c[0] as u32, c[1] as i64, c[2] as i64)).copied()
        };
        Graph {
            start: find(self.scene.start),
            goal: find(self.scene.goal),
            points: nodes
                .iter()
                .map(|&(i, j, k)| self.lattice.world(i, j, k))
                .collect(),
            nodes,
            moves,
        }
    }
}

/// The checker's own layered graph (see [`Checker::graph`]).
#[derive(Clone, Debug)]
pub struct Graph {
    /// Lattice coordinates of every in-bounds point, plane by plane.
    pub nodes: Vec<Node>,
    /// World positions.
    pub points: Vec<P3>,
    /// Per node: (target, verdict, length) of every move that is not a clear hit.
    pub moves: Vec<Vec<(usize, Verdict, f64)>>,
    /// Node of the start.
    pub start: Option<usize>,
    /// Node of the goal.
    pub goal: Option<usize>,
}

/// Shortest path over the checker's graph, computed twice.
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    /// Ambiguous moves counted as blocked (`None`: unreachable).
    pub strict: Option<f64>,
    /// Ambiguous moves counted as valid.
    pub lenient: Option<f64>,
}

impl Answer {
    /// Both readings agree on reachability and length (to `1e-12` relative).
    pub fn is_certain(&self) -> bool {
        match (self.strict, self.lenient) {
            (None, None) => true,
            (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * a.max(1.0),
            _ => false,
        }
    }
}

impl Graph {
    /// Index of a lattice node (nodes are sorted by plane, row, column).
    pub fn node(&self, n: Node) -> Option<usize> {
        self.nodes.binary_search(&n).ok()
    }

    /// Plane sweep from the start: shortest distance to the goal (the grid optimum).
    /// The start (and goal) must themselves be clearly free; a move's verdict covers its
    /// closed segment, so the end points are included.
    pub fn shortest(&self, lenient: bool) -> Option<f64> {
        let (s, g) = (self.start?, self.goal?);
        let mut best = vec![f64::INFINITY; self.nodes.len()];
        best[s] = 0.0;
        // Nodes are stored plane by plane, so index order is a topological order.
        for n in 0..self.nodes.len() {
            if !best[n].is_finite() {
                continue;
            }
            for &(t, v, len) in &self.moves[n] {
                if v == Verdict::Clear || (lenient && v == Verdict::Ambiguous) {
                    best[t] = best[t].min(best[n] + len);
                }
            }
        }
        best[g].is_finite().then_some(best[g])
    }

    /// Reachability by a breadth-first search over valid moves (no lengths involved).
    pub fn reachable(&self, lenient: bool) -> bool {
        let (Some(s), Some(g)) = (self.start, self.goal) else {
            return false;
        };
        let mut seen = vec![false; self.nodes.len()];
        let mut queue = std::collections::VecDeque::from([s]);
        seen[s] = true;
        while let Some(n) = queue.pop_front() {
            if n == g {
                return true;
            }
            for &(t, v, _) in &self.moves[n] {
                if (v == Verdict::Clear || (lenient && v == Verdict::Ambiguous)) && !seen[t] {
                    seen[t] = true;
                    queue.push_back(t);
                }
            }
        }
        false
    }

    /// The optimum both ways.
    pub fn answer(&self) -> Answer {
        Answer {
            strict: self.shortest(false),
            lenient: self.shortest(true),
        }
    }
}

/// Brute force: enumerates every sequence of window offsets from the start (one per plane),
/// checks each whole path with [`Checker::check_path`]'s geometry (bounds, window, every
/// segment against every obstacle, recomputed per path), and returns the shortest valid
/// length with ambiguous moves counted as blocked and as valid. Meant for tiny grids only.
pub fn brute_force(c: &Checker) -> Answer {
    let planes = c.lattice.last_plane as usize + 1;
    let (c0, _) = c.lattice.locate(c.scene.start);
    let (wa, wb) = (i64::from(c.scene.window[0]), i64::from(c.scene.window[1]));
    let offsets: Vec<(i64, i64)> = (-wa..=wa)
        .flat_map(|a| (-wb..=wb).map(move |b| (a, b)))
        .collect();
    let mut strict: Option<f64> = None;
    let mut lenient: Option<f64> = None;
    let mut choice = vec![0usize; planes - 1];
    loop {
        // Build this path's points.
        let mut pts = Vec::with_capacity(planes);
        let (mut j, mut k) = (c0[1] as i64, c0[2] as i64);
        pts.push(c.lattice.world(0, j, k));
        for (m, &o) in choice.iter().enumerate() {
            j += offsets[o].0;
            k += offsets[o].1;
            pts.push(c.lattice.world(m as u32 + 1, j, k));
        }
        let ends = dist(pts[planes - 1], c.scene.goal) <= c.tol;
        if ends && pts.iter().all(|p| c.in_bounds(*p)) {
            let mut verdict = Verdict::Clear;
            for w in pts.windows(2) {
                verdict = verdict.worst(c.segment(w[0], w[1]).0);
                if verdict == Verdict::Hit {
                    break;
                }
            }
            let len: f64 = pts.windows(2).map(|w| dist(w[0], w[1])).sum();
            let keep = |best: &mut Option<f64>| {
                if best.is_none_or(|b| len < b) {
                    *best = Some(len);
                }
            };
            if verdict == Verdict::Clear {
                keep(&mut strict);
            }
            if verdict != Verdict::Hit {
                keep(&mut lenient);
            }
        }
        // Next sequence (odometer).
        let mut m = 0;
        loop {
            if m == choice.len() {
                return Answer { strict, lenient };
            }
            choice[m] += 1;
            if choice[m] < offsets.len() {
                break;
            }
            choice[m] = 0;
            m += 1;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frustum_hull_has_six_faces_and_cube_six() {
        let raw = paper_raw();
        let h = Hull::new(&raw.obstacles[0], 0.0).unwrap();
        assert_eq!(h.faces.len(), 6);
        let cube: Vec<P3> = (0..8)
            .map(|c| {
                [
                    f64::from(c & 1),
                    f64::from((c >> 1) & 1),
                    f64::from((c >> 2) & 1),
                ]
            })
            .collect();
        let h = Hull::new(&cube, 0.5).unwrap();
        assert_eq!(h.faces.len(), 6);
        assert_eq!(h.point([1.4, 0.5, 0.5], 1e-9), Verdict::Hit);
        assert_eq!(h.point([1.5, 0.5, 0.5], 1e-9), Verdict::Ambiguous);
        assert_eq!(h.point([1.6, 0.5, 0.5], 1e-9), Verdict::Clear);
        // The inflated cube is a box (faces pushed out), not a rounded one: its corner moves
        // diagonally.
        assert_eq!(h.point([1.45, 1.45, 1.45], 1e-9), Verdict::Hit);
    }

    #[test]
    fn degenerate_hulls_are_refused() {
        let flat = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [1., 1., 0.]];
        assert_eq!(Hull::new(&flat, 0.0).err(), Some(HullFault::Flat));
        assert_eq!(Hull::new(&flat[..3], 0.0).err(), Some(HullFault::TooFew));
        let dup = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 0.]];
        assert_eq!(Hull::new(&dup, 0.0).err(), Some(HullFault::Duplicate));
    }

    #[test]
    fn segment_clip_handles_touching_and_parallel_segments() {
        let cube: Vec<P3> = (0..8)
            .map(|c| {
                [
                    f64::from(c & 1),
                    f64::from((c >> 1) & 1),
                    f64::from((c >> 2) & 1),
                ]
            })
            .collect();
        let h = Hull::new(&cube, 0.0).unwrap();
        // Through the middle.
        assert_eq!(
            h.segment([-1., 0.5, 0.5], [2., 0.5, 0.5], 1e-9),
            Verdict::Hit
        );
        // Along a face: touching.
        assert_eq!(
            h.segment([1.0, -1., 0.5], [1.0, 2., 0.5], 1e-9),
            Verdict::Ambiguous
        );
        // Parallel, outside.
        assert_eq!(
            h.segment([1.1, -1., 0.5], [1.1, 2., 0.5], 1e-9),
            Verdict::Clear
        );
        // Stops short of the cube.
        assert_eq!(
            h.segment([-2., 0.5, 0.5], [-0.1, 0.5, 0.5], 1e-9),
            Verdict::Clear
        );
        // Diagonal past a corner, missing it.
        assert_eq!(
            h.segment([1.2, -0.5, 0.5], [2.0, 0.3, 0.5], 1e-9),
            Verdict::Clear
        );
        // Diagonal through the edge at (1, 0): touching only.
        assert_eq!(
            h.segment([0.5, -0.5, 0.5], [1.5, 0.5, 0.5], 1e-9),
            Verdict::Ambiguous
        );
        // Diagonal cutting the corner region, both ends outside.
        assert_eq!(
            h.segment([0.5, -0.4, 0.5], [1.5, 0.6, 0.5], 1e-9),
            Verdict::Hit
        );
    }

    #[test]
    fn start_goal_lattice_is_orthonormal_and_hits_both_ends() {
        let mut raw = paper_raw();
        raw.axis = Axis::StartGoal;
        let l = Lattice::new(&raw);
        for a in 0..3 {
            for b in 0..3 {
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((dot(l.axes[a], l.axes[b]) - want).abs() < 1e-12);
            }
        }
        assert!(dist(l.world(0, 0, 0), raw.start) < 1e-12);
        assert!(dist(l.world(l.last_plane, 0, 0), raw.goal) < 1e-9);
    }
}

/// Glue between the raw scenes above and the core's types (used by the test files only to
/// *call* the planner; nothing the checker decides goes through here).
pub mod bridge {
    use super::{Axis, P3, RawScene};
    use spacearm_core::grid::{Grid, GridError, Heuristic};
    use spacearm_core::path::GridPath;
    use spacearm_core::reference::SmallGrid;
    use spacearm_core::scene::{MainAxis, Scene, SceneError, SceneParams};

    /// The core's parameter struct for a raw scene.
    pub fn params(raw: &RawScene) -> SceneParams {
        SceneParams {
            main_axis: match raw.axis {
                Axis::X => MainAxis::X,
                Axis::StartGoal => MainAxis::StartGoal,
            },
            bounds_min: raw.min,
            bounds_max: raw.max,
            spacing: raw.spacing,
            window: raw.window,
            clearance: raw.clearance,
            start: raw.start,
            goal: raw.goal,
        }
    }

    /// `Scene::new_checked` on a raw scene.
    pub fn scene(raw: &RawScene) -> Result<Scene, SceneError> {
        Scene::new_checked(params(raw), &raw.obstacle_slices())
    }

    /// Why a raw scene could not be planned on.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum BuildError {
        /// The scene was refused.
        Scene(SceneError),
        /// The grid was refused.
        Grid(GridError),
    }

    /// A validated scene and its [`SmallGrid`] (ratio heuristic), on the heap.
    pub fn small_grid(raw: &RawScene) -> Result<(Scene, Box<SmallGrid>), BuildError> {
        let s = scene(raw).map_err(BuildError::Scene)?;
        let mut g = Box::new(SmallGrid::new());
        g.build(&s, Heuristic::Ratio).map_err(BuildError::Grid)?;
        Ok((s, g))
    }

    /// World points of a grid path, as plain triples.
    pub fn world_points<const P: usize, const L: usize, const W: usize, const M: usize>(
        grid: &Grid<P, L, W>,
        path: &GridPath<M>,
    ) -> Vec<P3> {
        path.points()
            .iter()
            .map(|&g| {
                let w = grid.world(g);
                [w.x, w.y, w.z]
            })
            .collect()
    }
}

/// Running colonies and collecting everything a test compares.
pub mod runs {
    use super::P3;
    use super::bridge::world_points;
    use spacearm_core::colony::{Colony, ColonyConfig, ColonyError, Kernel};
    use spacearm_core::reference::{
        SMALL_ANTS, SMALL_ITERATIONS, SMALL_MOVES, SMALL_POINTS, SmallGrid, SmallPath,
    };

    /// A colony on [`SmallGrid`] with kernel `K`.
    pub type SmallColonyOf<K> = Colony<K, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;

    /// Everything observable about one finished run.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Outcome {
        /// Offset index of every move.
        pub moves: Vec<u8>,
        /// Best exact length.
        pub length: f64,
        /// Iteration of the best.
        pub iteration: u32,
        /// Best length after every iteration.
        pub history: Vec<f64>,
        /// The best path's world points.
        pub points: Vec<P3>,
        /// The best path's length as a `GridPath` reports it.
        pub path_length: f64,
        /// SPEC §5 hash of the best path.
        pub hash: u64,
    }

    impl Outcome {
        /// The outcome with every float replaced by its bits, for bit-exact comparison.
        pub fn bits(&self) -> (Vec<u8>, u64, u32, Vec<u64>, u64) {
            (
                self.moves.clone(),
                self.length.to_bits(),
                self.iteration,
                self.history.iter().map(|h| h.to_bits()).collect(),
                self.hash,
            )
        }
    }

    /// Reads the outcome of a finished (or partly run) colony.
    pub fn outcome<K: Kernel>(c: &SmallColonyOf<K>, grid: &SmallGrid) -> Outcome {
        let best = c
            .best()
            .expect("a run of at least one iteration has a best path");
        let path: SmallPath = c
            .best_path(grid)
            .expect("the best path is a feasible grid path");
        Outcome {
            moves: best.moves.to_vec(),
            length: best.length,
            iteration: best.iteration,
            history: c.history().to_vec(),
            points: world_points(grid, &path),
            path_length: path.length(),
            hash: path.hash(grid),
        }
    }

    /// One complete run with `run`.
    pub fn run<K: Kernel>(
        grid: &SmallGrid,
        cfg: &ColonyConfig,
        seed: u64,
    ) -> Result<Outcome, ColonyError> {
        let mut c: Box<SmallColonyOf<K>> = Box::new(Colony::new());
        c.start(grid, cfg, seed)?;
        c.run(grid)?;
        Ok(outcome(&c, grid))
    }
}

//! The path checker: start, goal, one point per plane, window, bounds, clearance, length.

use crate::{Axis, Graph, Hull, HullFault, Lattice, P3, RawScene, Verdict, dist, norm, sub};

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

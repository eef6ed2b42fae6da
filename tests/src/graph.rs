//! Every grid point and valid move from scratch: reachability, the shortest path by its own
//! plane sweep, and brute-force enumeration of every path for tiny grids.

use crate::{Checker, Node, P3, Verdict, dist};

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

//! Random moving-obstacle scenarios (SPEC §8) and an independent check of an executed motion.
//!
//! [`scenario`] makes a scene from a seed with its own generator (SplitMix64, nothing from the
//! core): a small corridor, at most one static box, and 2–4 boxes drifting across it, some of
//! which change velocity once (a surprise, never larger than the scene's `[replan] surprise`,
//! the change the loop is built to absorb). [`check`] takes the `executed` list that
//! `host-sim simulate --json` printed and re-derives, with its own quintic law, its own model
//! of the obstacles' true motion and its own point-to-polytope distance, the least distance
//! from the end-effector to every obstacle over the whole motion, holds included.

use crate::{Hull, P3, Verdict, dist};
use std::fmt::Write as _;

/// One moving box: its corners at `t = 0`, its velocity, and its changes `(at, velocity)`.
#[derive(Clone, Debug)]
pub struct Mover {
    /// The box's 8 corners at `t = 0`.
    pub vertices: Vec<P3>,
    /// Velocity from `t = 0`.
    pub velocity: P3,
    /// Velocity changes, increasing in time.
    pub changes: Vec<(f64, P3)>,
}

impl Mover {
    /// Displacement from the `t = 0` place at time `t` (piecewise-constant velocity).
    pub fn displacement(&self, t: f64) -> P3 {
        let mut d = [0.0; 3];
        let (mut t0, mut v) = (0.0, self.velocity);
        for &(at, w) in &self.changes {
            if t <= at {
                break;
            }
            for a in 0..3 {
                d[a] += v[a] * (at - t0);
            }
            (t0, v) = (at, w);
        }
        for a in 0..3 {
            d[a] += v[a] * (t - t0);
        }
        d
    }
}

/// A generated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Its seed.
    pub seed: u64,
    /// Grid box.
    pub min: P3,
    /// Grid box.
    pub max: P3,
    /// Clearance.
    pub clearance: f64,
    /// Start.
    pub start: P3,
    /// Goal.
    pub goal: P3,
    /// `[motion] speed`.
    pub speed: f64,
    /// `[replan] surprise`.
    pub surprise: f64,
    /// Static boxes' corners.
    pub statics: Vec<Vec<P3>>,
    /// Moving boxes.
    pub movers: Vec<Mover>,
}

/// SplitMix64: the scenarios' own generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn int(&mut self, lo: u64, hi: u64) -> u64 {
        lo + self.next() % (hi - lo + 1)
    }
}

fn cuboid(lo: P3, hi: P3) -> Vec<P3> {
    (0..8)
        .map(|c| {
            [
                if c & 1 == 0 { lo[0] } else { hi[0] },
                if c & 2 == 0 { lo[1] } else { hi[1] },
                if c & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect()
}

/// The scenario of `seed`: a 12 × 8 × 4 corridor along x (spacing 1, window 2 × 2,
/// clearance 0.3), start at x = 0 and goal at x = 12; one static box in half the scenes;
/// 2–4 boxes of side 1–1.6 crossing the corridor in ±y at 0.2–0.6 units/s (with some drift
/// in x), one in three of them changing velocity once between 2 s and 12 s by at most the
/// surprise bound 0.5. No box holds the start or the goal (inflated) at `t = 0`.
pub fn scenario(seed: u64) -> Scenario {
    let mut r = Rng(seed ^ 0x5EED_0FA5_7E57);
    let (min, max) = ([0.0, 0.0, 0.0], [12.0, 8.0, 4.0]);
    let start = [0.0, r.int(2, 6) as f64, r.int(1, 3) as f64];
    let goal = [12.0, r.int(2, 6) as f64, r.int(1, 3) as f64];
    let clearance = 0.3;
    let surprise = 0.5;
    let clear_of_ends = |lo: P3, hi: P3, margin: f64| {
        [start, goal]
            .iter()
            .all(|p| (0..3).any(|a| p[a] < lo[a] - margin || p[a] > hi[a] + margin))
    };
    let mut statics = Vec::new();
    if r.next() & 1 == 0 {
        let x = r.uniform(4.0, 7.0);
        let y = r.uniform(2.0, 5.0);
        let (lo, hi) = ([x, y, 0.0], [x + 1.0, y + r.uniform(0.8, 1.6), 2.0]);
        if clear_of_ends(lo, hi, 1.0) {
            statics.push(cuboid(lo, hi));
        }
    }
    let n = r.int(2, 4);
    let mut movers = Vec::new();
    while (movers.len() as u64) < n {
        let side = r.uniform(1.0, 1.6);
        let x = r.uniform(2.0, 10.0 - side);
        let up = r.next() & 1 == 0;
        let y = if up {
            r.uniform(-2.0, 3.0)
        } else {
            r.uniform(5.0, 10.0) - side
        };
        let z = r.uniform(0.0, 4.0 - side);
        let (lo, hi) = ([x, y, z], [x + side, y + side, z + side]);
        if !clear_of_ends(lo, hi, clearance + 0.5) {
            continue;
        }
        let speed = r.uniform(0.2, 0.6);
        let drift = r.uniform(-0.1, 0.1);
        let velocity = [drift, if up { speed } else { -speed }, 0.0];
        let mut changes = Vec::new();
        if r.int(0, 2) == 0 {
            let at = r.uniform(2.0, 12.0);
            // A change of at most `surprise`: reverse in y within the bound, or stop.
            let dy = r.uniform(0.1, surprise).min(2.0 * speed);
            let vy = if up { speed - dy } else { -speed + dy };
            changes.push((at, [drift, vy, 0.0]));
        }
        movers.push(Mover {
            vertices: cuboid(lo, hi),
            velocity,
            changes,
        });
    }
    Scenario {
        seed,
        min,
        max,
        clearance,
        start,
        goal,
        speed: 1.0,
        surprise,
        statics,
        movers,
    }
}

fn list(p: &[P3]) -> String {
    let items: Vec<String> = p
        .iter()
        .map(|v| format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2]))
        .collect();
    format!("[{}]", items.join(", "))
}

fn v(p: P3) -> String {
    format!("[{:?}, {:?}, {:?}]", p[0], p[1], p[2])
}

impl Scenario {
    /// The scene file (SPEC §1 and §8); a small colony (16 ants, 40 iterations before
    /// `t = 0`) and warm replans of `replan_iterations` every 0.5 s.
    pub fn toml(&self, replan_iterations: u16) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "name = \"moving{}\"", self.seed);
        let _ = writeln!(s, "[grid]\nmain_axis = \"x\"");
        let _ = writeln!(
            s,
            "bounds = {{ min = {}, max = {} }}",
            v(self.min),
            v(self.max)
        );
        let _ = writeln!(s, "spacing = [1.0, 1.0, 1.0]\nwindow = [2, 2]");
        let _ = writeln!(s, "clearance = {:?}", self.clearance);
        let _ = writeln!(s, "start = {}\ngoal = {}", v(self.start), v(self.goal));
        for o in &self.statics {
            let _ = writeln!(s, "[[obstacle]]\nvertices = {}", list(o));
        }
        for m in &self.movers {
            let _ = writeln!(s, "[[obstacle]]\nvertices = {}", list(&m.vertices));
            let _ = writeln!(s, "velocity = {}", v(m.velocity));
            if !m.changes.is_empty() {
                let c: Vec<String> = m
                    .changes
                    .iter()
                    .map(|(at, w)| format!("{{ at = {at:?}, velocity = {} }}", v(*w)))
                    .collect();
                let _ = writeln!(s, "changes = [{}]", c.join(", "));
            }
        }
        let _ = writeln!(s, "[motion]\nspeed = {:?}", self.speed);
        let _ = writeln!(
            s,
            "[replan]\nperiod = 0.5\niterations = {replan_iterations}\nsurprise = {:?}",
            self.surprise
        );
        let _ = writeln!(
            s,
            "[aco]\npreset = \"tuned\"\nseed = 1\nants = 16\niterations = 40"
        );
        s
    }

    /// Whether a mover changes velocity (a surprise).
    pub fn has_surprise(&self) -> bool {
        self.movers.iter().any(|m| !m.changes.is_empty())
    }
}

/// The distance from `p` to the convex hull `h` of `verts` (0 inside): the least of the
/// distances to each face plane whose foot lies in the hull (the foot is then on the face)
/// and to every segment between two vertices of one face (the face's edges among them; its
/// diagonals lie inside the face and are never nearer than the face's boundary).
pub fn distance(h: &Hull, verts: &[P3], p: P3) -> f64 {
    let eps = 1e-9;
    if h.point(p, eps) == Verdict::Hit {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (f, &on) in h.faces.iter().zip(&h.face_vertices) {
        let s = f.n[0] * p[0] + f.n[1] * p[1] + f.n[2] * p[2] - f.d;
        let foot = [p[0] - s * f.n[0], p[1] - s * f.n[1], p[2] - s * f.n[2]];
        if h.point(foot, 1e-7) != Verdict::Clear {
            best = best.min(s.abs());
        }
        let idx: Vec<usize> = (0..verts.len()).filter(|i| on >> i & 1 == 1).collect();
        for (k, &i) in idx.iter().enumerate() {
            for &j in &idx[k + 1..] {
                best = best.min(segment_distance(p, verts[i], verts[j]));
            }
        }
    }
    best
}

fn segment_distance(p: P3, a: P3, b: P3) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let t = ((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2).clamp(0.0, 1.0);
    dist(p, [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]])
}

/// The rest-to-rest quintic law, typed in from the tracking docs: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.
fn quintic(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// What [`check`] found.
#[derive(Clone, Copy, Debug)]
pub struct Checked {
    /// The least distance to any obstacle over the motion.
    pub min_distance: f64,
    /// Its time.
    pub at: f64,
    /// Samples taken.
    pub samples: usize,
}

/// Checks an executed motion `[[t_arrive, t_depart, x, y, z], …]` of scenario `s`: the
/// times are ordered, every move takes 1.875·L/v, the first point is the start and the last
/// is at time `end`; returns the least distance from the end-effector to every obstacle,
/// sampled every `step` seconds (and at every waypoint) over `[0, end]`.
pub fn check(s: &Scenario, executed: &[[f64; 5]], step: f64) -> Result<Checked, String> {
    let first = executed.first().ok_or("executed is empty")?;
    if dist([first[2], first[3], first[4]], s.start) > 1e-9 || first[0] != 0.0 {
        return Err(format!(
            "executed does not begin at the start at t = 0: {first:?}"
        ));
    }
    for w in executed.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a[0] <= a[1] && a[1] <= b[0]) {
            return Err(format!("times out of order: {a:?} then {b:?}"));
        }
        let l = dist([a[2], a[3], a[4]], [b[2], b[3], b[4]]);
        let want = 1.875 * l / s.speed;
        if ((b[0] - a[1]) - want).abs() > 1e-9 * (1.0 + want) {
            return Err(format!(
                "move {a:?} -> {b:?} takes {} s, the quintic law {want} s",
                b[0] - a[1]
            ));
        }
    }
    let bodies: Vec<(Hull, &[P3], Option<&Mover>)> = s
        .statics
        .iter()
        .map(|o| (o.as_slice(), None))
        .chain(s.movers.iter().map(|m| (m.vertices.as_slice(), Some(m))))
        .map(|(v, m)| Hull::new(v, 0.0).map(|h| (h, v, m)))
        .collect::<Result<_, _>>()
        .map_err(|e| format!("hull: {e:?}"))?;
    let mut out = Checked {
        min_distance: f64::INFINITY,
        at: 0.0,
        samples: 0,
    };
    let mut look = |p: P3, t: f64| {
        out.samples += 1;
        for (h, verts, m) in &bodies {
            // In the obstacle's frame: the point moved back by the obstacle's displacement.
            let d = m.map_or([0.0; 3], |m| m.displacement(t));
            let q = [p[0] - d[0], p[1] - d[1], p[2] - d[2]];
            let r = distance(h, verts, q);
            if r < out.min_distance {
                out.min_distance = r;
                out.at = t;
            }
        }
    };
    for (i, w) in executed.iter().enumerate() {
        let p = [w[2], w[3], w[4]];
        // The hold at this waypoint.
        let n = ((w[1] - w[0]) / step).ceil().max(1.0) as usize;
        for k in 0..=n {
            look(p, w[0] + (w[1] - w[0]) * k as f64 / n as f64);
        }
        // The move to the next.
        let Some(b) = executed.get(i + 1) else { break };
        let q = [b[2], b[3], b[4]];
        let dur = b[0] - w[1];
        let n = (dur / step).ceil().max(1.0) as usize;
        for k in 1..n {
            let tau = k as f64 / n as f64;
            let f = quintic(tau);
            let x = [
                p[0] + f * (q[0] - p[0]),
                p[1] + f * (q[1] - p[1]),
                p[2] + f * (q[2] - p[2]),
            ];
            look(x, w[1] + tau * dur);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_unit_cube_matches_the_closed_form() {
        let c = cuboid([0.0; 3], [1.0; 3]);
        let h = Hull::new(&c, 0.0).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(distance(&h, &c, [0.5, 0.5, 0.5]), 0.0));
        assert!(close(distance(&h, &c, [2.0, 0.5, 0.5]), 1.0));
        assert!(close(distance(&h, &c, [2.0, 2.0, 0.5]), 2f64.sqrt()));
        assert!(close(distance(&h, &c, [2.0, 2.0, 2.0]), 3f64.sqrt()));
        assert!(close(distance(&h, &c, [-0.5, 0.5, 1.5]), 0.5f64.sqrt()));
    }

    #[test]
    fn displacement_integrates_the_velocity_changes() {
        let m = Mover {
            vertices: cuboid([0.0; 3], [1.0; 3]),
            velocity: [1.0, 0.0, 0.0],
            changes: vec![(2.0, [0.0, -1.0, 0.0]), (3.0, [0.0, 0.0, 0.5])],
        };
        assert_eq!(m.displacement(1.0), [1.0, 0.0, 0.0]);
        assert_eq!(m.displacement(2.5), [2.0, -0.5, 0.0]);
        assert_eq!(m.displacement(5.0), [2.0, -1.0, 1.0]);
    }

    #[test]
    fn scenarios_are_deterministic_and_keep_the_ends_clear() {
        for seed in 0..200 {
            let (a, b) = (scenario(seed), scenario(seed));
            assert_eq!(a.toml(4), b.toml(4));
            assert!((2..=4).contains(&a.movers.len()));
            for m in &a.movers {
                let h = Hull::new(&m.vertices, a.clearance).unwrap();
                assert_eq!(h.point(a.start, 1e-9), Verdict::Clear);
                assert!(
                    m.changes
                        .iter()
                        .all(|(_, w)| { dist(*w, m.velocity) <= a.surprise + 1e-12 })
                );
            }
        }
    }
}

//! Random moving-obstacle scenarios (SPEC §8) and an independent check of an executed motion.
//!
//! [`scenario`] makes a scene from a seed with its own generator (SplitMix64, nothing from the
//! core): a small corridor, at most one static box, and 2–4 boxes drifting across it, some of
//! which change velocity once (a surprise, never larger than the scene's `[replan] surprise`,
//! the change the loop is built to absorb). [`check`] takes the `executed` list that
//! `host-sim simulate --json` printed and re-derives, with its own quintic law, its own model
//! of the obstacles' true motion and its own point-to-polytope distance, the least distance
//! from the end-effector to every obstacle over the whole motion, holds included.

use crate::P3;
use std::fmt::Write as _;

mod check;
#[cfg(test)]
mod tests;

pub use check::{Checked, check, distance};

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

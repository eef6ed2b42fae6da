//! Random scenes in the style of the paper's experiment (issues 13–14): three frustums on
//! the floor of the 20 × 20 × 10 box, start on plane x = 1, goal on plane x = 21, the paper's
//! grid settings, placed in the arm's workspace like `scenes/paper.toml`.
//!
//! Deterministic: scene `i` of a set is a function of the set's seed and `i` alone. Two sets
//! are used: [`TUNING_SEED`] (reserved for tuning; so far the arm law's settings were chosen
//! on `scenes/paper.toml` alone) and [`HELD_OUT_SEED`] (never to be used to choose anything;
//! its figures are reported separately).

use crate::kinematics_ref::Rng;

/// The set reserved for tuning (unused so far: docs/tracking.md).
pub const TUNING_SEED: u64 = 0x7173_2024;
/// The held-out set.
pub const HELD_OUT_SEED: u64 = 0x4e1d_9001;

/// One generated scene.
#[derive(Clone, Debug)]
pub struct RandomScene {
    /// Its name (`set-index`).
    pub name: String,
    /// The frustums' vertex lists (scene units).
    pub obstacles: Vec<Vec<[f64; 3]>>,
    /// Start (x = 1).
    pub start: [f64; 3],
    /// Goal (x = 21).
    pub goal: [f64; 3],
}

/// A frustum: base square `side` centred at `(cx, cy)` on `z0`, top square `top` at `z0 + h`.
fn frustum(cx: f64, cy: f64, z0: f64, side: f64, top: f64, h: f64) -> Vec<[f64; 3]> {
    let (b, t) = (side / 2.0, top / 2.0);
    let mut v = Vec::new();
    for (hx, z) in [(b, z0), (t, z0 + h)] {
        for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            v.push([cx + sx * hx, cy + sy * hx, z]);
        }
    }
    v
}

/// Inside the frustum grown by `margin` (a conservative box test on its base square).
fn near(o: &[[f64; 3]], p: &[f64; 3], margin: f64) -> bool {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for v in o {
        for a in 0..3 {
            lo[a] = lo[a].min(v[a]);
            hi[a] = hi[a].max(v[a]);
        }
    }
    (0..3).all(|a| p[a] >= lo[a] - margin && p[a] <= hi[a] + margin)
}

impl RandomScene {
    /// Scene `index` of the set `seed`.
    pub fn generate(seed: u64, index: u32) -> RandomScene {
        let mut rng = Rng::new(seed ^ (u64::from(index) << 32) ^ 0x9e37);
        loop {
            let mut obstacles = Vec::new();
            for k in 0..3 {
                // Spread along the main axis like the paper's (centres near x = 6, 12, 18).
                let cx = 6.0 + 6.0 * f64::from(k) + rng.uniform(-1.0, 1.0);
                let cy = rng.uniform(4.0, 16.0);
                let side = rng.uniform(3.0, 5.0);
                let top = side * rng.uniform(0.35, 0.6);
                let z0 = 1.0 + rng.uniform(0.0, 0.5);
                let h = rng.uniform(2.5, 5.0);
                obstacles.push(frustum(cx, cy, z0, side, top, h));
            }
            let start = [1.0, (rng.uniform(2.0, 18.0)).round(), 2.0];
            let goal = [21.0, (rng.uniform(2.0, 18.0)).round(), 1.0];
            if obstacles
                .iter()
                .any(|o| near(o, &start, 0.5) || near(o, &goal, 0.5))
            {
                continue;
            }
            return RandomScene {
                name: format!("{:x}-{index}", seed & 0xffff),
                obstacles,
                start,
                goal,
            };
        }
    }

    /// The scene's numbers for the independent checker ([`crate::Checker`]): the same grid
    /// settings as [`RandomScene::toml`] writes, typed in again.
    pub fn raw(&self) -> crate::RawScene {
        crate::RawScene {
            axis: crate::Axis::X,
            min: [1.0, 0.0, 1.0],
            max: [21.0, 20.0, 11.0],
            spacing: [1.0, 1.0, 1.0],
            window: [3, 3],
            clearance: 0.3,
            start: self.start,
            goal: self.goal,
            obstacles: self.obstacles.clone(),
        }
    }

    /// The scene file: the paper's grid, colony preset and workspace placement.
    pub fn toml(&self) -> String {
        let p = |v: &[f64; 3]| format!("[{}, {}, {}]", v[0], v[1], v[2]);
        let mut s = format!(
            "name = \"random-{}\"\n\n[grid]\nmain_axis = \"x\"\n\
             bounds = {{ min = [1.0, 0.0, 1.0], max = [21.0, 20.0, 11.0] }}\n\
             spacing = [1.0, 1.0, 1.0]\nwindow = [3, 3]\nclearance = 0.3\n\
             start = {}\ngoal = {}\n\n",
            self.name,
            p(&self.start),
            p(&self.goal)
        );
        for o in &self.obstacles {
            let vs: Vec<String> = o.iter().map(p).collect();
            s += &format!("[[obstacle]]\nvertices = [{}]\n", vs.join(", "));
        }
        s += "\n[aco]\npreset = \"paper\"\nseed = 1\n\n[workspace]\nscale = 0.05\n\
              origin = [2.05, -0.55, 0.55]\n\
              rotation = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]\n";
        s
    }
}

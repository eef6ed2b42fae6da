//! Random scenes with fixed seeds (issue 19): the tuning set and the held-out set that the
//! colony defaults and the smoother are settled and judged on, instead of the paper scene.
//!
//! Two families, both as [`RawScene`]s (SPEC §1 numbers) and as scene TOML ([`to_toml`]):
//!
//! - [`Family::Field`]: frustum fields in the paper's style. The paper scene's box, spacing,
//!   window and clearance (`[1,0,1]`–`[21,20,11]`, 1, `[3, 3]`, 0.3), 3–6 eight-vertex
//!   frustums on the floor (base z 1, 1.25 or 1.5 as in `scenes/paper.toml`; square base of
//!   side 3–5 at integer x, y; top inset by 1 on every side; height 2.5–5), start on plane
//!   x = 1 and goal on x = 21 at grid points low over the floor.
//! - [`Family::Clutter`]: 10–16 obstacles in a longer box (25–37 planes): floor frustums
//!   (base side 2–4, not always square, top inset 0.5–1, height 2–7) and 2–5 floating boxes
//!   turned about all three axes (edges 1.5–4, yaw any, roll and pitch up to 30°).
//!
//! Every scene is accepted only when the core validates it, the straight line S→G is blocked
//! (else every planner returns the same line) and the goal is reachable on its grid; a
//! refused draw is redrawn from the next attempt's seed, so a scene is a pure function of
//! (family, seed). The sets are [`TUNING`] and [`HELD_OUT`]: different seeds; the held-out
//! scenes are for judging only ([`FIRST_HELD_OUT`] is a retired judge).

use crate::RawScene;
use crate::bridge;
use crate::fuzz::Rng;
use crate::{Axis, P3};
use spacearm_core::geometry::vec3;
use spacearm_core::grid::Heuristic;
use spacearm_core::reference::HostGrid;
use std::fmt::Write as _;

/// A family of random scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Family {
    /// Frustum fields in the paper's style.
    Field,
    /// Cluttered scenes: floor frustums and floating turned boxes.
    Clutter,
}

impl Family {
    /// Both families.
    pub const ALL: [Family; 2] = [Family::Field, Family::Clutter];

    /// The name used in scene names and file names.
    pub fn name(self) -> &'static str {
        match self {
            Family::Field => "field",
            Family::Clutter => "clutter",
        }
    }

    /// The family named `name`.
    pub fn parse(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Seeds of the tuning set, per family: defaults are settled on these.
pub const TUNING: std::ops::RangeInclusive<u64> = 1..=48;
/// Seeds of the held-out set, per family: never tuned on, only judged.
pub const HELD_OUT: std::ops::RangeInclusive<u64> = 2001..=2010;
/// The first held-out set: looked at once while the mechanisms were being chosen (its
/// field-1008 showed a failure the then 16-seed tuning set lacked), so it was retired as a
/// judge and [`TUNING`] grew. Kept so that its figures can be reproduced.
pub const FIRST_HELD_OUT: std::ops::RangeInclusive<u64> = 1001..=1010;

/// Attempts before a seed gives up (never reached by the committed sets).
const ATTEMPTS: u64 = 1000;

/// One generated scene.
#[derive(Clone, Debug)]
pub struct Generated {
    /// `<family>-<seed>`, e.g. `field-1001`.
    pub name: String,
    /// Which family.
    pub family: Family,
    /// Its seed.
    pub seed: u64,
    /// The scene's numbers.
    pub raw: RawScene,
}

/// The scene of `family` and `seed`, or `None` if no attempt gave a valid scene.
pub fn generate(family: Family, seed: u64) -> Option<Generated> {
    (0..ATTEMPTS).find_map(|attempt| {
        // One stream per (family, seed, attempt); the constants only separate them.
        let salt = match family {
            Family::Field => 0x6669_656c_6400_0000,
            Family::Clutter => 0x636c_7574_0000_0000,
        };
        let mut rng = Rng::new(salt ^ seed.wrapping_mul(0x9E37_79B9) ^ (attempt << 40));
        let raw = match family {
            Family::Field => field(&mut rng),
            Family::Clutter => clutter(&mut rng),
        };
        acceptable(&raw).then(|| Generated {
            name: format!("{}-{seed}", family.name()),
            family,
            seed,
            raw,
        })
    })
}

/// The scenes of both families for `seeds`, field first, in seed order (generated in
/// parallel; each scene depends on its own family and seed only).
pub fn set(seeds: std::ops::RangeInclusive<u64>) -> Vec<Generated> {
    use rayon::prelude::*;
    let jobs: Vec<(Family, u64)> = Family::ALL
        .into_iter()
        .flat_map(|f| seeds.clone().map(move |s| (f, s)))
        .collect();
    let found = crate::on_big_stacks(|| {
        jobs.par_iter()
            .map(|&(f, s)| generate(f, s))
            .collect::<Vec<_>>()
    });
    // A pool that cannot start yields no scenes, which every caller sees as an incomplete set.
    found.unwrap_or_default().into_iter().flatten().collect()
}

/// Valid for the core, straight line blocked, goal reachable.
fn acceptable(raw: &RawScene) -> bool {
    let Ok(scene) = bridge::scene(raw) else {
        return false;
    };
    if scene.segment_is_clear(&vec3(raw.start), &vec3(raw.goal)) {
        return false;
    }
    let mut grid = Box::new(HostGrid::new());
    grid.build(&scene, Heuristic::Ratio)
        .is_ok_and(|s| s.reachable)
}

/// A grid point's coordinate: `lo + k` for `k` in `0..=n`.
fn grid_coord(rng: &mut Rng, lo: f64, n: usize) -> f64 {
    lo + rng.below(n + 1) as f64
}

/// A frustum on the floor: base rectangle `[x, x+bx] × [y, y+by]` at height `z0`, top
/// rectangle inset by `inset`, top at `z0 + h`.
fn frustum(x: f64, y: f64, bx: f64, by: f64, inset: f64, z0: f64, h: f64) -> Vec<P3> {
    let mut v = Vec::with_capacity(8);
    for (xs, ys) in [(0., 0.), (0., 1.), (1., 0.), (1., 1.)] {
        v.push([x + xs * bx, y + ys * by, z0]);
    }
    for (xs, ys) in [(0., 0.), (1., 0.), (0., 1.), (1., 1.)] {
        v.push([
            x + inset + xs * (bx - 2.0 * inset),
            y + inset + ys * (by - 2.0 * inset),
            z0 + h,
        ]);
    }
    v
}

/// A box of edges `e` centred at `c`, turned by yaw `rz`, then pitch `ry`, then roll `rx`.
fn turned_box(c: P3, e: P3, rx: f64, ry: f64, rz: f64) -> Vec<P3> {
    let (sx, cx) = rx.sin_cos();
    let (sy, cy) = ry.sin_cos();
    let (sz, cz) = rz.sin_cos();
    // R = Rz · Ry · Rx, rows.
    let r = [
        [cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
        [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
        [-sy, cy * sx, cy * cx],
    ];
    (0..8)
        .map(|k| {
            let l = [
                e[0] * (f64::from(k & 1) - 0.5),
                e[1] * (f64::from((k >> 1) & 1) - 0.5),
                e[2] * (f64::from((k >> 2) & 1) - 0.5),
            ];
            let mut p = c;
            for (i, row) in r.iter().enumerate() {
                p[i] += row[0] * l[0] + row[1] * l[1] + row[2] * l[2];
            }
            p
        })
        .collect()
}

/// Whether two base rectangles `(x, y, bx, by)` keep at least `gap` between them.
fn apart(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64), gap: f64) -> bool {
    a.0 + a.2 + gap <= b.0
        || b.0 + b.2 + gap <= a.0
        || a.1 + a.3 + gap <= b.1
        || b.1 + b.3 + gap <= a.1
}

/// Places up to `n` floor footprints of the sizes `size` draws, at least `gap` apart, within
/// x in `[x_lo, x_hi]` and y in `[y_lo, y_hi]` (integer corners). Bounded tries.
fn footprints(
    rng: &mut Rng,
    n: usize,
    (x_lo, x_hi, y_lo, y_hi): (f64, f64, f64, f64),
    gap: f64,
    mut size: impl FnMut(&mut Rng) -> (f64, f64),
) -> Vec<(f64, f64, f64, f64)> {
    let mut placed: Vec<(f64, f64, f64, f64)> = Vec::new();
    for _ in 0..n * 40 {
        if placed.len() == n {
            break;
        }
        let (bx, by) = size(rng);
        let xs = (x_hi - bx - x_lo).floor().max(0.0) as usize;
        let ys = (y_hi - by - y_lo).floor().max(0.0) as usize;
        let f = (grid_coord(rng, x_lo, xs), grid_coord(rng, y_lo, ys), bx, by);
        if placed.iter().all(|p| apart(*p, f, gap)) {
            placed.push(f);
        }
    }
    placed
}

/// A frustum field in the paper's style.
fn field(rng: &mut Rng) -> RawScene {
    let n = 4 + rng.below(5);
    let prints = footprints(rng, n, (3.0, 20.0, 1.0, 19.0), 1.0, |r| {
        let b = 3.0 + r.below(3) as f64;
        (b, b)
    });
    let obstacles = prints
        .iter()
        .map(|&(x, y, bx, by)| {
            let z0 = *rng.pick(&[1.0, 1.25, 1.5]);
            let h = rng.range(3.0, 6.0);
            frustum(x, y, bx, by, 1.0, z0, h)
        })
        .collect();
    RawScene {
        axis: Axis::X,
        min: [1.0, 0.0, 1.0],
        max: [21.0, 20.0, 11.0],
        spacing: [1.0; 3],
        window: [3, 3],
        clearance: 0.3,
        start: [1.0, grid_coord(rng, 1.0, 18), grid_coord(rng, 1.0, 3)],
        goal: [21.0, grid_coord(rng, 1.0, 18), grid_coord(rng, 1.0, 3)],
        obstacles,
    }
}

/// A cluttered scene: floor frustums and floating turned boxes.
fn clutter(rng: &mut Rng) -> RawScene {
    let len = 24.0 + rng.below(13) as f64;
    let total = 10 + rng.below(7);
    let boxes = 2 + rng.below(4);
    let prints = footprints(rng, total - boxes, (2.0, len - 2.0, 0.5, 19.5), 0.5, |r| {
        (2.0 + r.below(3) as f64, 2.0 + r.below(3) as f64)
    });
    let mut obstacles: Vec<Vec<P3>> = prints
        .iter()
        .map(|&(x, y, bx, by)| {
            let inset = rng.range(0.5, 1.0).min(bx.min(by) * 0.4);
            frustum(x, y, bx, by, inset, 1.0, rng.range(2.0, 7.0))
        })
        .collect();
    let tilt = 30f64.to_radians();
    for _ in 0..boxes {
        let c = [
            rng.range(4.0, len - 4.0),
            rng.range(3.0, 17.0),
            rng.range(4.0, 8.5),
        ];
        let e = [
            rng.range(1.5, 4.0),
            rng.range(1.5, 4.0),
            rng.range(1.5, 4.0),
        ];
        let yaw = rng.range(0.0, std::f64::consts::PI);
        obstacles.push(turned_box(
            c,
            e,
            rng.range(-tilt, tilt),
            rng.range(-tilt, tilt),
            yaw,
        ));
    }
    RawScene {
        axis: Axis::X,
        min: [0.0, 0.0, 1.0],
        max: [len, 20.0, 11.0],
        spacing: [1.0; 3],
        window: [3, 3],
        clearance: 0.3,
        start: [0.0, grid_coord(rng, 1.0, 18), grid_coord(rng, 1.0, 4)],
        goal: [len, grid_coord(rng, 1.0, 18), grid_coord(rng, 1.0, 4)],
        obstacles,
    }
}

/// The scene as a SPEC §1 TOML file (numbers in Rust's shortest round-trip form, so the file
/// reads back to the same bits). Without an `[aco]` table: the file takes the default preset.
pub fn to_toml(g: &Generated) -> String {
    let r = &g.raw;
    let v = |p: &P3| format!("[{:?}, {:?}, {:?}]", p[0], p[1], p[2]);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# Generated by `cargo run -p spacearm-tests --bin scenes` (family {}, seed {}).",
        g.family.name(),
        g.seed
    );
    let _ = writeln!(t, "name = \"{}\"\n\n[grid]", g.name);
    let axis = match r.axis {
        Axis::X => "x",
        Axis::StartGoal => "start-goal",
    };
    let _ = writeln!(t, "main_axis = \"{axis}\"");
    let _ = writeln!(t, "bounds = {{ min = {}, max = {} }}", v(&r.min), v(&r.max));
    let _ = writeln!(t, "spacing = {}", v(&r.spacing));
    let _ = writeln!(t, "window = [{}, {}]", r.window[0], r.window[1]);
    let _ = writeln!(t, "clearance = {:?}", r.clearance);
    let _ = writeln!(t, "start = {}", v(&r.start));
    let _ = writeln!(t, "goal = {}", v(&r.goal));
    for o in &r.obstacles {
        let verts: Vec<String> = o.iter().map(v).collect();
        let _ = writeln!(t, "\n[[obstacle]]\nvertices = [{}]", verts.join(", "));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generation_is_a_function_of_family_and_seed() {
        for f in Family::ALL {
            let a = generate(f, 3).unwrap();
            let b = generate(f, 3).unwrap();
            assert_eq!(a.raw, b.raw);
            assert_ne!(a.raw, generate(f, 4).unwrap().raw);
        }
    }

    #[test]
    fn turned_box_keeps_its_edges() {
        let b = turned_box([0.0; 3], [1.0, 2.0, 3.0], 0.3, -0.2, 1.1);
        assert!((crate::dist(b[0], b[1]) - 1.0).abs() < 1e-12);
        assert!((crate::dist(b[0], b[2]) - 2.0).abs() < 1e-12);
        assert!((crate::dist(b[0], b[4]) - 3.0).abs() < 1e-12);
    }
}

//! The cases: scene parameters and obstacle vertex lists, mostly near a valid scene, with
//! nasty values mixed in.

use super::*;

#[derive(Clone, Debug)]
pub(crate) struct Case {
    pub(crate) params: SceneParams,
    pub(crate) obstacles: Vec<Vec<P3>>,
    pub(crate) heuristic: Heuristic,
}

fn nasty(rng: &mut Rng, x: &mut f64) {
    *x = if rng.one_in(2) {
        *rng.pick(&NASTY_F64)
    } else {
        -*rng.pick(&NASTY_F64)
    };
}

/// A box obstacle, sometimes degenerate.
fn obstacle(rng: &mut Rng, lo: P3, hi: P3) -> Vec<P3> {
    let c: P3 = std::array::from_fn(|a| rng.range(lo[a], hi[a]));
    let h: P3 = std::array::from_fn(|_| rng.range(0.1, 3.0));
    let mut v: Vec<P3> = (0..8)
        .map(|m| {
            std::array::from_fn(|a| {
                if m >> a & 1 == 1 {
                    c[a] + h[a]
                } else {
                    c[a] - h[a]
                }
            })
        })
        .collect();
    match rng.below(28) {
        0 => v.truncate(rng.below(5)),               // too few vertices
        1 => v.iter_mut().for_each(|p| p[2] = c[2]), // flat
        2 => {
            let p = v[0];
            v.iter_mut().for_each(|q| *q = p); // all duplicates
        }
        3 => {
            let p = v[rng.below(8)];
            v.push(p); // one duplicate
        }
        4 => {
            let (i, a) = (rng.below(8), rng.below(3));
            nasty(rng, &mut v[i][a]);
        }
        5 => {
            // 17 vertices: over the hull's capacity.
            while v.len() < 17 {
                let p = std::array::from_fn(|a| rng.range(c[a] - h[a], c[a] + h[a]));
                v.push(p);
            }
        }
        6 => {
            // Random points (often a fine hull, sometimes nearly flat).
            let n = 4 + rng.below(8);
            v = (0..n)
                .map(|_| std::array::from_fn(|a| rng.range(c[a] - h[a], c[a] + h[a])))
                .collect();
        }
        _ => {}
    }
    v
}

pub(crate) fn generate(rng: &mut Rng) -> Case {
    let main_axis = if rng.one_in(3) {
        MainAxis::StartGoal
    } else {
        MainAxis::X
    };
    let h: P3 = std::array::from_fn(|_| *rng.pick(&[0.5, 1.0, 1.0, 2.0, 0.25]));
    let n: [u32; 3] = std::array::from_fn(|_| 2 + rng.below(14) as u32);
    let lo: P3 = std::array::from_fn(|_| rng.below(7) as f64 - 3.0);
    let hi: P3 = std::array::from_fn(|a| lo[a] + f64::from(n[a] - 1) * h[a]);
    let on = |rng: &mut Rng, plane: f64| -> P3 {
        [
            plane,
            lo[1] + rng.below(n[1] as usize) as f64 * h[1],
            lo[2] + rng.below(n[2] as usize) as f64 * h[2],
        ]
    };
    let start = on(rng, lo[0]);
    let goal = on(rng, hi[0]);
    let mut p = SceneParams {
        main_axis,
        bounds_min: lo,
        bounds_max: hi,
        spacing: h,
        window: [1 + rng.below(3) as u16, 1 + rng.below(3) as u16],
        clearance: *rng.pick(&[0.0, 0.0, 0.1, 0.3, 0.5]),
        start,
        goal,
    };
    let mut obstacles: Vec<Vec<P3>> = (0..rng.below(5)).map(|_| obstacle(rng, lo, hi)).collect();
    // Structured breakage.
    match rng.below(16) {
        0 => std::mem::swap(&mut p.bounds_min, &mut p.bounds_max), // inverted
        1 => p.bounds_max[rng.below(3)] = p.bounds_min[0],
        2 => {
            let v = *rng.pick(&[0.0, -1.0, 1e-300, 5e-324, 1e300, 1e-4, 1e-6, 1e-7, 3e-9]);
            if rng.one_in(2) {
                p.spacing = [v; 3];
            } else {
                p.spacing[rng.below(3)] = v;
            }
        }
        3 => p.window = [rng.below(8) as u16, rng.below(8) as u16],
        4 => p.window = [u16::MAX, rng.below(3) as u16],
        5 => p.goal = p.start,
        6 => p.clearance = -rng.range(0.0, 1.0),
        7 => {
            // Start on an obstacle face: a box whose x-min face holds the start.
            let s = p.start;
            let d = rng.range(0.2, 2.0);
            obstacles.push(
                (0..8)
                    .map(|m| {
                        [
                            s[0] + if m & 1 == 1 { d } else { 0.0 },
                            s[1] + if m & 2 == 2 { d } else { -d },
                            s[2] + if m & 4 == 4 { d } else { -d },
                        ]
                    })
                    .collect(),
            );
        }
        8 => {
            // Goal on a vertex of an obstacle.
            let g = p.goal;
            obstacles.push(vec![
                g,
                [g[0] - 1.0, g[1], g[2]],
                [g[0], g[1] + 1.0, g[2]],
                [g[0], g[1], g[2] + 1.0],
            ]);
        }
        9 => {
            for _ in 0..17 {
                obstacles.push(obstacle(rng, lo, hi));
            }
        }
        10 => p.start[rng.below(3)] += rng.range(-0.5, 0.5),
        11 => {
            p.bounds_min = [-1e6; 3];
            p.bounds_max = [1e6; 3];
        }
        _ => {}
    }
    // Sprinkle nasty numbers.
    if rng.one_in(4) {
        for _ in 0..1 + rng.below(3) {
            let a = rng.below(3);
            match rng.below(6) {
                0 => nasty(rng, &mut p.bounds_min[a]),
                1 => nasty(rng, &mut p.bounds_max[a]),
                2 => nasty(rng, &mut p.spacing[a]),
                3 => nasty(rng, &mut p.clearance),
                4 => nasty(rng, &mut p.start[a]),
                _ => nasty(rng, &mut p.goal[a]),
            }
        }
    }
    let heuristic = *rng.pick(&[Heuristic::Ratio, Heuristic::Product, Heuristic::Detour]);
    Case {
        params: p,
        obstacles,
        heuristic,
    }
}

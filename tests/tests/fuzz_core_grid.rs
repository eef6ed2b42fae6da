//! Fuzzing the core's scene validation and grid build on arbitrary numbers (issue 7).
//!
//! Every case builds `SceneParams` and obstacle vertex lists, mostly near a valid scene so
//! that many cases get past validation, with any number replaced now and then by a nasty
//! value (NaN, ±inf, huge, tiny, subnormal, ±0), bounds inverted, vertices duplicated or
//! made coplanar, the start put on an obstacle face, spacings zero or huge. Then:
//!
//! - `Scene::new_checked` returns `Ok` or a typed `SceneError`, never panics;
//! - an `Ok` scene's `SmallGrid` build returns `Ok` or a typed `GridError`;
//! - an `Ok` grid satisfies its invariants: point counts, start and goal indices, every
//!   mask bit leads from a live point to a live point of the next plane by a clear segment;
//!   when reachable the DP optimum exists, is a valid path and is no longer than any colony
//!   path, and a short colony run (both kernels) succeeds with a valid best path.
//!
//! Findings are printed with their case seed; interesting inputs are kept as TOML under
//! `tests/fuzz-corpus/scene-toml/` (replayed by `fuzz_scene_toml.rs` and by
//! `corpus_scenes_keep_core_invariants` here).

use spacearm_core::colony::{ColonyConfig, ColonyError, Fixed, Float, Kernel, Preset};
use spacearm_core::geometry::vec3;
use spacearm_core::grid::{GridError, Heuristic};
use spacearm_core::optimum::{GridOptimum, OptimumError};
use spacearm_core::reference::{SMALL_LIVE, SMALL_MOVES, SmallGrid, SmallPath};
use spacearm_core::scene::{MainAxis, Scene, SceneError, SceneParams};
use spacearm_tests::fuzz::{self, Budget, NASTY_F64, Report, Rng};
use spacearm_tests::runs::SmallColonyOf;

type P3 = [f64; 3];

#[derive(Clone, Debug)]
struct Case {
    params: SceneParams,
    obstacles: Vec<Vec<P3>>,
    heuristic: Heuristic,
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

fn generate(rng: &mut Rng) -> Case {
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

fn scene_label(e: &SceneError) -> String {
    let s = format!("{e:?}");
    let head = s.split('(').next().unwrap_or("?").to_string();
    format!("scene:{head}")
}

/// Runs one case; `Err` when an invariant is broken.
fn exercise(case: &Case, report: &mut Report) -> Result<(), String> {
    let slices: Vec<&[P3]> = case.obstacles.iter().map(Vec::as_slice).collect();
    let scene = match Scene::<16>::new_checked(case.params, &slices) {
        Ok(s) => s,
        Err(e) => {
            report.count(scene_label(&e));
            return Ok(());
        }
    };
    // Validated numbers are finite, the box is not empty, spacings are positive.
    let p = scene.params();
    let finite = |v: &P3| v.iter().all(|x| x.is_finite());
    if !(finite(&p.bounds_min) && finite(&p.bounds_max) && finite(&p.spacing) && finite(&p.start))
        || (0..3).any(|a| p.bounds_min[a] >= p.bounds_max[a] || p.spacing[a] <= 0.0)
    {
        return Err(format!("accepted a scene with bad numbers: {p:?}"));
    }
    if !scene.is_free(&vec3(p.start)) || !scene.is_free(&vec3(p.goal)) {
        return Err("accepted a scene whose start or goal is not free".into());
    }
    let mut grid = Box::new(SmallGrid::new());
    let stats = match grid.build(&scene, case.heuristic) {
        Ok(s) => s,
        Err(e) => {
            match e {
                GridError::TooManyPoints { .. } => report.count("grid:TooManyPoints"),
                GridError::TooManyLivePoints { .. } => report.count("grid:TooManyLivePoints"),
                other => report.count(format!("grid:{other:?}")),
            }
            return Ok(());
        }
    };
    let frame = *grid.frame().ok_or("built grid has no frame")?;
    if stats.points != frame.len() || stats.live > stats.free || stats.free > stats.points {
        return Err(format!("inconsistent stats {stats:?}"));
    }
    let (start, goal) = (grid.start(), grid.goal());
    if start >= stats.points || goal >= stats.points {
        return Err("start or goal index outside the grid".into());
    }
    if stats.reachable != grid.is_live(start) {
        return Err("reachable flag disagrees with the start's liveness".into());
    }
    // Every mask bit: live -> live, next plane, clear segment; bits only within the offsets.
    let planes = frame.dims()[0];
    let offsets = grid.offsets().count();
    let mut live = 0u32;
    for g in 0..stats.points {
        if !grid.is_live(g) {
            if grid.mask(g) != 0 {
                return Err(format!("dead point {g} has a mask"));
            }
            continue;
        }
        live += 1;
        let m = grid.mask(g);
        if g != goal && m == 0 {
            return Err(format!("live point {g} has no move"));
        }
        if offsets < 64 && m >> offsets != 0 {
            return Err(format!("mask of {g} has bits beyond {offsets} offsets"));
        }
        let plane = grid.coord(g)[0];
        for o in (0..offsets).filter(|o| m >> o & 1 == 1) {
            let t = grid.target(g, o);
            if t >= stats.points || !grid.is_live(t) || grid.coord(t)[0] != plane + 1 {
                return Err(format!(
                    "move {g} -o{o}-> {t} does not land on a live point"
                ));
            }
            if !scene.segment_is_clear(&grid.world(g), &grid.world(t)) {
                return Err(format!("move {g} -> {t} crosses an obstacle"));
            }
        }
    }
    if live != stats.live {
        return Err(format!("{live} live points, stats say {}", stats.live));
    }
    if !stats.reachable {
        report.count("grid:unreachable");
        return Ok(());
    }
    let mut dp = Box::new(GridOptimum::<SMALL_LIVE>::new());
    if planes as usize > SMALL_MOVES + 1 {
        // More planes than the small capacities hold paths for: typed refusals, not panics.
        let r: Result<SmallPath, _> = dp.solve(&grid);
        if r != Err(OptimumError::PathTooLong) {
            return Err(format!("{planes} planes: optimum gave {r:?}"));
        }
        let mut c: Box<SmallColonyOf<Fixed>> = Box::new(SmallColonyOf::<Fixed>::new());
        let r = c.start(&grid, &ColonyConfig::classic(), 1);
        if r != Err(ColonyError::GridTooLarge) {
            return Err(format!("{planes} planes: colony start gave {r:?}"));
        }
        report.count("capacity:too-many-planes");
        return Ok(());
    }
    let best: SmallPath = dp
        .solve(&grid)
        .map_err(|e| format!("reachable grid, no optimum: {e:?}"))?;
    if best.points().len() != planes as usize
        || best.points().first() != Some(&start)
        || best.points().last() != Some(&goal)
    {
        return Err("optimum does not go start to goal, one point per plane".into());
    }
    for w in best.points().windows(2) {
        if !scene.segment_is_clear(&grid.world(w[0]), &grid.world(w[1])) {
            return Err("optimum crosses an obstacle".into());
        }
    }
    colony::<Fixed>(&grid, best.length(), report)?;
    colony::<Float>(&grid, best.length(), report)?;
    report.count("planned");
    Ok(())
}

fn colony<K: Kernel>(grid: &SmallGrid, optimum: f64, report: &mut Report) -> Result<(), String> {
    let grid_h = grid.heuristic();
    let mut cfg = if grid_h == Heuristic::Product {
        ColonyConfig::improved(Preset::Paper)
    } else {
        ColonyConfig::classic()
    };
    cfg.ants = 3;
    cfg.iterations = 2;
    let mut c: Box<SmallColonyOf<K>> = Box::new(SmallColonyOf::<K>::new());
    match c.start(grid, &cfg, 7) {
        Ok(()) => {}
        Err(e) => {
            report.count(format!("colony:{e:?}"));
            return Ok(());
        }
    }
    c.run(grid)
        .map_err(|e| format!("colony run failed: {e:?}"))?;
    let path: SmallPath = c.best_path(grid).ok_or("colony has no valid best path")?;
    if path.length() + 1e-9 * optimum.max(1.0) < optimum {
        return Err(format!(
            "colony path {} shorter than the optimum {optimum}",
            path.length()
        ));
    }
    Ok(())
}

#[test]
fn fuzz_core_scene_and_grid_never_panic() {
    let budget = Budget::from_env();
    let report = fuzz::run(
        "core-grid",
        &budget,
        |rng, report| exercise(&generate(rng), report),
        |seed| format!("{:#?}", generate(&mut Rng::new(seed))).into_bytes(),
    );
    report.finish("core-grid", &budget);
}

/// The scene files of the corpus, read with the `toml` crate straight into core numbers
/// (not through host-sim), keep the invariants above.
#[test]
fn corpus_scenes_keep_core_invariants() {
    #[derive(serde::Deserialize)]
    struct F {
        grid: G,
        #[serde(default)]
        obstacle: Vec<O>,
    }
    #[derive(serde::Deserialize)]
    struct G {
        main_axis: String,
        bounds: B,
        spacing: P3,
        window: [u16; 2],
        clearance: f64,
        start: P3,
        goal: P3,
    }
    #[derive(serde::Deserialize)]
    struct B {
        min: P3,
        max: P3,
    }
    #[derive(serde::Deserialize)]
    struct O {
        vertices: Vec<P3>,
    }
    let mut n = 0;
    for f in fuzz::corpus_files("scene-toml", "toml") {
        let text = std::fs::read_to_string(&f).expect("readable");
        let Ok(file) = toml::from_str::<F>(&text) else {
            continue;
        };
        let g = file.grid;
        for heuristic in [Heuristic::Ratio, Heuristic::Product, Heuristic::Detour] {
            let case = Case {
                params: SceneParams {
                    main_axis: if g.main_axis == "x" {
                        MainAxis::X
                    } else {
                        MainAxis::StartGoal
                    },
                    bounds_min: g.bounds.min,
                    bounds_max: g.bounds.max,
                    spacing: g.spacing,
                    window: g.window,
                    clearance: g.clearance,
                    start: g.start,
                    goal: g.goal,
                },
                obstacles: file.obstacle.iter().map(|o| o.vertices.clone()).collect(),
                heuristic,
            };
            exercise(&case, &mut Report::default())
                .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        }
        n += 1;
    }
    assert!(n >= 5, "only {n} corpus scenes parsed");
}

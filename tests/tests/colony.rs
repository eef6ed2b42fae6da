//! Both colonies through their public API: a run (improved with both presets and both
//! heuristics, classic; fixed-point and `f32` kernels; both frames) returns a path the
//! independent checker accepts and that is never shorter than the grid optimum; `step`
//! counts iterations and reports `done` at the end; the history has one non-increasing entry
//! per iteration and agrees with `best_iteration`; and every misuse is a typed error
//! (`Config`, `TooManyAnts`, `TooManyIterations`, `NotStarted`, `GridChanged`,
//! `GridNotBuilt`, `Unreachable`, `GridTooLarge`).

use spacearm_core::colony::{
    Algorithm, Colony, ColonyConfig, ColonyError, ConfigError, Fixed, Float, Kernel, Preset,
};
use spacearm_core::grid::Heuristic;
use spacearm_core::optimum::GridOptimum;
use spacearm_core::reference::{SMALL_POINTS, SmallGrid, SmallPath};
use spacearm_tests::bridge::{self, world_points};
use spacearm_tests::runs::{self, SmallColonyOf};
use spacearm_tests::{Axis, Checker, RawScene, coarse_start_goal, paper_raw};

fn optimum(grid: &SmallGrid) -> f64 {
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    let p: SmallPath = dp.solve(grid).unwrap();
    p.length()
}

fn configs() -> Vec<(&'static str, ColonyConfig)> {
    vec![
        ("improved/tuned", ColonyConfig::improved(Preset::Tuned)),
        ("improved/paper", ColonyConfig::improved(Preset::Paper)),
        ("classic", ColonyConfig::classic()),
    ]
}

fn check_runs<K: Kernel>(
    raw: &RawScene,
    heuristic: Heuristic,
    seeds: std::ops::RangeInclusive<u64>,
) {
    let scene = bridge::scene(raw).unwrap();
    let mut grid = Box::new(SmallGrid::new());
    grid.build(&scene, heuristic).unwrap();
    let opt = optimum(&grid);
    let checker = Checker::new(raw).unwrap();
    for (name, cfg) in configs() {
        for seed in seeds.clone() {
            let o = runs::run::<K>(&grid, &cfg, seed).unwrap();
            let verdict = checker.check_path(&o.points, o.length);
            assert!(
                verdict.is_ok(),
                "{} {name} seed {seed}: {verdict:?}",
                K::NAME
            );
            assert!(
                o.length >= opt - 1e-9,
                "{name} beat the optimum: {} < {opt}",
                o.length
            );
            assert_eq!(o.history.len(), usize::from(cfg.iterations));
        }
    }
}

#[test]
fn runs_return_valid_paths_on_the_paper_scene() {
    check_runs::<Fixed>(&paper_raw(), Heuristic::Ratio, 1..=2);
    check_runs::<Float>(&paper_raw(), Heuristic::Ratio, 1..=2);
}

#[test]
fn runs_return_valid_paths_with_the_literal_heuristic() {
    check_runs::<Fixed>(&paper_raw(), Heuristic::Product, 1..=1);
    check_runs::<Float>(&paper_raw(), Heuristic::Product, 1..=1);
}

#[test]
fn runs_return_valid_paths_in_the_start_goal_frame() {
    let raw = coarse_start_goal();
    let (_, grid) = bridge::small_grid(&raw).unwrap();
    assert!(grid.is_reachable());
    check_runs::<Fixed>(&raw, Heuristic::Ratio, 1..=2);
    check_runs::<Float>(&raw, Heuristic::Ratio, 1..=2);
}

fn step_protocol<K: Kernel>(cfg: &ColonyConfig) {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let mut c: Box<SmallColonyOf<K>> = Box::new(Colony::new());
    c.start(&*grid, cfg, 7).unwrap();
    assert!(c.best().is_none() && c.history().is_empty() && !c.is_done());
    let iters = u32::from(cfg.iterations);
    let mut last = f64::INFINITY;
    for k in 1..=iters {
        let p = c.step(&*grid).unwrap();
        assert_eq!(p.iteration, k);
        assert_eq!(p.done, k == iters, "done only after the last iteration");
        assert_eq!(c.is_done(), p.done);
        assert!(p.best_length <= last, "best length grew at iteration {k}");
        assert_eq!(p.best_length, c.best().unwrap().length);
        assert_eq!(c.history().len(), k as usize);
        last = p.best_length;
    }
    // Stepping a finished run changes nothing.
    let again = c.step(&*grid).unwrap();
    assert_eq!((again.iteration, again.done), (iters, true));
    assert_eq!(c.history().len(), iters as usize);
    let h = c.history();
    assert!(
        h.windows(2).all(|w| w[1] <= w[0]),
        "history must not increase"
    );
    let best = c.best().unwrap();
    assert!(best.iteration < iters);
    let bi = best.iteration as usize;
    assert_eq!(
        h[bi], best.length,
        "history at best_iteration is the best length"
    );
    assert_eq!(*h.last().unwrap(), best.length);
    if bi > 0 {
        assert!(
            h[bi - 1] > best.length,
            "the best was found at best_iteration, not before"
        );
    }
}

#[test]
fn step_counts_iterations_and_history_is_consistent() {
    for (_, cfg) in configs() {
        step_protocol::<Fixed>(&cfg);
        step_protocol::<Float>(&cfg);
    }
}

#[test]
fn run_after_some_steps_finishes_the_run() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let cfg = ColonyConfig::improved(Preset::Tuned);
    let mut c: Box<SmallColonyOf<Fixed>> = Box::new(Colony::new());
    c.start(&*grid, &cfg, 3).unwrap();
    for _ in 0..5 {
        c.step(&*grid).unwrap();
    }
    let p = c.run(&*grid).unwrap();
    assert!(p.done);
    assert_eq!(p.iteration, u32::from(cfg.iterations));
    assert_eq!(c.history().len(), usize::from(cfg.iterations));
}

#[test]
fn configuration_and_capacity_errors() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let mut c: Box<SmallColonyOf<Fixed>> = Box::new(Colony::new());
    for algorithm in [Algorithm::Improved, Algorithm::Classic] {
        let base = ColonyConfig::for_algorithm(algorithm, Preset::Tuned);
        let zero = ColonyConfig { ants: 0, ..base };
        assert_eq!(
            c.start(&*grid, &zero, 1),
            Err(ColonyError::Config(ConfigError::Ants))
        );
        let no_iters = ColonyConfig {
            iterations: 0,
            ..base
        };
        assert_eq!(
            c.start(&*grid, &no_iters, 1),
            Err(ColonyError::Config(ConfigError::Iterations))
        );
        let bad_rho = ColonyConfig { rho: 0.0, ..base };
        assert_eq!(
            c.start(&*grid, &bad_rho, 1),
            Err(ColonyError::Config(ConfigError::Rho))
        );
        let many = ColonyConfig {
            ants: spacearm_core::reference::SMALL_ANTS as u16 + 1,
            ..base
        };
        assert_eq!(c.start(&*grid, &many, 1), Err(ColonyError::TooManyAnts));
        let long = ColonyConfig {
            iterations: spacearm_core::reference::SMALL_ITERATIONS as u16 + 1,
            ..base
        };
        assert_eq!(
            c.start(&*grid, &long, 1),
            Err(ColonyError::TooManyIterations)
        );
        // A refused start leaves the colony not started.
        assert_eq!(c.step(&*grid), Err(ColonyError::NotStarted));
    }
    let q0 = ColonyConfig {
        q0: 1.5,
        ..ColonyConfig::improved(Preset::Paper)
    };
    assert_eq!(
        c.start(&*grid, &q0, 1),
        Err(ColonyError::Config(ConfigError::Q0))
    );
    let alpha = ColonyConfig {
        alpha: 2,
        ..ColonyConfig::classic()
    };
    assert_eq!(
        c.start(&*grid, &alpha, 1),
        Err(ColonyError::Config(ConfigError::Alpha))
    );
}

#[test]
fn step_before_start_is_not_started() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let mut c: Box<SmallColonyOf<Float>> = Box::new(Colony::new());
    assert_eq!(c.step(&*grid), Err(ColonyError::NotStarted));
    assert_eq!(c.run(&*grid), Err(ColonyError::NotStarted));
    assert!(c.best().is_none());
}

#[test]
fn rebuilding_the_grid_mid_run_is_grid_changed() {
    let (scene, mut grid) = bridge::small_grid(&paper_raw()).unwrap();
    let mut c: Box<SmallColonyOf<Fixed>> = Box::new(Colony::new());
    c.start(&*grid, &ColonyConfig::improved(Preset::Tuned), 1)
        .unwrap();
    c.step(&*grid).unwrap();
    // Even a rebuild of the very same scene invalidates the run.
    grid.build(&scene, Heuristic::Ratio).unwrap();
    assert_eq!(c.step(&*grid), Err(ColonyError::GridChanged));
    // The run is over: it must be started again.
    assert_eq!(c.step(&*grid), Err(ColonyError::NotStarted));
    c.start(&*grid, &ColonyConfig::improved(Preset::Tuned), 1)
        .unwrap();
    assert!(c.step(&*grid).is_ok());
}

#[test]
fn unbuilt_unreachable_and_oversized_grids_are_refused() {
    let mut c: Box<SmallColonyOf<Fixed>> = Box::new(Colony::new());
    let empty = Box::new(SmallGrid::new());
    let cfg = ColonyConfig::improved(Preset::Tuned);
    assert_eq!(c.start(&*empty, &cfg, 1), Err(ColonyError::GridNotBuilt));

    // A wall across the whole cross-section at x = 10.
    let mut walled = paper_raw();
    walled.obstacles.push(
        (0..8)
            .map(|c| {
                [
                    if c & 1 == 0 { 9.8 } else { 10.2 },
                    if c & 2 == 0 { -1.0 } else { 21.0 },
                    if c & 4 == 0 { 0.0 } else { 12.0 },
                ]
            })
            .collect(),
    );
    let (_, grid) = bridge::small_grid(&walled).unwrap();
    assert!(!grid.is_reachable());
    for cfg in [cfg, ColonyConfig::classic()] {
        assert_eq!(c.start(&*grid, &cfg, 1), Err(ColonyError::Unreachable));
        let mut f: Box<SmallColonyOf<Float>> = Box::new(Colony::new());
        assert_eq!(f.start(&*grid, &cfg, 1), Err(ColonyError::Unreachable));
    }
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    assert_eq!(
        dp.solve::<_, _, _, _, _, 25>(&*grid).err(),
        Some(spacearm_core::optimum::OptimumError::Unreachable)
    );

    // 31 planes of 4 × 4 points fit the grid (496 points) but not 24 moves per path.
    let long = RawScene {
        axis: Axis::X,
        min: [0.0, 0.0, 0.0],
        max: [30.0, 3.0, 3.0],
        spacing: [1.0, 1.0, 1.0],
        window: [1, 1],
        clearance: 0.0,
        start: [0.0, 0.0, 0.0],
        goal: [30.0, 3.0, 3.0],
        obstacles: vec![],
    };
    let (_, grid) = bridge::small_grid(&long).unwrap();
    assert!(grid.is_reachable());
    assert_eq!(c.start(&*grid, &cfg, 1), Err(ColonyError::GridTooLarge));
}

#[test]
fn best_path_points_are_world_points_of_the_grid() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let mut c: Box<SmallColonyOf<Fixed>> = Box::new(Colony::new());
    c.start(&*grid, &ColonyConfig::improved(Preset::Tuned), 11)
        .unwrap();
    c.run(&*grid).unwrap();
    let path: SmallPath = c.best_path(&*grid).unwrap();
    let pts = world_points(&grid, &path);
    assert_eq!(pts.len(), 21);
    for (i, p) in pts.iter().enumerate() {
        assert_eq!(p[0], 1.0 + i as f64, "point {i} is on plane x = {}", 1 + i);
    }
    assert_eq!(pts[0], [1.0, 4.0, 2.0]);
    assert_eq!(pts[20], [21.0, 14.0, 1.0]);
}

/// Issue 16: a deposit K whose pheromone scale K/|SG| leaves the range where the `f32`
/// kernel's weights stay finite and normal, or a τ ratio below the fixed kernel's Q16 unit,
/// is refused by `start` (before: K = 1e38 ran, and planned far from the optimum).
#[test]
fn pheromone_scales_the_kernels_cannot_hold_are_refused() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let straight = (grid.world(grid.goal()) - grid.world(grid.start())).norm();
    let mut c: Box<SmallColonyOf<Float>> = Box::new(Colony::new());
    let base = ColonyConfig::improved(Preset::Paper);
    // |SG| = 22.38 on the paper scene: K/|SG| must be within [1e-20, 1e20].
    for k in [1e38, 1e22, 1e-19, 1e-40] {
        let cfg = ColonyConfig { deposit: k, ..base };
        assert_eq!(
            c.start(&*grid, &cfg, 1),
            Err(ColonyError::Config(ConfigError::PheromoneScale)),
            "K = {k}"
        );
        assert_eq!(cfg.validate_for(straight), Err(ConfigError::PheromoneScale));
    }
    for k in [1e-18, 1e21] {
        let cfg = ColonyConfig { deposit: k, ..base };
        assert!(c.start(&*grid, &cfg, 1).is_ok(), "K = {k}");
    }
    let classic = ColonyConfig {
        deposit: 1e30,
        ..ColonyConfig::classic()
    };
    assert_eq!(
        c.start(&*grid, &classic, 1),
        Err(ColonyError::Config(ConfigError::PheromoneScale))
    );
    for ratio in [1e-6, 1.0 / 65536.0] {
        let cfg = ColonyConfig {
            tau_min_ratio: ratio,
            ..base
        };
        assert_eq!(
            c.start(&*grid, &cfg, 1),
            Err(ColonyError::Config(ConfigError::TauBounds))
        );
    }
    let unit = ColonyConfig {
        tau_min_ratio: 1.0 / 65535.0,
        ..base
    };
    assert!(c.start(&*grid, &unit, 1).is_ok());
}

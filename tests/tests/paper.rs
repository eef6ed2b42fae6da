//! The paper scene (SPEC §1): `scenes/paper.toml` holds the same numbers as
//! `reference::paper_scene()` and as the checker's own copy; the grid optimum is 24.4600;
//! every improved (tuned and paper presets) and classic path for seeds 1..=100 (1..=25 in
//! debug builds) is valid according to the independent checker, never shorter than the
//! optimum, and has the same hash on a second run (every seed in release, every fifth in
//! debug); the fixed-point and `f32` kernels reach the same quality (mean
//! lengths over seeds 1..=50 within 1%).

use spacearm_core::colony::{ColonyConfig, Fixed, Float, Preset};
use spacearm_core::optimum::GridOptimum;
use spacearm_core::reference::{
    PAPER_OBSTACLES, PAPER_PARAMS, SMALL_POINTS, SmallGrid, SmallPath, paper_scene,
};
use spacearm_core::scene::MainAxis;
use spacearm_tests::bridge::{self, world_points};
use spacearm_tests::runs::{self, Outcome};
use spacearm_tests::{Checker, paper_raw};

fn paper_grid() -> Box<SmallGrid> {
    bridge::small_grid(&paper_raw())
        .expect("paper scene builds")
        .1
}

fn optimum(grid: &SmallGrid) -> SmallPath {
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    dp.solve(grid).expect("the paper scene is solvable")
}

fn triple(v: &toml::Value) -> [f64; 3] {
    let a = v.as_array().expect("a list of three numbers");
    assert_eq!(a.len(), 3);
    core::array::from_fn(|i| {
        a[i].as_float()
            .or_else(|| a[i].as_integer().map(|n| n as f64))
            .expect("a number")
    })
}

#[test]
fn scene_file_matches_the_reference_constants() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/paper.toml");
    let text = std::fs::read_to_string(path).expect("scenes/paper.toml exists");
    let doc: toml::Table = text.parse().expect("valid TOML");
    let g = &doc["grid"];
    assert_eq!(g["main_axis"].as_str(), Some("x"));
    assert_eq!(PAPER_PARAMS.main_axis, MainAxis::X);
    assert_eq!(triple(&g["bounds"]["min"]), PAPER_PARAMS.bounds_min);
    assert_eq!(triple(&g["bounds"]["max"]), PAPER_PARAMS.bounds_max);
    assert_eq!(triple(&g["spacing"]), PAPER_PARAMS.spacing);
    let w = g["window"].as_array().unwrap();
    assert_eq!(
        [w[0].as_integer().unwrap(), w[1].as_integer().unwrap()],
        PAPER_PARAMS.window.map(i64::from)
    );
    assert_eq!(g["clearance"].as_float(), Some(PAPER_PARAMS.clearance));
    assert_eq!(triple(&g["start"]), PAPER_PARAMS.start);
    assert_eq!(triple(&g["goal"]), PAPER_PARAMS.goal);
    let obs = doc["obstacle"].as_array().unwrap();
    assert_eq!(obs.len(), PAPER_OBSTACLES.len());
    for (o, want) in obs.iter().zip(PAPER_OBSTACLES.iter()) {
        let v: Vec<[f64; 3]> = o["vertices"]
            .as_array()
            .unwrap()
            .iter()
            .map(triple)
            .collect();
        assert_eq!(v, want.to_vec());
    }
    // The checker's copy, typed in from SPEC §1, is the same scene.
    let raw = paper_raw();
    assert_eq!(bridge::params(&raw), PAPER_PARAMS);
    assert_eq!(
        raw.obstacles,
        PAPER_OBSTACLES
            .iter()
            .map(|o| o.to_vec())
            .collect::<Vec<_>>()
    );
    assert!(paper_scene().is_ok());
}

#[test]
fn grid_optimum_is_24_4600_and_valid() {
    let grid = paper_grid();
    let best = optimum(&grid);
    let len = best.length();
    println!("paper grid optimum: {len:.6}");
    assert_eq!((len * 1e4).round(), 244_600.0, "optimum {len}");
    let checker = Checker::new(&paper_raw()).unwrap();
    assert_eq!(checker.check_path(&world_points(&grid, &best), len), Ok(0));
    // The checker's own plane sweep over its own graph finds the same optimum.
    let answer = checker.graph().answer();
    assert!(answer.is_certain(), "{answer:?}");
    let own = answer.strict.expect("reachable");
    assert!(
        (own - len).abs() <= 1e-12 * len,
        "checker {own} vs DP {len}"
    );
}

/// Seeds checked: 1..=100 in release (the figure), 1..=25 in debug builds, where a
/// colony run takes ~50 ms instead of ~1 ms (`cargo test --release -p spacearm-tests` runs
/// the full set).
const SEEDS: u64 = if cfg!(debug_assertions) { 25 } else { 100 };

/// Seeds whose run is repeated to compare hashes: all of them in release, every fifth in
/// debug builds (`tests/tests/determinism.rs` covers repeatability in depth).
const REPEAT_EVERY: u64 = if cfg!(debug_assertions) { 5 } else { 1 };

/// Runs seeds 1..=[`SEEDS`] with the fixed-point kernel, checks every path, and runs the
/// seeds selected by [`REPEAT_EVERY`] a second time.
fn all_seeds_valid(cfg: &ColonyConfig, name: &str) {
    let grid = paper_grid();
    let opt = optimum(&grid).length();
    let checker = Checker::new(&paper_raw()).unwrap();
    let mut lens = Vec::new();
    for seed in 1..=SEEDS {
        let a = runs::run::<Fixed>(&grid, cfg, seed).unwrap();
        if let Err(fault) = checker.check_path(&a.points, a.length) {
            panic!("{name} seed {seed}: invalid path {fault:?}: {:?}", a.points);
        }
        assert_eq!(a.length.to_bits(), a.path_length.to_bits());
        assert!(
            a.length >= opt - 1e-9,
            "{name} seed {seed}: {} < {opt}",
            a.length
        );
        if seed % REPEAT_EVERY == 0 {
            let b = runs::run::<Fixed>(&grid, cfg, seed).unwrap();
            assert_eq!(
                a.hash, b.hash,
                "{name} seed {seed}: hash changed between runs"
            );
            assert_eq!(a.bits(), b.bits());
        }
        lens.push(a.length);
    }
    let mean = lens.iter().sum::<f64>() / lens.len() as f64;
    let hits = lens
        .iter()
        .filter(|l| (**l - opt).abs() <= 1e-9 * opt)
        .count();
    println!("{name}: mean {mean:.4} over {SEEDS} seeds, {hits} at the optimum {opt:.4}");
}

#[test]
fn improved_tuned_paths_for_every_seed_are_valid() {
    all_seeds_valid(&ColonyConfig::improved(Preset::Tuned), "improved/tuned");
}

#[test]
fn improved_paper_paths_for_every_seed_are_valid() {
    all_seeds_valid(&ColonyConfig::improved(Preset::Paper), "improved/paper");
}

#[test]
fn classic_paths_for_every_seed_are_valid() {
    all_seeds_valid(&ColonyConfig::classic(), "classic");
}

#[test]
fn fixed_and_float_kernels_reach_the_same_quality() {
    let grid = paper_grid();
    let cfg = ColonyConfig::improved(Preset::Tuned);
    let checker = Checker::new(&paper_raw()).unwrap();
    let mean = |f: &dyn Fn(u64) -> Outcome| {
        let lens: Vec<f64> = (1..=50)
            .map(|s| {
                let o = f(s);
                assert!(checker.check_path(&o.points, o.length).is_ok());
                o.length
            })
            .collect();
        lens.iter().sum::<f64>() / 50.0
    };
    let fixed = mean(&|s| runs::run::<Fixed>(&grid, &cfg, s).unwrap());
    let float = mean(&|s| runs::run::<Float>(&grid, &cfg, s).unwrap());
    let opt = optimum(&grid).length();
    println!(
        "improved/tuned over seeds 1..=50: fixed mean {fixed:.4}, f32 mean {float:.4}, optimum {opt:.4}"
    );
    let rel = (fixed - float).abs() / fixed.min(float);
    assert!(
        rel <= 0.01,
        "fixed {fixed} vs f32 {float}: {:.3}% apart",
        rel * 100.0
    );
}

//! Determinism (SPEC §5): for the fixed-point and the `f32` kernel, and for the improved
//! (both presets) and the classic colony, the same seed gives a bit-identical result (moves,
//! length bits, best iteration, history bits, hash) over repeated runs, on a reused colony
//! object, and for a `step`-by-`step` run versus `run`; different seeds give different
//! results at least sometimes.

use spacearm_core::colony::{Colony, ColonyConfig, Fixed, Float, Kernel, Preset};
use spacearm_core::reference::SmallGrid;
use spacearm_tests::bridge;
use spacearm_tests::paper_raw;
use spacearm_tests::runs::{self, SmallColonyOf, outcome};
use std::collections::BTreeSet;

/// The three configurations, shortened to 40 iterations to keep debug runs quick.
fn configs() -> [ColonyConfig; 3] {
    [
        ColonyConfig::improved(Preset::Tuned),
        ColonyConfig::improved(Preset::Paper),
        ColonyConfig::classic(),
    ]
    .map(|c| ColonyConfig {
        iterations: 40,
        ..c
    })
}

fn same_seed_same_result<K: Kernel>(grid: &SmallGrid) {
    for cfg in configs() {
        for seed in [1u64, u64::MAX] {
            let a = runs::run::<K>(grid, &cfg, seed).unwrap();
            let b = runs::run::<K>(grid, &cfg, seed).unwrap();
            assert_eq!(
                a.bits(),
                b.bits(),
                "{} {:?} seed {seed}",
                K::NAME,
                cfg.algorithm
            );

            // Step by step on a colony that already ran another seed.
            let mut c: Box<SmallColonyOf<K>> = Box::new(Colony::new());
            c.start(grid, &cfg, seed ^ 0x5555).unwrap();
            c.run(grid).unwrap();
            c.start(grid, &cfg, seed).unwrap();
            while !c.step(grid).unwrap().done {}
            let s = outcome(&c, grid);
            assert_eq!(a.bits(), s.bits(), "step-wise vs run, seed {seed}");
            assert_eq!(a.points, s.points);
        }
    }
}

#[test]
fn fixed_kernel_is_deterministic() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    same_seed_same_result::<Fixed>(&grid);
}

#[test]
fn float_kernel_is_deterministic() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    same_seed_same_result::<Float>(&grid);
}

#[test]
fn a_rebuilt_grid_gives_the_same_result() {
    let (scene, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let cfg = ColonyConfig::improved(Preset::Tuned);
    let a = runs::run::<Fixed>(&grid, &cfg, 9).unwrap();
    let mut again = Box::new(SmallGrid::new());
    again
        .build(&scene, spacearm_core::grid::Heuristic::Ratio)
        .unwrap();
    let b = runs::run::<Fixed>(&again, &cfg, 9).unwrap();
    assert_eq!(a.bits(), b.bits());
}

fn different_seeds_differ<K: Kernel>(grid: &SmallGrid) {
    for cfg in configs() {
        let results: BTreeSet<_> = (1..=8u64)
            .map(|s| runs::run::<K>(grid, &cfg, s).unwrap().bits())
            .collect();
        assert!(
            results.len() >= 2,
            "{} {:?}: eight seeds gave one result",
            K::NAME,
            cfg.algorithm
        );
    }
}

#[test]
fn different_seeds_give_different_results() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    different_seeds_differ::<Fixed>(&grid);
    different_seeds_differ::<Float>(&grid);
}

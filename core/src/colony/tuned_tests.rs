//! Tests of the tuned preset on its [`Heuristic::Detour`] grid, in both kernels.

extern crate std;

use super::*;
use crate::optimum::GridOptimum;
use crate::path::GridPath;
use crate::reference::testing::paper_grid;
use crate::reference::{SMALL_MOVES, SMALL_POINTS, SmallColony, SmallFloatColony, SmallGrid};
use std::boxed::Box;

fn optimum(g: &SmallGrid) -> f64 {
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    let p: GridPath<{ SMALL_MOVES + 1 }> = dp.solve(g).unwrap();
    p.length()
}

#[test]
fn presets_name_their_heuristic() {
    assert_eq!(Preset::Paper.heuristic(), Heuristic::Ratio);
    assert_eq!(Preset::Tuned.heuristic(), Heuristic::Detour);
    let paper = ColonyConfig::improved(Preset::Paper);
    assert_eq!((paper.ants, paper.iterations), (20, 100));
    assert_eq!((paper.q0, paper.local_decay, paper.rho), (0.5, 0.9, 0.2));
    assert_eq!((paper.deposit, paper.beta), (100.0, 1));
}

#[test]
fn tuned_preset_reaches_the_grid_optimum_in_both_kernels() {
    let g = paper_grid(Preset::Tuned.heuristic());
    let opt = optimum(&g);
    let cfg = ColonyConfig::improved(Preset::Tuned);
    let mut fixed = Box::new(SmallColony::new());
    let mut float = Box::new(SmallFloatColony::new());
    for seed in 1..=8 {
        fixed.start(&g, &cfg, seed).unwrap();
        fixed.run(&g).unwrap();
        float.start(&g, &cfg, seed).unwrap();
        float.run(&g).unwrap();
        for l in [fixed.best().unwrap().length, float.best().unwrap().length] {
            assert!((l - opt).abs() <= 1e-9 * opt, "seed {seed}: {l} vs {opt}");
        }
    }
}

#[test]
fn detour_grid_runs_are_deterministic_and_classic_works_on_it() {
    let g = paper_grid(Heuristic::Detour);
    let opt = optimum(&g);
    for cfg in [
        ColonyConfig::improved(Preset::Tuned),
        ColonyConfig::classic(),
    ] {
        let mut a = Box::new(SmallColony::new());
        let mut b = Box::new(SmallColony::new());
        a.start(&g, &cfg, 7).unwrap();
        a.run(&g).unwrap();
        b.start(&g, &cfg, 7).unwrap();
        b.run(&g).unwrap();
        assert_eq!(a.best(), b.best());
        assert_eq!(a.history(), b.history());
        let l = a.best().unwrap().length;
        assert!(l >= opt - 1e-9 && l < opt * 1.2, "{l} vs optimum {opt}");
    }
}

#[test]
fn detour_weights_follow_the_heuristic() {
    // Equal pheromone: the weight ratio of two moves is e^(−λ·ΔD) when both land on points
    // with the same Q* and S, up to the 1/64-halving code rounding.
    let fixed = [
        Fixed::detour_weight(1000, 384),
        Fixed::detour_weight(1000, 384 + 64),
        Fixed::detour_weight(1000, 384 + 640),
    ];
    assert_eq!(fixed[0] / 2, fixed[1]);
    assert_eq!(fixed[0] >> 10, fixed[2]);
    assert_eq!(
        Fixed::detour_weight(65, 60_000),
        0,
        "beyond the largest code"
    );
    assert_eq!(
        Fixed::drawable(Fixed::detour_weight(65, 60_000)),
        1,
        "the floor"
    );
    let float = Float::detour_weight(1.0, 384 + 32);
    assert!((float - libm::exp2f(-6.5)).abs() < 1e-6);
}

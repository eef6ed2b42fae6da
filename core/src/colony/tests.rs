//! Unit tests of the parent module (moved out of it to keep it short).

use super::*;
use crate::reference::testing::paper_grid;
use crate::reference::{SmallColony, SmallFloatColony, SmallGrid};

extern crate std;
use std::boxed::Box;

fn run_fixed(g: &SmallGrid, cfg: &ColonyConfig, seed: u64) -> (std::vec::Vec<u8>, u64) {
    let mut c = Box::new(SmallColony::new());
    c.start(g, cfg, seed).unwrap();
    c.run(g).unwrap();
    let b = c.best().unwrap();
    (b.moves.to_vec(), b.length.to_bits())
}

#[test]
fn q0_of_one_is_purely_greedy_so_the_seed_does_not_matter() {
    let g = paper_grid(Heuristic::Ratio);
    let cfg = ColonyConfig {
        q0: 1.0,
        iterations: 10,
        ..ColonyConfig::improved(Preset::Paper)
    };
    let a = run_fixed(&g, &cfg, 1);
    for seed in 2..6 {
        assert_eq!(run_fixed(&g, &cfg, seed), a, "seed {seed}");
    }
    // With the roulette wheel in play, seeds do matter.
    let cfg = ColonyConfig { q0: 0.0, ..cfg };
    let b = run_fixed(&g, &cfg, 1);
    assert!((2..6).any(|s| run_fixed(&g, &cfg, s) != b));
}

#[test]
fn best_length_is_the_exact_length_of_the_best_moves() {
    let g = paper_grid(Heuristic::Ratio);
    let mut c = Box::new(SmallFloatColony::new());
    c.start(&g, &ColonyConfig::classic(), 5).unwrap();
    c.run(&g).unwrap();
    let b = c.best().unwrap();
    assert_eq!(b.length, exact_length(&g, b.moves));
    assert_eq!(b.moves.len(), 20);
    let p: GridPath<21> = c.best_path(&g).unwrap();
    assert_eq!(p.length(), b.length);
}

#[test]
fn errors_display_a_reason() {
    use std::string::ToString;
    for e in [
        ColonyError::GridNotBuilt,
        ColonyError::Unreachable,
        ColonyError::GridChanged,
        ColonyError::NotStarted,
        ColonyError::Config(ConfigError::Ants),
        ColonyError::TooManyAnts,
        ColonyError::TooManyIterations,
        ColonyError::GridTooLarge,
        ColonyError::Stuck,
        ColonyError::Origin,
        ColonyError::NotTimed,
        ColonyError::Holds,
    ] {
        assert!(!e.to_string().is_empty());
    }
}

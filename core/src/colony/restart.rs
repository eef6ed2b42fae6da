//! Stagnation: the pheromone reinitialisation and the stopping rule (issue 19), both
//! counted in iterations without a shorter path, both decided after an iteration's update.

use super::{Colony, Kernel};

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// The stopping rule: the run's best has not improved for `stop_after` iterations
    /// (`self.iter` iterations are complete; the last one has index `self.iter - 1`).
    pub(super) fn converged(&self) -> bool {
        let k = u32::from(self.config.stop_after);
        k > 0 && self.has_best && self.iter.saturating_sub(1 + self.best_iter) >= k
    }

    /// The epoch's best has not improved for `restart_after` iterations.
    pub(super) fn stagnant(&self) -> bool {
        let k = u32::from(self.config.restart_after);
        k > 0 && self.has_epoch && self.iter.saturating_sub(1 + self.epoch_iter) >= k
    }

    /// A new epoch: every point's τ back to τ0 (as [`Colony::start`] sets it) and the epoch's
    /// best forgotten. The run's best, the random stream and the iteration count go on.
    pub(super) fn reinitialise(&mut self) {
        let tau0 = K::tau0(&self.consts);
        let points = (self.points as usize).min(P);
        for t in self.tau.iter_mut().take(points) {
            *t = tau0;
        }
        self.has_epoch = false;
        self.restarts = self.restarts.saturating_add(1);
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ColonyConfig, Preset};
    use crate::reference::{SmallColony, SmallFloatColony, SmallGrid, paper_scene};

    extern crate std;
    use std::boxed::Box;
    use std::vec::Vec;

    fn grid() -> Box<SmallGrid> {
        let mut g = Box::new(SmallGrid::new());
        g.build(&paper_scene().unwrap(), Preset::Robust.heuristic())
            .unwrap();
        g
    }

    /// Best moves, best iteration, history and restarts of one run.
    fn run(g: &SmallGrid, cfg: &ColonyConfig, seed: u64) -> (Vec<u8>, u32, Vec<f64>, u32) {
        let mut c = Box::new(SmallColony::new());
        c.start(g, cfg, seed).unwrap();
        let p = c.run(g).unwrap();
        assert!(p.done);
        assert_eq!(p.iteration as usize, c.history().len());
        let b = c.best().unwrap();
        (
            b.moves.to_vec(),
            b.iteration,
            c.history().to_vec(),
            c.restarts(),
        )
    }

    #[test]
    fn robust_is_tuned_with_restarts_and_a_stop() {
        let robust = ColonyConfig::improved(Preset::Robust);
        assert_eq!((robust.restart_after, robust.stop_after), (10, 60));
        let plain = ColonyConfig {
            restart_after: 0,
            stop_after: 0,
            ..robust
        };
        assert_eq!(plain, ColonyConfig::improved(Preset::Tuned));
        let paper = ColonyConfig::improved(Preset::Paper);
        assert_eq!((paper.restart_after, paper.stop_after), (0, 0));
    }

    /// The stopping rule only cuts the run short: the history is a prefix of the full run's,
    /// it ends `stop_after` iterations after the last improvement, and the path is the same
    /// as without the rule on the paper scene (no later iteration finds a shorter one).
    #[test]
    fn the_stop_ends_the_run_early_with_the_same_path() {
        let g = grid();
        let stop = ColonyConfig::improved(Preset::Robust);
        let full = ColonyConfig {
            stop_after: 0,
            ..stop
        };
        for seed in 1..=4 {
            let (moves, at, history, _) = run(&g, &stop, seed);
            let (all_moves, all_at, all_history, _) = run(&g, &full, seed);
            assert_eq!(all_history.len(), 100);
            assert_eq!(history.len() as u32, at + 1 + 60, "seed {seed}");
            assert_eq!(history[..], all_history[..history.len()], "seed {seed}");
            assert_eq!((moves, at), (all_moves, all_at), "seed {seed}");
        }
    }

    /// A reinitialisation never loses the run's best (the history never gets longer), the
    /// run is still a pure function of the seed, and reinitialising changes what follows.
    #[test]
    fn reinitialisation_keeps_the_best_and_is_deterministic() {
        let g = grid();
        let restart = ColonyConfig {
            stop_after: 0,
            ..ColonyConfig::improved(Preset::Robust)
        };
        let plain = ColonyConfig::improved(Preset::Tuned);
        for seed in 1..=3 {
            let a = run(&g, &restart, seed);
            assert_eq!(a, run(&g, &restart, seed));
            assert!(
                a.3 >= 1,
                "seed {seed}: no reinitialisation in 100 iterations"
            );
            assert!(a.2.windows(2).all(|w| w[1] <= w[0]));
            let b = run(&g, &plain, seed);
            assert_eq!(b.3, 0);
            // Up to the first reinitialisation, after the first iteration that ends 10
            // iterations without a shorter path, both runs are the same colony.
            let mut last = 0;
            let first = (1..b.2.len())
                .find(|&i| {
                    if b.2[i] < b.2[i - 1] {
                        last = i;
                    }
                    i - last >= 10
                })
                .unwrap();
            assert_eq!(a.2[..=first], b.2[..=first], "seed {seed}");
        }
        let mut f = Box::new(SmallFloatColony::new());
        f.start(&g, &restart, 1).unwrap();
        f.run(&g).unwrap();
        assert!(f.restarts() >= 1);
        // The f32 kernel compares f32 lengths, so its exact best may move by their rounding.
        assert!(f.history().windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-6)));
    }
}

//! The pheromone updates after the ants of an iteration have walked: the improved colony's
//! global update on the best path (eqs. 12–13), the Ant System's evaporation and deposits.

use super::{Colony, Kernel};
use crate::grid::Grid;

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// Improved colony, eqs. (12)–(13): every point of the best path so far moves toward
    /// K / L_best. "So far" is since the last pheromone (re)initialisation: without
    /// [`ColonyConfig::restart_after`](super::ColonyConfig::restart_after), the whole run.
    pub(super) fn reinforce_best<const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) {
        self.reinforce_best_from(grid, || grid.start());
    }

    /// [`Self::reinforce_best`] for a best path that starts at `from()`. The start is asked
    /// for only when there is a best path and the body is inlined, so that the static run
    /// compiles exactly as it did before this variant (its instruction counts on the target
    /// are the README's: with the start computed first, 28 fewer per iteration on a
    /// Cortex-M4, which would have changed them).
    #[inline(always)]
    pub(super) fn reinforce_best_from<
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        from: impl FnOnce() -> u32,
    ) {
        if !self.has_epoch {
            return;
        }
        let delta = K::deposit_for(&self.consts, self.epoch_len);
        let mut at = from();
        self.global_at(at, delta);
        for m in 0..self.moves {
            let o = self.epoch_moves.get(m).copied().unwrap_or(0);
            at = grid.target(at, usize::from(o));
            self.global_at(at, delta);
        }
    }

    fn global_at(&mut self, g: u32, delta: K::Tau) {
        if let Some(t) = self.tau.get_mut(g as usize) {
            *t = K::global_update(&self.consts, *t, delta);
        }
    }

    /// Classic Ant System: evaporation on every point, then each ant deposits Q / L_k on
    /// the points of its own path.
    pub(super) fn evaporate_and_deposit<
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) {
        self.evaporate_and_deposit_from(grid, grid.start(), u64::MAX);
    }

    /// [`Self::evaporate_and_deposit`] for paths from `from`; only the ants whose bit is set
    /// in `finished` deposit (a timed ant that was dropped has no path to reward).
    pub(super) fn evaporate_and_deposit_from<
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        from: u32,
        finished: u64,
    ) {
        let points = (self.points as usize).min(P);
        for t in self.tau.iter_mut().take(points) {
            *t = K::evaporate(&self.consts, *t);
        }
        for a in 0..usize::from(self.config.ants).min(A) {
            if finished >> (a & 63) & 1 == 0 {
                continue;
            }
            let len = self.lens.get(a).copied().unwrap_or(K::LEN_ZERO);
            let delta = K::deposit_for(&self.consts, len);
            let mut at = from;
            self.deposit_at(at, delta);
            for m in 0..self.moves {
                let o = self
                    .paths
                    .get(a)
                    .and_then(|p| p.get(m))
                    .copied()
                    .unwrap_or(0);
                at = grid.target(at, usize::from(o));
                self.deposit_at(at, delta);
            }
        }
    }

    fn deposit_at(&mut self, g: u32, delta: K::Tau) {
        if let Some(t) = self.tau.get_mut(g as usize) {
            *t = K::add_deposit(&self.consts, *t, delta);
        }
    }
}

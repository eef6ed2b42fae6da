//! The bookkeeping every kind of iteration shares (static, arm and timed): whether a step
//! may run on this grid, the pheromone update, and what a finished iteration records.
//!
//! One place for it so the three steps cannot drift apart; each step adds only its walk
//! (and, for the static length objective, the stopping rule and the restart).

use super::{Algorithm, Colony, ColonyError, Kernel, Progress, State};
use crate::grid::Grid;
use rand_xoshiro::Xoshiro128PlusPlus;

/// What [`Colony::begin_iteration`] found.
pub(super) enum Begun {
    /// The run had already ended: the step reports this progress and walks nothing.
    Finished(Progress),
    /// The step may walk; the generator is the run's (hand it back with the walk's result).
    Walk(Xoshiro128PlusPlus),
}

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// Resets the run's best, epoch, restarts and iteration count, and marks it running.
    pub(super) fn reset_run(&mut self) {
        self.has_best = false;
        self.best_iter = 0;
        self.best_exact = 0.0;
        self.has_epoch = false;
        self.epoch_iter = 0;
        self.restarts = 0;
        self.iter = 0;
        self.state = State::Running;
    }

    /// Checks that the run is going and the grid is the one it started on (else it goes
    /// idle: its pheromone belongs to another grid), and takes the generator.
    #[inline(never)]
    pub(super) fn begin_iteration<
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Result<Begun, ColonyError> {
        match self.state {
            State::Idle => return Err(ColonyError::NotStarted),
            State::Done => return Ok(Begun::Finished(self.progress())),
            State::Running => {}
        }
        if grid.generation() != self.generation || grid.frame().is_none() {
            self.state = State::Idle;
            return Err(ColonyError::GridChanged);
        }
        self.rng
            .take()
            .map(Begun::Walk)
            .ok_or(ColonyError::NotStarted)
    }

    /// The pheromone update of the run's algorithm from the grid's start: the improved
    /// colony reinforces its best path; the classic one evaporates and every ant deposits.
    /// (`start` validated the configuration, which refuses `Optimal`.)
    #[inline(never)]
    pub(super) fn update_pheromone<
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) {
        if self.config.algorithm == Algorithm::Improved {
            self.reinforce_best(grid);
        } else {
            self.evaporate_and_deposit(grid);
        }
    }

    /// Records the best-so-far length in the history and counts the iteration; the run is
    /// done at its configured iteration count.
    #[inline(never)]
    pub(super) fn count_iteration(&mut self) {
        if let Some(h) = self.history.get_mut(self.iter as usize) {
            *h = self.best_exact;
        }
        self.iter += 1;
        if self.iter >= u32::from(self.config.iterations) {
            self.state = State::Done;
        }
    }
}

//! A timed iteration, whole ([`Colony::step_timed`]) or a slice of ants at a time
//! ([`Colony::step_timed_ants`]): the ants walk in order, each from the origin in time
//! (`timed.rs`), and after the last one the pheromone update of the run's algorithm. A slice
//! continues the iteration where the previous one stopped (the random stream and the local
//! pheromone updates run on in the same order), so an iteration cut into slices is the same
//! bits as one walked whole.

use super::iteration::Begun;
use super::walk::rule;
use super::wheel::Wheel;
use super::{Colony, ColonyError, Kernel, Progress, TimedAnts};
use super::{NB, NS};
use crate::grid::Grid;
use crate::law;
use crate::motion::Dynamic;
use rand_xoshiro::Xoshiro128PlusPlus;

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// One timed iteration: every ant walks from the origin in time (or is dropped), then
    /// the pheromone update of the run's algorithm from the origin.
    pub fn step_timed<D: Dynamic, const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        ants: &mut TimedAnts<A, N>,
    ) -> Result<Progress, ColonyError> {
        let done = self.step_timed_ants(grid, dynamic, ants, u8::MAX)?;
        Ok(done.unwrap_or_else(|| self.progress()))
    }

    /// Up to `most` (at least one) more ants of the current timed iteration; after its last
    /// ant the pheromone update, and `Some` of the progress. `None`: the iteration goes on at
    /// the next call. A finished run is `Some` at once.
    pub fn step_timed_ants<D: Dynamic, const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        ants: &mut TimedAnts<A, N>,
        most: u8,
    ) -> Result<Option<Progress>, ColonyError> {
        let t = dynamic.timing();
        let timed = t.count() != 0 && t.count() == grid.offsets().count();
        let mut rng = match self.begin_iteration(grid)? {
            Begun::Finished(progress) => return Ok(Some(progress)),
            Begun::Walk(rng) => rng,
        };
        if !timed {
            self.rng = Some(rng);
            return Err(ColonyError::NotTimed);
        }
        let count = usize::from(self.config.ants).min(A);
        let from = usize::from(ants.next);
        let to = count.min(from + usize::from(most.max(1)));
        let walked = self.walk_timed_range(grid, dynamic, &mut rng, ants, from, to);
        self.rng = Some(rng);
        if walked.is_err() || to >= count {
            ants.next = 0;
        } else {
            ants.next = to as u8;
            return walked.map(|()| None);
        }
        walked?;
        if self.config.algorithm == super::Algorithm::Improved {
            let origin = ants.origin;
            self.reinforce_best_from(grid, || origin);
        } else {
            self.evaporate_and_deposit_from(grid, ants.origin, ants.finished);
        }
        self.count_iteration();
        Ok(Some(self.progress()))
    }

    /// Ants `from..to` of the iteration walk (the first one clears the iteration's counts).
    fn walk_timed_range<D: Dynamic, const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        rng: &mut Xoshiro128PlusPlus,
        ants: &mut TimedAnts<A, N>,
        from: usize,
        to: usize,
    ) -> Result<(), ColonyError> {
        let mut wheel = Wheel::<K>::new();
        let rule = self.rule();
        let t = *dynamic.timing();
        let t0 = t.at(ants.start);
        if from == 0 {
            ants.finished = 0;
            ants.dropped = 0;
        }
        for a in from..to {
            let arrival = match rule {
                rule::RATIO => self.walk_timed::<D, L, W, { NS }, { NB }, { rule::RATIO }>(
                    grid, dynamic, rng, a, &mut wheel, ants,
                ),
                rule::DETOUR => self.walk_timed::<D, L, W, { NS }, { NB }, { rule::DETOUR }>(
                    grid, dynamic, rng, a, &mut wheel, ants,
                ),
                rule::BETA => self.walk_timed::<D, L, W, { NS }, { NB }, { rule::BETA }>(
                    grid, dynamic, rng, a, &mut wheel, ants,
                ),
                _ => self.walk_timed::<D, L, W, { NS }, { NB }, { rule::CLASSIC }>(
                    grid, dynamic, rng, a, &mut wheel, ants,
                ),
            }?;
            let Some(arrival) = arrival else {
                ants.dropped += 1;
                continue;
            };
            ants.finished |= 1 << (a & 63);
            let seconds = arrival - t0;
            if let Some(l) = self.lens.get_mut(a) {
                *l = K::world_len(grid.offsets(), seconds * t.speed() / law::PEAK);
            }
            if self.offer(a, |_| seconds) {
                if let Some(h) = ants.holds.get(a) {
                    ants.best_holds = *h;
                }
            }
        }
        Ok(())
    }
}

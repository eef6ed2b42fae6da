//! A timed colony as the loop's [`SlicePlanner`]: a fixed number of ants a slice
//! ([`Colony::step_timed_ants`]; the last slice of an iteration also updates the pheromone),
//! or a whole iteration a slice, cold ([`Colony::start_timed`]) or warm
//! ([`Colony::restart_timed`], pheromone and random stream kept).
//!
//! The loop's latency follows: a replan of `n` iterations of `a` ants, `k` ants a slice and
//! one slice a control period of `s` seconds is ready `n · ⌈a / k⌉ · s` after its update
//! ([`latency`]); `host-sim simulate` and the firmware both take that figure.

use super::slice::{Slice, SlicePlanner};
use crate::colony::{Colony, ColonyConfig, ColonyError, Kernel, TimedAnts, TimedConfig};
use crate::grid::Grid;
use crate::motion::Dynamic;

/// What a colony's slices keep between calls: the cold configuration and seed, the warm
/// iteration count, and the iterations left of the running plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColonyRun {
    /// The cold plan's configuration (its `iterations` are the cold plan's).
    pub config: ColonyConfig,
    /// The cold plan's seed.
    pub seed: u64,
    /// How the ants hold.
    pub timed: TimedConfig,
    /// Iterations of a warm replan.
    pub warm_iterations: u16,
    /// Ants a slice walks (0: a whole iteration a slice).
    pub ants_per_slice: u8,
    left: u16,
    dropped: u64,
}

impl ColonyRun {
    /// Cold plans of `config` from `seed`, warm replans of `warm_iterations`.
    pub const fn new(config: ColonyConfig, seed: u64, warm_iterations: u16) -> Self {
        ColonyRun {
            config,
            seed,
            timed: TimedConfig::DEFAULT,
            warm_iterations,
            ants_per_slice: 0,
            left: 0,
            dropped: 0,
        }
    }

    /// The same, `ants_per_slice` ants a slice (0: a whole iteration).
    pub const fn with_ants_per_slice(mut self, ants_per_slice: u8) -> Self {
        self.ants_per_slice = ants_per_slice;
        self
    }

    /// Ants dropped over every slice so far.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }
}

/// A colony, its timed ants and its run, lent to the loop for a call.
pub struct ColonySlices<
    'a,
    K: Kernel,
    const P: usize,
    const N: usize,
    const A: usize,
    const I: usize,
> {
    /// The colony (its pheromone is what a warm replan reuses).
    pub colony: &'a mut Colony<K, P, N, A, I>,
    /// Its timed ants.
    pub ants: &'a mut TimedAnts<A, N>,
    /// What the slices keep between calls.
    pub run: &'a mut ColonyRun,
}

impl<
    K,
    D,
    const P: usize,
    const L: usize,
    const W: usize,
    const N: usize,
    const A: usize,
    const I: usize,
    const M: usize,
> SlicePlanner<Grid<P, L, W>, D, M> for ColonySlices<'_, K, P, N, A, I>
where
    K: Kernel,
    D: Dynamic,
{
    type Error = ColonyError;

    fn start_cold(
        &mut self,
        grid: &Grid<P, L, W>,
        origin: u32,
        start: u32,
    ) -> Result<(), ColonyError> {
        let r = &mut *self.run;
        r.left = 0;
        self.colony
            .start_timed(grid, &r.config, r.seed, &r.timed, self.ants, origin, start)?;
        r.left = r.config.iterations;
        Ok(())
    }

    fn start_warm(
        &mut self,
        grid: &Grid<P, L, W>,
        origin: u32,
        start: u32,
    ) -> Result<(), ColonyError> {
        let r = &mut *self.run;
        r.left = 0;
        self.colony
            .restart_timed(grid, self.ants, origin, start, r.warm_iterations)?;
        r.left = r.warm_iterations;
        Ok(())
    }

    /// The next `ants_per_slice` ants of the iteration (or all of it); the last iteration (by
    /// count, or when the colony says it is done) gives the best plan. A failed iteration
    /// ends the plan with nothing.
    fn slice(&mut self, grid: &Grid<P, L, W>, dynamic: &D) -> Slice<M> {
        let r = &mut *self.run;
        if r.left == 0 {
            return Slice::Done(None);
        }
        let most = match r.ants_per_slice {
            0 => u8::MAX,
            k => k,
        };
        match self.colony.step_timed_ants(grid, dynamic, self.ants, most) {
            Ok(None) => Slice::Running,
            Ok(Some(p)) => {
                r.dropped += u64::from(self.ants.dropped());
                r.left -= 1;
                if p.done || r.left == 0 {
                    r.left = 0;
                    Slice::Done(self.colony.best_timed(self.ants))
                } else {
                    Slice::Running
                }
            }
            Err(_) => {
                r.left = 0;
                Slice::Done(None)
            }
        }
    }
}

/// Seconds from an update until a replan of `iterations` iterations of `ants` ants is ready,
/// `ants_per_slice` ants a slice (0: a whole iteration) and one slice every `slice_seconds`.
pub fn latency(iterations: u16, ants: u16, ants_per_slice: u8, slice_seconds: f64) -> f64 {
    let slices = match ants_per_slice {
        0 => 1,
        k => ants.max(1).div_ceil(u16::from(k)),
    };
    f64::from(iterations) * f64::from(slices) * slice_seconds
}

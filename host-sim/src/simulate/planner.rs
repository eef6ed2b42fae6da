//! The planners of a simulation: a timed colony (cold at `t = 0`, warm at every update) or
//! the time-expanded optimum, behind one trait.

use spacearm_core::colony::{ColonyConfig, Kernel, TimedAnts, TimedConfig};
use spacearm_core::motion::{Movers, TimedPlan};
use spacearm_core::optimum::TimedOptimum;
use spacearm_core::reference::{HOST_ANTS, HOST_ITERATIONS, HOST_MOVES, HOST_POINTS, HostGrid};

/// The simulator's moving-obstacle capacity: the scene's, with the core's largest hulls.
pub type HostMovers =
    Movers<{ spacearm_core::scene::MAX_OBSTACLES }, { spacearm_core::geometry::MAX_FACES }>;

/// A plan at the host's capacity.
pub type HostPlan = TimedPlan<HOST_MOVES>;

/// What a simulation asks of its planner.
pub trait TimedPlanner {
    /// The plan made before `t = 0` (a full run).
    fn cold(
        &mut self,
        grid: &HostGrid,
        movers: &HostMovers,
        origin: u32,
        start: u32,
    ) -> Option<HostPlan>;
    /// A replan at an update (bounded work).
    fn warm(
        &mut self,
        grid: &HostGrid,
        movers: &HostMovers,
        origin: u32,
        start: u32,
    ) -> Option<HostPlan>;
    /// Ants dropped so far (0 for the optimum).
    fn dropped(&self) -> u64;
}

type HostColonyOf<K> =
    spacearm_core::colony::Colony<K, HOST_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS>;

/// A timed colony: the scene's configuration, seeded once; warm replans keep its pheromone.
pub struct ColonyPlanner<K: Kernel> {
    colony: Box<HostColonyOf<K>>,
    ants: Box<TimedAnts<HOST_ANTS, HOST_MOVES>>,
    config: ColonyConfig,
    seed: u64,
    warm_iterations: u16,
    dropped: u64,
}

impl<K: Kernel> ColonyPlanner<K> {
    /// A planner running `config` from `seed`, `warm_iterations` per replan.
    pub fn new(config: ColonyConfig, seed: u64, warm_iterations: u16) -> Self {
        ColonyPlanner {
            colony: Box::new(HostColonyOf::<K>::new()),
            ants: Box::new(TimedAnts::new()),
            config,
            seed,
            warm_iterations,
            dropped: 0,
        }
    }

    fn iterate(&mut self, grid: &HostGrid, movers: &HostMovers) -> Option<HostPlan> {
        for _ in 0..self.colony.config().iterations {
            let p = self.colony.step_timed(grid, movers, &mut self.ants).ok()?;
            self.dropped += u64::from(self.ants.dropped());
            if p.done {
                break;
            }
        }
        self.colony.best_timed(&self.ants)
    }
}

impl<K: Kernel> TimedPlanner for ColonyPlanner<K> {
    fn cold(
        &mut self,
        grid: &HostGrid,
        movers: &HostMovers,
        origin: u32,
        start: u32,
    ) -> Option<HostPlan> {
        let timed = TimedConfig::DEFAULT;
        let c = &mut self.colony;
        c.start_timed(
            grid,
            &self.config,
            self.seed,
            &timed,
            &mut self.ants,
            origin,
            start,
        )
        .ok()?;
        self.iterate(grid, movers)
    }

    fn warm(
        &mut self,
        grid: &HostGrid,
        movers: &HostMovers,
        origin: u32,
        start: u32,
    ) -> Option<HostPlan> {
        let n = self.warm_iterations;
        if self
            .colony
            .restart_timed(grid, &mut self.ants, origin, start, n)
            .is_err()
        {
            // Never started (or refused): plan cold from here.
            return self.cold(grid, movers, origin, start);
        }
        self.iterate(grid, movers)
    }

    fn dropped(&self) -> u64 {
        self.dropped
    }
}

/// The time-expanded optimum at every plan (host only: its scratch is live × horizon bits).
pub struct OptimalPlanner {
    bits: Vec<u32>,
    horizon: u32,
}

impl OptimalPlanner {
    /// Scratch for `live` points over `horizon` buckets.
    pub fn new(live: u32, horizon: u32) -> Self {
        OptimalPlanner {
            bits: vec![0; TimedOptimum::words_for(live as usize, horizon as usize)],
            horizon,
        }
    }
}

impl TimedPlanner for OptimalPlanner {
    fn cold(
        &mut self,
        grid: &HostGrid,
        movers: &HostMovers,
        origin: u32,
        start: u32,
    ) -> Option<HostPlan> {
        let mut dp = TimedOptimum::new(&mut self.bits);
        dp.solve(grid, movers, origin, start, self.horizon)
            .ok()
            .map(|(p, _)| p)
    }

    fn warm(
        &mut self,
        grid: &HostGrid,
        movers: &HostMovers,
        origin: u32,
        start: u32,
    ) -> Option<HostPlan> {
        self.cold(grid, movers, origin, start)
    }

    fn dropped(&self) -> u64 {
        0
    }
}

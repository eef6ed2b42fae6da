//! The planners of a simulation: a timed colony (cold at `t = 0`, warm at every update, one
//! iteration a slice: the core's [`ColonySlices`]) or the time-expanded optimum (the whole
//! solve in one slice), as the core loop's [`SlicePlanner`]s.

use spacearm_core::colony::{ColonyConfig, Kernel, TimedAnts};
use spacearm_core::motion::{Movers, TimedPlan};
use spacearm_core::optimum::TimedOptimum;
use spacearm_core::reference::{HOST_ANTS, HOST_ITERATIONS, HOST_MOVES, HOST_POINTS, HostGrid};
use spacearm_core::replan::{ColonyRun, ColonySlices, Slice, SlicePlanner};

/// The simulator's moving-obstacle capacity: the scene's, with the core's largest hulls.
pub type HostMovers =
    Movers<{ spacearm_core::scene::MAX_OBSTACLES }, { spacearm_core::geometry::MAX_FACES }>;

/// A plan at the host's capacity.
pub type HostPlan = TimedPlan<HOST_MOVES>;

/// What a simulation asks of its planner: the core loop's slices (a plan that cannot start
/// says only that), and the ants it dropped.
pub trait TimedPlanner: SlicePlanner<HostGrid, HostMovers, HOST_MOVES, Error = ()> {
    /// Ants dropped so far (0 for the optimum).
    fn dropped(&self) -> u64;
}

type HostColonyOf<K> =
    spacearm_core::colony::Colony<K, HOST_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS>;

/// A timed colony: the scene's configuration, seeded once; warm replans keep its pheromone.
pub struct ColonyPlanner<K: Kernel> {
    colony: Box<HostColonyOf<K>>,
    ants: Box<TimedAnts<HOST_ANTS, HOST_MOVES>>,
    run: ColonyRun,
}

impl<K: Kernel> ColonyPlanner<K> {
    /// A planner running `config` from `seed`, `warm_iterations` per replan,
    /// `ants_per_slice` ants a slice (0: a whole iteration).
    pub fn new(config: ColonyConfig, seed: u64, warm_iterations: u16, ants_per_slice: u8) -> Self {
        ColonyPlanner {
            colony: Box::new(HostColonyOf::<K>::new()),
            ants: Box::new(TimedAnts::new()),
            run: ColonyRun::new(config, seed, warm_iterations).with_ants_per_slice(ants_per_slice),
        }
    }

    fn slices(
        &mut self,
    ) -> ColonySlices<'_, K, HOST_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS> {
        ColonySlices {
            colony: &mut self.colony,
            ants: &mut self.ants,
            run: &mut self.run,
        }
    }
}

impl<K: Kernel> SlicePlanner<HostGrid, HostMovers, HOST_MOVES> for ColonyPlanner<K> {
    type Error = ();

    fn start_cold(&mut self, grid: &HostGrid, origin: u32, start: u32) -> Result<(), ()> {
        let mut s = self.slices();
        SlicePlanner::<_, HostMovers, HOST_MOVES>::start_cold(&mut s, grid, origin, start)
            .map_err(|_| ())
    }

    fn start_warm(&mut self, grid: &HostGrid, origin: u32, start: u32) -> Result<(), ()> {
        let mut s = self.slices();
        SlicePlanner::<_, HostMovers, HOST_MOVES>::start_warm(&mut s, grid, origin, start)
            .map_err(|_| ())
    }

    fn slice(&mut self, grid: &HostGrid, movers: &HostMovers) -> Slice<HOST_MOVES> {
        self.slices().slice(grid, movers)
    }
}

impl<K: Kernel> TimedPlanner for ColonyPlanner<K> {
    fn dropped(&self) -> u64 {
        self.run.dropped()
    }
}

/// The time-expanded optimum at every plan (host only: its scratch is live × horizon bits).
pub struct OptimalPlanner {
    bits: Vec<u32>,
    horizon: u32,
    /// The plan to make: origin and start bucket.
    from: (u32, u32),
}

impl OptimalPlanner {
    /// Scratch for `live` points over `horizon` buckets.
    pub fn new(live: u32, horizon: u32) -> Self {
        OptimalPlanner {
            bits: vec![0; TimedOptimum::words_for(live as usize, horizon as usize)],
            horizon,
            from: (0, 0),
        }
    }
}

impl SlicePlanner<HostGrid, HostMovers, HOST_MOVES> for OptimalPlanner {
    type Error = ();

    fn start_cold(&mut self, _grid: &HostGrid, origin: u32, start: u32) -> Result<(), ()> {
        self.from = (origin, start);
        Ok(())
    }

    /// The optimum keeps nothing between plans: a replan is a cold plan.
    fn start_warm(&mut self, grid: &HostGrid, origin: u32, start: u32) -> Result<(), ()> {
        SlicePlanner::<_, HostMovers, HOST_MOVES>::start_cold(self, grid, origin, start)
    }

    /// The whole solve.
    fn slice(&mut self, grid: &HostGrid, movers: &HostMovers) -> Slice<HOST_MOVES> {
        let mut dp = TimedOptimum::new(&mut self.bits);
        let (origin, start) = self.from;
        Slice::Done(
            dp.solve(grid, movers, origin, start, self.horizon)
                .ok()
                .map(|(p, _)| p),
        )
    }
}

impl TimedPlanner for OptimalPlanner {
    fn dropped(&self) -> u64 {
        0
    }
}

//! The replanning planner (SPEC §8, issue 18) behind the control loop's
//! [`StepPlanner`](crate::planner::StepPlanner): the mover updates that arrive over the link
//! ([`MoverUpdate`](crate::protocol::MoverUpdate)) drive the core's step-wise closed loop ([`Session`]), and the warm
//! replan that each update starts runs one colony iteration per control period
//! ([`StepPlanner::step`](crate::planner::StepPlanner::step)) while the committed motion
//! executes.
//!
//! The loop is the core's, the one `host-sim simulate` drives too
//! (`spacearm_core::replan::Session`, its module docs say what an update, a start and a
//! step do), here on the target's capacities with the colony as its
//! [`SlicePlanner`](spacearm_core::replan::SlicePlanner) ([`ColonySlices`]): for the same
//! updates the executed motion is the host's to the bit. This module adds what belongs to
//! the link: the scene and the moving obstacles' shapes, the start request's preset and
//! seed, the errors of the protocol and the waypoints reply.
//!
//! The loop's latency is the replan's slices, one per control period ([`CONTROL_PERIOD_S`]):
//! `warm_iterations` of them, or `warm_iterations · ⌈ants / ants_per_period⌉` when a period
//! walks `ants_per_period` ants ([`ReplanConfig`]). The cut lets the new plan depart only
//! after it, so a replan is always ready in time unless updates come faster than that.

use spacearm_core::colony::{ColonyConfig, Fixed, TimedAnts};
use spacearm_core::geometry::{ConvexPolyhedron, Vec3};
use spacearm_core::motion::{Dynamic, Movers, TimedPlan, Waypoint};
use spacearm_core::reference::{SMALL_ANTS, SMALL_MOVES, SmallGrid};
use spacearm_core::replan::{
    ColonyRun, ColonySlices, LoopConfig, LoopStats, Phase, Session, SessionError, latency,
};

pub use spacearm_core::replan::Outcome;

use crate::capacity::{MOVER_FACES, MOVERS};
use crate::core_planner::{CorePlanner, PlanError};
use crate::protocol::PlanRequest;

/// Seconds of one control period: one colony iteration each (host-sim's
/// `ITERATION_SECONDS`).
pub const CONTROL_PERIOD_S: f64 = 0.01;

/// The moving obstacles the loop tracks.
pub type ReplanMovers = Movers<MOVERS, MOVER_FACES>;
/// The timed ants.
pub type ReplanAnts = TimedAnts<SMALL_ANTS, SMALL_MOVES>;
/// A timed plan at the target's capacity.
pub type ReplanPlan = TimedPlan<SMALL_MOVES>;

/// The large part of the loop's state besides the static planner (about 2 KB): build it
/// inside a `static`.
pub struct ReplanState {
    ants: ReplanAnts,
    movers: ReplanMovers,
}

impl ReplanState {
    /// Empty.
    pub const fn new() -> Self {
        ReplanState {
            ants: TimedAnts::new(),
            movers: Movers::new(),
        }
    }
}

impl Default for ReplanState {
    fn default() -> Self {
        Self::new()
    }
}

/// The loop's numbers (the scene's `[motion]`, `[replan]` and `[aco] iterations`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplanConfig {
    /// End-effector speed (`[motion] speed`).
    pub speed: f64,
    /// Period, latency and surprise guard of the closed loop.
    pub loop_config: LoopConfig,
    /// Iterations of the cold plan (`[aco] iterations`).
    pub cold_iterations: u16,
    /// Iterations of a warm replan (`[replan] iterations`).
    pub warm_iterations: u16,
    /// Ants of an iteration (the start request's preset must have as many).
    pub ants: u16,
    /// Ants a control period walks (`[replan] ants_per_period`; 0: a whole iteration).
    pub ants_per_period: u8,
}

impl ReplanConfig {
    /// Checks every number; the latency is the replan's slices, one per control period
    /// (`spacearm_core::replan::latency`: `warm_iterations · ⌈ants / ants_per_period⌉`
    /// periods).
    pub fn new_checked(
        speed: f64,
        period: f64,
        surprise: f64,
        (cold_iterations, warm_iterations): (u16, u16),
        (ants, ants_per_period): (u16, u8),
    ) -> Result<Self, PlanError> {
        let bad = PlanError::Motion;
        if !(speed.is_finite() && speed > 0.0) {
            return Err(bad(spacearm_core::motion::MotionError::BadSpeed));
        }
        if cold_iterations == 0 || warm_iterations == 0 || ants == 0 {
            return Err(PlanError::Unsupported);
        }
        let latency = latency(warm_iterations, ants, ants_per_period, CONTROL_PERIOD_S);
        let loop_config = LoopConfig::new_checked(period, latency, surprise).map_err(bad)?;
        Ok(ReplanConfig {
            speed,
            loop_config,
            cold_iterations,
            warm_iterations,
            ants,
            ants_per_period,
        })
    }
}

/// The replanning planner: the static planner's grid and colony, the loop's state and the
/// core's closed loop.
pub struct ReplanPlanner<'a> {
    core: &'a mut CorePlanner<Fixed>,
    state: &'a mut ReplanState,
    config: ReplanConfig,
    session: Session<SMALL_MOVES>,
    /// Whether the moving obstacles are bound to the loaded scene's grid.
    bound: bool,
    request: PlanRequest,
    run: ColonyRun,
}

impl<'a> ReplanPlanner<'a> {
    /// The loop over `core` (whatever scene it holds) and `state`.
    pub fn new(
        core: &'a mut CorePlanner<Fixed>,
        state: &'a mut ReplanState,
        config: ReplanConfig,
    ) -> Self {
        state.movers.clear();
        ReplanPlanner {
            core,
            state,
            config,
            session: Session::new(config.loop_config),
            bound: false,
            request: PlanRequest::ZERO,
            run: ColonyRun::new(ColonyConfig::IDLE, 0, config.warm_iterations)
                .with_ants_per_slice(config.ants_per_period),
        }
    }

    /// Binds the moving obstacles (their hulls at `t = 0`, already inflated by the scene's
    /// clearance) to the loaded scene's grid; the loop starts afresh. Mover updates then
    /// carry their states in this order.
    pub fn bind_movers<const V: usize, const F: usize>(
        &mut self,
        hulls: &[ConvexPolyhedron<V, F>],
    ) -> Result<(), PlanError> {
        let speed = self.config.speed;
        let (grid, _) = self.core.grid_and_colony()?;
        let m = &mut self.state.movers;
        m.bind(grid, speed).map_err(PlanError::Motion)?;
        for h in hulls {
            if let Err(e) = m.push(h) {
                m.clear();
                return Err(PlanError::Motion(e));
            }
        }
        self.reset(true);
        Ok(())
    }

    /// A fresh loop (`bound`: with the moving obstacles bound).
    fn reset(&mut self, bound: bool) {
        self.session = Session::new(self.config.loop_config);
        self.bound = bound;
    }

    /// The grid of the loaded scene.
    pub fn grid(&self) -> &SmallGrid {
        self.core.grid()
    }

    /// What the latest finished plan or replan did (`None` before the cold plan).
    pub fn outcome(&self) -> Option<Outcome> {
        self.session.outcome()
    }

    /// Replans abandoned because the next update came first.
    pub fn unfinished(&self) -> u32 {
        self.session.unfinished()
    }

    /// The closed loop's counts.
    pub fn stats(&self) -> LoopStats {
        self.session.stats()
    }

    /// Whether the arm is on its last move (updates change nothing any more).
    pub fn is_finished(&self) -> bool {
        self.session.phase() == Phase::Finished
    }

    /// The executed motion so far and the rest of the current plan (start first), and the
    /// digest of all of it (`LogHash`: `host-sim simulate`'s `executed_hash` at the end).
    pub fn executed(&self, each: impl FnMut(&Waypoint)) -> u64 {
        let timing = self.state.movers.timing();
        self.session.executed(self.core.grid(), timing, each)
    }

    /// The current plan's length (f32 of the f64 sum), each waypoint given to `each`.
    fn plan_length(&self, mut each: impl FnMut([f32; 3])) -> Option<f32> {
        let c = self.session.closed()?;
        let grid = self.core.grid();
        let mut length = 0.0;
        let mut prev: Option<Vec3> = None;
        for w in c.plan().waypoints(grid, self.state.movers.timing()) {
            let p = grid.world(w.point);
            if let Some(q) = prev {
                length += (p - q).norm();
            }
            prev = Some(p);
            each([p.x as f32, p.y as f32, p.z as f32]);
        }
        Some(length as f32)
    }

    /// The parts of the planner one call of the core's loop borrows: the grid, the moving
    /// obstacles, the colony as the loop's slice planner, and the loop.
    fn parts(&mut self) -> Result<Parts<'_>, PlanError> {
        let (grid, colony) = self.core.grid_and_colony()?;
        let s = &mut *self.state;
        let slices = ColonySlices {
            colony,
            ants: &mut s.ants,
            run: &mut self.run,
        };
        Ok((grid, &mut s.movers, slices, &mut self.session))
    }
}

type Parts<'p> = (
    &'p SmallGrid,
    &'p mut ReplanMovers,
    ColonySlices<
        'p,
        Fixed,
        { spacearm_core::reference::SMALL_POINTS },
        SMALL_MOVES,
        SMALL_ANTS,
        { spacearm_core::reference::SMALL_ITERATIONS },
    >,
    &'p mut Session<SMALL_MOVES>,
);

/// The loop's refusal as the planner's.
fn refused(e: SessionError) -> PlanError {
    match e {
        SessionError::Motion(m) => PlanError::Motion(m),
        _ => PlanError::NotRunning,
    }
}

mod step;

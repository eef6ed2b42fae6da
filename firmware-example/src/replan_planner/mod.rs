//! The replanning planner (SPEC §8, issue 18) behind the control loop's
//! [`StepPlanner`](crate::planner::StepPlanner): the mover updates that arrive over the link
//! ([`MoverUpdate`]) drive the core's closed loop ([`Closed`]), and the warm replan that each
//! update starts runs one colony iteration per control period
//! ([`StepPlanner::step`](crate::planner::StepPlanner::step)) while the committed motion
//! executes.
//!
//! The sequence of core calls is `host-sim simulate`'s (`host-sim/src/simulate/mod.rs`), so
//! for the same updates the executed motion is the host's to the bit:
//!
//! - an update before the first plan: the prediction (and its surprise guard up to the next
//!   update); a start (`StartPlan`) then runs the cold timed plan from the start at `t = 0`,
//!   `cold_iterations` periods;
//! - an update after it: the cut (the unit in progress and what departs before the replan is
//!   ready is committed and enters the executed digest), the warm restart from the cut's end,
//!   then `warm_iterations` periods; the last one adopts the result ([`Closed::adopt`]: the
//!   new plan, the previous one, or a hold);
//! - an update that arrives before the replan of the previous one is done: that replan is
//!   abandoned and the loop falls back as if it had found nothing (the rest of the previous
//!   plan if still safe, else a hold), counted in [`ReplanPlanner::unfinished`] and reported
//!   as [`Outcome::Unfinished`]; then the new update is taken as usual.
//!
//! The loop's latency is `warm_iterations` control periods ([`CONTROL_PERIOD_S`]): the cut
//! lets the new plan depart only after it, so a replan that runs one iteration per period
//! is always ready in time unless updates come faster than that.

use spacearm_core::colony::{Fixed, TimedAnts};
use spacearm_core::geometry::{ConvexPolyhedron, Vec3};
use spacearm_core::motion::{Dynamic, Movers, TimedPlan, Waypoint};
use spacearm_core::reference::{SMALL_ANTS, SMALL_MOVES, SmallGrid};
use spacearm_core::replan::{Adopted, Closed, LogHash, LoopConfig, LoopStats};

use crate::capacity::{MOVER_FACES, MOVERS};
use crate::core_planner::{CorePlanner, PlanError};
use crate::protocol::{MoverUpdate, PlanRequest};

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
}

impl ReplanConfig {
    /// Checks every number; the latency is `warm_iterations` control periods.
    pub fn new_checked(
        speed: f64,
        period: f64,
        surprise: f64,
        cold_iterations: u16,
        warm_iterations: u16,
    ) -> Result<Self, PlanError> {
        let bad = PlanError::Motion;
        if !(speed.is_finite() && speed > 0.0) {
            return Err(bad(spacearm_core::motion::MotionError::BadSpeed));
        }
        if cold_iterations == 0 || warm_iterations == 0 {
            return Err(PlanError::Unsupported);
        }
        let latency = f64::from(warm_iterations) * CONTROL_PERIOD_S;
        let loop_config = LoopConfig::new_checked(period, latency, surprise).map_err(bad)?;
        Ok(ReplanConfig {
            speed,
            loop_config,
            cold_iterations,
            warm_iterations,
        })
    }
}

/// What the latest finished plan or replan did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The cold plan: found a plan, or none (the arm holds at the start).
    Cold(bool),
    /// A replan adopted as [`Closed::adopt`] says.
    Replan(Adopted),
    /// A replan not done when the next update came: abandoned, and the loop fell back as
    /// [`Closed::adopt`] says (kept the previous plan or held).
    Unfinished(Adopted),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// No scene, or no moving obstacles bound yet.
    Idle,
    /// Scene and movers ready, no plan yet.
    Loaded,
    Cold,
    Replanning,
    /// A plan is being executed, nothing is being planned.
    Executing,
    /// The arm is on its last move: nothing is left to replan.
    Finished,
    /// The cold plan could not start.
    Failed,
}

/// The replanning planner: the static planner's grid and colony, the loop's state and the
/// core's closed loop.
pub struct ReplanPlanner<'a> {
    core: &'a mut CorePlanner<Fixed>,
    state: &'a mut ReplanState,
    config: ReplanConfig,
    closed: Option<Closed<SMALL_MOVES>>,
    phase: Phase,
    request: PlanRequest,
    /// Iterations the running plan may still take.
    left: u16,
    /// Time of the latest accepted update.
    last_update: Option<f64>,
    log: LogHash,
    outcome: Option<Outcome>,
    unfinished: u32,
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
            closed: None,
            phase: Phase::Idle,
            request: PlanRequest::ZERO,
            left: 0,
            last_update: None,
            log: LogHash::new(),
            outcome: None,
            unfinished: 0,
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
        self.reset(Phase::Loaded);
        Ok(())
    }

    fn reset(&mut self, phase: Phase) {
        self.closed = None;
        self.phase = phase;
        self.left = 0;
        self.last_update = None;
        self.log = LogHash::new();
        self.outcome = None;
        self.unfinished = 0;
    }

    /// The grid of the loaded scene.
    pub fn grid(&self) -> &SmallGrid {
        self.core.grid()
    }

    /// What the latest finished plan or replan did (`None` before the cold plan).
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// Replans abandoned because the next update came first.
    pub fn unfinished(&self) -> u32 {
        self.unfinished
    }

    /// The closed loop's counts.
    pub fn stats(&self) -> LoopStats {
        self.closed.as_ref().map(Closed::stats).unwrap_or_default()
    }

    /// Whether the arm is on its last move (updates change nothing any more).
    pub fn is_finished(&self) -> bool {
        self.phase == Phase::Finished
    }

    /// The executed motion so far and the rest of the current plan (start first), and the
    /// digest of all of it (`LogHash`: `host-sim simulate`'s `executed_hash` at the end).
    pub fn executed(&self, mut each: impl FnMut(&Waypoint)) -> u64 {
        let mut hash = self.log.clone();
        if let Some(c) = &self.closed {
            let grid = self.core.grid();
            for w in c.waypoints(grid, self.state.movers.timing()) {
                add(&mut hash, grid, &w);
                each(&w);
            }
        }
        hash.finish()
    }

    /// The current plan's length (f32 of the f64 sum), each waypoint given to `each`.
    fn plan_length(&self, mut each: impl FnMut([f32; 3])) -> Option<f32> {
        let c = self.closed.as_ref()?;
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

    /// The update's checks, before anything changes.
    fn check(&self, u: &MoverUpdate) -> Result<(), PlanError> {
        match self.phase {
            Phase::Idle => return Err(PlanError::NoScene),
            Phase::Cold => return Err(PlanError::NotRunning),
            _ => {}
        }
        if u.movers().len() != self.state.movers.len() {
            return Err(PlanError::Motion(
                spacearm_core::motion::MotionError::StateCount,
            ));
        }
        if self.last_update.is_some_and(|last| u.time() <= last) {
            return Err(PlanError::Motion(
                spacearm_core::motion::MotionError::BadTime,
            ));
        }
        Ok(())
    }

    /// A new cut at update `u` after the first plan: commits, logs, restarts warm.
    fn replan_at(&mut self, u: &MoverUpdate) -> Result<(), PlanError> {
        let cfg = self.config;
        let (grid, colony) = self.core.grid_and_colony()?;
        let s = &mut *self.state;
        let Some(closed) = self.closed.as_mut() else {
            return Err(PlanError::NotRunning);
        };
        let timing = *s.movers.timing();
        if self.phase == Phase::Replanning {
            self.unfinished += 1;
            self.outcome = Some(Outcome::Unfinished(closed.adopt(grid, &s.movers, None)));
        }
        let t = u.time();
        if closed.is_final(grid, &timing, t) {
            self.phase = Phase::Finished;
            return Ok(());
        }
        let motion = PlanError::Motion;
        s.movers.predict(t, u.movers()).map_err(motion)?;
        let before = closed.guard_before(&timing, t);
        let (growth, period) = (cfg.loop_config.surprise, cfg.loop_config.period);
        s.movers.guard(growth, before, period).map_err(motion)?;
        let Some(req) = closed.cut(grid, &s.movers, t) else {
            self.phase = Phase::Finished;
            return Ok(());
        };
        for w in closed.committed(grid, &timing) {
            add(&mut self.log, grid, &w);
        }
        let warm = cfg.warm_iterations;
        self.left = warm;
        self.phase = Phase::Replanning;
        if colony
            .restart_timed(grid, &mut s.ants, req.origin, req.start, warm)
            .is_err()
        {
            // Never started (or refused): plan cold from here, as host-sim does.
            self.left = cfg.cold_iterations;
            if step::start_cold(colony, grid, s, &cfg, &self.request, req.origin, req.start)
                .is_err()
            {
                self.left = 0;
            }
        }
        Ok(())
    }

    /// Ends the running plan: the cold plan starts the loop, a replan is adopted.
    fn finish(&mut self, plan: Option<ReplanPlan>) {
        let grid = self.core.grid();
        if self.phase == Phase::Cold {
            let found = plan.is_some();
            self.closed = Some(Closed::new(plan, grid.start(), self.config.loop_config));
            self.outcome = Some(Outcome::Cold(found));
        } else if let Some(c) = self.closed.as_mut() {
            let adopted = c.adopt(grid, &self.state.movers, plan.as_ref());
            self.outcome = Some(Outcome::Replan(adopted));
        }
        self.phase = Phase::Executing;
    }
}

fn add(hash: &mut LogHash, grid: &SmallGrid, w: &Waypoint) {
    let p = grid.world(w.point);
    hash.add(w.arrive, w.depart, [p.x, p.y, p.z]);
}

mod step;

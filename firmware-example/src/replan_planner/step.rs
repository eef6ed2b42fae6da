//! The [`StepPlanner`] side of the [`ReplanPlanner`]: what the control loop calls.

use heapless::Vec;
use spacearm_core::colony::{ColonyConfig, Fixed, TimedConfig};
use spacearm_core::motion::Dynamic;
use spacearm_core::reference::SmallGrid;

use super::{Phase, ReplanConfig, ReplanPlanner, ReplanState};
use crate::core_planner::{ColonyOf, PlanError};
use crate::planner::StepPlanner;
use crate::protocol::{MAX_WAYPOINTS, MoverUpdate, PlanRequest, PlanState, SceneMsg};

/// Starts a cold timed plan of the request's preset from `origin` at bucket `start`.
pub(super) fn start_cold(
    colony: &mut ColonyOf<Fixed>,
    grid: &SmallGrid,
    s: &mut ReplanState,
    cfg: &ReplanConfig,
    req: &PlanRequest,
    origin: u32,
    start: u32,
) -> Result<(), PlanError> {
    let mut config = ColonyConfig::for_algorithm(req.algorithm, req.preset);
    config.iterations = cfg.cold_iterations;
    let timed = TimedConfig::DEFAULT;
    colony
        .start_timed(grid, &config, req.seed, &timed, &mut s.ants, origin, start)
        .map_err(PlanError::Colony)
}

impl StepPlanner for ReplanPlanner<'_> {
    type Error = PlanError;

    /// Loads a scene; the moving obstacles must be bound again ([`Self::bind_movers`]).
    fn load_scene(&mut self, scene: &SceneMsg) -> Result<(), PlanError> {
        self.core.load_scene(scene)?;
        self.state.movers.clear();
        self.reset(Phase::Idle);
        Ok(())
    }

    /// The cold plan, from the start at `t = 0` against the latest update's prediction.
    fn start(&mut self, request: &PlanRequest) -> Result<(), PlanError> {
        if !matches!(self.phase, Phase::Loaded | Phase::Failed) || self.last_update.is_none() {
            return Err(PlanError::NotRunning);
        }
        if !request.algorithm.is_colony() {
            return Err(PlanError::Unsupported);
        }
        let cfg = self.config;
        let (grid, colony) = self.core.grid_and_colony()?;
        let origin = grid.start();
        match start_cold(colony, grid, self.state, &cfg, request, origin, 0) {
            Ok(()) => {
                self.request = *request;
                self.left = cfg.cold_iterations;
                self.phase = Phase::Cold;
                Ok(())
            }
            Err(e) => {
                self.phase = Phase::Failed;
                Err(e)
            }
        }
    }

    /// The mover update: a prediction before the first plan, a cut and a warm restart after
    /// it (see the module docs). A refused update changes nothing.
    fn update_movers(&mut self, u: &MoverUpdate) -> Result<(), PlanError> {
        self.check(u)?;
        if self.closed.is_none() {
            let cfg = self.config.loop_config;
            let m = &mut self.state.movers;
            m.predict(u.time(), u.movers()).map_err(PlanError::Motion)?;
            let before = m.timing().bucket_at_or_after(u.time() + cfg.period);
            m.guard(cfg.surprise, before, cfg.period)
                .map_err(PlanError::Motion)?;
        } else if self.phase != Phase::Finished {
            self.replan_at(u)?;
        }
        self.last_update = Some(u.time());
        Ok(())
    }

    /// One colony iteration of the cold plan or the running replan; the last one ends it.
    fn step(&mut self) -> Result<bool, PlanError> {
        if !matches!(self.phase, Phase::Cold | Phase::Replanning) {
            return Err(PlanError::NotRunning);
        }
        if self.left == 0 {
            // The fallback cold start failed: nothing to offer.
            self.finish(None);
            return Ok(true);
        }
        let (grid, colony) = self.core.grid_and_colony()?;
        let s = &mut *self.state;
        let plan = match colony.step_timed(grid, &s.movers, &mut s.ants) {
            Ok(p) => {
                self.left -= 1;
                if !(p.done || self.left == 0) {
                    return Ok(false);
                }
                colony.best_timed(&s.ants)
            }
            Err(_) => None,
        };
        self.finish(plan);
        Ok(true)
    }

    fn best(&self, out: &mut Vec<[f32; 3], MAX_WAYPOINTS>) -> Option<f32> {
        out.clear();
        let mut full = false;
        let length = self.plan_length(|p| full |= out.push(p).is_err())?;
        (!full).then_some(length)
    }

    fn best_length(&self) -> Option<f32> {
        self.plan_length(|_| {})
    }

    /// The digest of the executed motion with the rest of the current plan.
    fn hash(&self) -> Option<u64> {
        self.closed.as_ref()?;
        Some(self.executed(|_| {}))
    }

    fn state(&self) -> PlanState {
        match self.phase {
            Phase::Idle => PlanState::Idle,
            Phase::Loaded => PlanState::SceneLoaded,
            Phase::Cold | Phase::Replanning => PlanState::Planning,
            Phase::Executing | Phase::Finished => PlanState::Done,
            Phase::Failed => PlanState::Failed,
        }
    }

    fn request(&self) -> Option<PlanRequest> {
        matches!(
            self.phase,
            Phase::Cold | Phase::Replanning | Phase::Executing | Phase::Finished | Phase::Failed
        )
        .then_some(self.request)
    }

    fn has_scene(&self) -> bool {
        self.core.has_scene()
    }
}

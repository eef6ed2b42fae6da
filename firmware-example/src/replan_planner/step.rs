//! The [`StepPlanner`] side of the [`ReplanPlanner`]: what the control loop calls, each
//! call one of the core loop's ([`Session`](spacearm_core::replan::Session)).

use heapless::Vec;
use spacearm_core::colony::ColonyConfig;
use spacearm_core::replan::Phase;

use super::{ReplanPlanner, refused};
use crate::core_planner::PlanError;
use crate::planner::StepPlanner;
use crate::protocol::{MAX_WAYPOINTS, MoverUpdate, PlanRequest, PlanState, SceneMsg};

impl StepPlanner for ReplanPlanner<'_> {
    type Error = PlanError;

    /// Loads a scene; the moving obstacles must be bound again ([`Self::bind_movers`]).
    fn load_scene(&mut self, scene: &SceneMsg) -> Result<(), PlanError> {
        self.core.load_scene(scene)?;
        self.state.movers.clear();
        self.reset(false);
        Ok(())
    }

    /// The cold plan of the request's preset and seed, from the start at `t = 0` against the
    /// latest update's prediction.
    fn start(&mut self, request: &PlanRequest) -> Result<(), PlanError> {
        let s = &self.session;
        let ready = matches!(s.phase(), Phase::Priming | Phase::Failed);
        if !self.bound || !ready || s.last_update().is_none() {
            return Err(PlanError::NotRunning);
        }
        if !request.algorithm.is_colony() {
            return Err(PlanError::Unsupported);
        }
        let mut config = ColonyConfig::for_algorithm(request.algorithm, request.preset);
        if config.ants != self.config.ants {
            // The loop's latency counts the configured ants' slices.
            return Err(PlanError::Unsupported);
        }
        config.iterations = self.config.cold_iterations;
        self.run.config = config;
        self.run.seed = request.seed;
        let (grid, movers, mut slices, session) = self.parts()?;
        match session
            .start(grid, movers, &mut slices, grid.start())
            .map_err(refused)?
        {
            Ok(()) => {
                self.request = *request;
                Ok(())
            }
            Err(e) => Err(PlanError::Colony(e)),
        }
    }

    /// The mover update: a prediction before the first plan, a cut and a warm restart after
    /// it (the core loop's). A refused update changes nothing.
    fn update_movers(&mut self, u: &MoverUpdate) -> Result<(), PlanError> {
        if !self.bound {
            return Err(PlanError::NoScene);
        }
        let (grid, movers, mut slices, session) = self.parts()?;
        session
            .update(grid, movers, &mut slices, u.time(), u.movers())
            .map_err(refused)?;
        Ok(())
    }

    /// One colony iteration of the cold plan or the running replan; the last one ends it.
    fn step(&mut self) -> Result<bool, PlanError> {
        let (grid, movers, mut slices, session) = self.parts()?;
        session.step(grid, movers, &mut slices).map_err(refused)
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
        self.session.closed()?;
        Some(self.executed(|_| {}))
    }

    fn state(&self) -> PlanState {
        if !self.bound {
            return PlanState::Idle;
        }
        match self.session.phase() {
            Phase::Priming => PlanState::SceneLoaded,
            Phase::Cold | Phase::Replanning => PlanState::Planning,
            Phase::Executing | Phase::Finished => PlanState::Done,
            _ => PlanState::Failed,
        }
    }

    fn request(&self) -> Option<PlanRequest> {
        (self.bound && self.session.phase() != Phase::Priming).then_some(self.request)
    }

    fn has_scene(&self) -> bool {
        self.core.has_scene()
    }
}

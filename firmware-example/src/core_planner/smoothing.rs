//! Smoothing a finished plan on the target (issue 8): the best grid path off the grid.

use spacearm_core::colony::Kernel;
use spacearm_core::smooth::{SmoothConfig, SmoothError, smooth};

use super::{CorePlanner, Phase, PlanError, SmoothedPath, Work};
use crate::capacity::{SCENE_OBSTACLES, SMOOTH_WAYPOINTS};
use crate::protocol::SceneMsg;

impl<K: Kernel> CorePlanner<K> {
    /// Smooths the finished plan's best path off the grid (`spacearm_core::smooth::smooth`
    /// with [`SmoothConfig::new`], the configuration `host-sim plan --smooth` uses) and
    /// returns it: [`Self::stage_smoothing`] then [`Self::smooth_staged`].
    ///
    /// `msg` must be the scene the planner holds (the last one loaded, e.g. the
    /// controller's [`crate::app::Controller::scene`]): the core scene is not kept after the
    /// grid build, so it is rebuilt in place in the work slot, which the colony occupies until
    /// then. This is one long call (not a control-loop slice), like `load_scene`.
    ///
    /// Smooths the **best path only**; `host-sim plan --smooth` on a colony run smooths its
    /// best 4 distinct ant paths and keeps the shortest.
    ///
    /// State afterwards, on success or error: the grid is kept, the work slot holds an idle
    /// colony, and the planner is `SceneLoaded` (ready for [`crate::StepPlanner::start`]);
    /// the plan's result is **gone** ([`crate::StepPlanner::best`] and
    /// [`crate::StepPlanner::hash`] return `None`), so send it first. Without a finished plan
    /// it returns [`PlanError::NoPlan`] and changes nothing.
    pub fn smooth_best(&mut self, msg: &SceneMsg) -> Result<SmoothedPath, PlanError> {
        self.stage_smoothing(msg)?;
        self.smooth_staged()
    }

    /// First half of [`Self::smooth_best`]: moves the best path's world points and the scene
    /// `msg` (rebuilt in place) into the work slot. The plan's result is gone from here on
    /// and the planner is `SceneLoaded`. Split out so that a caller can drop `msg` from its
    /// stack before the smoothing, as with [`Self::stage_scene`].
    #[inline(never)]
    pub fn stage_smoothing(&mut self, msg: &SceneMsg) -> Result<(), PlanError> {
        // The grid path (point indices, small), taken before the colony is overwritten; its
        // world points go into the work slot beside the scene.
        let path = self.best_path().ok_or(PlanError::NoPlan)?;
        if msg.obstacles.len() > SCENE_OBSTACLES {
            return Err(PlanError::TooManyObstacles);
        }
        // No `validate` here (its probe scene would be the deepest frame of the image): the
        // scene was validated when it was loaded, and `Scene::rebuild` checks it again in
        // place.
        self.phase = Phase::Loaded;
        self.commit_scene(msg, super::scene_params(msg), true)?;
        let Work::Smoothing(_, points) = &mut self.work else {
            self.fresh_colony();
            return Err(PlanError::NoScene);
        };
        for &g in path.points() {
            let w = self.grid.world(g);
            if points.push([w.x, w.y, w.z]).is_err() {
                self.fresh_colony();
                return Err(PlanError::Smooth(SmoothError::TooManyPoints));
            }
        }
        Ok(())
    }

    /// Second half of [`Self::smooth_best`]: smooths the staged path, then puts an idle
    /// colony into the work slot (planner `SceneLoaded`). [`PlanError::NoPlan`] if nothing is
    /// staged.
    pub fn smooth_staged(&mut self) -> Result<SmoothedPath, PlanError> {
        if !matches!(self.work, Work::Smoothing(..)) {
            return Err(PlanError::NoPlan);
        }
        let result = self.smooth_in_slot();
        self.fresh_colony();
        result
    }

    /// The smoothing itself, on the scene and path in the work slot. Not inlined, so its
    /// frame (the smoother's buffers) is not added to `commit_scene`'s path.
    #[inline(never)]
    fn smooth_in_slot(&self) -> Result<SmoothedPath, PlanError> {
        let Work::Smoothing(scene, points) = &self.work else {
            return Err(PlanError::NoScene);
        };
        smooth::<_, _, _, SMOOTH_WAYPOINTS>(scene, points, &SmoothConfig::new())
            .map_err(PlanError::Smooth)
    }
}

//! Loading a scene: validation without side effects, the scene rebuilt in place in the work
//! slot, the grid build.

use heapless::Vec;
use spacearm_core::colony::Kernel;
use spacearm_core::frame::Frame;
use spacearm_core::geometry::filter::SolidF32;
use spacearm_core::grid::{GridError, Heuristic};
use spacearm_core::reference::{SMALL_MOVES, SMALL_POINTS};
use spacearm_core::scene::{Scene, SceneError, SceneParams};

use super::{CorePlanner, Phase, PlanError, Work};
use crate::capacity::{OBSTACLE_VERTICES, PlannerScene, ProbeScene, SCENE_OBSTACLES};
use crate::decimal::widen;
use crate::protocol::{ObstacleMsg, SceneMsg};

/// One obstacle's vertices, widened (about 0.2 KB).
pub(super) type Vertices = Vec<[f64; 3], OBSTACLE_VERTICES>;

fn widen3(v: [f32; 3]) -> [f64; 3] {
    [widen(v[0]), widen(v[1]), widen(v[2])]
}

/// The core's scene numbers for a wire scene.
pub fn scene_params(msg: &SceneMsg) -> SceneParams {
    SceneParams {
        main_axis: msg.main_axis,
        bounds_min: widen3(msg.bounds_min),
        bounds_max: widen3(msg.bounds_max),
        spacing: widen3(msg.spacing),
        window: [u16::from(msg.window[0]), u16::from(msg.window[1])],
        clearance: widen(msg.clearance),
        start: widen3(msg.start),
        goal: widen3(msg.goal),
    }
}

pub(super) fn widen_vertices(o: &ObstacleMsg) -> Vertices {
    let mut out = Vertices::new();
    for v in &o.vertices {
        // Same capacity (OBSTACLE_VERTICES) on both sides: cannot fail.
        let _ = out.push(widen3(*v));
    }
    out
}

/// Validates a wire scene without keeping it (see `load_scene`) and returns its core
/// numbers (see [`validate_parts`]).
#[inline(never)]
fn validate(msg: &SceneMsg) -> Result<SceneParams, PlanError> {
    let params = scene_params(msg);
    validate_parts(&params, msg.obstacles.iter().map(widen_vertices))?;
    Ok(params)
}

/// Validates a scene's numbers and obstacles without keeping them: the numbers, endpoints
/// and frame with no obstacles, the grid size against the capacities, then each obstacle
/// alone. Hull and endpoint checks are per obstacle, so this covers the full scene's. The
/// probe is a [`ProbeScene`] (about 1.2 KB) rebuilt in place on the stack; not inlined, so it
/// is gone from the stack before the grid build runs.
#[inline(never)]
fn validate_parts<O: AsRef<[[f64; 3]]>>(
    params: &SceneParams,
    obstacles: impl ExactSizeIterator<Item = O>,
) -> Result<(), PlanError> {
    if obstacles.len() > SCENE_OBSTACLES {
        return Err(PlanError::TooManyObstacles);
    }
    let params = *params;
    let mut probe = ProbeScene::new();
    probe.rebuild(params, &[]).map_err(PlanError::Scene)?;
    let frame = Frame::new(probe.params()).map_err(|e| PlanError::Scene(e.into()))?;
    let moves = frame.dims()[0] as usize - 1;
    // A path has moves + 1 <= SMALL_MOVES + 1 = PATH_POINTS points: the wire carries them all.
    if frame.len() as usize > SMALL_POINTS || moves > SMALL_MOVES {
        return Err(PlanError::GridTooLarge);
    }
    for (i, o) in obstacles.enumerate() {
        if let Err(e) = probe.rebuild(params, &[o.as_ref()]) {
            // Report the obstacle's index in the whole scene.
            let i = u8::try_from(i).unwrap_or(u8::MAX);
            return Err(PlanError::Scene(match e {
                SceneError::Obstacle(_, h) => SceneError::Obstacle(i, h),
                SceneError::StartInObstacle(_) => SceneError::StartInObstacle(i),
                SceneError::GoalInObstacle(_) => SceneError::GoalInObstacle(i),
                other => other,
            }));
        }
    }
    Ok(())
}

impl<K: Kernel> CorePlanner<K> {
    /// First half of [`crate::StepPlanner::load_scene`]: validates `msg` without touching
    /// `self` (a refused scene changes nothing), then discards any plan and rebuilds the scene
    /// in place in the work slot. The grid is the previous one until [`Self::build_staged`];
    /// in between the planner has no scene. Split out so that a caller can drop `msg` (about
    /// 0.5 KB) from its stack before the grid build, the deepest call.
    pub fn stage_scene(&mut self, msg: &SceneMsg) -> Result<(), PlanError> {
        let params = validate(msg)?;
        // Cannot fail now (it passed the same checks above); if it somehow did, the slot
        // holds an idle colony and the planner has no scene.
        self.phase = Phase::NoScene;
        self.heuristic = msg.heuristic;
        self.commit_scene(msg, params, false)
    }

    /// [`Self::stage_scene`] for a scene given as the core's numbers (exact `f64`, not the
    /// wire's `f32`): the extra scenes compiled in ([`crate::scenes`]). The same checks, then
    /// the scene is rebuilt in place in the work slot; [`Self::build_staged`] builds its grid.
    pub fn stage_numbers(
        &mut self,
        params: &SceneParams,
        obstacles: &[&[[f64; 3]]],
        heuristic: Heuristic,
    ) -> Result<(), PlanError> {
        validate_parts(params, obstacles.iter())?;
        self.phase = Phase::NoScene;
        self.heuristic = heuristic;
        let Some(scene) = self.scene_slot(false) else {
            return Err(PlanError::Grid);
        };
        if let Err(e) = scene.rebuild(*params, obstacles) {
            self.fresh_colony();
            return Err(PlanError::Scene(e));
        }
        Ok(())
    }

    /// Second half of [`crate::StepPlanner::load_scene`]: builds the grid in place from the
    /// staged scene (the one long call), then puts an idle colony into the work slot.
    pub fn build_staged(&mut self) -> Result<(), PlanError> {
        if !matches!(self.work, Work::Scene(..)) {
            return Err(PlanError::NoScene);
        }
        self.phase = Phase::NoScene;
        let built = self.build_grid();
        self.fresh_colony();
        match built {
            Ok(()) => {}
            Err(GridError::TooManyLivePoints { .. }) => return Err(PlanError::TooManyLivePoints),
            Err(GridError::TooManyPoints { .. }) => return Err(PlanError::GridTooLarge),
            Err(_) => return Err(PlanError::Grid),
        }
        self.phase = Phase::Loaded;
        Ok(())
    }

    /// Puts the trivial scene (with an empty path if `smoothing`) into the work slot and
    /// returns it, to be rebuilt in place.
    #[inline(never)]
    fn scene_slot(&mut self, smoothing: bool) -> Option<&mut PlannerScene> {
        self.work = if smoothing {
            Work::Smoothing(Scene::new(), Vec::new())
        } else {
            Work::Scene(Scene::new(), [SolidF32::EMPTY; SCENE_OBSTACLES])
        };
        match &mut self.work {
            Work::Scene(s, _) | Work::Smoothing(s, _) => Some(s),
            Work::Colony(_) => None,
        }
    }

    /// Rebuilds the (validated) scene in place in the work slot (as [`Work::Smoothing`] if
    /// `smoothing`); on error the slot holds an idle colony again. Not inlined: the widened
    /// vertices of the obstacle being built (0.2 KB) leave the stack before the grid build.
    #[inline(never)]
    pub(super) fn commit_scene(
        &mut self,
        msg: &SceneMsg,
        params: SceneParams,
        smoothing: bool,
    ) -> Result<(), PlanError> {
        let n = msg.obstacles.len().min(SCENE_OBSTACLES);
        let Some(scene) = self.scene_slot(smoothing) else {
            return Err(PlanError::Grid);
        };
        // One obstacle's widened vertices at a time on the stack (0.2 KB), not all of them.
        let widened = |i: usize| {
            msg.obstacles
                .get(i)
                .map_or_else(Vertices::new, widen_vertices)
        };
        if let Err(e) = scene.rebuild_each(params, n, widened) {
            self.fresh_colony();
            return Err(PlanError::Scene(e));
        }
        Ok(())
    }

    /// Builds the grid from the scene in the work slot. Not inlined, so its frame (the
    /// core's build context) is not added to `load_scene`'s.
    #[inline(never)]
    fn build_grid(&mut self) -> Result<(), GridError> {
        let Work::Scene(scene, solids) = &mut self.work else {
            return Err(GridError::Scene(SceneError::GridTooLarge));
        };
        // `Heuristic::Detour` with the core's default sharpness λ, as `host-sim plan` builds
        // it.
        self.grid
            .build_in(scene, self.heuristic, solids)
            .map(|_| ())
    }
}

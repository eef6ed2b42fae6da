//! Glue between the checkers' raw scenes ([`crate::RawScene`]) and the core's types (used by
//! the test files only to *call* the planner; nothing the checker decides goes through here).

use crate::{Axis, P3, RawScene};
use spacearm_core::grid::{Grid, GridError, Heuristic};
use spacearm_core::path::GridPath;
use spacearm_core::reference::SmallGrid;
use spacearm_core::scene::{MainAxis, Scene, SceneError, SceneParams};

/// The core's parameter struct for a raw scene.
pub fn params(raw: &RawScene) -> SceneParams {
    SceneParams {
        main_axis: match raw.axis {
            Axis::X => MainAxis::X,
            Axis::StartGoal => MainAxis::StartGoal,
        },
        bounds_min: raw.min,
        bounds_max: raw.max,
        spacing: raw.spacing,
        window: raw.window,
        clearance: raw.clearance,
        start: raw.start,
        goal: raw.goal,
    }
}

/// `Scene::new_checked` on a raw scene.
pub fn scene(raw: &RawScene) -> Result<Scene, SceneError> {
    scene_of(raw)
}

/// [`scene`] with room for `O` obstacles.
pub fn scene_of<const O: usize>(raw: &RawScene) -> Result<Scene<O>, SceneError> {
    Scene::new_checked(params(raw), &raw.obstacle_slices())
}

/// Why a raw scene could not be planned on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BuildError {
    /// The scene was refused.
    Scene(SceneError),
    /// The grid was refused.
    Grid(GridError),
}

/// A validated scene and its [`SmallGrid`] (ratio heuristic), on the heap.
pub fn small_grid(raw: &RawScene) -> Result<(Scene, Box<SmallGrid>), BuildError> {
    let s = scene(raw).map_err(BuildError::Scene)?;
    let mut g = Box::new(SmallGrid::new());
    g.build(&s, Heuristic::Ratio).map_err(BuildError::Grid)?;
    Ok((s, g))
}

/// World points of a grid path, as plain triples.
pub fn world_points<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
    const M: usize,
>(
    grid: &Grid<P, L, W, S, B>,
    path: &GridPath<M>,
) -> Vec<P3> {
    path.points()
        .iter()
        .map(|&g| {
            let w = grid.world(g);
            [w.x, w.y, w.z]
        })
        .collect()
}

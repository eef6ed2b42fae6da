//! The planner path: a scene, a grid, the improved and the classic colony, the DP.

use super::{OBSTACLES, VERTICES};
use spacearm_core::colony::{ArmCosts, ColonyConfig, ColonyError};
use spacearm_core::grid::Heuristic;
use spacearm_core::reference::{SmallColony, SmallFloatColony, SmallGrid, SmallOptimum, SmallPath};
use spacearm_core::scene::{Scene, SceneParams};

/// Everything the planner path depends on: a scene, a heuristic, two colonies and a seed.
#[derive(Clone, Copy, Debug)]
pub struct PlannerInput {
    /// Scene numbers.
    pub params: SceneParams,
    /// Vertex slots of every obstacle.
    pub vertices: [[[f64; 3]; VERTICES]; OBSTACLES],
    /// How many of each obstacle's slots are used.
    pub vertex_counts: [usize; OBSTACLES],
    /// How many obstacles are used.
    pub obstacle_count: usize,
    /// 0 ratio, 1 product, anything else detour.
    pub heuristic: u8,
    /// Detour sharpness for [`SmallGrid::build_detour`].
    pub lambda: f64,
    /// Configuration of the improved colony.
    pub improved: ColonyConfig,
    /// Configuration of the classic colony.
    pub classic: ColonyConfig,
    /// Random seed.
    pub seed: u64,
    /// How many single steps to take before running to the end.
    pub steps: u32,
    /// The arm objective's table, the same entry for every live point: map, cost, weight
    /// per radian, length cap (`colony::ArmCosts`, as the firmware's `arm` image fills it).
    pub arm: ([f64; 9], f64, f64, f64),
}

/// The caller-owned planner state (about 150 KB with these capacities).
pub struct PlannerState {
    scene: Scene,
    grid: SmallGrid,
    fixed: SmallColony,
    float: SmallFloatColony,
    optimum: SmallOptimum,
    arm: ArmCosts<ARM_LIVE>,
}

/// Live-point capacity of the workload's arm table (the firmware's `arm` image's).
pub const ARM_LIVE: usize = 4096;

impl PlannerState {
    /// Empty state.
    pub const fn new() -> Self {
        PlannerState {
            scene: Scene::new(),
            grid: SmallGrid::new(),
            fixed: SmallColony::new(),
            float: SmallFloatColony::new(),
            optimum: SmallOptimum::new(),
            arm: ArmCosts::new(),
        }
    }
}

impl Default for PlannerState {
    fn default() -> Self {
        Self::new()
    }
}

/// What the planner path produced, folded so that nothing can be optimised away.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlannerOutput {
    /// Hash of the grid optimum (0 if none).
    pub optimum_hash: u64,
    /// Length of the grid optimum (0 if none).
    pub optimum_length: f64,
    /// Hash of the improved (fixed-point) colony's best path.
    pub improved_hash: u64,
    /// Hash of the classic (`f32`) colony's best path.
    pub classic_hash: u64,
    /// Sum of the optimum path's world coordinates.
    pub world_sum: f64,
    /// Error codes met on the way, one bit per stage.
    pub errors: u32,
}

fn colony_bit(e: ColonyError) -> u32 {
    match e {
        ColonyError::GridNotBuilt => 1 << 8,
        ColonyError::Unreachable => 1 << 9,
        ColonyError::GridChanged => 1 << 10,
        ColonyError::NotStarted => 1 << 11,
        ColonyError::Config(_) => 1 << 12,
        ColonyError::TooManyAnts => 1 << 13,
        ColonyError::TooManyIterations => 1 << 14,
        ColonyError::GridTooLarge => 1 << 15,
        _ => 1 << 16,
    }
}

/// Scene validation, grid build, both colonies (start, single steps, run) in both
/// kernels, the DP optimum, path hashes and world points.
pub fn planner(input: &PlannerInput, state: &mut PlannerState) -> PlannerOutput {
    let mut out = PlannerOutput::default();
    let mut slices: [&[[f64; 3]]; OBSTACLES] = [&[]; OBSTACLES];
    for ((slot, verts), &n) in slices
        .iter_mut()
        .zip(input.vertices.iter())
        .zip(input.vertex_counts.iter())
    {
        *slot = verts.get(..n).unwrap_or(verts);
    }
    let obstacles = slices.get(..input.obstacle_count).unwrap_or(&slices);
    if state.scene.rebuild(input.params, obstacles).is_err() {
        out.errors |= 1;
    }
    let built = match input.heuristic {
        0 => state.grid.build(&state.scene, Heuristic::Ratio),
        1 => state.grid.build(&state.scene, Heuristic::Product),
        _ => state.grid.build_detour(&state.scene, input.lambda),
    };
    if built.is_err() {
        out.errors |= 2;
    }
    let grid = &state.grid;

    match state
        .optimum
        .solve::<_, _, _, _, _, { spacearm_core::reference::SMALL_MOVES + 1 }>(grid)
    {
        Ok(path) => {
            let path: SmallPath = path;
            out.optimum_hash = path.hash(grid);
            out.optimum_length = path.length();
            for &g in path.points() {
                let p = grid.world(g);
                out.world_sum += p.x + p.y + p.z;
            }
        }
        Err(_) => out.errors |= 4,
    }

    match state.fixed.start(grid, &input.improved, input.seed) {
        Ok(()) => {
            for _ in 0..input.steps {
                if let Err(e) = state.fixed.step(grid) {
                    out.errors |= colony_bit(e);
                }
            }
            if let Err(e) = state.fixed.run(grid) {
                out.errors |= colony_bit(e);
            }
            if let Some(p) = state
                .fixed
                .best_path::<{ spacearm_core::reference::SMALL_MOVES + 1 }, _, _, _, _>(grid)
            {
                out.improved_hash = p.hash(grid);
            }
            out.world_sum += state.fixed.history().iter().sum::<f64>();
        }
        Err(e) => out.errors |= colony_bit(e),
    }

    // The arm objective: the table filled for the built grid, the fixed colony run under it.
    let (map, cost, weight, cap) = input.arm;
    if state.arm.begin(grid, weight).is_err() {
        out.errors |= 1 << 30;
    }
    for g in 0..grid.stats().points {
        if grid.is_live(g) && state.arm.set(grid, g, map, cost).is_err() {
            out.errors |= 1 << 31;
        }
    }
    if state.arm.set_length_cap(cap).is_err() {
        out.errors |= 1 << 29;
    }
    match state.fixed.start(grid, &input.improved, input.seed) {
        Ok(()) => {
            if let Err(e) = state.fixed.step_arm(grid, &state.arm) {
                out.errors |= colony_bit(e);
            }
            if let Err(e) = state.fixed.run_arm(grid, &state.arm) {
                out.errors |= colony_bit(e);
            }
            if let Some(b) = state.fixed.best() {
                out.world_sum += b.length;
            }
        }
        Err(e) => out.errors |= colony_bit(e),
    }

    match state.float.start(grid, &input.classic, input.seed) {
        Ok(()) => {
            for _ in 0..input.steps {
                if let Err(e) = state.float.step(grid) {
                    out.errors |= colony_bit(e) << 9;
                }
            }
            if let Err(e) = state.float.run(grid) {
                out.errors |= colony_bit(e) << 9;
            }
            if let Some(b) = state.float.best() {
                out.world_sum += b.length + f64::from(b.iteration);
            }
            if let Some(p) = state
                .float
                .best_path::<{ spacearm_core::reference::SMALL_MOVES + 1 }, _, _, _, _>(grid)
            {
                out.classic_hash = p.hash(grid);
            }
        }
        Err(e) => out.errors |= colony_bit(e) << 9,
    }
    out
}

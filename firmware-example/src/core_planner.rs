//! The real planner: `spacearm-core`'s grid and improved/classic colony behind
//! [`StepPlanner`].
//!
//! # Memory
//!
//! All state is one [`CorePlanner`] value (`const fn new()`, all zero bytes, so
//! a `static` holding it lands in `.bss`): a [`SmallGrid`] and one *work slot*
//! that holds either the colony or, only while [`StepPlanner::load_scene`]
//! runs, the validated core [`Scene`]. The two are never needed at the same
//! time (loading a scene discards any plan), and a `Scene` is large (about
//! 2.7 KB per obstacle with the core's hull capacity), so sharing the slot is
//! what keeps it off the 8 KB stack and the planner within 48 KB.
//!
//! # Slices
//!
//! * [`StepPlanner::load_scene`] is **one long call**: it validates the scene
//!   and builds the grid (free test of every point, segment tests of every
//!   move, reachability passes). It is the only unbounded-ish call and happens
//!   once per scene upload; on the paper scene it is measured separately in
//!   the README. It is not split: the core's `Grid::build` is a single call.
//! * [`StepPlanner::start`] validates the configuration and resets the
//!   pheromone (O(grid points)).
//! * [`StepPlanner::step`] is exactly one colony iteration (every ant walks
//!   start to goal, then the pheromone update): the bounded slice the control
//!   loop runs once per period.
//!
//! # Error contract
//!
//! Every check that can refuse a scene (numbers, obstacle hulls, endpoints
//! inside obstacles, grid size against the capacities) runs *before* anything
//! is changed, so a refused scene leaves the planner exactly as it was, as the
//! trait requires. The one exception is [`PlanError::TooManyLivePoints`],
//! which the core can only detect while building: the grid is then lost and
//! the planner is left with no scene (never with a half-built one).
//!
//! # Wire reals
//!
//! Scene numbers travel as `f32`; the core works in `f64`. A plain `as f64`
//! would turn the clearance 0.3 into 0.30000001192…, a different scene from
//! the `0.3` of `scenes/paper.toml` that `host-sim` parses. Each value is
//! therefore widened to the `f64` nearest the shortest decimal that
//! round-trips the `f32` ([`widen`]), i.e. to the number the ground wrote,
//! whenever it has at most about 7 significant digits.

use core::fmt::{self, Write as _};

use heapless::Vec;
use spacearm_core::colony::{Algorithm as CoreAlgorithm, Colony, ColonyConfig, ColonyError};
use spacearm_core::colony::{Fixed, Kernel, Preset as CorePreset};
use spacearm_core::frame::Frame;
use spacearm_core::grid::{GridError, Heuristic};
use spacearm_core::reference::{SMALL_ANTS, SMALL_ITERATIONS, SMALL_MOVES, SMALL_POINTS};
use spacearm_core::reference::{SmallGrid, SmallPath};
use spacearm_core::scene::{MainAxis as CoreAxis, Scene, SceneError, SceneParams};

use crate::planner::StepPlanner;
use crate::wire::{self, MAX_VERTICES, MAX_WAYPOINTS, PlanRequest, SceneMsg};

/// Obstacles the planner accepts in one scene. The wire allows
/// [`wire::MAX_OBSTACLES`]; a core `Scene` of this many obstacles must fit in
/// the colony's slot (see the module docs), which holds 4 with the core's
/// current hull capacity (16 vertices, 28 faces per obstacle).
pub const SCENE_OBSTACLES: usize = 4;

/// The colony type for a kernel, at the firmware's capacities.
pub type ColonyOf<K> = Colony<K, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;

/// Why the [`CorePlanner`] refused a call. Small and `Copy`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanError {
    /// `start`/`step` before a scene was loaded.
    NoScene,
    /// `step` without a running plan.
    NotRunning,
    /// More obstacles than [`SCENE_OBSTACLES`].
    TooManyObstacles,
    /// The scene failed the core's validation.
    Scene(SceneError),
    /// The grid has more points or planes than the firmware's capacity.
    GridTooLarge,
    /// More live points than the grid's capacity: found only while building,
    /// so the previous grid is gone (the planner has no scene).
    TooManyLivePoints,
    /// The grid could not be built for another reason.
    Grid,
    /// The requested algorithm is not in the firmware (the optimum needs its
    /// own scratch memory).
    Unsupported,
    /// The colony refused to start or to continue.
    Colony(ColonyError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::NoScene => f.write_str("no scene loaded"),
            PlanError::NotRunning => f.write_str("no plan running"),
            PlanError::TooManyObstacles => {
                write!(f, "more than {SCENE_OBSTACLES} obstacles")
            }
            PlanError::Scene(e) => write!(f, "scene: {e}"),
            PlanError::GridTooLarge => f.write_str("grid exceeds the firmware capacity"),
            PlanError::TooManyLivePoints => f.write_str("too many live points (scene dropped)"),
            PlanError::Grid => f.write_str("grid build failed"),
            PlanError::Unsupported => f.write_str("algorithm not supported on the target"),
            PlanError::Colony(e) => write!(f, "colony: {e}"),
        }
    }
}

/// The work slot: the colony, or the scene while the grid is being built.
// `repr(u8)`: tag first, no niche tricks, so `Empty` (tag 0) is all zero bytes.
#[repr(u8)]
#[allow(clippy::large_enum_variant)] // it is a slot; both variants are big on purpose
enum Work<K: Kernel> {
    Empty = 0,
    Colony(ColonyOf<K>),
    Scene(Result<Scene<SCENE_OBSTACLES>, SceneError>),
}

/// Validates a wire scene without keeping it (see `load_scene`). Not inlined,
/// so its temporaries do not add to the frame of the build.
#[inline(never)]
fn validate(msg: &SceneMsg, verts: &Vertices) -> Result<SceneParams, PlanError> {
    let params = scene_params(msg);
    let n = msg.obstacles.len();
    // Numbers, endpoints and frame, with no obstacles (a tiny Scene<0>).
    let bare = Scene::<0>::new_checked(params, &[]).map_err(PlanError::Scene)?;
    let frame = Frame::new(&bare).map_err(PlanError::Scene)?;
    let moves = frame.dims()[0] as usize - 1;
    if frame.len() as usize > SMALL_POINTS || moves > SMALL_MOVES || moves >= MAX_WAYPOINTS {
        return Err(PlanError::GridTooLarge);
    }
    // Each obstacle alone (a Scene<1>): hull and endpoint checks are per
    // obstacle, so this covers the full scene's.
    for (i, v) in verts.iter().take(n).enumerate() {
        if let Err(e) = Scene::<1>::new_checked(params, &[v.as_slice()]) {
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
    Ok(params)
}

/// Builds the core scene straight into the work slot (`*slot = ...` through a
/// `&mut` lets the compiler construct it in place instead of on the stack).
#[inline(never)]
fn fill_scene(
    slot: &mut Result<Scene<SCENE_OBSTACLES>, SceneError>,
    params: SceneParams,
    obstacles: &[&[[f64; 3]]],
) {
    *slot = Scene::new_checked(params, obstacles);
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
enum Phase {
    NoScene = 0,
    Loaded,
    Running,
    Done,
}

/// `spacearm-core`'s planner with all its state in one value (see the module
/// docs). `K` is the colony arithmetic: [`Fixed`] for flight, `Float` as the
/// reference.
pub struct CorePlanner<K: Kernel = Fixed> {
    grid: SmallGrid,
    work: Work<K>,
    phase: Phase,
    seed: u64,
}

impl<K: Kernel> CorePlanner<K> {
    /// An empty planner, all zero bytes; build it inside a `static`.
    pub const fn new() -> Self {
        Self {
            grid: SmallGrid::new(),
            work: Work::Empty,
            phase: Phase::NoScene,
            seed: 0,
        }
    }

    /// Bytes of this type: the grid plus the work slot plus a few words.
    pub const fn memory_bytes() -> usize {
        core::mem::size_of::<Self>()
    }

    /// The grid (read-only), for reports.
    pub fn grid(&self) -> &SmallGrid {
        &self.grid
    }

    /// The finished plan's exact (f64) length, as `host-sim` prints it.
    pub fn best_length(&self) -> Option<f64> {
        self.best_path().map(|p| p.length())
    }

    /// The seed of the current or last plan.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Puts an idle colony into the work slot (not inlined: one colony-sized
    /// store, kept out of `load_scene`'s frame).
    #[inline(never)]
    fn fresh_colony(&mut self) {
        self.work = Work::Colony(ColonyOf::<K>::new());
    }

    fn colony(&self) -> Option<&ColonyOf<K>> {
        match &self.work {
            Work::Colony(c) => Some(c),
            _ => None,
        }
    }

    fn best_path(&self) -> Option<SmallPath> {
        if self.phase != Phase::Done {
            return None;
        }
        self.colony()?.best_path(&self.grid)
    }
}

impl<K: Kernel> Default for CorePlanner<K> {
    fn default() -> Self {
        Self::new()
    }
}

/// Widens a wire `f32` to the `f64` of its shortest round-trip decimal
/// (0.3f32 -> 0.3, not 0.30000001192092896). Non-finite values pass through
/// as `as f64` and are refused by the core's checks.
pub fn widen(x: f32) -> f64 {
    let mut s: heapless::String<64> = heapless::String::new();
    if x.is_finite() && write!(s, "{x}").is_ok() {
        if let Ok(v) = s.parse::<f64>() {
            return v;
        }
    }
    f64::from(x)
}

fn widen3(v: [f32; 3]) -> [f64; 3] {
    [widen(v[0]), widen(v[1]), widen(v[2])]
}

/// The core's scene numbers for a wire scene.
pub fn scene_params(msg: &SceneMsg) -> SceneParams {
    SceneParams {
        main_axis: match msg.main_axis {
            wire::MainAxis::X => CoreAxis::X,
            wire::MainAxis::StartGoal => CoreAxis::StartGoal,
        },
        bounds_min: widen3(msg.bounds_min),
        bounds_max: widen3(msg.bounds_max),
        spacing: widen3(msg.spacing),
        window: [u16::from(msg.window[0]), u16::from(msg.window[1])],
        clearance: widen(msg.clearance),
        start: widen3(msg.start),
        goal: widen3(msg.goal),
    }
}

/// Widened vertices of every obstacle (about 0.8 KB: on the caller's stack).
type Vertices = [Vec<[f64; 3], MAX_VERTICES>; SCENE_OBSTACLES];

fn widen_obstacles(msg: &SceneMsg) -> Result<Vertices, PlanError> {
    if msg.obstacles.len() > SCENE_OBSTACLES {
        return Err(PlanError::TooManyObstacles);
    }
    let mut out: Vertices = Default::default();
    for (o, slot) in msg.obstacles.iter().zip(out.iter_mut()) {
        for v in &o.vertices {
            // Same capacity (MAX_VERTICES) on both sides: cannot fail.
            let _ = slot.push(widen3(*v));
        }
    }
    Ok(out)
}

impl<K: Kernel> StepPlanner for CorePlanner<K> {
    type Error = PlanError;

    fn load_scene(&mut self, msg: &SceneMsg) -> Result<(), PlanError> {
        // 1. Validate everything without touching `self`.
        let verts = widen_obstacles(msg)?;
        let params = validate(msg, &verts)?;
        let n = msg.obstacles.len();

        // 2. Commit: the plan is discarded and the scene goes into the work
        //    slot. It cannot fail now; if it somehow did, the grid is still
        //    the previous one and stays usable.
        let mut refs: [&[[f64; 3]]; SCENE_OBSTACLES] = [&[]; SCENE_OBSTACLES];
        for (r, v) in refs.iter_mut().zip(verts.iter()) {
            *r = v.as_slice();
        }
        if self.phase != Phase::NoScene {
            self.phase = Phase::Loaded;
        }
        self.work = Work::Scene(Err(SceneError::GridTooLarge));
        let Work::Scene(slot) = &mut self.work else {
            return Err(PlanError::Grid);
        };
        fill_scene(slot, params, refs.get(..n).unwrap_or(&[]));
        let scene = match slot {
            Ok(s) => &*s,
            Err(e) => {
                let e = *e;
                self.work = Work::Empty;
                return Err(PlanError::Scene(e));
            }
        };

        // 3. Build the grid in place: the one long call.
        self.phase = Phase::NoScene;
        let built = self.grid.build(scene, Heuristic::Ratio);
        self.work = Work::Empty;
        match built {
            Ok(_) => {}
            Err(GridError::TooManyLivePoints { .. }) => return Err(PlanError::TooManyLivePoints),
            Err(GridError::TooManyPoints { .. }) => return Err(PlanError::GridTooLarge),
            Err(_) => return Err(PlanError::Grid),
        }
        self.fresh_colony();
        self.phase = Phase::Loaded;
        Ok(())
    }

    fn start(&mut self, request: &PlanRequest) -> Result<(), PlanError> {
        if self.phase == Phase::NoScene {
            return Err(PlanError::NoScene);
        }
        let preset = match request.preset {
            wire::Preset::Paper => CorePreset::Paper,
            wire::Preset::Tuned => CorePreset::Tuned,
        };
        let algorithm = match request.algorithm {
            wire::Algorithm::Improved => CoreAlgorithm::Improved,
            wire::Algorithm::Classic => CoreAlgorithm::Classic,
            wire::Algorithm::Optimal => return Err(PlanError::Unsupported),
        };
        let config = ColonyConfig::for_algorithm(algorithm, preset);
        let Work::Colony(colony) = &mut self.work else {
            return Err(PlanError::NoScene);
        };
        // `Colony::start` validates before it changes anything it keeps, but
        // it does mark the colony idle first: a refused start ends the
        // previous plan (its result is no longer offered).
        match colony.start(&self.grid, &config, request.seed) {
            Ok(()) => {
                self.seed = request.seed;
                self.phase = Phase::Running;
                Ok(())
            }
            Err(e) => {
                self.phase = Phase::Loaded;
                Err(PlanError::Colony(e))
            }
        }
    }

    fn step(&mut self) -> Result<bool, PlanError> {
        match self.phase {
            Phase::NoScene => return Err(PlanError::NoScene),
            Phase::Loaded => return Err(PlanError::NotRunning),
            Phase::Done => return Ok(true),
            Phase::Running => {}
        }
        let Work::Colony(colony) = &mut self.work else {
            return Err(PlanError::NoScene);
        };
        match colony.step(&self.grid) {
            Ok(p) => {
                if p.done {
                    self.phase = Phase::Done;
                }
                Ok(p.done)
            }
            Err(e) => {
                self.phase = Phase::Loaded;
                Err(PlanError::Colony(e))
            }
        }
    }

    fn best(&self, out: &mut Vec<[f32; 3], MAX_WAYPOINTS>) -> Option<f32> {
        out.clear();
        let path = self.best_path()?;
        for &g in path.points() {
            let w = self.grid.world(g);
            // At most SMALL_MOVES + 1 < MAX_WAYPOINTS points (checked at load).
            out.push([w.x as f32, w.y as f32, w.z as f32]).ok()?;
        }
        Some(path.length() as f32)
    }

    fn hash(&self) -> Option<u64> {
        Some(self.best_path()?.hash(&self.grid))
    }
}

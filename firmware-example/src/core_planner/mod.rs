//! The real planner: `spacearm-core`'s grid and improved/classic colony behind
//! [`StepPlanner`].
//!
//! # Memory
//!
//! All state is one [`CorePlanner`] value (`const fn new()`, all zero bytes, so a `static`
//! holding it lands in `.bss`): a [`SmallGrid`] and one *work slot* that holds either the
//! colony or, only while [`StepPlanner::load_scene`] runs (and while a finished plan is
//! smoothed), the core [`Scene`](spacearm_core::scene::Scene), rebuilt in place there (with
//! the grid build's `f32` obstacle images beside it while the grid builds). The two are
//! never needed at the same time (loading a scene discards any plan), and a scene is large
//! (1,080 B per obstacle, plus 220 B of `f32` images), so sharing the slot is what keeps it
//! off the stack and the planner within 48 KB.
//!
//! # Slices
//!
//! * [`StepPlanner::load_scene`] is **one long call**: it validates the scene and builds the
//!   grid (free test of every point, segment tests of every move, reachability passes). It
//!   happens once per scene upload; on the paper scene it is measured separately in the
//!   README. It is not split: the core's `Grid::build` is a single call.
//! * [`StepPlanner::start`] validates the configuration and resets the pheromone.
//! * [`StepPlanner::step`] is exactly one colony iteration (every ant walks start to goal,
//!   then the pheromone update): the bounded slice the control loop runs once per period.
//!
//! # Error contract
//!
//! Every check that can refuse a scene (numbers, obstacle hulls, endpoints inside obstacles,
//! grid size against the capacities) runs *before* anything is changed, so a refused scene
//! leaves the planner exactly as it was, as the trait requires. The one exception is
//! [`PlanError::TooManyLivePoints`], which the core can only detect while building: the grid
//! is then lost and the planner is left with no scene (never with a half-built one).
//!
//! # Wire reals
//!
//! Scene numbers travel as `f32`; the core works in `f64`. A plain `as f64` would turn the
//! clearance 0.3 into 0.30000001192…, a different scene from the `0.3` of
//! `scenes/paper.toml` that `host-sim` parses. Each value is therefore widened to the `f64`
//! nearest the shortest decimal that round-trips the `f32` ([`crate::decimal::widen`]), i.e.
//! to the number the ground wrote, whenever it has at most about 7 significant digits.

mod load;
mod smoothing;
#[cfg(test)]
mod tests;

use core::fmt;

use heapless::Vec;
use spacearm_core::colony::{Colony, ColonyConfig, ColonyError};
use spacearm_core::colony::{Fixed, Kernel};
use spacearm_core::grid::Heuristic;
use spacearm_core::motion::MotionError;
use spacearm_core::reference::{SMALL_ANTS, SMALL_ITERATIONS, SMALL_MOVES, SMALL_POINTS};
use spacearm_core::reference::{SmallGrid, SmallPath};
use spacearm_core::scene::SceneError;
use spacearm_core::smooth::{SmoothError, Smoothed};

use crate::capacity::{
    OBSTACLE_FACES, PATH_POINTS, PlannerScene, SCENE_OBSTACLES, SMOOTH_WAYPOINTS,
};
use crate::planner::StepPlanner;
use crate::protocol::{
    Algorithm, MAX_WAYPOINTS, MoverUpdate, PlanRequest, PlanState, Preset, SceneMsg,
};
use spacearm_core::geometry::filter::SolidF32;

pub use load::scene_params;

/// A smoothed path at the firmware's capacity (about 0.8 KB).
pub type SmoothedPath = Smoothed<SMOOTH_WAYPOINTS>;

/// The colony type for a kernel, at the firmware's capacities.
pub type ColonyOf<K> = Colony<K, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;

/// Why the [`CorePlanner`] refused a call. Small and `Copy`.
#[non_exhaustive]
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
    /// More live points than the grid's capacity: found only while building, so the
    /// previous grid is gone (the planner has no scene).
    TooManyLivePoints,
    /// The grid could not be built for another reason.
    Grid,
    /// The requested algorithm is not in the firmware (the optimum needs its own scratch
    /// memory).
    Unsupported,
    /// The colony refused to start or to continue.
    Colony(ColonyError),
    /// [`CorePlanner::smooth_best`] without a finished plan.
    NoPlan,
    /// The smoother refused the path (e.g. a scene that is not the loaded one).
    Smooth(SmoothError),
    /// A mover update to a planner without moving obstacles.
    NoMovers,
    /// The moving obstacles or an update were refused (count, time, numbers).
    Motion(MotionError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::NoScene => f.write_str("no scene loaded"),
            PlanError::NotRunning => f.write_str("no plan running"),
            PlanError::TooManyObstacles => write!(f, "more than {SCENE_OBSTACLES} obstacles"),
            PlanError::Scene(e) => write!(f, "scene: {e}"),
            PlanError::GridTooLarge => f.write_str("grid exceeds the firmware capacity"),
            PlanError::TooManyLivePoints => f.write_str("too many live points (scene dropped)"),
            PlanError::Grid => f.write_str("grid build failed"),
            PlanError::Unsupported => f.write_str("algorithm not supported on the target"),
            PlanError::Colony(e) => write!(f, "colony: {e}"),
            PlanError::NoPlan => f.write_str("no finished plan to smooth"),
            PlanError::Smooth(e) => write!(f, "smoothing: {e}"),
            PlanError::NoMovers => f.write_str("no moving obstacles"),
            PlanError::Motion(e) => write!(f, "moving obstacles: {e}"),
        }
    }
}

impl core::error::Error for PlanError {}

/// The work slot: the colony, or the scene while the grid is being built (and, with the
/// input path, while a plan is smoothed).
///
/// `repr(u8)` with the colony as tag 0: `Work::Colony(Colony::new())` is all zero bytes, so
/// [`CorePlanner::new`] is too (the static lands in `.bss`) and [`CorePlanner::FRESH`] is
/// stored with a `memset`, never through a colony-sized temporary on the stack.
#[repr(u8)]
#[allow(clippy::large_enum_variant)] // it is a slot; both variants are big on purpose
enum Work<K: Kernel> {
    Colony(ColonyOf<K>) = 0,
    /// The scene and, for the grid build, its obstacles' `f32` filter images (0.2 KB each;
    /// here rather than on the build's stack).
    Scene(PlannerScene, Solids) = 1,
    /// While [`CorePlanner::smooth_best`] runs: the scene and the best path's world points
    /// (0.6 KB, kept here rather than on the stack; the pair is still smaller than the
    /// fixed-point colony).
    Smoothing(PlannerScene, PathPoints) = 2,
}

/// World points of a grid path.
type PathPoints = Vec<[f64; 3], PATH_POINTS>;

/// The grid build's `f32` images of the scene's obstacles ([`SmallGrid::build_in`]).
pub(super) type Solids = [SolidF32<OBSTACLE_FACES>; SCENE_OBSTACLES];

/// Where the planner is; `NoScene` is 0, so a new planner is all zero bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
enum Phase {
    NoScene = 0,
    Loaded,
    Running,
    Done,
    Failed,
}

/// `spacearm-core`'s planner with all its state in one value (see the module docs). `K` is
/// the colony arithmetic: [`Fixed`] for flight, `Float` as the reference.
pub struct CorePlanner<K: Kernel = Fixed> {
    grid: SmallGrid,
    work: Work<K>,
    phase: Phase,
    /// The heuristic of the staged scene, for the grid build (`Heuristic::Ratio` is
    /// discriminant 0: `new()` stays all zero bytes).
    heuristic: Heuristic,
    /// The request of the running, finished or failed plan, as three fields (a
    /// `PlanRequest` field would move the others: the hot loop's addressing of the grid and
    /// the work slot depends on the layout, and measured worse).
    seed: u64,
    algorithm: Algorithm,
    preset: Preset,
}

impl<K: Kernel> CorePlanner<K> {
    /// The work slot holding an idle colony: all zero bytes (see [`Work`]).
    const FRESH: Work<K> = Work::Colony(ColonyOf::<K>::new());

    /// An empty planner, all zero bytes; build it inside a `static`.
    pub const fn new() -> Self {
        Self {
            grid: SmallGrid::new(),
            work: Self::FRESH,
            phase: Phase::NoScene,
            heuristic: Heuristic::Ratio,
            seed: 0,
            algorithm: Algorithm::Improved,
            preset: Preset::Paper,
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
    pub fn best_length_f64(&self) -> Option<f64> {
        self.best_path().map(|p| p.length())
    }

    /// Waypoints of the finished plan (start and goal included).
    pub fn waypoint_count(&self) -> Option<usize> {
        self.best_path().map(|p| p.points().len())
    }

    /// The loaded grid and the colony, for a loop that drives the colony itself (the timed
    /// replans of `bin/replan.rs`): the work slot is made a colony if it is not one, and any
    /// plan of the step-wise API is dropped (the planner is left loaded).
    pub fn grid_and_colony(&mut self) -> Result<(&SmallGrid, &mut ColonyOf<K>), PlanError> {
        if self.phase == Phase::NoScene {
            return Err(PlanError::NoScene);
        }
        if self.colony().is_none() {
            self.fresh_colony();
        }
        self.phase = Phase::Loaded;
        match &mut self.work {
            Work::Colony(c) => Ok((&self.grid, c)),
            _ => Err(PlanError::NotRunning),
        }
    }

    /// Puts an idle colony into the work slot (a `memset` of zeros).
    #[inline(never)]
    fn fresh_colony(&mut self) {
        self.work = Self::FRESH;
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

impl<K: Kernel> StepPlanner for CorePlanner<K> {
    type Error = PlanError;

    // The three calls are not inlined into the caller: `step` holds the colony's roulette
    // arrays (about 0.5 KB) and `load_scene` leads to the deepest call (the grid build);
    // inlined, each would add its frame to the caller's and so to the other's path.
    #[inline(never)]
    fn load_scene(&mut self, msg: &SceneMsg) -> Result<(), PlanError> {
        self.stage_scene(msg)?;
        self.build_staged()
    }

    #[inline(never)]
    fn start(&mut self, request: &PlanRequest) -> Result<(), PlanError> {
        if self.phase == Phase::NoScene {
            return Err(PlanError::NoScene);
        }
        if !request.algorithm.is_colony() {
            return Err(PlanError::Unsupported);
        }
        let config = ColonyConfig::for_algorithm(request.algorithm, request.preset);
        if !matches!(self.work, Work::Colony(_)) {
            // A smoothing was staged and not run: drop it.
            self.fresh_colony();
        }
        let Work::Colony(colony) = &mut self.work else {
            return Err(PlanError::NoScene);
        };
        // `Colony::start` validates before it changes anything it keeps, but it does mark
        // the colony idle first: a refused start ends the previous plan (its result is no
        // longer offered).
        match colony.start(&self.grid, &config, request.seed) {
            Ok(()) => {
                self.seed = request.seed;
                self.algorithm = request.algorithm;
                self.preset = request.preset;
                self.phase = Phase::Running;
                Ok(())
            }
            Err(e) => {
                self.phase = Phase::Loaded;
                Err(PlanError::Colony(e))
            }
        }
    }

    #[inline(never)]
    fn step(&mut self) -> Result<bool, PlanError> {
        match self.phase {
            Phase::NoScene => return Err(PlanError::NoScene),
            Phase::Loaded | Phase::Failed => return Err(PlanError::NotRunning),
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
                self.phase = Phase::Failed;
                Err(PlanError::Colony(e))
            }
        }
    }

    fn best(&self, out: &mut Vec<[f32; 3], MAX_WAYPOINTS>) -> Option<f32> {
        out.clear();
        let path = self.best_path()?;
        for &g in path.points() {
            let w = self.grid.world(g);
            // At most PATH_POINTS = MAX_WAYPOINTS points: cannot fail.
            out.push([w.x as f32, w.y as f32, w.z as f32]).ok()?;
        }
        Some(path.length() as f32)
    }

    fn best_length(&self) -> Option<f32> {
        self.best_length_f64().map(|l| l as f32)
    }

    fn hash(&self) -> Option<u64> {
        Some(self.best_path()?.hash(&self.grid))
    }

    /// The static planner tracks no moving obstacles (`crate::replan_planner` does).
    fn update_movers(&mut self, _: &MoverUpdate) -> Result<(), PlanError> {
        Err(PlanError::NoMovers)
    }

    fn state(&self) -> PlanState {
        match self.phase {
            Phase::NoScene => PlanState::Idle,
            Phase::Loaded => PlanState::SceneLoaded,
            Phase::Running => PlanState::Planning,
            Phase::Done => PlanState::Done,
            Phase::Failed => PlanState::Failed,
        }
    }

    fn request(&self) -> Option<PlanRequest> {
        matches!(self.phase, Phase::Running | Phase::Done | Phase::Failed).then_some(PlanRequest {
            seed: self.seed,
            algorithm: self.algorithm,
            preset: self.preset,
        })
    }
}

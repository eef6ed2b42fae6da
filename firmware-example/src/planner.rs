//! The interface the control loop drives, and a test double.
//!
//! The control loop must keep its period, so it never calls "plan"; it calls
//! [`StepPlanner::step`] once per period and each call does a bounded slice of work. The real
//! planner is [`crate::core_planner::CorePlanner`]; [`DummyPlanner`] is a cheap,
//! obstacle-blind test double for the application-layer tests.

use core::fmt;

use heapless::Vec;

use crate::protocol::{MAX_WAYPOINTS, MainAxis, MoverUpdate, PlanRequest, PlanState, SceneMsg};

/// What the control loop needs from a planner: bounded work per call, and its state, which
/// the loop reports and acts on without keeping a copy.
///
/// Contract every implementation must keep, because the application layer relies on it to
/// guarantee that bad input never corrupts planning: a method that returns `Err` leaves the
/// planner exactly as it was, with one exception: a `load_scene` that passes every check of
/// the scene and then fails in a way only building it can find (a grid with more live points
/// than the planner holds) may leave no scene loaded, because the build reuses the old grid's
/// memory. [`StepPlanner::has_scene`] tells; the application layer then loads its previous
/// scene again.
pub trait StepPlanner {
    /// Why a call was refused. Small and `Copy` so it can be stored and reported.
    type Error: fmt::Debug + fmt::Display + Copy;
    /// Load a scene (already decoded from a frame); stops any running plan (state
    /// [`PlanState::SceneLoaded`]).
    fn load_scene(&mut self, scene: &SceneMsg) -> Result<(), Self::Error>;
    /// Start a plan on the loaded scene; discards any previous result (state
    /// [`PlanState::Planning`]).
    fn start(&mut self, request: &PlanRequest) -> Result<(), Self::Error>;
    /// The moving obstacles' places and velocities at an update (SPEC §8): a planner that
    /// replans (`crate::replan_planner::ReplanPlanner`) cuts its plan and starts a replan
    /// (state [`PlanState::Planning`]); one without moving obstacles refuses.
    fn update_movers(&mut self, update: &MoverUpdate) -> Result<(), Self::Error>;
    /// Advance planning by one bounded slice; returns `true` when finished (state
    /// [`PlanState::Done`]). A failed slice ends the plan (state [`PlanState::Failed`]).
    fn step(&mut self) -> Result<bool, Self::Error>;
    /// The finished plan's waypoints (world coordinates, start first) and length, if any.
    fn best(&self, out: &mut Vec<[f32; 3], MAX_WAYPOINTS>) -> Option<f32>;
    /// The finished plan's length, if any.
    fn best_length(&self) -> Option<f32>;
    /// Stable digest of the finished plan (SPEC section 5), if finished.
    fn hash(&self) -> Option<u64>;
    /// Where the planner is.
    fn state(&self) -> PlanState;
    /// The request of the running, finished or failed plan (`None` in the other states).
    fn request(&self) -> Option<PlanRequest>;
    /// Whether a scene is loaded (plans can start).
    fn has_scene(&self) -> bool {
        self.state() != PlanState::Idle
    }
}

/// Why the [`DummyPlanner`] refused a call.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DummyError {
    /// `start` or `step` before any scene was loaded.
    NoScene,
    /// `step` without a running plan.
    NotRunning,
    /// The scene needs more planes than [`MAX_WAYPOINTS`] - 1, or none.
    BadPlaneCount,
    /// A mover update: the dummy has no moving obstacles.
    NoMovers,
}

impl fmt::Display for DummyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DummyError::NoScene => "no scene loaded",
            DummyError::NotRunning => "no plan running",
            DummyError::BadPlaneCount => "plane count out of range",
            DummyError::NoMovers => "no moving obstacles",
        })
    }
}

impl core::error::Error for DummyError {}

/// TEST DOUBLE: a straight-line planner for the application-layer tests.
///
/// It ignores obstacles and returns the straight line from start to goal, one waypoint per
/// grid plane, adding exactly one waypoint per [`step`] (so a plan of n planes takes n
/// slices, which the tests count on). Its lengths and hashes mean nothing for the project's
/// results and are never compared with `host-sim`; the firmware runs
/// [`crate::core_planner::CorePlanner`].
///
/// [`step`]: StepPlanner::step
#[derive(Clone, Debug, PartialEq)]
pub struct DummyPlanner {
    start: [f32; 3],
    goal: [f32; 3],
    /// Moves from start to goal (waypoints = planes + 1).
    planes: u16,
    state: PlanState,
    request: PlanRequest,
    path: Vec<[f32; 3], MAX_WAYPOINTS>,
    length: f32,
}

impl DummyPlanner {
    /// An empty planner; `const` so it is built at compile time inside a `static` and never
    /// touches the stack (the real planner's state is tens of kilobytes and must be created
    /// the same way).
    pub const fn new() -> Self {
        Self {
            start: [0.0; 3],
            goal: [0.0; 3],
            planes: 0,
            state: PlanState::Idle,
            request: PlanRequest::ZERO,
            path: Vec::new(),
            length: 0.0,
        }
    }

    /// Number of slices the current plan takes.
    pub fn planes(&self) -> u16 {
        self.planes
    }

    fn dist(a: &[f32; 3], b: &[f32; 3]) -> f32 {
        let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        libm::sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    }
}

impl Default for DummyPlanner {
    fn default() -> Self {
        Self::new()
    }
}

impl StepPlanner for DummyPlanner {
    type Error = DummyError;

    fn load_scene(&mut self, scene: &SceneMsg) -> Result<(), DummyError> {
        // Validate everything before touching `self` (trait contract).
        let along = match scene.main_axis {
            MainAxis::X => (scene.goal[0] - scene.start[0]) / scene.spacing[0],
            MainAxis::StartGoal => Self::dist(&scene.start, &scene.goal) / scene.spacing[0],
        };
        let planes = libm::ceilf(libm::fabsf(along) - 1e-4);
        if !(planes >= 1.0 && planes < MAX_WAYPOINTS as f32) {
            return Err(DummyError::BadPlaneCount);
        }
        *self = Self::new();
        self.start = scene.start;
        self.goal = scene.goal;
        self.planes = planes as u16;
        self.state = PlanState::SceneLoaded;
        Ok(())
    }

    fn start(&mut self, request: &PlanRequest) -> Result<(), DummyError> {
        if self.state == PlanState::Idle {
            return Err(DummyError::NoScene);
        }
        self.path.clear();
        // Cannot fail: capacity >= 1.
        let _ = self.path.push(self.start);
        self.request = *request;
        self.length = 0.0;
        self.state = PlanState::Planning;
        Ok(())
    }

    fn update_movers(&mut self, _: &MoverUpdate) -> Result<(), DummyError> {
        Err(DummyError::NoMovers)
    }

    fn step(&mut self) -> Result<bool, DummyError> {
        match self.state {
            PlanState::Idle => return Err(DummyError::NoScene),
            PlanState::Planning => {}
            _ => return Err(DummyError::NotRunning),
        }
        let i = self.path.len() as f32;
        let t = i / f32::from(self.planes);
        let p = [
            self.start[0] + t * (self.goal[0] - self.start[0]),
            self.start[1] + t * (self.goal[1] - self.start[1]),
            self.start[2] + t * (self.goal[2] - self.start[2]),
        ];
        let prev = self.path.last().copied().unwrap_or(self.start);
        self.length += Self::dist(&prev, &p);
        if self.path.push(p).is_err() {
            self.state = PlanState::Failed;
            return Err(DummyError::BadPlaneCount);
        }
        if self.path.len() > usize::from(self.planes) {
            self.state = PlanState::Done;
        }
        Ok(self.state == PlanState::Done)
    }

    fn best(&self, out: &mut Vec<[f32; 3], MAX_WAYPOINTS>) -> Option<f32> {
        out.clear();
        if self.state != PlanState::Done {
            return None;
        }
        // Same capacity, cannot fail.
        let _ = out.extend_from_slice(&self.path);
        Some(self.length)
    }

    fn best_length(&self) -> Option<f32> {
        (self.state == PlanState::Done).then_some(self.length)
    }

    fn state(&self) -> PlanState {
        self.state
    }

    fn request(&self) -> Option<PlanRequest> {
        matches!(
            self.state,
            PlanState::Planning | PlanState::Done | PlanState::Failed
        )
        .then_some(self.request)
    }

    fn hash(&self) -> Option<u64> {
        if self.state != PlanState::Done {
            return None;
        }
        // FNV-1a over seed, waypoint bits and length bits. Placeholder only: the real hash
        // is the core's (grid indices + length bits, SPEC 5).
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for b in bytes {
                h ^= u64::from(*b);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        eat(&self.request.seed.to_le_bytes());
        for p in &self.path {
            for c in p {
                eat(&c.to_bits().to_le_bytes());
            }
        }
        eat(&self.length.to_bits().to_le_bytes());
        Some(h)
    }
}

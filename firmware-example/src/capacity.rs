//! The firmware planner's capacities: how much one scene, one obstacle and one plan may hold
//! on the target. Each is the core's small preset's (`spacearm_core::reference`: the types
//! [`SmallScene`], `SmallGrid`, `SmallPath` state them), and the link protocol takes its
//! limits from here ([`crate::protocol`]), so a frame the link accepts always fits the
//! planner, and raising a capacity is one edit, in the core.

use spacearm_core::reference::SmallScene;
use spacearm_core::reference::{SMALL_FACES, SMALL_MOVES, SMALL_OBSTACLES, SMALL_VERTICES};
use spacearm_core::scene::Scene;

/// Obstacles in one scene: the core's [`SMALL_OBSTACLES`]. A core scene of this many
/// obstacles must fit in the planner's work slot beside nothing else (it takes the colony's
/// place while a scene loads, see [`crate::core_planner`]).
pub const SCENE_OBSTACLES: usize = SMALL_OBSTACLES;

/// Vertices of one obstacle as uploaded: the core's [`SMALL_VERTICES`]. The planner widens
/// them to `f64` on the stack, this many per obstacle; the core's scene holds this many.
pub const OBSTACLE_VERTICES: usize = SMALL_VERTICES;

/// Faces of one obstacle's hull: the core's [`SMALL_FACES`], the most a hull of
/// [`OBSTACLE_VERTICES`] vertices can have (12 for 8; the host's 16-vertex hulls keep 28).
pub const OBSTACLE_FACES: usize = SMALL_FACES;

/// Fewest vertices of one obstacle: a convex hull needs at least a tetrahedron.
pub const MIN_VERTICES: usize = 4;

/// Points of the longest grid path the planner produces (start and goal included): the
/// capacity of [`spacearm_core::reference::SmallPath`].
pub const PATH_POINTS: usize = SMALL_MOVES + 1;

/// Waypoint capacity of a smoothed path on the target: room for the longest grid path plus
/// what densification adds on the paper scene (it stays below 32 there, so the result is the
/// host's; `tests/tests/firmware_qemu.rs` checks it against the core on the host).
pub const SMOOTH_WAYPOINTS: usize = 32;

/// The core scene the planner holds: the core's [`SmallScene`].
pub type PlannerScene = SmallScene;

/// The core scene of one obstacle with which the planner validates an upload.
pub type ProbeScene = Scene<1, OBSTACLE_VERTICES, OBSTACLE_FACES>;

const _: () = assert!(SCENE_OBSTACLES <= spacearm_core::scene::MAX_OBSTACLES);
const _: () = assert!(OBSTACLE_VERTICES <= spacearm_core::geometry::MAX_VERTICES);
const _: () = assert!(MIN_VERTICES <= OBSTACLE_VERTICES);
// Counts travel as one byte.
const _: () = assert!(SCENE_OBSTACLES <= 255 && OBSTACLE_VERTICES <= 255 && PATH_POINTS <= 255);

/// Moving obstacles the replanning loop tracks (SPEC §8; `crate::replan`): the crossing
/// scenes' two boxes. A mover update carries exactly this many or fewer.
pub const MOVERS: usize = 2;

/// Faces of one moving obstacle's hull (boxes: 6).
pub const MOVER_FACES: usize = 6;

//! Parameters layer, a leaf: the numbers of a scene, the limits the other layers check them
//! against, and the one definition of every named choice (heuristic, algorithm, preset,
//! objective, kernel, main axis) with its name, help line and wire code.
//!
//! Nothing here uses another module of the crate, so every layer may use it, and host tools
//! and the firmware map their spellings and bytes to these definitions.

mod choice;
mod limits;
mod planner;
mod scene_params;

pub use choice::Choice;
pub use limits::{MAX_OBSTACLES, MAX_OFFSETS, MAX_WINDOW_OFFSETS, MIN_SPACING_TOLERANCES};
pub use planner::{Algorithm, Heuristic, KernelKind, Objective, Preset};
pub use scene_params::{MainAxis, SceneParams};

//! The extra scenes compiled in from `SPACEARM_FW_SCENES` (`build/scenes.rs`): each is
//! planned by the scenario image for its file's `[aco]` seed and preset, one `PLAN` line
//! each, so that any scene that fits the small preset can be checked on the target. The
//! build has already checked every one against the core's capacities; the planner checks it
//! again as it loads it ([`crate::CorePlanner::stage_numbers`]). Without the variable the
//! list is empty.

use spacearm_core::params::{Preset, SceneParams};

/// One scene as its file gives it, in exact `f64` (not narrowed to the wire's `f32`).
#[derive(Clone, Copy, Debug)]
pub struct ExtraScene {
    /// The file's `name`.
    pub name: &'static str,
    /// `[aco] preset` (default `robust`, as `host-sim`).
    pub preset: Preset,
    /// `[aco] seed` (default 1).
    pub seed: u64,
    /// `[grid]`.
    pub params: SceneParams,
    /// The static obstacles' vertex lists.
    pub obstacles: &'static [&'static [[f64; 3]]],
}

include!(concat!(env!("OUT_DIR"), "/extra_scenes.rs"));

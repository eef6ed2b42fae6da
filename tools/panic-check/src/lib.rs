//! # panic-check
//!
//! The workload of the link-time panic-freedom proof (issues 7 and 16). [`planner`] and
//! [`kinematics`] drive spacearm-core's public API the way the firmware and the simulator
//! do; [`firmware`] drives the firmware's own code: every link decoder (the code that takes
//! untrusted bytes), the encoders, the control loop with the real planner, the smoother; `src/main.rs` calls them on inputs the optimiser cannot see
//! (`core::hint::black_box`) and, on the bare-metal targets, links them with
//! `panic-never`, whose panic handler is an undefined symbol. The release link therefore
//! fails if any panic branch of this code, of the core or of its dependencies survives
//! optimisation. `scripts/panic-check.sh` runs it in CI.
//!
//! On the host the same functions run on the paper scene and the reference arm as a smoke
//! test (`cargo run -p panic-check`).
#![no_std]
#![forbid(unsafe_code)]

pub mod firmware;
mod kinematics;
mod planner;

pub use kinematics::{KinematicsInput, arm, kinematics};
pub use planner::{PlannerInput, PlannerOutput, PlannerState, planner};

/// Most obstacles the workload passes to the scene (the firmware's link limit is 6).
pub const OBSTACLES: usize = 6;
/// Vertices per obstacle slot (the paper's frustums have 8; the hull takes up to 16).
pub const VERTICES: usize = 16;

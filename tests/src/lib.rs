//! Independent checkers shared by the cross-crate tests.
//!
//! Nothing here uses the planner's grid, masks, frame or `geometry` module: the checker takes
//! the raw numbers of a scene (bounds, spacing, window, clearance, start, goal, obstacle
//! vertex lists) and plain `[f64; 3]` points, and recomputes everything from SPEC §2:
//!
//! - **hulls** ([`Hull`]): face planes found by grouping vertices by the supporting plane they
//!   lie on (a face is identified by the *set* of vertices on it, not by comparing normals),
//!   with orientation determinants computed without normalisation, then inflated by the
//!   clearance (`d <- d + clearance`);
//! - **segments** ([`Hull::segment`]): an exact closed-interval clip of the parameter range
//!   `[0, 1]` by every inflated half-space, cross-checked by dense sampling (a sample found
//!   strictly inside while the clip says "clear" is a checker bug and panics);
//! - **frames** ([`Lattice`]): the plane positions, lattice coordinates and window steps of
//!   both main-axis choices, from SPEC §2 and the frame rule documented in `core/src/frame.rs`
//!   (second axis = the world axis least aligned with S→G, ties to the lower axis,
//!   Gram–Schmidt; third = first × second);
//! - **paths** ([`Checker::check_path`]): start, goal, one point per plane, window, bounds,
//!   obstacle clearance and length;
//! - **graphs** ([`Checker::graph`]): every grid point and valid move, enumerated from
//!   scratch, with reachability, the shortest path by its own plane sweep, and brute-force
//!   enumeration of every path for tiny grids.
//!
//! Every geometric verdict is three-valued ([`Verdict`]): a point or segment within `eps` of
//! an inflated boundary is [`Verdict::Ambiguous`], since the planner's own rounding may put it
//! on either side. Path checks accept ambiguous moves (they touch an obstacle to within
//! 1e-9 of the scene size); graph answers are computed both ways so that a test can tell a
//! real disagreement from a boundary case.

pub mod arm_ref;
pub mod arm_run;
pub mod bridge;
mod checker;
pub mod clearance_ref;
pub mod cli;
pub mod evaluate;
pub mod frames;
pub mod frames_ref;
pub mod fuzz;
pub mod fw_replan;
mod graph;
mod hull_ref;
pub mod kinematics_ref;
mod lattice;
pub mod many;
pub mod moving;
pub mod qemu;
pub mod runs;
pub mod scene_sets;
pub mod scenes;
#[cfg(test)]
mod tests;
mod vec3;

/// Runs `f` on a rayon pool whose threads have room for the host-sized grid, optimum and
/// colony (each 0.3–0.6 MB, which a debug build moves through the stack).
pub fn on_big_stacks<T: Send>(f: impl FnOnce() -> T + Send) -> Result<T, String> {
    rayon::ThreadPoolBuilder::new()
        .stack_size(64 << 20)
        .build()
        .map(|pool| pool.install(f))
        .map_err(|e| e.to_string())
}

pub use checker::*;
pub use graph::*;
pub use hull_ref::*;
pub use lattice::*;
pub use vec3::*;

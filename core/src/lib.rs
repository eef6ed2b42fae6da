//! # spacearm-core
//!
//! The onboard planner of spacearm: obstacle-avoidance planning for the end-effector of a
//! free-floating 7-DOF space manipulator, after Zhou, Wang & Zhang (2016), built as
//! flight-style software: `#![no_std]`, no heap, no panics, fixed memory, deterministic.
//!
//! The layers, bottom up (each a module):
//!
//! 1. [`geometry`]: convex obstacles as face planes, clearance inflation, the exact closed
//!    segment-versus-polyhedron test. `f64`, used only while building a grid.
//! 2. [`scene`]: bounds, spacing, window, clearance, start, goal and obstacles, validated
//!    once by [`scene::Scene::new_checked`].
//! 3. [`frame`]: grid coordinates ↔ world points, for planes along `x` or along S→G.
//! 4. [`grid`]: the static grid built once per scene: live points, move masks, heuristic
//!    tables. After this layer no geometry, floating point or square root is needed.
//! 5. [`colony`]: the improved ant colony (SPEC §3) and the classic Ant System (SPEC §4),
//!    each in fixed point (the flight kernel) and in `f32` (the reference), step-wise or
//!    run to completion.
//! 6. [`optimum`]: the exact grid optimum by dynamic programming over the planes.
//! 7. [`path`]: grid paths, their exact lengths and the stable hash printed by every tool.
//! 8. [`smooth`]: path post-processing off the grid: shortcutting and continuous relaxation
//!    of a valid path into a shorter one, valid under the same exact segment test.
//!
//! Beside the planner, [`kinematics`] models the free-floating S-R-S arm: forward
//! kinematics, the fixed-base Jacobian, the momentum matrices and the Generalized Jacobian
//! J* of the paper's eq. (1), generic over `f32`/`f64`. [`mod@reference`] holds the paper scene
//! and the capacity presets. [`tracking`] follows a planned path with that arm: damped
//! least squares on J*, joint limits, and the reacting free-floating base integrated.
//!
//! The caller owns all storage (`const fn new()` everywhere, so state can live in a
//! `static`), and every fallible operation returns a small `Copy` error enum.
#![no_std]
#![forbid(unsafe_code)]
// No panics in flight code: every index is checked (`get`) or proven by a comment.
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing,
        clippy::unreachable,
        clippy::todo,
        clippy::unimplemented
    )
)]

pub mod colony;
pub mod frame;
pub mod geometry;
pub mod grid;
pub mod kinematics;
pub mod optimum;
pub mod path;
pub mod reference;
pub mod scene;
pub mod smooth;
pub mod tracking;

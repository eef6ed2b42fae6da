//! # spacearm-core
//!
//! The onboard planner of spacearm: obstacle-avoidance planning for the end-effector of a
//! free-floating 7-DOF space manipulator, after Zhou, Wang & Zhang (2016), built as
//! flight-style software: `#![no_std]`, no heap, no panics, fixed memory, deterministic.
//!
//! ## Layers
//!
//! Each layer is a module, and a module uses only the layers listed above it in its stack:
//! `core/tests/layers.rs` reads these two lists and every `crate::` and `super::` path of the
//! crate's code, and fails on any other import (tests inside a module may use any layer).
//!
//! ### The planner, bottom up
//!
//! 1. [`params`], [`geometry`] and [`law`], the leaves. `params`: the numbers of a scene
//!    ([`params::SceneParams`]), the limits ([`params::MAX_OBSTACLES`], [`params::MAX_OFFSETS`])
//!    and the one definition of every named choice (heuristic, algorithm, preset, objective,
//!    kernel, main axis) with its name and wire code. `geometry`: convex obstacles as face
//!    planes (capacities of vertices and faces in the types), clearance inflation, the exact
//!    closed segment-versus-polyhedron test in `f64`, and `f32` certificates of its verdicts
//!    with a proven error bound (`geometry::filter`).
//!    `law`: the quintic rest-to-rest time law of SPEC §8 (also the tracker's).
//! 2. [`frame`]: grid coordinates ↔ world points, for planes along `x` or along S→G.
//! 3. [`scene`]: bounds, spacing, window, clearance, start, goal and obstacles, validated
//!    once by [`scene::Scene::new_checked`].
//! 4. [`grid`]: the static grid built once per scene: live points, move masks, heuristic
//!    tables. After this layer no geometry, floating point or square root is needed.
//! 5. [`path`]: grid paths, their exact lengths and the stable hash printed by every tool.
//! 6. [`motion`]: moving obstacles (SPEC §8): the bucket timing of a plan's moves, timed
//!    plans, obstacles' true tracks, and the conservative swept test of a move or a hold
//!    against the obstacles' predicted motion (the `Dynamic` hook of the planners).
//! 7. [`colony`] and [`optimum`], the planners. `colony`: the improved ant colony (SPEC §3)
//!    and the classic Ant System (SPEC §4), each in fixed point (the flight kernel) and in
//!    `f32` (the reference), step-wise or run to completion, on the static grid or in time
//!    against moving obstacles from any live point and bucket. `optimum`: the exact grid
//!    optimum by dynamic programming over the planes, and over (point, bucket) in time.
//! 8. [`smooth`] and [`replan`]. `smooth`: path post-processing off the grid: shortcutting
//!    and continuous relaxation of a valid path into a shorter one, valid under the same
//!    exact segment test. `replan`: the closed loop of SPEC §8: what an update commits,
//!    where and when the warm replan starts, and what the arm does if it cannot.
//! 9. [`mod@reference`]: the paper scene and the capacity presets (`SmallGrid`, `HostGrid`, …).
//!
//! ### The arm, bottom up (it may use the planner's leaves, nothing else of it)
//!
//! 1. [`kinematics`]: the free-floating S-R-S arm: forward kinematics, the fixed-base
//!    Jacobian, the momentum matrices and the Generalized Jacobian J* of the paper's eq. (1),
//!    generic over `f32`/`f64`.
//! 2. [`tracking`]: follows a planned path with that arm: damped least squares on J*, joint
//!    limits, and the reacting free-floating base integrated; the arm law keeps every link
//!    clear (GJK distances of the links' capsules) and the base still in the task's null
//!    space.
//!
//! ## One plan, through the layers
//!
//! A scene file's numbers are a [`params::SceneParams`]; [`scene::Scene::new_checked`] checks
//! them, builds each obstacle's hull and inflated hull (`geometry`) and proves that a
//! [`frame::Frame`] exists. [`grid::Grid::build`] walks that frame in three passes (one per file
//! in `grid/build/`): which points are free and live, which moves are valid (the exact segment
//! test's verdicts, mostly certified in `f32`), and the η and per-offset tables.
//! From then on planning is table lookups: [`colony::Colony::start`] checks a
//! [`colony::ColonyConfig`] against the grid, each [`colony::Colony::step`] walks every ant
//! (one decision per plane: the current point's move mask, a weight per candidate, argmax or
//! roulette) and updates the pheromone; [`optimum::GridOptimum::solve`] gives the yardstick.
//! Either result is a [`path::GridPath`], whose hash the simulator and the firmware both
//! print, and [`smooth::smooth`] may shorten it off the grid.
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
pub mod law;
pub mod motion;
pub mod optimum;
pub mod params;
pub mod path;
pub mod reference;
pub mod replan;
pub mod scene;
pub mod smooth;
pub mod tracking;

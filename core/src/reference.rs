//! The paper's experiment as constants (SPEC §1), and capacity presets.
//!
//! `scenes/paper.toml` is the same scene as a file; a test keeps the two identical. The
//! firmware plans this scene without a file system, and the capacities below are sized so
//! that the whole planner for it fits the RAM budget of a small Cortex-M.

use crate::colony::{Colony, Fixed, Float};
use crate::grid::{Grid, WIDE_SLOTS, words_for};
use crate::optimum::GridOptimum;
use crate::path::GridPath;
use crate::scene::{MainAxis, Scene, SceneError, SceneParams, faces_for};

/// The paper scene's grid and endpoints (bounds, spacing, window and clearance are the
/// project's reference choice; S and G are the paper's).
pub const PAPER_PARAMS: SceneParams = SceneParams {
    main_axis: MainAxis::X,
    bounds_min: [1.0, 0.0, 1.0],
    bounds_max: [21.0, 20.0, 11.0],
    spacing: [1.0, 1.0, 1.0],
    window: [3, 3],
    clearance: 0.3,
    start: [1.0, 4.0, 2.0],
    goal: [21.0, 14.0, 1.0],
};

/// The paper's three frustum obstacles, vertices as printed in the paper.
pub const PAPER_OBSTACLES: [[[f64; 3]; 8]; 3] = [
    [
        [4., 4., 1.],
        [4., 8., 1.],
        [8., 4., 1.],
        [8., 8., 1.],
        [5., 5., 4.],
        [7., 5., 4.],
        [5., 7., 4.],
        [7., 7., 4.],
    ],
    [
        [10., 8., 1.25],
        [10., 12., 1.25],
        [14., 8., 1.25],
        [14., 12., 1.25],
        [11., 9., 5.],
        [11., 11., 5.],
        [13., 9., 5.],
        [13., 11., 5.],
    ],
    [
        [16., 12., 1.5],
        [16., 16., 1.5],
        [20., 12., 1.5],
        [20., 16., 1.5],
        [17., 13., 6.],
        [17., 15., 6.],
        [19., 13., 6.],
        [19., 15., 6.],
    ],
];

/// Grid points of the smallest capacity preset: the paper grid has 21 × 21 × 11 = 4851.
pub const SMALL_POINTS: usize = 4864;
/// Live points of the smallest preset (the paper grid has fewer; see the README).
pub const SMALL_LIVE: usize = 3328;
/// Moves per path of the smallest preset (the paper grid needs 20).
pub const SMALL_MOVES: usize = 24;
/// Ants of the smallest preset.
pub const SMALL_ANTS: usize = 24;
/// Ants of the host preset.
pub const HOST_ANTS: usize = 64;
/// Iterations of history of the smallest preset.
pub const SMALL_ITERATIONS: usize = 128;
/// Obstacles of the smallest preset (the paper scene has 3): a [`SmallScene`] is no larger
/// than a [`SmallColony`], so a firmware can keep the scene in the colony's storage while no
/// colony runs (a unit test checks it). The firmware and its link take this capacity from
/// here. 8 is every frustum field of the scene sets; the firmware's work slot holds the
/// scene and the grid build's `f32` obstacle images (8,832 + 1,760 B of the colony's
/// 11,760 B), and what stops at 8 is the scenario image's stack headroom (its statics grow
/// 590 B per obstacle: the wire's receive buffer and the ground station's; see the README).
pub const SMALL_OBSTACLES: usize = 8;
/// Vertices of one obstacle of the smallest preset (the paper's frustums have 8).
pub const SMALL_VERTICES: usize = 8;
/// Faces of one obstacle of the smallest preset: the most a hull of [`SMALL_VERTICES`]
/// vertices can have (12 for 8), not the host's default for 16-vertex hulls (28).
pub const SMALL_FACES: usize = faces_for(SMALL_VERTICES);

/// Grid points of the host preset.
pub const HOST_POINTS: usize = 65_536;
/// Live points of the host preset.
pub const HOST_LIVE: usize = 65_536;
/// Moves per path of the host preset.
pub const HOST_MOVES: usize = 255;
/// Iterations of history of the host preset.
pub const HOST_ITERATIONS: usize = 1024;

/// Bitmap words of the host preset.
pub const HOST_WORDS: usize = words_for(HOST_POINTS);

/// Grid points of the large host preset: 2.1 million, the paper scene at spacing 0.125
/// (161 × 161 × 81 = 2,099,601 points).
pub const LARGE_POINTS: usize = 2_100_000;
/// Live points of the large host preset (every point may be live).
pub const LARGE_LIVE: usize = LARGE_POINTS;
/// Bitmap words of the large host preset.
pub const LARGE_WORDS: usize = words_for(LARGE_POINTS);
/// Mask bytes per live point of the large host preset: 232 offsets, so windows up to
/// [7, 7] (225) or [5, 10] (231).
pub const LARGE_MASK_BYTES: usize = 29;

/// A scene sized for a microcontroller: [`SMALL_OBSTACLES`] obstacles of at most
/// [`SMALL_VERTICES`] vertices and [`SMALL_FACES`] faces.
pub type SmallScene = Scene<SMALL_OBSTACLES, SMALL_VERTICES, SMALL_FACES>;
/// A grid sized for the paper scene on a microcontroller.
pub type SmallGrid = Grid<SMALL_POINTS, SMALL_LIVE, { words_for(SMALL_POINTS) }>;
/// The fixed-point colony for [`SmallGrid`].
pub type SmallColony = Colony<Fixed, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;
/// The `f32` reference colony for [`SmallGrid`].
pub type SmallFloatColony = Colony<Float, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;
/// Optimum scratch for [`SmallGrid`].
pub type SmallOptimum = GridOptimum<SMALL_POINTS>;
/// A path on [`SmallGrid`].
pub type SmallPath = GridPath<{ SMALL_MOVES + 1 }>;

/// A grid for host tools (about 0.6 MB: allocate it on the heap).
pub type HostGrid = Grid<HOST_POINTS, HOST_LIVE, HOST_WORDS>;
/// A wide grid for host tools with large windows or many points (about 65 MB: allocate it
/// on the heap, off the stack).
pub type LargeGrid = Grid<LARGE_POINTS, LARGE_LIVE, LARGE_WORDS, WIDE_SLOTS, LARGE_MASK_BYTES>;
/// The fixed-point colony for [`LargeGrid`].
pub type LargeColony = Colony<Fixed, LARGE_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS>;
/// Optimum scratch for [`LargeGrid`].
pub type LargeOptimum = GridOptimum<LARGE_POINTS>;

/// The fixed-point colony for [`HostGrid`].
pub type HostColony = Colony<Fixed, HOST_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS>;
/// The `f32` reference colony for [`HostGrid`].
pub type HostFloatColony = Colony<Float, HOST_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS>;
/// Optimum scratch for [`HostGrid`].
pub type HostOptimum = GridOptimum<HOST_POINTS>;
/// A path on [`HostGrid`].
pub type HostPath = GridPath<{ HOST_MOVES + 1 }>;

/// What one more unit of a capacity costs in the small preset's types, in bytes: the
/// difference of the sizes of two instantiations that differ in that capacity alone, so it is
/// measured (on the target it is compiled for), not estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CapacityCost {
    /// [`SmallGrid`] bytes per 32 grid points: η (`u16` each) and one live-bitmap word with
    /// its rank.
    pub grid_per_32_points: usize,
    /// [`SmallGrid`] bytes per live point: its move mask.
    pub grid_per_live_point: usize,
    /// [`SmallColony`] bytes per 32 grid points: τ.
    pub colony_per_32_points: usize,
    /// [`SmallScene`] bytes per obstacle: its hull (vertices, faces, box) and its inflated
    /// solid.
    pub scene_per_obstacle: usize,
}

/// The [`CapacityCost`] of the small preset (`SmallGrid`, `SmallColony`, `SmallScene`).
pub const fn small_capacity_cost() -> CapacityCost {
    use core::mem::size_of;
    const MORE: usize = SMALL_POINTS + 32;
    type MorePoints = Grid<MORE, SMALL_LIVE, { words_for(MORE) }>;
    type MoreLive = Grid<SMALL_POINTS, { SMALL_LIVE + 8 }, { words_for(SMALL_POINTS) }>;
    type MoreTau = Colony<Fixed, MORE, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;
    type MoreObstacles = Scene<{ SMALL_OBSTACLES + 1 }, SMALL_VERTICES, SMALL_FACES>;
    CapacityCost {
        grid_per_32_points: size_of::<MorePoints>() - size_of::<SmallGrid>(),
        grid_per_live_point: (size_of::<MoreLive>() - size_of::<SmallGrid>()) / 8,
        colony_per_32_points: size_of::<MoreTau>() - size_of::<SmallColony>(),
        scene_per_obstacle: size_of::<MoreObstacles>() - size_of::<SmallScene>(),
    }
}

/// The paper scene, validated.
pub fn paper_scene() -> Result<Scene, SceneError> {
    let [a, b, c] = &PAPER_OBSTACLES;
    Scene::new_checked(PAPER_PARAMS, &[a, b, c])
}

/// Test support: the paper scene's grids, for every unit test that needs one.
#[cfg(test)]
pub(crate) mod testing {
    extern crate std;
    use super::{SmallGrid, paper_scene};
    use crate::params::Heuristic;
    use crate::scene::{MainAxis, Scene, SceneParams};
    use std::boxed::Box;

    /// The paper scene's grid with heuristic `h` (on the heap: 36 KB).
    pub(crate) fn paper_grid(h: Heuristic) -> Box<SmallGrid> {
        let mut g = Box::new(SmallGrid::new());
        g.build(&paper_scene().unwrap(), h).unwrap();
        g
    }

    /// An open box along x from the origin to `bounds_max`: unit spacing, no clearance.
    pub(crate) fn open_params(
        bounds_max: [f64; 3],
        window: [u16; 2],
        start: [f64; 3],
        goal: [f64; 3],
    ) -> SceneParams {
        SceneParams {
            main_axis: MainAxis::X,
            bounds_min: [0.0; 3],
            bounds_max,
            spacing: [1.0; 3],
            window,
            clearance: 0.0,
            start,
            goal,
        }
    }

    /// The grid of `params` with no obstacle, heuristic `h` (on the heap).
    pub(crate) fn open_grid(params: SceneParams, h: Heuristic) -> Box<SmallGrid> {
        let mut g = Box::new(SmallGrid::new());
        g.build(&Scene::<1>::new_checked(params, &[]).unwrap(), h)
            .unwrap();
        g
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;

    /// The measured costs are what the layouts say: η `u16` + a bitmap and a rank word per 32
    /// points, 7 mask bytes per live point, τ `u16` per point, and an obstacle is its hull's
    /// vertices, two sets of faces (`f64` planes) and boxes, plus the vectors' lengths.
    #[test]
    fn capacity_costs_are_the_layouts() {
        let c = small_capacity_cost();
        std::println!("{c:?}");
        assert_eq!(c.grid_per_32_points, 32 * 2 + 4 + 4);
        assert_eq!(c.grid_per_live_point, 7);
        assert_eq!(c.colony_per_32_points, 32 * 2);
        let vec_len = core::mem::size_of::<usize>();
        let solid = SMALL_FACES * 32 + vec_len + 48;
        let shape = SMALL_VERTICES * 24 + vec_len + solid;
        assert_eq!(c.scene_per_obstacle, shape + solid);
        // The host's default obstacle (16 vertices, 28 faces), by the same layout.
        use crate::geometry::{MAX_FACES, MAX_VERTICES};
        let host = core::mem::size_of::<crate::scene::Obstacle>();
        std::println!("host obstacle {host} B");
        let solid = MAX_FACES * 32 + vec_len + 48;
        assert_eq!(host, MAX_VERTICES * 24 + vec_len + solid + solid);
    }

    #[test]
    fn a_small_scene_fits_the_storage_of_a_small_colony() {
        assert!(core::mem::size_of::<SmallScene>() <= SmallColony::memory_bytes());
        assert!(SMALL_OBSTACLES >= PAPER_OBSTACLES.len());
    }
}

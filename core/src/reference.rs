//! The paper's experiment as constants (SPEC §1), and capacity presets.
//!
//! `scenes/paper.toml` is the same scene as a file; a test keeps the two identical. The
//! firmware plans this scene without a file system, and the capacities below are sized so
//! that the whole planner for it fits the RAM budget of a small Cortex-M.

use crate::colony::{Colony, Fixed, Float};
use crate::grid::{Grid, WIDE_SLOTS, words_for};
use crate::optimum::GridOptimum;
use crate::path::GridPath;
use crate::scene::{MainAxis, Scene, SceneError, SceneParams};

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
/// colony runs (a unit test checks it).
pub const SMALL_OBSTACLES: usize = 4;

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

/// A scene sized for a microcontroller.
pub type SmallScene = Scene<SMALL_OBSTACLES>;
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
    use super::*;

    #[test]
    fn a_small_scene_fits_the_storage_of_a_small_colony() {
        assert!(core::mem::size_of::<SmallScene>() <= SmallColony::memory_bytes());
        assert!(SMALL_OBSTACLES >= PAPER_OBSTACLES.len());
    }
}

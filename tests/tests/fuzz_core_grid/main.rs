//! Fuzzing the core's scene validation and grid build on arbitrary numbers (issue 7).
//!
//! Every case builds `SceneParams` and obstacle vertex lists, mostly near a valid scene so
//! that many cases get past validation, with any number replaced now and then by a nasty
//! value (NaN, ±inf, huge, tiny, subnormal, ±0), bounds inverted, vertices duplicated or
//! made coplanar, the start put on an obstacle face, spacings zero or huge. Then:
//!
//! - `Scene::new_checked` returns `Ok` or a typed `SceneError`, never panics;
//! - an `Ok` scene's `SmallGrid` build returns `Ok` or a typed `GridError`;
//! - an `Ok` grid satisfies its invariants: point counts, start and goal indices, every
//!   mask bit leads from a live point to a live point of the next plane by a clear segment;
//!   when reachable the DP optimum exists, is a valid path and is no longer than any colony
//!   path, and a short colony run (both kernels) succeeds with a valid best path.
//!
//! Findings are printed with their case seed; interesting inputs are kept as TOML under
//! `tests/fuzz-corpus/scene-toml/` (replayed by `fuzz_scene_toml.rs` and by
//! `corpus_scenes_keep_core_invariants` here). Cases come from [`generate`], the invariants
//! are checked by [`exercise`].

use spacearm_core::colony::{ColonyConfig, ColonyError, Fixed, Float, Kernel, Preset};
use spacearm_core::geometry::vec3;
use spacearm_core::grid::{GridError, Heuristic};
use spacearm_core::optimum::{GridOptimum, OptimumError};
use spacearm_core::reference::{SMALL_MOVES, SMALL_POINTS, SmallGrid, SmallPath};
use spacearm_core::scene::{MainAxis, Scene, SceneError, SceneParams};
use spacearm_tests::fuzz::{self, Budget, NASTY_F64, Report, Rng};
use spacearm_tests::runs::SmallColonyOf;

type P3 = [f64; 3];

mod exercise;
mod generate;

use exercise::exercise;
use generate::{Case, generate};

#[test]
fn fuzz_core_scene_and_grid_never_panic() {
    let budget = Budget::from_env();
    let report = fuzz::run(
        "core-grid",
        &budget,
        |rng, report| exercise(&generate(rng), report),
        |seed| format!("{:#?}", generate(&mut Rng::new(seed))).into_bytes(),
    );
    report.finish("core-grid", &budget);
}

/// The scene files of the corpus, read with the `toml` crate straight into core numbers
/// (not through host-sim), keep the invariants above.
#[test]
fn corpus_scenes_keep_core_invariants() {
    #[derive(serde::Deserialize)]
    struct F {
        grid: G,
        #[serde(default)]
        obstacle: Vec<O>,
    }
    #[derive(serde::Deserialize)]
    struct G {
        main_axis: String,
        bounds: B,
        spacing: P3,
        window: [u16; 2],
        clearance: f64,
        start: P3,
        goal: P3,
    }
    #[derive(serde::Deserialize)]
    struct B {
        min: P3,
        max: P3,
    }
    #[derive(serde::Deserialize)]
    struct O {
        vertices: Vec<P3>,
    }
    let mut n = 0;
    for f in fuzz::corpus_files("scene-toml", "toml") {
        let text = std::fs::read_to_string(&f).expect("readable");
        let Ok(file) = toml::from_str::<F>(&text) else {
            continue;
        };
        let g = file.grid;
        for heuristic in [Heuristic::Ratio, Heuristic::Product, Heuristic::Detour] {
            let case = Case {
                params: SceneParams {
                    main_axis: if g.main_axis == "x" {
                        MainAxis::X
                    } else {
                        MainAxis::StartGoal
                    },
                    bounds_min: g.bounds.min,
                    bounds_max: g.bounds.max,
                    spacing: g.spacing,
                    window: g.window,
                    clearance: g.clearance,
                    start: g.start,
                    goal: g.goal,
                },
                obstacles: file.obstacle.iter().map(|o| o.vertices.clone()).collect(),
                heuristic,
            };
            exercise(&case, &mut Report::default())
                .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        }
        n += 1;
    }
    assert!(n >= 5, "only {n} corpus scenes parsed");
}

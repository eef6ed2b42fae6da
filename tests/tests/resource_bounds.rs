//! Resource bounds (issue 7): the work of one colony step and of the grid build is bounded
//! by the capacities, whatever the input.
//!
//! The core has no work counters (none in its hot loops, on purpose), so the work is counted
//! here through the public API, from the same tables the loops read:
//!
//! - **Grid build.** Each pass visits every grid point once and, for a point, every window
//!   offset whose target lies in the next plane; each such pair costs one segment test per
//!   obstacle (the Cyrus–Beck clip loops over at most `MAX_FACES` faces). The number of
//!   pairs, counted from the frame, is at most `points × offsets ≤ P × MAX_OFFSETS`.
//! - **Colony step.** Each ant makes exactly `planes − 1 ≤ N` moves; at a point it weighs
//!   the candidates of the point's move mask, so its walk costs at most
//!   `Σ over planes of max popcount(mask)` candidate weighings, counted from the grid, and at
//!   most `N × MAX_OFFSETS`. A step is `ants ≤ A` walks plus one pheromone update over at
//!   most `P` points. Every step advances the iteration by exactly one, a finished colony's
//!   step does no work, and `run` stops after the configured iterations.
//!
//! The scenes are the worst cases at the `SmallGrid` capacity: the largest window the move
//! mask holds (55 offsets: `[2, 5]` or `[5, 2]`) over a grid that fills `SMALL_POINTS` as
//! far as the live-point capacity allows, with and without obstacles. Time is not asserted.
//! A hook to count the real inner iterations (a `work-counters` cargo feature adding
//! counters to `Ctx::clear` and the walk's candidate loop, off by default) is proposed in
//! the issue rather than added to the hot loops.

use spacearm_core::colony::{Colony, ColonyConfig, ColonyError, Fixed, Float, Kernel, Preset};
use spacearm_core::geometry::MAX_FACES;
use spacearm_core::grid::{GridError, Heuristic, MAX_OFFSETS};
use spacearm_core::params::MAX_WINDOW_OFFSETS;
use spacearm_core::reference::{
    SMALL_ANTS, SMALL_ITERATIONS, SMALL_LIVE, SMALL_MOVES, SMALL_POINTS, SmallGrid,
};
use spacearm_core::scene::{MAX_OBSTACLES, MainAxis, Scene, SceneError, SceneParams};
use spacearm_tests::runs::SmallColonyOf;

/// Every window the scene accepts has at most `MAX_WINDOW_OFFSETS` (255) offsets, the largest
/// [7, 8]'s 255; the narrow grid builds those of at most `MAX_OFFSETS` (the largest has 55) and
/// refuses the rest by name.
#[test]
fn the_largest_accepted_window_has_255_offsets_and_the_narrow_grid_55() {
    let (mut largest, mut narrow) = (0, 0);
    for a in 1..=60u16 {
        for b in 1..=60u16 {
            let p = params([8, 8], [a, b], 1.0);
            let n = (2 * usize::from(a) + 1) * (2 * usize::from(b) + 1);
            match Scene::<1>::new_checked(p, &[]) {
                Ok(s) => {
                    assert!(
                        n <= MAX_WINDOW_OFFSETS,
                        "window {a}x{b}: {n} offsets accepted"
                    );
                    largest = largest.max(n);
                    let mut g = Box::new(SmallGrid::new());
                    match g.build(&s, Heuristic::Ratio) {
                        Ok(_) => {
                            assert!(n <= MAX_OFFSETS);
                            assert_eq!(g.offsets().count(), n);
                            narrow = narrow.max(n);
                        }
                        Err(e) => {
                            let want = GridError::TooManyOffsets {
                                needed: n as u32,
                                capacity: MAX_OFFSETS as u32,
                            };
                            assert_eq!(e, want, "window {a}x{b}");
                        }
                    }
                }
                Err(e) => {
                    assert_eq!(e, SceneError::WindowTooLarge, "window {a}x{b}");
                    assert!(n > MAX_WINDOW_OFFSETS);
                }
            }
        }
    }
    assert_eq!((largest, narrow), (255, 55));
}

/// Planes along x, `rows × cols` cross-section with unit spacing, start and goal centred.
fn params(cross: [u16; 2], window: [u16; 2], clearance: f64) -> SceneParams {
    let planes = SMALL_MOVES as f64; // planes − 1 = SMALL_MOVES
    let (r, c) = (f64::from(cross[0] - 1), f64::from(cross[1] - 1));
    SceneParams {
        main_axis: MainAxis::X,
        bounds_min: [0.0; 3],
        bounds_max: [planes, r, c],
        spacing: [1.0; 3],
        window,
        clearance,
        start: [0.0, (r / 2.0).floor(), (c / 2.0).floor()],
        goal: [planes, (r / 2.0).floor(), (c / 2.0).floor()],
    }
}

/// A column of boxes across the middle planes: many segment tests fail and succeed.
fn pillars(cross: [u16; 2]) -> Vec<Vec<[f64; 3]>> {
    let mut out = Vec::new();
    for (i, x) in [5.0, 11.0, 17.0].into_iter().enumerate() {
        let y = if i % 2 == 0 {
            1.0
        } else {
            f64::from(cross[0]) - 5.0
        };
        let (y0, y1, z0, z1) = (y, y + 3.0, 1.0, f64::from(cross[1]) - 3.0);
        out.push(
            (0..8)
                .map(|m| {
                    [
                        if m & 1 == 0 { x } else { x + 1.5 },
                        if m & 2 == 0 { y0 } else { y1 },
                        if m & 4 == 0 { z0 } else { z1 },
                    ]
                })
                .collect(),
        );
    }
    out
}

/// The (point, offset) pairs one build pass examines: targets inside the next plane.
fn candidate_pairs(g: &SmallGrid) -> u64 {
    let f = g.frame().expect("built");
    let [planes, rows, cols] = f.dims();
    let off = g.offsets();
    let mut pairs = 0u64;
    for _ in 0..planes - 1 {
        for j in 0..rows {
            for k in 0..cols {
                pairs += (0..off.count())
                    .filter(|&o| {
                        let (dj, dk) = off.step(o);
                        let (tj, tk) = (i64::from(j) + i64::from(dj), i64::from(k) + i64::from(dk));
                        (0..i64::from(rows)).contains(&tj) && (0..i64::from(cols)).contains(&tk)
                    })
                    .count() as u64;
            }
        }
    }
    pairs
}

/// The most candidates one ant can weigh in one walk: per plane, the largest mask.
fn worst_walk(g: &SmallGrid) -> u64 {
    let f = g.frame().expect("built");
    (0..f.dims()[0] - 1)
        .map(|i| {
            f.plane_range(i)
                .filter(|&p| g.is_live(p))
                .map(|p| u64::from(g.mask(p).count_ones()))
                .max()
                .unwrap_or(0)
        })
        .sum()
}

/// Finds the largest cross-section (rows, cols) whose grid fits `SMALL_POINTS` and whose
/// live points fit `SMALL_LIVE` with this window and these obstacles.
fn worst_case_grid(window: [u16; 2], obstacles: bool) -> (Scene, Box<SmallGrid>, [u16; 2]) {
    let mut shapes: Vec<[u16; 2]> = (4..=40u16)
        .flat_map(|r| (4..=40u16).map(move |c| [r, c]))
        .filter(|[r, c]| (SMALL_MOVES + 1) * usize::from(*r) * usize::from(*c) <= SMALL_POINTS)
        .collect();
    // Largest grids first; among equals, the squarer cross-section.
    shapes.sort_by_key(|[r, c]| {
        (
            std::cmp::Reverse(u32::from(*r) * u32::from(*c)),
            r.abs_diff(*c),
        )
    });
    for cross in shapes {
        let obs = if obstacles { pillars(cross) } else { vec![] };
        let slices: Vec<&[[f64; 3]]> = obs.iter().map(Vec::as_slice).collect();
        let Ok(scene) = Scene::new_checked(params(cross, window, 0.3), &slices) else {
            continue;
        };
        let mut g = Box::new(SmallGrid::new());
        match g.build(&scene, Heuristic::Ratio) {
            Ok(s) if s.reachable => return (scene, g, cross),
            Ok(_) | Err(GridError::TooManyLivePoints { .. }) => {}
            Err(e) => panic!("unexpected {e:?}"),
        }
    }
    panic!("no grid fits the capacities")
}

#[test]
fn grid_build_work_is_bounded_by_points_times_offsets() {
    for window in [[2, 5], [5, 2], [3, 3]] {
        for obstacles in [false, true] {
            let (scene, g, cross) = worst_case_grid(window, obstacles);
            let stats = g.stats();
            let offsets = g.offsets().count() as u64;
            let pairs = candidate_pairs(&g);
            let o = scene.obstacles().len() as u64;
            let face_tests_per_pass = pairs * o * MAX_FACES as u64;
            eprintln!(
                "window {window:?}, {} obstacles, cross-section {cross:?}: {} points, {} live, \
                 {offsets} offsets, {pairs} move candidates per pass (bound {}), \
                 <= {face_tests_per_pass} face tests per pass",
                o,
                stats.points,
                stats.live,
                u64::from(stats.points) * offsets
            );
            assert!(stats.points as usize <= SMALL_POINTS && stats.live as usize <= SMALL_LIVE);
            assert!(pairs <= u64::from(stats.points) * offsets);
            assert!(pairs <= (SMALL_POINTS * MAX_OFFSETS) as u64);
            assert!(
                face_tests_per_pass
                    <= (SMALL_POINTS * MAX_OFFSETS * MAX_OBSTACLES * MAX_FACES) as u64
            );
            // Masks only hold offsets of the window.
            for p in 0..stats.points {
                assert!(g.mask(p) >> offsets == 0);
            }
        }
    }
}

fn step_is_bounded<K: Kernel>(g: &SmallGrid, cfg: &ColonyConfig) {
    let moves = g.frame().expect("built").dims()[0] as u64 - 1;
    let walk = worst_walk(g);
    let per_step = u64::from(cfg.ants) * walk;
    eprintln!(
        "{}: {} ants x {moves} moves, worst walk {walk} candidates, step <= {per_step} \
         weighings (bound {}) + {} pheromone points",
        K::NAME,
        cfg.ants,
        (SMALL_ANTS * SMALL_MOVES * MAX_OFFSETS) as u64,
        SMALL_POINTS
    );
    assert!(moves as usize <= SMALL_MOVES);
    assert!(walk <= moves * MAX_OFFSETS as u64);
    assert!(per_step <= (SMALL_ANTS * SMALL_MOVES * MAX_OFFSETS) as u64);
    let mut c: Box<SmallColonyOf<K>> = Box::new(Colony::new());
    c.start(g, cfg, 42).expect("starts");
    for i in 1..=u32::from(cfg.iterations) {
        let p = c.step(g).expect("steps");
        assert_eq!(p.iteration, i, "one step is one iteration");
        assert_eq!(p.done, i == u32::from(cfg.iterations));
    }
    // A finished colony does no more work.
    let p = c.step(g).expect("done colony steps");
    assert_eq!(p.iteration, u32::from(cfg.iterations));
    assert_eq!(c.history().len(), usize::from(cfg.iterations));
    let p = c.run(g).expect("done colony runs");
    assert_eq!(p.iteration, u32::from(cfg.iterations));
}

#[test]
fn colony_step_work_is_bounded_by_ants_moves_and_offsets() {
    let (_, g, _) = worst_case_grid([2, 5], true);
    let mut improved = ColonyConfig::improved(Preset::Tuned);
    improved.ants = SMALL_ANTS as u16;
    improved.iterations = 3;
    let mut classic = ColonyConfig::classic();
    classic.ants = SMALL_ANTS as u16;
    classic.iterations = 3;
    step_is_bounded::<Fixed>(&g, &improved);
    step_is_bounded::<Fixed>(&g, &classic);
    step_is_bounded::<Float>(&g, &improved);
    step_is_bounded::<Float>(&g, &classic);
}

#[test]
fn capacities_are_enforced_before_any_work() {
    let (_, g, _) = worst_case_grid([3, 3], false);
    let mut cfg = ColonyConfig::improved(Preset::Tuned);
    cfg.ants = SMALL_ANTS as u16 + 1;
    let mut c: Box<SmallColonyOf<Fixed>> = Box::new(Colony::new());
    assert_eq!(c.start(&g, &cfg, 1), Err(ColonyError::TooManyAnts));
    cfg.ants = 1;
    cfg.iterations = SMALL_ITERATIONS as u16 + 1;
    assert_eq!(c.start(&g, &cfg, 1), Err(ColonyError::TooManyIterations));
    assert_eq!(c.step(&g), Err(ColonyError::NotStarted));
    // One plane more than the colony's path capacity: refused at start, not during a walk.
    let mut p = params([6, 6], [1, 1], 0.0);
    p.bounds_max[0] += 1.0;
    p.goal[0] += 1.0;
    let s = Scene::<1>::new_checked(p, &[]).expect("valid");
    let mut big = Box::new(SmallGrid::new());
    big.build(&s, Heuristic::Ratio).expect("fits the points");
    cfg.iterations = 1;
    assert_eq!(c.start(&big, &cfg, 1), Err(ColonyError::GridTooLarge));
    // More points than the grid holds: refused before any pass.
    let mut p = params([40, 40], [1, 1], 0.0);
    p.bounds_max[0] = 100.0;
    p.goal[0] = 100.0;
    let s = Scene::<1>::new_checked(p, &[]).expect("valid");
    assert!(matches!(
        big.build(&s, Heuristic::Ratio),
        Err(GridError::TooManyPoints { .. })
    ));
}

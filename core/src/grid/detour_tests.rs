//! Tests of the [`Heuristic::Detour`] tables: the lower bound's closed form, its
//! admissibility on the paper grid, and the code-difference range the colony relies on.

extern crate std;

use super::lower_bound::moves_lower_bound;
use super::*;
use crate::optimum::GridOptimum;
use crate::path::GridPath;
use crate::reference::testing::paper_grid;
use crate::reference::{SMALL_MOVES, SMALL_POINTS, SmallGrid, paper_scene};

/// A 3×3 window's offsets on a grid of spacing `h`.
fn window_offsets(h: [f64; 3]) -> Offsets {
    use crate::scene::{MainAxis, Scene, SceneParams};
    let params = SceneParams {
        main_axis: MainAxis::X,
        bounds_min: [0.0, 0.0, 0.0],
        bounds_max: [h[0] * 4.0, h[1] * 20.0, h[2] * 20.0],
        spacing: h,
        window: [3, 3],
        clearance: 0.0,
        start: [0.0, 0.0, 0.0],
        goal: [h[0] * 4.0, 0.0, 0.0],
    };
    let scene: Scene = Scene::new_checked(params, &[]).unwrap();
    let frame = crate::frame::Frame::new(scene.params()).unwrap();
    Offsets::build(&frame, [3, 3])
}

/// Brute force: the shortest `n` moves with steps in `[-w, w]²` reaching `(dj, dk)`.
fn brute(n: u32, dj: i32, dk: i32, h: [f64; 3], w: i32) -> f64 {
    if n == 0 {
        return if dj == 0 && dk == 0 {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let mut best = f64::INFINITY;
    for a in -w..=w {
        for b in -w..=w {
            let (y, z) = (f64::from(a) * h[1], f64::from(b) * h[2]);
            let d = libm::sqrt(h[0] * h[0] + y * y + z * z);
            best = best.min(d + brute(n - 1, dj - a, dk - b, h, w));
        }
    }
    best
}

#[test]
fn lower_bound_is_admissible_and_exact_on_a_cubic_grid() {
    for h in [[1.0, 1.0, 1.0], [1.3, 0.7, 1.1], [0.5, 1.0, 2.0]] {
        let offsets = window_offsets(h);
        for n in 1..=3u32 {
            for dj in 0..=(3 * n) {
                for dk in 0..=(3 * n) {
                    let lb = moves_lower_bound(&offsets, n, dj, dk, h);
                    let exact = brute(n, dj as i32, dk as i32, h, 3);
                    let straight = libm::sqrt(
                        (f64::from(n) * h[0]).powi(2)
                            + (f64::from(dj) * h[1]).powi(2)
                            + (f64::from(dk) * h[2]).powi(2),
                    );
                    assert!(
                        lb <= exact + 1e-9,
                        "n {n} dj {dj} dk {dk} h {h:?}: {lb} > {exact}"
                    );
                    assert!(
                        lb >= straight - 1e-9,
                        "n {n} dj {dj} dk {dk} h {h:?}: {lb} below straight line {straight} ({} offsets)",
                        offsets.count()
                    );
                    if h == [1.0, 1.0, 1.0] {
                        assert!(
                            (lb - exact).abs() < 1e-9,
                            "n {n} dj {dj} dk {dk}: {lb} vs {exact}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn lower_bound_never_exceeds_the_optimal_remainder() {
    let grid = paper_grid(Heuristic::Detour);
    let mut dp = std::boxed::Box::new(GridOptimum::<SMALL_POINTS>::new());
    let path: GridPath<{ SMALL_MOVES + 1 }> = dp.solve(&grid).unwrap();
    let pts = path.points();
    let mut rest = path.length();
    for w in pts.windows(2) {
        let lb = grid.lower_bound_to_goal(w[0]);
        assert!(lb <= rest + 1e-9, "lower bound {lb} above remainder {rest}");
        rest -= (grid.world(w[1]) - grid.world(w[0])).norm();
    }
    assert!(grid.lower_bound_to_goal(grid.start()) > 22.38);
    // Consistency on every feasible move, up to the window-edge slack (documented).
    for (g, o, t) in feasible_moves(&grid) {
        let (lg, lt) = (grid.lower_bound_to_goal(g), grid.lower_bound_to_goal(t));
        assert!(
            lg <= grid.offsets().exact(o) + lt + 1e-9,
            "inconsistent at {:?} -> {:?}: {lg} > {} + {lt}",
            grid.coord(g),
            grid.coord(t),
            grid.offsets().exact(o)
        );
    }
}

/// Every feasible move of a grid: (point, offset, target).
fn feasible_moves(grid: &SmallGrid) -> impl Iterator<Item = (u32, usize, u32)> + '_ {
    (0..grid.stats().points).flat_map(move |g| {
        let m = grid.mask(g);
        (0..64)
            .filter(move |o| m >> o & 1 == 1)
            .map(move |o| (g, o, grid.target(g, o)))
    })
}

#[test]
fn detour_code_differences_stay_within_the_bias_and_i16() {
    // The colony adds 6 halvings (384 units) to d(o) + c(t) − c(here), read as i16.
    for lambda in [0.25, DETOUR_LAMBDA, DETOUR_LAMBDA_MAX] {
        let mut grid = paper_grid(Heuristic::Ratio);
        grid.build_detour(&paper_scene().unwrap(), lambda).unwrap();
        assert_eq!(grid.detour_lambda(), Some(lambda));
        let (mut lo, mut hi) = (i32::MAX, i32::MIN);
        for (g, o, t) in feasible_moves(&grid) {
            let raw = i32::from(grid.offsets().detour(o)) + i32::from(grid.eta(t))
                - i32::from(grid.eta(g));
            let rel = i32::from(
                grid.offsets()
                    .detour(o)
                    .wrapping_add(grid.eta(t))
                    .wrapping_sub(grid.eta(g)) as i16,
            );
            // Away from the 2^16 wrap the two readings agree.
            if raw.abs() < 30_000 {
                assert_eq!(raw, rel);
            }
            lo = lo.min(rel);
            hi = hi.max(rel);
        }
        assert!(lo + 384 >= 0, "λ {lambda}: smallest difference {lo}");
        assert!(hi < 30_000, "λ {lambda}: largest difference {hi}");
    }
}

#[test]
fn detour_build_checks_lambda_and_keeps_liveness() {
    let scene = paper_scene().unwrap();
    let mut grid = SmallGrid::new();
    for bad in [0.0, -1.0, f64::NAN, DETOUR_LAMBDA_MAX * 2.0] {
        assert_eq!(grid.build_detour(&scene, bad), Err(GridError::Lambda));
        assert!(grid.frame().is_none());
    }
    let ratio = paper_grid(Heuristic::Ratio);
    let detour = paper_grid(Heuristic::Detour);
    assert_eq!(ratio.stats(), detour.stats());
    assert_eq!(ratio.detour_lambda(), None);
    for g in 0..ratio.stats().points {
        assert_eq!(ratio.is_live(g), detour.is_live(g));
        assert_eq!(ratio.mask(g), detour.mask(g));
    }
}

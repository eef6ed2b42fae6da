//! The grid optimum (dynamic programming) against brute force: on tiny scenes (5 planes of
//! 4 × 4 points, window 1, one random box or tetrahedron; 40 placements, both frames where
//! they fit) every start-to-goal offset sequence is enumerated and checked by the independent
//! checker, and the DP length equals the brute-force minimum to 1e-12 (relative); the DP path
//! is itself valid; and when brute force finds no valid path the DP and the grid say
//! `Unreachable`.

use spacearm_core::optimum::{GridOptimum, OptimumError};
use spacearm_core::reference::{SMALL_POINTS, SmallGrid, SmallPath};
use spacearm_tests::bridge::{self, BuildError, world_points};
use spacearm_tests::fuzz::Rng;
use spacearm_tests::{Axis, Checker, P3, RawScene, brute_force};

/// A whole number in `0..n`, as a coordinate (the fuzz harness's splitmix64, so every run
/// draws the same scenes).
fn int(rng: &mut Rng, n: u32) -> f64 {
    rng.range(0.0, f64::from(n)).floor()
}

fn solve(grid: &SmallGrid) -> Result<SmallPath, OptimumError> {
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    dp.solve(grid)
}

/// 5 planes × 4 × 4, window 1, one obstacle: a box or a tetrahedron somewhere in the middle.
fn tiny(rng: &mut Rng) -> RawScene {
    let c = [
        rng.range(1.0, 3.0),
        rng.range(0.5, 2.5),
        rng.range(0.5, 2.5),
    ];
    let obstacle: Vec<P3> = if rng.range(0.0, 1.0) < 0.5 {
        let h = [
            rng.range(0.2, 1.0),
            rng.range(0.2, 1.5),
            rng.range(0.2, 1.5),
        ];
        (0..8)
            .map(|m| {
                [
                    c[0] + if m & 1 == 0 { -h[0] } else { h[0] },
                    c[1] + if m & 2 == 0 { -h[1] } else { h[1] },
                    c[2] + if m & 4 == 0 { -h[2] } else { h[2] },
                ]
            })
            .collect()
    } else {
        let s = rng.range(0.8, 2.0);
        vec![
            [c[0] - s / 2.0, c[1] - s / 2.0, c[2] - s / 2.0],
            [c[0] + s / 2.0, c[1] - s / 3.0, c[2] - s / 4.0],
            [c[0] - s / 3.0, c[1] + s / 2.0, c[2] - s / 5.0],
            [c[0] - s / 4.0, c[1] - s / 5.0, c[2] + s / 2.0],
        ]
    };
    RawScene {
        axis: Axis::X,
        min: [0.0, 0.0, 0.0],
        max: [4.0, 3.0, 3.0],
        spacing: [1.0, 1.0, 1.0],
        window: [1, 1],
        clearance: rng.range(0.0, 0.3),
        start: [0.0, int(rng, 4), int(rng, 4)],
        goal: [4.0, int(rng, 4), int(rng, 4)],
        obstacles: vec![obstacle],
    }
}

/// Checks one scene; returns whether it was reachable, or `None` when it had to be skipped
/// (endpoint inside the obstacle, or a boundary case the checker cannot decide).
fn dp_equals_brute_force(raw: &RawScene) -> Option<bool> {
    let (_, grid) = match bridge::small_grid(raw) {
        Ok(x) => x,
        Err(BuildError::Scene(_)) => return None,
        Err(e) => panic!("{e:?}"),
    };
    let checker = Checker::new(raw).unwrap();
    let brute = brute_force(&checker);
    if !brute.is_certain() {
        return None;
    }
    let sweep = checker.graph().answer();
    assert_eq!(
        brute, sweep,
        "brute force and the checker's own sweep agree"
    );
    match (solve(&grid), brute.strict) {
        (Ok(path), Some(min)) => {
            let len = path.length();
            assert!(
                (len - min).abs() <= 1e-12 * min,
                "DP {len} vs brute force {min} on {raw:?}"
            );
            let pts = world_points(&grid, &path);
            assert!(checker.check_path(&pts, len).is_ok());
            assert!(grid.is_reachable());
            Some(true)
        }
        (Err(OptimumError::Unreachable), None) => {
            assert!(!grid.is_reachable());
            Some(false)
        }
        (dp, bf) => panic!("DP {dp:?} vs brute force {bf:?} on {raw:?}"),
    }
}

#[test]
fn dp_equals_brute_force_on_tiny_x_scenes() {
    let mut rng = Rng::new(5);
    let (mut reachable, mut unreachable) = (0, 0);
    let mut n = 0;
    while n < 40 {
        let raw = tiny(&mut rng);
        match dp_equals_brute_force(&raw) {
            Some(true) => reachable += 1,
            Some(false) => unreachable += 1,
            None => continue,
        }
        n += 1;
    }
    println!("{reachable} reachable, {unreachable} unreachable");
    assert!(reachable >= 20, "{reachable} reachable scenes");
}

#[test]
fn dp_equals_brute_force_on_tiny_start_goal_scenes() {
    let mut rng = Rng::new(77);
    let mut n = 0;
    while n < 20 {
        let mut raw = tiny(&mut rng);
        raw.axis = Axis::StartGoal;
        raw.start = [
            rng.range(0.0, 1.0),
            rng.range(0.0, 3.0),
            rng.range(0.0, 3.0),
        ];
        raw.goal = [
            rng.range(3.0, 4.0),
            rng.range(0.0, 3.0),
            rng.range(0.0, 3.0),
        ];
        raw.spacing = [1.2, 1.0, 1.0];
        if dp_equals_brute_force(&raw).is_some() {
            n += 1;
        }
    }
}

#[test]
fn a_wall_makes_every_path_invalid() {
    let mut raw = tiny(&mut Rng::new(1));
    raw.obstacles = vec![
        (0..8)
            .map(|m| {
                [
                    if m & 1 == 0 { 1.6 } else { 2.4 },
                    if m & 2 == 0 { -1.0 } else { 4.0 },
                    if m & 4 == 0 { -1.0 } else { 4.0 },
                ]
            })
            .collect(),
    ];
    assert_eq!(dp_equals_brute_force(&raw), Some(false));
    // A hole through the wall (two slabs leaving y in (1.2, 1.8) open) lets paths through.
    let slab = |y0: f64, y1: f64| -> Vec<P3> {
        (0..8)
            .map(|m| {
                [
                    if m & 1 == 0 { 1.6 } else { 2.4 },
                    if m & 2 == 0 { y0 } else { y1 },
                    if m & 4 == 0 { -1.0 } else { 4.0 },
                ]
            })
            .collect()
    };
    raw.clearance = 0.0;
    raw.obstacles = vec![slab(-1.0, 0.5), slab(1.5, 4.0)];
    raw.start = [0.0, 1.0, 1.0];
    raw.goal = [4.0, 1.0, 2.0];
    assert_eq!(dp_equals_brute_force(&raw), Some(true));
}

#[test]
fn unbuilt_grid_has_no_optimum() {
    let grid = Box::new(SmallGrid::new());
    assert_eq!(solve(&grid).err(), Some(OptimumError::GridNotBuilt));
}

#[test]
fn result_capacity_too_small_is_path_too_long() {
    let (_, grid) = bridge::small_grid(&spacearm_tests::paper_raw()).unwrap();
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    // 21 points do not fit a path of capacity 20.
    assert_eq!(
        dp.solve::<_, _, _, _, _, 20>(&grid).err(),
        Some(OptimumError::PathTooLong)
    );
    assert!(dp.solve::<_, _, _, _, _, 21>(&grid).is_ok());
}

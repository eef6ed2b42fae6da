//! Unit tests of the parent module (moved out of it to keep it short).

use super::*;
use crate::reference::testing::paper_grid;
use crate::reference::{SmallColony, SmallGrid, SmallOptimum, paper_scene};

extern crate std;

#[test]
fn ranks_number_the_live_points_in_dense_order() {
    let g = paper_grid(Heuristic::Ratio);
    let mut next = 0;
    for p in 0..g.stats().points {
        match g.rank(p) {
            Some(r) => {
                assert!(g.is_live(p));
                assert_eq!(r, next);
                next += 1;
            }
            None => assert!(!g.is_live(p) && g.mask(p) == 0),
        }
    }
    assert_eq!(next, g.stats().live);
    assert!(g.rank(g.stats().points + 100).is_none());
}

#[test]
fn fixed_move_lengths_are_at_most_one_longest_move() {
    let g = paper_grid(Heuristic::Ratio);
    let o = g.offsets();
    let longest = (0..o.count()).map(|i| o.fixed(i)).max();
    assert_eq!(longest, Some(1 << LENGTH_FRAC_BITS));
    assert!((0..o.count()).all(|i| o.fixed(i) > 0));
}

#[test]
fn every_live_point_but_the_goal_has_a_move_and_the_goal_has_none() {
    let g = paper_grid(Heuristic::Ratio);
    let last = g.planes() - 1;
    for p in 0..g.stats().points {
        if !g.is_live(p) {
            continue;
        }
        let plane = g.coord(p)[0];
        if p == g.goal() {
            assert_eq!(g.mask(p), 0);
        } else {
            assert!(plane < last, "only the goal is live on the last plane");
            assert_ne!(g.mask(p), 0, "dead end at {:?}", g.coord(p));
        }
    }
    assert!(g.is_live(g.start()) && g.is_live(g.goal()));
}

#[test]
fn a_failed_build_leaves_the_grid_unbuilt_and_bumps_the_generation() {
    let mut g = paper_grid(Heuristic::Ratio);
    let before = g.generation();
    let mut p = *paper_scene().unwrap().params();
    p.spacing = [0.25, 0.25, 0.25];
    let big = crate::scene::Scene::<3>::new_checked(p, &[]).unwrap();
    assert!(matches!(
        g.build(&big, Heuristic::Ratio),
        Err(GridError::TooManyPoints { .. })
    ));
    assert_ne!(g.generation(), before);
    assert!(g.frame().is_none() && !g.is_reachable() && g.planes() == 0);
}

#[test]
fn the_paper_planner_fits_the_ram_budget() {
    // Grid + fixed-point colony is what the firmware keeps; the DP scratch is optional.
    let planner = SmallGrid::memory_bytes() + SmallColony::memory_bytes();
    std::println!(
        "grid {} B, colony {} B, optimum scratch {} B",
        SmallGrid::memory_bytes(),
        SmallColony::memory_bytes(),
        core::mem::size_of::<SmallOptimum>()
    );
    assert!(planner < 64 * 1024, "{planner} bytes");
}

/// `build_in` with caller storage that held a larger scene's `f32` images gives the grid
/// `build` gives (every η and mask, and the filter's counts), for both heuristics.
#[test]
fn build_in_stale_storage_is_build() {
    use crate::geometry::filter::SolidF32;
    use crate::reference::{PAPER_OBSTACLES, PAPER_PARAMS, SmallScene};
    let [a, b, c] = &PAPER_OBSTACLES;
    let three = SmallScene::new_checked(PAPER_PARAMS, &[a, b, c]).unwrap();
    let one = SmallScene::new_checked(PAPER_PARAMS, &[b]).unwrap();
    let mut solids = [SolidF32::EMPTY; crate::reference::SMALL_OBSTACLES];
    for h in [Heuristic::Ratio, Heuristic::Detour] {
        // (The host grid: one obstacle leaves more live points than the small grid holds.)
        let mut fresh = std::boxed::Box::new(crate::reference::HostGrid::new());
        let mut reused = std::boxed::Box::new(crate::reference::HostGrid::new());
        reused.build_in(&three, h, &mut solids).unwrap();
        let want = fresh.build(&one, h).unwrap();
        assert_eq!(reused.build_in(&one, h, &mut solids).unwrap(), want);
        assert_eq!(reused.filter_counts(), fresh.filter_counts());
        for p in 0..want.points {
            assert_eq!(reused.eta(p), fresh.eta(p), "{h:?} point {p}");
            assert_eq!(reused.mask(p), fresh.mask(p), "{h:?} point {p}");
        }
    }
}

/// `Scene::rebuild_each` builds the scene `rebuild` builds from the same lists, and refuses
/// what it refuses.
#[test]
fn rebuild_each_is_rebuild() {
    use crate::reference::{PAPER_OBSTACLES, PAPER_PARAMS, SmallScene};
    let lists: std::vec::Vec<&[[f64; 3]]> = PAPER_OBSTACLES.iter().map(|o| &o[..]).collect();
    let want = SmallScene::new_checked(PAPER_PARAMS, &lists).unwrap();
    let mut got = SmallScene::new();
    let each = |i: usize| heapless::Vec::from_slice(lists[i]).unwrap();
    got.rebuild_each(PAPER_PARAMS, lists.len(), each).unwrap();
    assert_eq!(got.obstacles(), want.obstacles());
    assert_eq!(got.params(), want.params());
    // A flat obstacle (all four vertices on one plane) is refused, by index, and resets.
    let flat = [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]];
    let bad = |i: usize| match i {
        1 => heapless::Vec::from_slice(&flat).unwrap(),
        _ => heapless::Vec::from_slice(lists[i]).unwrap(),
    };
    let mut slices = lists.clone();
    slices[1] = &flat;
    let refused = SmallScene::new_checked(PAPER_PARAMS, &slices).unwrap_err();
    assert_eq!(got.rebuild_each(PAPER_PARAMS, 3, bad), Err(refused));
    assert!(got.obstacles().is_empty());
}

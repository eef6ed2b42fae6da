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

//! The sweeps and the corridors against the DP's own optimum on the paper scene.

use super::via::farthest_apart;
use super::*;
use crate::params::Heuristic;
use crate::path::exact_length;
use crate::reference::{
    SMALL_MOVES, SMALL_POINTS, SmallGrid, SmallOptimum, SmallPath, paper_scene,
};

extern crate std;
use std::boxed::Box;

#[test]
fn through_lengths_paths_and_corridors_agree_with_the_optimum() {
    let mut g = Box::new(SmallGrid::new());
    g.build(&paper_scene().unwrap(), Heuristic::Ratio).unwrap();
    let mut solo = Box::new(SmallOptimum::new());
    let best: SmallPath = solo.solve(&g).unwrap();
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    let mut fw = Box::new(Corridors::new());
    let swept = fw.sweep(&mut dp, &g).unwrap();
    // The swept scratch gives the optimum's own path, bit for bit.
    let again: SmallPath = swept.optimum_path().unwrap();
    assert_eq!(again.points(), best.points());
    assert_eq!(again.length().to_bits(), best.length().to_bits());
    // The sweep adds from the goal back, a path's length from the start on.
    assert!((swept.optimum() - best.length()).abs() <= 1e-12 * best.length());
    // Every point of the optimum is passed by a path of the optimum's length, and the
    // best path through any live point has the length the sweeps say.
    for &p in best.points() {
        let t = swept.through(p).unwrap();
        assert!((t - best.length()).abs() <= 1e-12 * t, "{t}");
    }
    let frame = *g.frame().unwrap();
    for p in frame.plane_range(9).step_by(7) {
        let Some(t) = swept.through(p) else { continue };
        let moves = swept.path_through::<SMALL_MOVES>(p).unwrap();
        let path: SmallPath = GridPath::from_moves(&g, &moves).unwrap();
        assert!(path.points().contains(&p));
        assert!((exact_length(&g, &moves) - t).abs() <= 1e-12 * t);
        assert!(t >= best.length() * (1.0 - 1e-12));
    }
    let kept = swept.distinct::<6, SMALL_MOVES>(&CorridorConfig::new());
    assert!(
        kept.len() >= 2,
        "the paper scene has more than one corridor"
    );
    assert_eq!(kept[0].as_slice(), &best_moves(&g, &best)[..]);
    for (i, a) in kept.iter().enumerate() {
        let l = exact_length(&g, a);
        assert!(l <= best.length() * 1.06 + 1e-9);
        for b in &kept[..i] {
            assert!(farthest_apart(&g, a, b) >= 3);
        }
    }
}

fn best_moves(g: &SmallGrid, p: &SmallPath) -> std::vec::Vec<u8> {
    p.points()
        .windows(2)
        .map(|w| {
            (0..g.offsets().count())
                .find(|&o| g.target(w[0], o) == w[1])
                .unwrap() as u8
        })
        .collect()
}

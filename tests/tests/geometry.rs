//! Geometry through the independent checker: the move that cuts the corner of a frustum
//! between two free grid points is rejected by the checker, by the core's exact segment test
//! and by the grid (its mask bit is clear, so no planner can take it), while a check of the
//! end points alone would accept it; and the core's point and segment tests agree with the
//! checker's on thousands of random queries that are not within 1e-9 of a boundary.

use spacearm_core::geometry::{ConvexPolyhedron, vec3};
use spacearm_core::grid::Heuristic;
use spacearm_core::reference::SmallGrid;
use spacearm_tests::bridge;
use spacearm_tests::fuzz::Rng;
use spacearm_tests::{Axis, Checker, Hull, P3, PathFault, RawScene, Verdict, paper_raw};

/// One paper frustum, a start one plane before its base corner, and a window wide enough to
/// cut the corner. (3,6,1) and (4,3,1) are both live: the second is reached via (3,3,1).
fn corner_scene() -> RawScene {
    RawScene {
        axis: Axis::X,
        min: [2.0, 0.0, 1.0],
        max: [12.0, 12.0, 5.0],
        spacing: [1.0, 1.0, 1.0],
        window: [3, 3],
        clearance: 0.3,
        start: [2.0, 6.0, 1.0],
        goal: [12.0, 6.0, 1.0],
        obstacles: vec![paper_raw().obstacles[0].clone()],
    }
}

#[test]
fn corner_cutting_move_is_rejected_everywhere() {
    let raw = corner_scene();
    let checker = Checker::new(&raw).unwrap();
    let (a, b) = ([3.0, 6.0, 1.0], [4.0, 3.0, 1.0]);
    // Both end points are clearly free: an end-point-only check would accept the move.
    assert_eq!(checker.point(a), Verdict::Clear);
    assert_eq!(checker.point(b), Verdict::Clear);
    assert_eq!(checker.segment(a, b), (Verdict::Hit, Some(0)));
    // A path that takes the move is refused at that move, although every point is free.
    let path: Vec<P3> = [
        [2., 6., 1.],
        a,
        b,
        [5., 3., 1.],
        [6., 3., 1.],
        [7., 3., 1.],
        [8., 3., 1.],
        [9., 3., 1.],
        [10., 4., 1.],
        [11., 5., 1.],
        [12., 6., 1.],
    ]
    .to_vec();
    assert!(path.iter().all(|p| checker.point(*p) == Verdict::Clear));
    let len: f64 = path
        .windows(2)
        .map(|w| spacearm_tests::dist(w[0], w[1]))
        .sum();
    assert_eq!(
        checker.check_path(&path, len),
        Err(PathFault::Collision(1, 0))
    );
    // The same move one row further out clears the corner.
    assert_eq!(
        checker.segment([3.0, 5.0, 1.0], [4.0, 2.0, 1.0]).0,
        Verdict::Clear
    );

    // The core agrees, and the grid never offers the move.
    let (scene, grid) = bridge::small_grid(&raw).unwrap();
    assert!(!scene.segment_is_clear(&vec3(a), &vec3(b)));
    assert!(scene.is_free(&vec3(a)) && scene.is_free(&vec3(b)));
    let frame = grid.frame().unwrap();
    let s = frame.index([1, 6, 0]).unwrap();
    let t = frame.index([2, 3, 0]).unwrap();
    assert!(
        grid.is_live(s) && grid.is_live(t),
        "both ends are live points"
    );
    let o = (0..grid.offsets().count())
        .find(|&o| grid.offsets().step(o) == (-3, 0))
        .expect("offset (-3, 0) is in the window");
    assert_eq!(grid.target(s, o), t);
    assert_eq!(
        grid.mask(s) & (1 << o),
        0,
        "the corner-cutting move is not feasible"
    );
    // ...while (3,6,1) has other feasible moves, and (3,3,1) -> (4,3,1) is one.
    assert_ne!(grid.mask(s), 0);
    let via = frame.index([1, 3, 0]).unwrap();
    let straight = (0..grid.offsets().count())
        .find(|&o| grid.offsets().step(o) == (0, 0))
        .unwrap();
    assert_eq!(grid.target(via, straight), t);
    assert_ne!(grid.mask(via) & (1 << straight), 0);
}

#[test]
fn corner_cut_with_and_without_clearance() {
    // Without clearance the same move misses the frustum: it reaches x = 4 at y = 3, outside
    // the base's y range [4, 8]. So the rejection above is the inflation's doing.
    let mut raw = corner_scene();
    raw.clearance = 0.0;
    let checker = Checker::new(&raw).unwrap();
    assert_eq!(
        checker.segment([3.0, 6.0, 1.0], [4.0, 3.0, 1.0]).0,
        Verdict::Clear
    );
    let scene = bridge::scene(&raw).unwrap();
    assert!(scene.segment_is_clear(&vec3([3.0, 6.0, 1.0]), &vec3([4.0, 3.0, 1.0])));
    let mut grid = Box::new(SmallGrid::new());
    grid.build(&scene, Heuristic::Ratio).unwrap();
    let o = (0..grid.offsets().count())
        .find(|&o| grid.offsets().step(o) == (-3, 0))
        .unwrap();
    let s = grid.frame().unwrap().index([1, 6, 0]).unwrap();
    assert_ne!(grid.mask(s) & (1 << o), 0, "clear without inflation");
}

/// A random point in the cube `[lo, hi)³` (the fuzz harness's splitmix64, so the sample is the
/// same on every run).
fn point(rng: &mut Rng, lo: f64, hi: f64) -> P3 {
    [0, 1, 2].map(|_| rng.range(lo, hi))
}

#[test]
fn core_and_checker_agree_on_random_points_and_segments() {
    let mut rng = Rng::new(2016);
    let mut shapes: Vec<Vec<P3>> = paper_raw().obstacles;
    // Random tetrahedra and random 6-point hulls (some points interior).
    for _ in 0..6 {
        shapes.push((0..4).map(|_| point(&mut rng, 0.0, 4.0)).collect());
        shapes.push((0..6).map(|_| point(&mut rng, 0.0, 4.0)).collect());
    }
    let (mut compared, mut hits) = (0, 0);
    for verts in &shapes {
        for clearance in [0.0, 0.3] {
            let Ok(core) = ConvexPolyhedron::from_vertices(verts) else {
                continue;
            };
            let core = core.inflated(clearance);
            let mine = Hull::new(verts, clearance).unwrap();
            let (lo, hi) = {
                let b = core.bounds();
                (b.min.min() - 1.0, b.max.max() + 1.0)
            };
            for _ in 0..400 {
                let (a, b) = (point(&mut rng, lo, hi), point(&mut rng, lo, hi));
                match mine.point(a, 1e-9) {
                    Verdict::Hit => assert!(core.contains(&vec3(a)), "{a:?} in {verts:?}"),
                    Verdict::Clear => assert!(!core.contains(&vec3(a)), "{a:?} in {verts:?}"),
                    Verdict::Ambiguous => continue,
                }
                match mine.segment(a, b, 1e-9) {
                    Verdict::Hit => {
                        hits += 1;
                        assert!(core.intersects_segment(&vec3(a), &vec3(b)), "{a:?}-{b:?}")
                    }
                    Verdict::Clear => {
                        assert!(!core.intersects_segment(&vec3(a), &vec3(b)), "{a:?}-{b:?}")
                    }
                    Verdict::Ambiguous => continue,
                }
                compared += 1;
            }
        }
    }
    assert!(compared > 5000, "only {compared} comparisons");
    assert!(
        hits > 500 && compared - hits > 500,
        "{hits} hits of {compared}"
    );
}

#[test]
fn hull_face_counts_match_the_core() {
    let mut rng = Rng::new(7);
    for _ in 0..50 {
        let verts: Vec<P3> = (0..8).map(|_| point(&mut rng, -2.0, 2.0)).collect();
        let core = ConvexPolyhedron::from_vertices(&verts).unwrap();
        let mine = Hull::new(&verts, 0.0).unwrap();
        assert_eq!(core.faces().len(), mine.faces.len(), "{verts:?}");
    }
}

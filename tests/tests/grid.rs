//! Frame and grid against the independent checker.
//!
//! Frame: for `"x"` and `"start-goal"`, start and goal are grid points, the axes are
//! orthonormal and right-handed, index ↔ coordinates ↔ world round-trips for every point,
//! world points match the checker's own lattice (which pins the documented axis choice), and
//! grid points outside the world bounds are never free.
//!
//! Grid: on the paper scene (and its start-goal variant) points, free and live counts satisfy
//! live ≤ free ≤ points and equal the checker's own counts; the live set is exactly the
//! checker's "reachable from S and reaching G"; every mask bit is a move the checker accepts
//! to a live point and every checker-valid move between live points has its bit; and η is
//! recomputed from the checker's own safety factor S (so a point beside an obstacle, with
//! S < 1, is shown to weigh less than it would with S = 1).

use spacearm_core::grid::Heuristic;
use spacearm_core::reference::SmallGrid;
use spacearm_tests::bridge;
use spacearm_tests::{
    Axis, Checker, Graph, P3, RawScene, Verdict, coarse_start_goal, dist, paper_raw,
};

fn w(grid: &SmallGrid, g: u32) -> P3 {
    let p = grid.world(g);
    [p.x, p.y, p.z]
}

/// The checker's node for grid point `g` (start-goal lattices are centred on S).
fn node_of(grid: &SmallGrid, checker: &Checker, graph: &Graph, g: u32) -> Option<usize> {
    let (c, dev) = checker.lattice.locate(w(grid, g));
    assert!(dev < 1e-9, "grid point {g} is not on the checker's lattice");
    graph.node((c[0] as u32, c[1] as i64, c[2] as i64))
}

#[test]
fn x_frame_round_trips_and_lattice() {
    let (_, grid) = bridge::small_grid(&paper_raw()).unwrap();
    let f = grid.frame().unwrap();
    assert_eq!(f.dims(), [21, 21, 11]);
    assert_eq!(f.start(), [0, 4, 1]);
    assert_eq!(f.goal(), [20, 14, 0]);
    assert_eq!(w(&grid, grid.start()), [1.0, 4.0, 2.0]);
    assert_eq!(w(&grid, grid.goal()), [21.0, 14.0, 1.0]);
    for g in 0..f.len() {
        let c = f.coord(g);
        assert_eq!(f.index(c), Some(g));
        assert_eq!(
            w(&grid, g),
            [
                1.0 + f64::from(c[0]),
                f64::from(c[1]),
                1.0 + f64::from(c[2])
            ]
        );
    }
    assert_eq!(f.index([21, 0, 0]), None);
    assert_eq!(f.index([0, 21, 0]), None);
    assert_eq!(f.index([0, 0, 11]), None);
}

#[test]
fn start_goal_frame_is_orthonormal_right_handed_and_matches_the_checker() {
    let raw = coarse_start_goal();
    let (scene, grid) = bridge::small_grid(&raw).unwrap();
    let f = grid.frame().unwrap();
    let [e0, e1, e2] = f.axes();
    for (a, b, want) in [
        (e0, e0, 1.0),
        (e1, e1, 1.0),
        (e2, e2, 1.0),
        (e0, e1, 0.0),
        (e0, e2, 0.0),
        (e1, e2, 0.0),
    ] {
        assert!((a.dot(&b) - want).abs() < 1e-12);
    }
    assert!((e0.cross(&e1).dot(&e2) - 1.0).abs() < 1e-12, "right-handed");
    let sg = [20.0, 10.0, -1.0];
    let len = dist(sg, [0.0; 3]);
    assert!((e0.x - sg[0] / len).abs() < 1e-12 && (e0.z - sg[2] / len).abs() < 1e-12);
    // n = ceil(|SG| / 2.5) = ceil(22.38 / 2.5) = 9 planes after the start.
    assert_eq!(f.dims()[0], 10);
    assert!((f.step()[0] - len / 9.0).abs() < 1e-12);
    assert!(dist(w(&grid, grid.start()), raw.start) < 1e-12);
    assert!(dist(w(&grid, grid.goal()), raw.goal) < 1e-9);

    let checker = Checker::new(&raw).unwrap();
    let l = checker.lattice;
    let (hj, hk) = (i64::from(f.start()[1]), i64::from(f.start()[2]));
    let mut outside = 0;
    for g in 0..f.len() {
        let c = f.coord(g);
        assert_eq!(f.index(c), Some(g));
        let mine = l.world(c[0], i64::from(c[1]) - hj, i64::from(c[2]) - hk);
        assert!(
            dist(w(&grid, g), mine) < 1e-9,
            "point {c:?}: {:?} vs {mine:?}",
            w(&grid, g)
        );
        if !checker.in_bounds(mine) {
            outside += 1;
            assert!(
                !scene.is_free(&grid.world(g)),
                "{c:?} is outside the bounds"
            );
            assert!(!grid.is_live(g));
        }
    }
    assert!(
        outside > 100,
        "the cross-section grid sticks out of the bounds ({outside})"
    );
}

/// Live = forward-reachable from S and backward-reaching G over the checker's valid moves.
fn checker_live(graph: &Graph) -> Vec<bool> {
    let n = graph.nodes.len();
    let mut fwd = vec![false; n];
    let mut bwd = vec![false; n];
    fwd[graph.start.unwrap()] = true;
    for a in 0..n {
        if fwd[a] {
            for &(t, v, _) in &graph.moves[a] {
                fwd[t] |= v == Verdict::Clear;
            }
        }
    }
    bwd[graph.goal.unwrap()] = true;
    for a in (0..n).rev() {
        bwd[a] |= graph.moves[a]
            .iter()
            .any(|&(t, v, _)| v == Verdict::Clear && bwd[t]);
    }
    (0..n).map(|a| fwd[a] && bwd[a]).collect()
}

fn grid_matches_checker(raw: &RawScene) {
    let (_, grid) = bridge::small_grid(raw).unwrap();
    let checker = Checker::new(raw).unwrap();
    let graph = checker.graph();
    let f = grid.frame().unwrap();
    let stats = grid.stats();
    assert_eq!(stats.points, f.len());
    assert!(
        stats.live <= stats.free && stats.free <= stats.points,
        "{stats:?}"
    );
    assert!(stats.reachable && grid.is_reachable());
    let any_ambiguous = graph
        .moves
        .iter()
        .flatten()
        .any(|m| m.1 == Verdict::Ambiguous);
    assert!(!any_ambiguous, "this scene has no boundary cases");

    let free = graph
        .points
        .iter()
        .filter(|p| checker.point(**p) == Verdict::Clear)
        .count();
    assert_eq!(stats.free as usize, free, "free points");
    let live = checker_live(&graph);
    assert_eq!(stats.live as usize, live.iter().filter(|l| **l).count());

    let offsets = grid.offsets();
    let mut bits = 0;
    for g in 0..f.len() {
        let node = node_of(&grid, &checker, &graph, g);
        let is_live = node.is_some_and(|n| live[n]);
        assert_eq!(grid.is_live(g), is_live, "live flag of {:?}", f.coord(g));
        if !is_live {
            assert_eq!(grid.mask(g), 0);
            continue;
        }
        let mask = grid.mask(g);
        let c = f.coord(g);
        for o in 0..offsets.count() {
            let (dj, dk) = offsets.step(o);
            let (tj, tk) = (
                i64::from(c[1]) + i64::from(dj),
                i64::from(c[2]) + i64::from(dk),
            );
            let in_range = c[0] + 1 < f.dims()[0]
                && (0..i64::from(f.dims()[1])).contains(&tj)
                && (0..i64::from(f.dims()[2])).contains(&tk);
            let set = mask & (1 << o) != 0;
            if !in_range {
                assert!(!set, "mask bit {o} of {c:?} leaves the grid");
                continue;
            }
            let t = grid.target(g, o);
            assert_eq!(f.coord(t), [c[0] + 1, tj as u32, tk as u32]);
            let (v, _) = checker.segment(w(&grid, g), w(&grid, t));
            let target_live = node_of(&grid, &checker, &graph, t).is_some_and(|n| live[n]);
            if set {
                bits += 1;
                assert_eq!(
                    v,
                    Verdict::Clear,
                    "mask bit {o} of {c:?}: checker says {v:?}"
                );
                assert!(
                    grid.is_live(t),
                    "mask bit {o} of {c:?} leads to a dead point"
                );
            } else {
                assert!(
                    !(v == Verdict::Clear && target_live),
                    "valid move {c:?} + ({dj},{dk}) to a live point is missing from the mask"
                );
            }
        }
    }
    assert!(bits > 100, "only {bits} feasible moves");
}

#[test]
fn paper_grid_live_set_and_masks_match_the_checker() {
    grid_matches_checker(&paper_raw());
}

#[test]
fn start_goal_grid_live_set_and_masks_match_the_checker() {
    grid_matches_checker(&coarse_start_goal());
}

/// The core's Q16 quantisation of a ratio in (0, 1], as documented in `grid/offsets.rs`.
fn q16(x: f64) -> i64 {
    (x * 65535.0).round().clamp(1.0, 65535.0) as i64
}

/// Grid coordinates of the checker lattice's (0, 0) cross-section point: `bounds.min` for
/// `"x"`, S (the centre) for `"start-goal"`.
fn centre(checker: &Checker, grid: &SmallGrid) -> (i64, i64) {
    match checker.scene.axis {
        Axis::X => (0, 0),
        Axis::StartGoal => {
            let s = grid.frame().unwrap().start();
            (i64::from(s[1]), i64::from(s[2]))
        }
    }
}

/// S = (Num − UNum) / Num over the next plane's window of `g`, from the checker alone.
fn safety(checker: &Checker, grid: &SmallGrid, g: u32) -> f64 {
    let f = grid.frame().unwrap();
    let c = f.coord(g);
    let (wa, wb) = (
        i64::from(checker.scene.window[0]),
        i64::from(checker.scene.window[1]),
    );
    let (hj, hk) = centre(checker, grid);
    let from = checker
        .lattice
        .world(c[0], i64::from(c[1]) - hj, i64::from(c[2]) - hk);
    let (mut num, mut ok) = (0, 0);
    for dj in -wa..=wa {
        for dk in -wb..=wb {
            let (tj, tk) = (i64::from(c[1]) + dj, i64::from(c[2]) + dk);
            if !(0..i64::from(f.dims()[1])).contains(&tj)
                || !(0..i64::from(f.dims()[2])).contains(&tk)
            {
                continue;
            }
            let to = checker.lattice.world(c[0] + 1, tj - hj, tk - hk);
            if !checker.in_bounds(to) {
                continue;
            }
            num += 1;
            if checker.point(to) == Verdict::Clear && checker.segment(from, to).0 == Verdict::Clear
            {
                ok += 1;
            }
        }
    }
    if num == 0 {
        0.0
    } else {
        f64::from(ok) / f64::from(num)
    }
}

fn eta_matches(raw: &RawScene) {
    let scene = bridge::scene(raw).unwrap();
    let checker = Checker::new(raw).unwrap();
    for heuristic in [Heuristic::Ratio, Heuristic::Product] {
        let mut grid = Box::new(SmallGrid::new());
        grid.build(&scene, heuristic).unwrap();
        let f = *grid.frame().unwrap();
        let goal = w(&grid, grid.goal());
        let h0 = f.step()[0];
        let [a, b, c] = f.dims();
        let q_max = (0..8u32)
            .map(|m| {
                let corner = [
                    if m & 1 == 0 { 0 } else { a - 1 },
                    if m & 2 == 0 { 0 } else { b - 1 },
                    if m & 4 == 0 { 0 } else { c - 1 },
                ];
                let p = f.world(corner);
                dist([p.x, p.y, p.z], goal)
            })
            .fold(h0, f64::max);
        let (mut unsafe_points, mut checked) = (0, 0);
        for g in 0..f.len() {
            if !grid.is_live(g) || g == grid.goal() {
                continue;
            }
            let s = safety(&checker, &grid, g);
            let q = dist(w(&grid, g), goal);
            let (want, full) = match heuristic {
                Heuristic::Ratio => (q16(s / q * h0), q16(h0 / q)),
                Heuristic::Product => (q16(s * q / q_max), q16(q / q_max)),
                // Detour's log-domain code is checked in core/src/grid/detour_tests.rs.
                Heuristic::Detour => unreachable!("only ratio and product are iterated"),
            };
            let got = i64::from(grid.eta(g));
            assert!(
                (got - want).abs() <= 1,
                "{heuristic:?} η of {:?}: {got}, expected {want} (S = {s})",
                f.coord(g)
            );
            if s < 1.0 {
                unsafe_points += 1;
                if full - want > 2 {
                    assert!(got < full - 1, "S < 1 must lower η at {:?}", f.coord(g));
                }
            }
            checked += 1;
        }
        assert!(
            checked > 100 && unsafe_points > 10,
            "{checked} live, {unsafe_points} with S < 1"
        );
    }
}

#[test]
fn eta_is_the_checkers_safety_over_distance() {
    eta_matches(&paper_raw());
    eta_matches(&coarse_start_goal());
}

#[test]
fn the_point_beside_the_first_frustum_is_less_safe() {
    // (3,6,1) sees the blocked corner-cutting move (-3, 0) to (4,3,1) in its window, so its
    // S (from the checker) is below 1 and its η is below that of S = 1 at the same Q.
    let raw = paper_raw();
    let checker = Checker::new(&raw).unwrap();
    let (_, grid) = bridge::small_grid(&raw).unwrap();
    let f = grid.frame().unwrap();
    let beside = f.index([2, 6, 0]).unwrap();
    assert!(grid.is_live(beside));
    let s = safety(&checker, &grid, beside);
    assert!(s < 1.0, "S = {s}");
    let q = dist(w(&grid, beside), raw.goal);
    assert!(i64::from(grid.eta(beside)) < q16(1.0 / q) - 1);
}

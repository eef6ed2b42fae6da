//! Property tests (proptest) on random small scenes, both frames: few planes, small
//! cross-sections, window 1–2, 0–3 random convex obstacles (boxes, tetrahedra, and slabs
//! that may wall the goal off), random start and goal.
//!
//! For every scene: the core accepts it exactly when the checker sees start and goal free;
//! the grid is reachable, the DP finds a path and both colonies start exactly when the
//! checker's own breadth-first search over its own moves finds a path (else every one of
//! them says `Unreachable`); the DP length equals the checker's own plane-sweep optimum and,
//! on grids small enough, brute force; every returned path (DP, improved and classic, fixed
//! and `f32`) is valid per the checker; and no colony result is shorter than the DP optimum
//! (1e-9). Scenes the checker cannot decide (a move within 1e-9 of a boundary) are rejected
//! and regenerated. A separate test checks the generator produces both reachable and
//! unreachable scenes, so the "exactly when" is not vacuous.
//!
//! 128 cases per frame (`PROPTEST_CASES` overrides).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use spacearm_core::colony::{Colony, ColonyConfig, ColonyError, Fixed, Float, Kernel, Preset};
use spacearm_core::optimum::{GridOptimum, OptimumError};
use spacearm_core::reference::{SMALL_POINTS, SmallGrid, SmallPath};
use spacearm_core::scene::SceneError;
use spacearm_tests::bridge::{self, BuildError, world_points};
use spacearm_tests::runs::SmallColonyOf;
use spacearm_tests::{Axis, Checker, P3, RawScene, Verdict, brute_force};

const SPACINGS: [f64; 4] = [0.5, 0.75, 1.0, 1.25];

fn corner_box(lo: P3, hi: P3) -> Vec<P3> {
    (0..8)
        .map(|m| {
            [
                if m & 1 == 0 { lo[0] } else { hi[0] },
                if m & 2 == 0 { lo[1] } else { hi[1] },
                if m & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect()
}

/// A random convex obstacle around a point of the box `[lo, hi]`: a box, a tetrahedron
/// (volume guaranteed: a dominant diagonal), or a thin slab spanning most of a plane.
fn obstacle(lo: P3, hi: P3) -> impl Strategy<Value = Vec<P3>> {
    let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let centre = (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(move |(a, b, c)| {
        [
            lo[0] + a * size[0],
            lo[1] + b * size[1],
            lo[2] + c * size[2],
        ]
    });
    let boxy =
        (centre.clone(), 0.15..1.2f64, 0.15..1.2f64, 0.15..1.2f64).prop_map(|(c, a, b, d)| {
            corner_box(
                [c[0] - a, c[1] - b, c[2] - d],
                [c[0] + a, c[1] + b, c[2] + d],
            )
        });
    let tet = (
        centre.clone(),
        prop::array::uniform3(0.5..1.8f64),
        prop::array::uniform6(-0.3..0.3f64),
        prop::array::uniform3(any::<bool>()),
    )
        .prop_map(|(c, d, j, s)| {
            let sg = |b: bool| if b { 1.0 } else { -1.0 };
            vec![
                c,
                [c[0] + sg(s[0]) * d[0], c[1] + j[0], c[2] + j[1]],
                [c[0] + j[2], c[1] + sg(s[1]) * d[1], c[2] + j[3]],
                [c[0] + j[4], c[1] + j[5], c[2] + sg(s[2]) * d[2]],
            ]
        });
    let slab = (centre, 0.05..0.4f64, 0.3..1.0f64, 0.3..1.0f64).prop_map(move |(c, t, fy, fz)| {
        corner_box(
            [c[0] - t, lo[1] - 1.0, lo[2] - 1.0],
            [
                c[0] + t,
                lo[1] + fy * (size[1] + 2.0),
                lo[2] + fz * (size[2] + 2.0),
            ],
        )
    });
    prop_oneof![3 => boxy, 2 => tet, 1 => slab]
}

/// `"x"` scenes: 3–7 planes, 2–5 × 2–5 cross-section points.
fn x_scene() -> impl Strategy<Value = RawScene> {
    (
        (2u32..=6, 1u32..=4, 1u32..=4),
        (
            prop::sample::select(SPACINGS.to_vec()),
            prop::sample::select(SPACINGS.to_vec()),
            prop::sample::select(SPACINGS.to_vec()),
        ),
        prop::array::uniform3(-1.0..1.0f64),
        (1u16..=2, 1u16..=2),
        0.0..0.4f64,
    )
        .prop_flat_map(|(n, h, o, w, clearance)| {
            let h = [h.0, h.1, h.2];
            let max = [
                o[0] + f64::from(n.0) * h[0],
                o[1] + f64::from(n.1) * h[1],
                o[2] + f64::from(n.2) * h[2],
            ];
            (
                Just((h, o, max, w, clearance)),
                (0..=n.1, 0..=n.2, 0..=n.1, 0..=n.2),
                prop::collection::vec(obstacle(o, max), 0..=3),
            )
        })
        .prop_map(
            |((h, o, max, w, clearance), (sj, sk, gj, gk), obstacles)| RawScene {
                axis: Axis::X,
                min: o,
                max,
                spacing: h,
                window: [w.0, w.1],
                clearance,
                start: [
                    o[0],
                    o[1] + f64::from(sj) * h[1],
                    o[2] + f64::from(sk) * h[2],
                ],
                goal: [
                    max[0],
                    o[1] + f64::from(gj) * h[1],
                    o[2] + f64::from(gk) * h[2],
                ],
                obstacles,
            },
        )
}

/// `"start-goal"` scenes: a box of 2–4 per side, any start and goal at least 1 apart.
fn start_goal_scene() -> impl Strategy<Value = RawScene> {
    (
        prop::array::uniform3(2.0..4.0f64),
        (0.8..1.5f64, 0.8..1.5f64, 0.8..1.5f64),
        (1u16..=2, 1u16..=2),
        0.0..0.4f64,
    )
        .prop_flat_map(|(size, h, w, clearance)| {
            let point = (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64)
                .prop_map(move |(a, b, c)| [a * size[0], b * size[1], c * size[2]]);
            (
                Just((size, h, w, clearance)),
                point.clone(),
                point,
                prop::collection::vec(obstacle([0.0; 3], size), 0..=3),
            )
        })
        .prop_filter("start and goal at least 1 apart", |(_, s, g, _)| {
            spacearm_tests::dist(*s, *g) >= 1.0
        })
        .prop_map(
            |((size, h, w, clearance), start, goal, obstacles)| RawScene {
                axis: Axis::StartGoal,
                min: [0.0; 3],
                max: size,
                spacing: [h.0, h.1, h.2],
                window: [w.0, w.1],
                clearance,
                start,
                goal,
                obstacles,
            },
        )
}

/// Drops obstacles that swallow the start or the goal (after checking that the core and the
/// checker agree about it), so that most generated scenes are plannable.
fn plannable(mut raw: RawScene) -> Result<RawScene, TestCaseError> {
    loop {
        let checker = Checker::new(&raw).map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        match bridge::scene(&raw) {
            Ok(_) => {
                for p in [raw.start, raw.goal] {
                    prop_assert_ne!(
                        checker.point(p),
                        Verdict::Hit,
                        "core accepted an endpoint inside"
                    );
                }
                return Ok(raw);
            }
            Err(SceneError::StartInObstacle(i)) | Err(SceneError::GoalInObstacle(i)) => {
                let (i, p) = (usize::from(i), raw.start);
                let g = raw.goal;
                let v = checker.hulls[i].point(p, checker.eps);
                let u = checker.hulls[i].point(g, checker.eps);
                prop_assert!(
                    v != Verdict::Clear || u != Verdict::Clear,
                    "core refused a free endpoint"
                );
                raw.obstacles.remove(i);
            }
            Err(e) => {
                return Err(TestCaseError::fail(format!(
                    "generator made a bad scene: {e:?}"
                )));
            }
        }
    }
}

/// Short runs: validity, not quality, is the property.
fn short(cfg: ColonyConfig) -> ColonyConfig {
    ColonyConfig {
        ants: 8,
        iterations: 12,
        ..cfg
    }
}

fn colony_paths<K: Kernel>(
    grid: &SmallGrid,
    checker: &Checker,
    opt: Option<f64>,
    seed: u64,
) -> Result<(), TestCaseError> {
    for cfg in [
        short(ColonyConfig::improved(Preset::Tuned)),
        short(ColonyConfig::improved(Preset::Paper)),
        short(ColonyConfig::classic()),
    ] {
        let mut c: Box<SmallColonyOf<K>> = Box::new(Colony::new());
        match (c.start(grid, &cfg, seed), opt) {
            (Err(ColonyError::Unreachable), None) => continue,
            (Ok(()), Some(opt)) => {
                c.run(grid)
                    .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
                let best = c.best().expect("a best path after a run");
                let path: SmallPath = c.best_path(grid).expect("feasible best path");
                let pts = world_points(grid, &path);
                let v = checker.check_path(&pts, best.length);
                prop_assert!(
                    v.is_ok(),
                    "{} {:?}: {:?} {:?}",
                    K::NAME,
                    cfg.algorithm,
                    v,
                    pts
                );
                prop_assert!(
                    best.length >= opt - 1e-9 * opt.max(1.0),
                    "{} {:?} beat the optimum: {} < {}",
                    K::NAME,
                    cfg.algorithm,
                    best.length,
                    opt
                );
            }
            (got, want) => {
                return Err(TestCaseError::fail(format!(
                    "{} {:?}: start {got:?} but optimum {want:?}",
                    K::NAME,
                    cfg.algorithm
                )));
            }
        }
    }
    Ok(())
}

/// What one scene exercised.
#[derive(Clone, Copy, Debug, Default)]
struct Covered {
    reachable: bool,
    brute_forced: bool,
}

/// The whole property for one scene.
fn check_scene(raw: RawScene, seed: u64) -> Result<Covered, TestCaseError> {
    let raw = plannable(raw)?;
    let (_, grid) = match bridge::small_grid(&raw) {
        Ok(x) => x,
        Err(BuildError::Grid(spacearm_core::grid::GridError::TooManyPoints { .. })) => {
            return Err(TestCaseError::reject("grid larger than SmallGrid"));
        }
        Err(e) => return Err(TestCaseError::fail(format!("{e:?}"))),
    };
    let checker = Checker::new(&raw).unwrap();
    let graph = checker.graph();
    let answer = graph.answer();
    let (bfs, bfs_lenient) = (graph.reachable(false), graph.reachable(true));
    if !answer.is_certain() || bfs != bfs_lenient {
        return Err(TestCaseError::reject("a move within eps of a boundary"));
    }
    prop_assert_eq!(
        bfs,
        answer.strict.is_some(),
        "checker's BFS and sweep disagree"
    );

    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    let solved: Result<SmallPath, OptimumError> = dp.solve(&*grid);
    prop_assert_eq!(grid.is_reachable(), bfs, "grid reachability vs checker BFS");
    let mut covered = Covered::default();
    let opt = match (&solved, answer.strict) {
        (Ok(path), Some(own)) => {
            let len = path.length();
            prop_assert!(
                (len - own).abs() <= 1e-12 * own.max(1.0),
                "DP {} vs checker {}",
                len,
                own
            );
            let v = checker.check_path(&world_points(&grid, path), len);
            prop_assert!(v.is_ok(), "DP path invalid: {:?}", v);
            if checker.brute_force_size() <= 20_000.0 {
                let brute = brute_force(&checker);
                prop_assert_eq!(brute.strict.is_some(), true);
                let b = brute.strict.unwrap_or(f64::NAN);
                prop_assert!(
                    (len - b).abs() <= 1e-12 * b.max(1.0),
                    "DP {} vs brute force {}",
                    len,
                    b
                );
                covered.brute_forced = true;
            }
            Some(len)
        }
        (Err(OptimumError::Unreachable), None) => None,
        (dp, own) => {
            return Err(TestCaseError::fail(format!("DP {dp:?} vs checker {own:?}")));
        }
    };
    colony_paths::<Fixed>(&grid, &checker, opt, seed)?;
    colony_paths::<Float>(&grid, &checker, opt, seed)?;
    covered.reachable = opt.is_some();
    Ok(covered)
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(128)
}

proptest! {
    #![proptest_config(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    })]

    #[test]
    fn x_frame_scenes_hold_every_property(raw in x_scene(), seed in any::<u64>()) {
        check_scene(raw, seed)?;
    }

    #[test]
    fn start_goal_frame_scenes_hold_every_property(raw in start_goal_scene(), seed in any::<u64>()) {
        check_scene(raw, seed)?;
    }
}

/// The generators are not vacuous: a fixed-seed sample of each frame has both reachable and
/// unreachable scenes, runs through the same property, and is mostly decidable.
#[test]
fn generators_cover_reachable_and_unreachable_scenes() {
    for (name, strategy) in [
        ("x", x_scene().boxed()),
        ("start-goal", start_goal_scene().boxed()),
    ] {
        let mut runner = TestRunner::deterministic();
        let (mut yes, mut no, mut rejected, mut brute) = (0, 0, 0, 0);
        for i in 0..48u64 {
            let raw = strategy.new_tree(&mut runner).unwrap().current();
            match check_scene(raw, i) {
                Ok(c) => {
                    if c.reachable {
                        yes += 1;
                    } else {
                        no += 1;
                    }
                    brute += usize::from(c.brute_forced);
                }
                Err(TestCaseError::Reject(_)) => rejected += 1,
                Err(e) => panic!("{name}: {e}"),
            }
        }
        println!(
            "{name}: {yes} reachable ({brute} brute-forced), {no} unreachable, {rejected} rejected"
        );
        assert!(
            yes >= 10 && no >= 3 && rejected <= 8,
            "{name}: {yes}/{no}/{rejected}"
        );
        assert!(
            brute >= 5,
            "{name}: only {brute} scenes small enough for brute force"
        );
    }
}

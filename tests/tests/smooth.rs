//! Path smoothing (issue 8): every smoothed path is checked by the tests library's
//! independent geometry (`spacearm_tests::Hull`: face planes recomputed from the raw vertex
//! lists by brute force over vertex triples, inflated by the clearance, a closed clip and 257
//! samples per segment), never by the core's `intersects_segment`.

use host_sim::planner::{Prepared, Request, SMOOTH_WAYPOINTS, run, run_smoothed};
use host_sim::scene_file::SceneFile;
use spacearm_core::params::Algorithm;
use spacearm_core::reference::{SmallColony, SmallGrid, paper_scene};
use spacearm_core::scene::{MainAxis, Scene, SceneParams};
use spacearm_core::smooth::{
    SmoothConfig, SmoothError, Smoothed, polyline_length, smooth, smooth_best_of,
};
use spacearm_tests::{Hull, P3, Verdict, dist};
use std::path::{Path, PathBuf};

/// The independent world: the tests library's inflated hulls (face planes recomputed by brute
/// force over vertex triples, closed clip plus 257 samples per segment) and the bounds.
struct World {
    hulls: Vec<Hull>,
    min: P3,
    max: P3,
}

/// Margin of the hull verdicts: a smoothed path keeps far more, so no touch is accepted.
const EPS: f64 = 1e-9;

impl World {
    fn of(scene: &Scene) -> World {
        let p = scene.params();
        World {
            hulls: scene
                .obstacles()
                .iter()
                .map(|o| {
                    let v: Vec<P3> = o.shape.vertices().iter().map(|v| [v.x, v.y, v.z]).collect();
                    Hull::new(&v, p.clearance).expect("a hull of the scene's vertices")
                })
                .collect(),
            min: p.bounds_min,
            max: p.bounds_max,
        }
    }

    /// Valid: inside the bounds (1e-9 tolerance) and every segment clearly clear of every
    /// inflated hull.
    fn check(&self, pts: &[P3]) -> Result<(), String> {
        for (i, p) in pts.iter().enumerate() {
            for c in 0..3 {
                if !(p[c] >= self.min[c] - EPS && p[c] <= self.max[c] + EPS) {
                    return Err(format!("point {i} {p:?} outside the bounds"));
                }
            }
        }
        for (i, w) in pts.windows(2).enumerate() {
            for (h, hull) in self.hulls.iter().enumerate() {
                let v = hull.segment(w[0], w[1], EPS);
                if v != Verdict::Clear {
                    return Err(format!("segment {i} meets obstacle {h} ({v:?})"));
                }
            }
        }
        Ok(())
    }
}

fn scene_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    assert!(v.len() >= 3);
    v
}

fn prepared(path: &Path) -> Prepared {
    Prepared::new(
        SceneFile::load(path).unwrap(),
        spacearm_core::params::Heuristic::Ratio,
    )
    .unwrap()
}

fn request(p: &Prepared, method: Algorithm, seed: u64) -> Request {
    Request {
        method,
        config: p.file.improved,
        kernel: Default::default(),
        seed,
    }
}

fn same_bits(a: &[P3], b: &[P3]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| p.iter().zip(q).all(|(x, y)| x.to_bits() == y.to_bits()))
}

#[test]
fn checker_rejects_a_corner_cut_and_accepts_a_detour() {
    let scene = paper_scene().unwrap();
    let w = World::of(&scene);
    assert_eq!(w.hulls.len(), 3);
    assert!(w.hulls.iter().all(|h| h.faces.len() == 6));
    // The straight line S -> G crosses the obstacles.
    assert!(w.check(&[[1.0, 4.0, 2.0], [21.0, 14.0, 1.0]]).is_err());
    // High above everything is free.
    assert!(
        w.check(&[
            [1.0, 4.0, 2.0],
            [1.0, 4.0, 10.0],
            [21.0, 14.0, 10.0],
            [21.0, 14.0, 1.0]
        ])
        .is_ok()
    );
}

#[test]
fn smoothed_paths_are_valid_shorter_and_keep_their_end_points() {
    for path in scene_files() {
        let p = prepared(&path);
        let world = World::of(&p.file.scene);
        for (method, seed) in [
            (Algorithm::Optimal, 0),
            (Algorithm::Improved, 1),
            (Algorithm::Improved, 2),
            (Algorithm::Classic, 1),
        ] {
            let (out, s) = run_smoothed(&p, &request(&p, method, seed)).unwrap();
            let name = format!("{} {} seed {seed}", p.file.name, method.name());
            world
                .check(&out.world)
                .unwrap_or_else(|e| panic!("{name}: grid path: {e}"));
            world
                .check(&s.world)
                .unwrap_or_else(|e| panic!("{name}: smoothed path: {e}"));
            assert!(
                s.length <= out.length,
                "{name}: smoothed {} longer than the grid path {}",
                s.length,
                out.length
            );
            let recomputed: f64 = s.world.windows(2).map(|w| dist(w[0], w[1])).sum();
            assert!((recomputed - s.length).abs() <= 1e-12 * s.length, "{name}");
            assert!(
                same_bits(&s.world[..1], &out.world[..1]),
                "{name}: start moved"
            );
            assert!(
                same_bits(
                    &s.world[s.world.len() - 1..],
                    &out.world[out.world.len() - 1..]
                ),
                "{name}: goal moved"
            );
            println!(
                "{name}: grid {:.6} -> smoothed {:.6} ({} waypoints)",
                out.length,
                s.length,
                s.world.len()
            );
        }
    }
}

#[test]
fn a_free_straight_line_is_returned_exactly() {
    let params = SceneParams {
        main_axis: MainAxis::X,
        bounds_min: [0.0, 0.0, 0.0],
        bounds_max: [10.0, 6.0, 6.0],
        spacing: [1.0, 1.0, 1.0],
        window: [2, 2],
        clearance: 0.2,
        start: [0.0, 1.0, 1.0],
        goal: [10.0, 4.0, 3.0],
    };
    // A box well away from the line.
    let obstacle: [[f64; 3]; 8] = [
        [4., 4.5, 0.],
        [6., 4.5, 0.],
        [4., 6., 0.],
        [6., 6., 0.],
        [4., 4.5, 1.],
        [6., 4.5, 1.],
        [4., 6., 1.],
        [6., 6., 1.],
    ];
    let scene: Scene = Scene::new_checked(params, &[&obstacle]).unwrap();
    let mut grid = Box::new(SmallGrid::new());
    grid.build(&scene, Default::default()).unwrap();
    let mut opt = Box::new(spacearm_core::reference::SmallOptimum::new());
    let path: spacearm_core::reference::SmallPath = opt.solve(&grid).unwrap();
    let pts: Vec<P3> = path
        .points()
        .iter()
        .map(|&g| {
            let w = grid.world(g);
            [w.x, w.y, w.z]
        })
        .collect();
    assert!(pts.len() > 2, "the grid path is a staircase");
    let s: Smoothed<64> = smooth(&scene, &pts, &SmoothConfig::new()).unwrap();
    assert!(same_bits(s.points(), &[params.start, params.goal]));
    assert_eq!(
        s.length().to_bits(),
        dist(params.start, params.goal).to_bits()
    );
    assert!(World::of(&scene).check(s.points()).is_ok());
}

#[test]
fn repeated_runs_are_bit_identical() {
    for path in scene_files() {
        let p = prepared(&path);
        for (method, seed) in [(Algorithm::Optimal, 0), (Algorithm::Improved, 3)] {
            let (o1, s1) = run_smoothed(&p, &request(&p, method, seed)).unwrap();
            let (o2, s2) = run_smoothed(&p, &request(&p, method, seed)).unwrap();
            assert!(o1.same_bits(&o2));
            // Smoothing does not change the plan itself.
            assert!(o1.same_bits(&run(&p, &request(&p, method, seed)).unwrap()));
            assert!(same_bits(&s1.world, &s2.world), "{}", p.file.name);
            assert_eq!(s1.length.to_bits(), s2.length.to_bits());
            assert_eq!(s1.rank, s2.rank);
        }
        // The core entry point on its own.
        let o = run(&p, &request(&p, Algorithm::Optimal, 0)).unwrap();
        let a: Smoothed<SMOOTH_WAYPOINTS> =
            smooth(&p.file.scene, &o.world, &SmoothConfig::new()).unwrap();
        let b: Smoothed<SMOOTH_WAYPOINTS> =
            smooth(&p.file.scene, &o.world, &SmoothConfig::new()).unwrap();
        assert!(same_bits(a.points(), b.points()));
        assert_eq!(a.length().to_bits(), b.length().to_bits());
    }
}

/// Measured: the smoothed grid optimum of the paper scene is 23.421436 (OMPL RRT* plus its
/// simplifier: best 23.447, median 23.51 over 20 seeds; the blocked straight line 22.383).
#[test]
fn paper_scene_smoothed_optimum_beats_ompl() {
    let p = prepared(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/paper.toml"));
    let (out, s) = run_smoothed(&p, &request(&p, Algorithm::Optimal, 0)).unwrap();
    assert!((out.length - 24.459973).abs() < 1e-6);
    println!("paper: grid {:.6} -> smoothed {:.6}", out.length, s.length);
    assert!(s.length <= 23.45, "target 23.45, got {}", s.length);
    assert!(s.length < 23.447, "OMPL's best is 23.447, got {}", s.length);
    assert!(s.length < 23.4215, "measured 23.421436, got {}", s.length);
    assert!(s.length > 22.383, "cannot beat the blocked straight line");
    // The same scene in the start-goal frame reaches the same corridor optimum.
    let q =
        prepared(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/paper-start-goal.toml"));
    let (_, t) = run_smoothed(&q, &request(&q, Algorithm::Optimal, 0)).unwrap();
    assert!(t.length < 23.4215, "start-goal frame: {}", t.length);
}

#[test]
fn the_firmware_sized_population_path_is_valid_and_not_longer() {
    let scene = paper_scene().unwrap();
    let world = World::of(&scene);
    let mut grid = Box::new(SmallGrid::new());
    grid.build(&scene, Default::default()).unwrap();
    let mut colony = Box::new(SmallColony::new());
    let config =
        spacearm_core::colony::ColonyConfig::improved(spacearm_core::colony::Preset::Tuned);
    colony.start(&grid, &config, 7).unwrap();
    colony.run(&grid).unwrap();
    let best = colony.best().unwrap();
    let ants = colony.ant_paths().count();
    assert_eq!(ants, usize::from(config.ants));
    let candidates = core::iter::once(best.moves).chain(colony.ant_paths());
    let (s, rank): (Smoothed<64>, usize) = smooth_best_of::<_, _, _, _, _, _, _, _, 64, 4>(
        &scene,
        &grid,
        candidates,
        &SmoothConfig::new(),
    )
    .unwrap();
    assert!(rank < 4);
    assert!(
        s.length() <= best.length,
        "{} > {}",
        s.length(),
        best.length
    );
    world.check(s.points()).unwrap();
    assert_eq!(s.length().to_bits(), polyline_length(s.points()).to_bits());
    println!(
        "paper, small colony seed 7: grid {:.6} -> best of 4 smoothed {:.6} (rank {rank})",
        best.length,
        s.length()
    );
}

#[test]
fn invalid_input_is_a_typed_error() {
    let scene = paper_scene().unwrap();
    let cfg = SmoothConfig::new();
    let r: Result<Smoothed<8>, _> = smooth(&scene, &[[1.0, 4.0, 2.0]], &cfg);
    assert_eq!(r, Err(SmoothError::TooFewPoints));
    let r: Result<Smoothed<8>, _> = smooth(&scene, &[[1.0, 4.0, 2.0], [21.0, 14.0, 1.0]], &cfg);
    assert_eq!(r, Err(SmoothError::Blocked(0)));
    let r: Result<Smoothed<8>, _> = smooth(&scene, &[[1.0, 4.0, 2.0], [1.0, f64::NAN, 2.0]], &cfg);
    assert_eq!(r, Err(SmoothError::BadPoint(1)));
    let r: Result<Smoothed<8>, _> = smooth(&scene, &[[1.0, 4.0, 2.0], [1.0, 4.0, 0.5]], &cfg);
    assert_eq!(r, Err(SmoothError::BadPoint(1)));
    let r: Result<Smoothed<2>, _> = smooth(
        &scene,
        &[[1.0, 4.0, 2.0], [1.0, 4.0, 3.0], [1.0, 4.0, 4.0]],
        &cfg,
    );
    assert_eq!(r, Err(SmoothError::TooManyPoints));
    let bad = SmoothConfig {
        max_segment: 0.0,
        ..SmoothConfig::new()
    };
    let r: Result<Smoothed<8>, _> = smooth(&scene, &[[1.0, 4.0, 2.0], [1.0, 4.0, 3.0]], &bad);
    assert_eq!(r, Err(SmoothError::BadConfig));
}

#[test]
fn plan_smooth_adds_the_spec_keys_and_keeps_the_others() {
    use host_sim::cli::CommonFlags;
    use host_sim::commands::ColonyFlags;
    use host_sim::commands::plan::{PlanArgs, run as plan};
    let args = |smooth: bool, algorithm: Algorithm| PlanArgs {
        scene: Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/paper.toml"),
        algorithm,
        seed: Some(1),
        smooth,
        objective: Some(spacearm_core::params::Objective::Length),
        model: None,
        colony: ColonyFlags {
            preset: None,
            restart_after: None,
            stop_after: None,
            kernel: Default::default(),
            heuristic: None,
        },
        common: CommonFlags {
            json: true,
            quiet: true,
        },
    };
    for algorithm in [Algorithm::Optimal, Algorithm::Improved] {
        use host_sim::output::Report as _;
        let report = |smooth| plan(&args(smooth, algorithm)).unwrap().report;
        let plain = serde_json::to_value(report(false)).unwrap();
        let with = report(true);
        let j = &serde_json::to_value(&with).unwrap();
        for key in [
            "scene",
            "algorithm",
            "seed",
            "path",
            "length",
            "valid",
            "best_iteration",
            "history",
            "hash",
        ] {
            assert_eq!(j[key], plain[key], "{key} changed under --smooth");
        }
        assert!(plain.get("smoothed_path").is_none());
        let pts: Vec<P3> = j["smoothed_path"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                let v: Vec<f64> = p
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                [v[0], v[1], v[2]]
            })
            .collect();
        let len = j["smoothed_length"].as_f64().unwrap();
        let recomputed: f64 = pts.windows(2).map(|w| dist(w[0], w[1])).sum();
        assert!((recomputed - len).abs() < 1e-9);
        assert!(len <= j["length"].as_f64().unwrap());
        World::of(&paper_scene().unwrap()).check(&pts).unwrap();
        assert!(with.text().contains("smoothed"));
    }
}

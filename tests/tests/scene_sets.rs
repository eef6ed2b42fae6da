//! The random scene sets of issue 19 (`spacearm_tests::scenes`): disjoint, in the documented
//! ranges, blocked and reachable by the independent checker, written as files that read back
//! to the same bits; and the planners' paths on them checked by the independent checker.
//!
//! Debug builds take one to three seconds per grid build, so this file builds the first
//! three held-out scenes of each family and their grids once; the `scenes` tool (release)
//! refuses an incomplete set and checks every colony path of its runs with the same checker.

use host_sim::scene_file::SceneFile;
use spacearm_core::colony::{ColonyConfig, Preset};
use spacearm_tests::evaluate::{self, Bench, Setup};
use spacearm_tests::scene_sets::{self, Family, Generated};
use spacearm_tests::{Checker, Verdict, bridge};
use std::path::Path;
use std::sync::OnceLock;

fn held_out() -> &'static [Generated] {
    static SET: OnceLock<Vec<Generated>> = OnceLock::new();
    SET.get_or_init(|| {
        let first = *scene_sets::HELD_OUT.start();
        scene_sets::set(first..=first + 2)
    })
}

/// The held-out scenes' grids (the tuned preset's detour heuristic), optima and checkers.
fn benches() -> &'static [Bench] {
    static BENCHES: OnceLock<Vec<Bench>> = OnceLock::new();
    BENCHES.get_or_init(|| evaluate::benches(held_out(), &Setup::preset(Preset::Tuned)).unwrap())
}

#[test]
fn held_out_scenes_are_complete_disjoint_and_in_range() {
    let held = held_out();
    assert_eq!(held.len(), 6);
    assert!(
        scene_sets::TUNING.end() < scene_sets::HELD_OUT.start(),
        "disjoint seeds"
    );
    for g in held {
        let r = &g.raw;
        let planes = ((r.max[0] - r.min[0]) / r.spacing[0]).round() as usize + 1;
        match g.family {
            Family::Field => {
                assert_eq!((r.min, r.max), ([1.0, 0.0, 1.0], [21.0, 20.0, 11.0]));
                assert_eq!((r.window, r.clearance), ([3, 3], 0.3));
                assert!((4..=8).contains(&r.obstacles.len()), "{}", g.name);
                for o in &r.obstacles {
                    assert_eq!(o.len(), 8);
                    let floor = o.iter().map(|v| v[2]).fold(f64::INFINITY, f64::min);
                    assert!([1.0, 1.25, 1.5].contains(&floor), "{}", g.name);
                }
            }
            Family::Clutter => {
                assert!((25..=37).contains(&planes), "{}: {planes} planes", g.name);
                assert!((10..=16).contains(&r.obstacles.len()), "{}", g.name);
                let floating = r
                    .obstacles
                    .iter()
                    .filter(|o| o.iter().all(|v| v[2] > 1.0))
                    .count();
                assert!((2..=5).contains(&floating), "{}: {floating} boxes", g.name);
            }
        }
        let c = Checker::new(r).unwrap();
        assert_eq!(c.point(r.start), Verdict::Clear, "{}", g.name);
        assert_eq!(c.point(r.goal), Verdict::Clear, "{}", g.name);
        assert_eq!(c.segment(r.start, r.goal).0, Verdict::Hit, "{}", g.name);
    }
}

#[test]
fn scene_files_read_back_to_the_same_numbers() {
    for g in held_out() {
        let text = scene_sets::to_toml(g);
        let file = SceneFile::parse(Path::new("generated.toml"), text).unwrap();
        assert_eq!(file.name, g.name);
        assert_eq!(*file.scene.params(), bridge::params(&g.raw));
        let verts: Vec<Vec<[f64; 3]>> = file
            .scene
            .obstacles()
            .iter()
            .map(|o| o.shape.vertices().iter().map(|v| [v.x, v.y, v.z]).collect())
            .collect();
        assert_eq!(verts, g.raw.obstacles, "{}", g.name);
        assert_eq!(file.improved, ColonyConfig::improved(Preset::default()));
    }
}

/// The DP optimum of two scenes of each family equals the checker's own plane sweep over its
/// own graph (no grid, masks or core geometry), and its path passes the checker.
#[test]
fn grid_optimum_on_random_scenes_matches_the_checkers_sweep() {
    let picked: Vec<&Bench> = Family::ALL
        .iter()
        .flat_map(|f| {
            benches()
                .iter()
                .filter(move |b| b.scene.family == *f)
                .take(2)
        })
        .collect();
    for bench in picked {
        let g = &bench.scene;
        let answer = bench.checker.graph().answer();
        assert!(answer.is_certain(), "{}: {answer:?}", g.name);
        let want = answer.strict.unwrap();
        let got = bench.optimum.length();
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "{}: {got} vs {want}",
            g.name
        );
        let pts = bridge::world_points(&bench.grid, &bench.optimum);
        bench.checker.check_path(&pts, got).unwrap();
    }
}

/// Every best path of a short improved run on each of those scenes passes the independent
/// checker (the harness checks each run and fails on the first invalid one) and is never
/// shorter than the grid optimum.
#[test]
fn colony_paths_on_random_scenes_pass_the_checker() {
    let mut setup = Setup::preset(Preset::Tuned);
    setup.config.iterations = 10;
    let results = evaluate::colony_on(benches(), &setup, 1..=2).unwrap();
    assert_eq!(results.len(), 6);
    for r in &results {
        for run in &r.runs {
            assert!(run.length >= r.optimum * (1.0 - 1e-12), "{}", r.name);
        }
    }
}

/// The smoothed paths of the optimum's corridors and of a robust colony run on each of those
/// scenes pass the independent checker as off-grid paths (every segment clearly free, inside
/// the bounds, start to goal) and are not longer than the grid path they came from.
#[test]
fn smoothed_paths_on_random_scenes_pass_the_checker() {
    // Debug builds move the host-sized scratch (about 0.6 MB each) through the stack.
    spacearm_tests::on_big_stacks(smoothed_paths_pass).unwrap();
}

fn smoothed_paths_pass() {
    use host_sim::planner::{Prepared, Request, run_smoothed};
    use spacearm_core::params::{Algorithm, Heuristic};
    for g in held_out() {
        let file = SceneFile::parse(Path::new("generated.toml"), scene_sets::to_toml(g)).unwrap();
        let p = Prepared::new(file, Heuristic::Detour).unwrap();
        let checker = Checker::new(&g.raw).unwrap();
        for method in [Algorithm::Optimal, Algorithm::Improved] {
            let req = Request {
                method,
                config: ColonyConfig::improved(Preset::Robust),
                kernel: Default::default(),
                seed: 1,
            };
            let (out, s) = run_smoothed(&p, &req).unwrap();
            checker
                .check_polyline(&s.world, s.length)
                .unwrap_or_else(|f| panic!("{} {method:?}: {f:?}", g.name));
            assert!(s.length <= out.length, "{} {method:?}", g.name);
            assert!(s.candidates >= 1 && s.rank < s.candidates, "{}", g.name);
        }
    }
}

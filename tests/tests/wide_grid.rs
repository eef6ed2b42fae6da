//! Wide grids (issue 17, the host side): windows of more than the narrow grid's 56 offsets.
//!
//! - On a window both hold (the paper scene's [3, 3]), a wide grid is the narrow grid bit for
//!   bit: the same live points, η and masks, and every colony run (both kernels, every move
//!   rule) and the optimum choose the same moves. The wide walk is a plain loop of its own
//!   (`core/src/colony/wide.rs`), so this compares two implementations of each decision.
//! - The paper scene at spacing 0.5 with the paper's physical window ([6, 6], 169 offsets,
//!   `scenes/large/paper-half.toml`) plans through the real binary: its optimum is no longer than
//!   the spacing-1 grid's (every spacing-1 path is a path there too) and its path passes the
//!   independent checker.
//! - A 64-obstacle random scene on a [4, 4] window: the grid optimum equals the checker's
//!   own plane sweep over every lattice move (`tests/src/graph.rs`).

use spacearm_core::colony::{Colony, ColonyConfig, Fixed, Float, Kernel, Preset};
use spacearm_core::grid::{Grid, Heuristic, SLOTS, WIDE_SLOTS, words_for};
use spacearm_core::optimum::GridOptimum;
use spacearm_core::path::GridPath;
use spacearm_core::reference::{SMALL_LIVE, SMALL_POINTS, SmallGrid, paper_scene};
use spacearm_core::scene::Scene;
use spacearm_tests::bridge::{scene_of, world_points};
use spacearm_tests::many::{FIELD_OBSTACLES, field};
use spacearm_tests::{Checker, paper_raw};

/// A wide grid with the narrow preset's point capacities (9 mask bytes: 72 offsets).
type WideSmall = Grid<SMALL_POINTS, SMALL_LIVE, { words_for(SMALL_POINTS) }, WIDE_SLOTS, 9>;
/// The same with 11 mask bytes (88 offsets), for the [4, 4] window of the 64-obstacle fields.
type WideField = Grid<SMALL_POINTS, SMALL_LIVE, { words_for(SMALL_POINTS) }, WIDE_SLOTS, 11>;
type TestColony<K> = Colony<K, SMALL_POINTS, 31, 24, 128>;
type Path = GridPath<32>;

fn narrow_and_wide(scene: &Scene, h: Heuristic) -> (Box<SmallGrid>, Box<WideSmall>) {
    let mut n = Box::new(SmallGrid::new());
    let mut w = Box::new(WideSmall::new());
    n.build(scene, h).unwrap();
    w.build(scene, h).unwrap();
    (n, w)
}

/// Best moves, length bits, history bits and reinitialisations of one run.
fn run<K: Kernel, const S: usize, const B: usize>(
    grid: &Grid<SMALL_POINTS, SMALL_LIVE, { words_for(SMALL_POINTS) }, S, B>,
    config: &ColonyConfig,
    seed: u64,
) -> (Vec<u8>, u64, Vec<u64>, u32) {
    let mut c = Box::new(TestColony::<K>::new());
    c.start(grid, config, seed).unwrap();
    c.run(grid).unwrap();
    let best = c.best().unwrap();
    let history = c.history().iter().map(|h| h.to_bits()).collect();
    (
        best.moves.to_vec(),
        best.length.to_bits(),
        history,
        c.restarts(),
    )
}

fn configs() -> Vec<(&'static str, ColonyConfig)> {
    vec![
        ("paper", ColonyConfig::improved(Preset::Paper)),
        ("tuned", ColonyConfig::improved(Preset::Tuned)),
        ("robust", ColonyConfig::improved(Preset::Robust)),
        (
            "beta 2",
            ColonyConfig {
                beta: 2,
                iterations: 30,
                ..ColonyConfig::improved(Preset::Paper)
            },
        ),
        ("classic", ColonyConfig::classic()),
    ]
}

#[test]
fn a_wide_grid_is_the_narrow_grid_on_a_window_both_hold() {
    let scene = paper_scene().unwrap();
    for h in [Heuristic::Ratio, Heuristic::Product, Heuristic::Detour] {
        let (n, w) = narrow_and_wide(&scene, h);
        assert_eq!(n.stats(), w.stats(), "{h:?}");
        for g in 0..n.stats().points {
            assert_eq!(n.eta(g), w.eta(g), "{h:?} η at {g}");
            let words = w.mask_words(g);
            assert_eq!(words[0], n.mask(g), "{h:?} mask at {g}");
            assert!(words[1..].iter().all(|x| *x == 0));
            assert_eq!(n.mask_words(g), words);
        }
        let dn: Path = GridOptimum::<SMALL_POINTS>::new().solve(&*n).unwrap();
        let dw: Path = GridOptimum::<SMALL_POINTS>::new().solve(&*w).unwrap();
        assert_eq!(dn, dw, "{h:?} optimum");
        for (name, config) in configs() {
            for seed in 1..=2 {
                let fixed = run::<Fixed, SLOTS, 7>(&n, &config, seed);
                assert_eq!(fixed, run::<Fixed, WIDE_SLOTS, 9>(&w, &config, seed));
                let float = run::<Float, SLOTS, 7>(&n, &config, seed);
                assert_eq!(float, run::<Float, WIDE_SLOTS, 9>(&w, &config, seed));
                println!("{h:?} {name} seed {seed}: same moves, length and history");
            }
        }
    }
}

#[test]
fn a_narrow_grid_refuses_a_wide_window_by_name() {
    let mut raw = paper_raw();
    raw.window = [4, 4];
    let scene = scene_of::<4>(&raw).unwrap();
    let mut narrow = Box::new(SmallGrid::new());
    let err = narrow.build(&scene, Heuristic::Ratio).unwrap_err();
    assert_eq!(
        err.to_string(),
        "window too wide: 81 offsets, capacity 56 (the move-mask width)"
    );
    let mut wide = Box::new(WideSmall::new());
    raw.window = [5, 5];
    let err = wide
        .build(&scene_of::<4>(&raw).unwrap(), Heuristic::Ratio)
        .unwrap_err();
    assert!(
        err.to_string().contains("121 offsets, capacity 72"),
        "{err}"
    );
}

/// `host-sim` with `args` from the repository root; its stdout as JSON.
fn host_sim_json(args: &[&str]) -> serde_json::Value {
    let root = spacearm_tests::cli::root();
    let out = spacearm_tests::cli::run(&root, args);
    assert!(
        out.status.success(),
        "host-sim {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_paper_scene_at_half_spacing_plans_with_the_paper_window_through_the_binary() {
    // The spacing-1 grid's optimum, by the core on the narrow grid.
    let coarse: Path = GridOptimum::<SMALL_POINTS>::new()
        .solve(&*narrow_and_wide(&paper_scene().unwrap(), Heuristic::Ratio).0)
        .unwrap();
    let plan = host_sim_json(&[
        "plan",
        "scenes/large/paper-half.toml",
        "--algorithm",
        "optimal",
        "--json",
    ]);
    let length = plan["length"].as_f64().unwrap();
    assert!(
        length <= coarse.length() + 1e-9,
        "{length} vs {}",
        coarse.length()
    );
    let mut raw = paper_raw();
    raw.spacing = [0.5; 3];
    raw.window = [6, 6];
    let path: Vec<[f64; 3]> = serde_json::from_value(plan["path"].clone()).unwrap();
    assert_eq!(path.len(), 41);
    Checker::new(&raw)
        .unwrap()
        .check_path(&path, length)
        .unwrap();

    let bench = host_sim_json(&[
        "bench",
        "scenes/large/paper-half.toml",
        "--runs",
        "2",
        "--json",
    ]);
    assert_eq!(bench["optimum"].as_f64(), Some(length));
    for colony in ["improved", "classic"] {
        let best = bench["algorithms"][colony]["min"].as_f64().unwrap();
        assert!(
            best >= length - 1e-9,
            "{colony} {best} below the optimum {length}"
        );
    }
    println!(
        "paper-half optimum {length:.4} (spacing 1: {:.4})",
        coarse.length()
    );
}

#[test]
fn a_64_obstacle_scene_plans_to_the_checkers_own_optimum() {
    let (mut planned, mut blocked) = (0, 0);
    for seed in 1..=3 {
        let raw = field(seed);
        assert_eq!(raw.obstacles.len(), FIELD_OBSTACLES);
        let scene = scene_of::<FIELD_OBSTACLES>(&raw).unwrap();
        let mut grid = Box::new(WideField::new());
        let stats = grid.build(&scene, Heuristic::Ratio).unwrap();
        let checker = Checker::new(&raw).unwrap();
        let answer = checker.graph().answer();
        assert!(answer.is_certain(), "seed {seed}: a boundary case");
        match (
            GridOptimum::<SMALL_POINTS>::new().solve(&*grid),
            answer.strict,
        ) {
            (Ok(path), Some(best)) => {
                let p: Path = path;
                assert!(
                    (p.length() - best).abs() <= 1e-12 * best,
                    "seed {seed}: {} vs the checker's {best}",
                    p.length()
                );
                let pts = world_points(&grid, &p);
                checker.check_path(&pts, p.length()).unwrap();
                let mut c = Box::new(TestColony::<Fixed>::new());
                c.start(&*grid, &ColonyConfig::improved(Preset::Robust), seed)
                    .unwrap();
                c.run(&*grid).unwrap();
                let colony: Path = c.best_path(&*grid).unwrap();
                checker
                    .check_path(&world_points(&grid, &colony), colony.length())
                    .unwrap();
                assert!(colony.length() >= best - 1e-9);
                let straight = spacearm_tests::dist(raw.start, raw.goal);
                blocked += usize::from(best > straight + 1e-9);
                planned += 1;
                println!(
                    "field {seed}: {} live of {} points, optimum {best:.4}, robust colony {:.4}",
                    stats.live,
                    stats.points,
                    colony.length()
                );
            }
            (Err(_), None) => assert!(!grid.is_reachable()),
            (dp, bf) => panic!("seed {seed}: DP {dp:?} vs the checker's {bf:?}"),
        }
    }
    assert!(planned >= 2, "{planned} of 3 fields reachable");
    assert!(
        blocked >= 2,
        "{blocked} of {planned} with the straight line blocked"
    );
}

use super::load::{Vertices, widen_vertices};
use super::*;
use crate::paper::paper_scene;
use crate::protocol::{Algorithm, Heuristic, Preset};
use spacearm_core::colony::Float;
use spacearm_core::smooth::{SmoothConfig, smooth};

/// Starts an improved plan with `seed` and `preset` and steps it to the end.
fn plan_to_end(p: &mut CorePlanner<Fixed>, seed: u64, preset: Preset) -> PlanRequest {
    let req = PlanRequest {
        seed,
        algorithm: Algorithm::Improved,
        preset,
    };
    p.start(&req).unwrap();
    while !p.step().unwrap() {}
    req
}

/// The core's own scene for an uploaded one (what the host would load).
fn core_scene(scene: &SceneMsg) -> std::boxed::Box<PlannerScene> {
    let mut core_scene = std::boxed::Box::new(PlannerScene::new());
    let verts: std::vec::Vec<Vertices> = scene.obstacles.iter().map(widen_vertices).collect();
    let refs: std::vec::Vec<&[[f64; 3]]> = verts.iter().map(|v| v.as_slice()).collect();
    core_scene.rebuild(scene_params(scene), &refs).unwrap();
    core_scene
}

/// The planner's state is the grid plus the larger of the colony and the scene: within the
/// 48 KB budget with the fixed-point colony.
#[test]
fn planner_state_fits_the_budget() {
    let grid = core::mem::size_of::<SmallGrid>();
    let colony = core::mem::size_of::<ColonyOf<Fixed>>();
    let float_colony = core::mem::size_of::<ColonyOf<Float>>();
    let scene = core::mem::size_of::<PlannerScene>();
    let planner = CorePlanner::<Fixed>::memory_bytes();
    std::println!(
        "grid={grid} colony={colony} f32_colony={float_colony} scene={scene} planner={planner} f32_planner={}",
        CorePlanner::<Float>::memory_bytes()
    );
    // The scene slot (the scene and the grid build's f32 obstacle images) and the smoothing
    // slot (the scene and a path) both fit in the colony's room: the planner is the grid and
    // the colony.
    let solids = core::mem::size_of::<super::Solids>();
    let path = core::mem::size_of::<super::PathPoints>();
    std::println!(
        "scene slot={} smoothing slot={}",
        scene + solids,
        scene + path
    );
    assert!(scene + solids <= colony && scene + path <= colony);
    assert!(planner <= grid + colony + 32);
    assert!(planner <= 48 * 1024);
}

#[test]
fn plans_the_paper_scene_like_the_core() {
    let mut p = std::boxed::Box::new(CorePlanner::<Fixed>::new());
    assert_eq!(p.state(), PlanState::Idle);
    p.load_scene(&paper_scene(Heuristic::Ratio)).unwrap();
    assert_eq!(p.state(), PlanState::SceneLoaded);
    assert_eq!(p.request(), None);
    let req = plan_to_end(&mut p, 1, Preset::Paper);
    assert_eq!(p.state(), PlanState::Done);
    assert_eq!(p.request(), Some(req));
    // The seed-1 paper-preset hash host-sim prints for scenes/paper.toml.
    assert_eq!(p.hash(), Some(0x4b30_c5ec_5f87_0b0c));
    assert_eq!(p.grid().heuristic(), Heuristic::Ratio);
    assert_eq!(p.best_length(), p.best_length_f64().map(|l| l as f32));
}

/// `smooth_best` smooths the best path like the core does on the host, and leaves the
/// planner loaded, without a plan, ready to start again.
#[test]
fn smooth_best_matches_the_core_and_leaves_the_planner_loaded() {
    let mut p = std::boxed::Box::new(CorePlanner::<Fixed>::new());
    let scene = paper_scene(Heuristic::Ratio);
    assert_eq!(p.smooth_best(&scene).err(), Some(PlanError::NoPlan));
    p.load_scene(&scene).unwrap();
    assert_eq!(p.smooth_best(&scene).err(), Some(PlanError::NoPlan));
    let req = plan_to_end(&mut p, 3, Preset::Paper);
    let hash = p.hash();
    let grid_length = p.best_length_f64().unwrap();
    let path: std::vec::Vec<[f64; 3]> = p
        .best_path()
        .unwrap()
        .points()
        .iter()
        .map(|&g| {
            let w = p.grid().world(g);
            [w.x, w.y, w.z]
        })
        .collect();

    let s = p.smooth_best(&scene).unwrap();
    assert!(s.length() < grid_length);
    assert_eq!(s.points().first(), path.first());
    assert_eq!(s.points().last(), path.last());
    // The core's smoother on the same path and scene, directly.
    let core_scene = core_scene(&scene);
    let direct: SmoothedPath = smooth(&core_scene, &path, &SmoothConfig::new()).unwrap();
    assert_eq!(s, direct);
    // host-sim plan --seed 3 --smooth: best of 4 came from rank 0, this path.
    assert_eq!(std::format!("{:.9}", s.length()), "23.421436188");

    // The plan is gone, the planner is loaded and plans the same again.
    assert_eq!(p.state(), PlanState::SceneLoaded);
    assert!(matches!(p.work, Work::Colony(_)));
    assert_eq!(p.hash(), None);
    assert_eq!(p.step(), Err(PlanError::NotRunning));
    assert_eq!(p.smooth_best(&scene).err(), Some(PlanError::NoPlan));
    p.start(&req).unwrap();
    while !p.step().unwrap() {}
    assert_eq!(p.hash(), hash);

    // A staged smoothing that is not run is dropped by the next start.
    p.stage_smoothing(&scene).unwrap();
    assert_eq!(p.hash(), None);
    p.start(&req).unwrap();
    while !p.step().unwrap() {}
    assert_eq!(p.hash(), hash);
    assert_eq!(p.smooth_staged().err(), Some(PlanError::NoPlan));
}

/// The scene's heuristic byte selects the grid: a detour upload builds a detour grid (with
/// the core's default lambda), like `host-sim plan --preset tuned`, and the tuned plan on it
/// is the core's.
#[test]
fn builds_the_grid_with_the_uploaded_heuristic() {
    use spacearm_core::grid::DETOUR_LAMBDA;
    let mut p = std::boxed::Box::new(CorePlanner::<Fixed>::new());
    let scene = paper_scene(Heuristic::Detour);
    p.load_scene(&scene).unwrap();
    assert_eq!(p.grid().heuristic(), Heuristic::Detour);
    assert_eq!(p.grid().detour_lambda(), Some(DETOUR_LAMBDA));
    plan_to_end(&mut p, 1, Preset::Tuned);
    let fw = p.hash();

    // The core directly, on its own detour grid.
    let core_scene = core_scene(&scene);
    let mut grid = std::boxed::Box::new(SmallGrid::new());
    grid.build(&core_scene, Preset::Tuned.heuristic()).unwrap();
    let mut colony = std::boxed::Box::new(ColonyOf::<Fixed>::new());
    let config = ColonyConfig::for_algorithm(Algorithm::Improved, Preset::Tuned);
    colony.start(&grid, &config, 1).unwrap();
    while !colony.step(&grid).unwrap().done {}
    let path: SmallPath = colony.best_path(&grid).unwrap();
    assert_eq!(fw, Some(path.hash(&grid)));

    // Back to ratio with the next upload.
    p.load_scene(&paper_scene(Heuristic::Ratio)).unwrap();
    assert_eq!(p.grid().heuristic(), Heuristic::Ratio);
}

/// A refused scene changes nothing: the running plan goes on and ends with the same result.
#[test]
fn a_refused_scene_leaves_the_running_plan_alone() {
    let mut p = std::boxed::Box::new(CorePlanner::<Fixed>::new());
    let scene = paper_scene(Heuristic::Ratio);
    p.load_scene(&scene).unwrap();
    let req = plan_to_end(&mut p, 2, Preset::Paper);
    let undisturbed = p.hash();
    p.start(&req).unwrap();
    for _ in 0..10 {
        p.step().unwrap();
    }
    let mut bad = scene.clone();
    bad.start = bad.obstacles[0].vertices[0];
    assert!(matches!(p.load_scene(&bad), Err(PlanError::Scene(_))));
    assert_eq!(p.state(), PlanState::Planning);
    assert_eq!(p.request(), Some(req));
    while !p.step().unwrap() {}
    assert_eq!(p.hash(), undisturbed);
    assert_eq!(
        p.start(&PlanRequest {
            algorithm: Algorithm::Optimal,
            ..req
        }),
        Err(PlanError::Unsupported)
    );
}

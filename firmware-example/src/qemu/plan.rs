//! Planning the paper scene by calling the planner directly, and the `PLAN` / `SMOOTH`
//! lines every QEMU image prints.

use cortex_m_semihosting::hprintln;
use spacearm_core::colony::Kernel;

use super::{FwError, MAX_STEPS, SEEDS};
use crate::core_planner::{CorePlanner, PlanError, SmoothedPath};
use crate::decimal::Decimal9;
use crate::paper::paper_scene;
use crate::planner::StepPlanner;
use crate::protocol::{Algorithm, Heuristic, PlanRequest, Preset, SceneMsg};
use crate::scenes::{EXTRA_SCENES, ExtraScene};

/// The presets planned, in order (`paper` is `scenes/paper.toml`'s default).
pub const PRESETS: [Preset; 2] = [Preset::Paper, Preset::Tuned];

/// Loads the paper scene with grid heuristic `heuristic` (what `load_scene` of its upload
/// does) without keeping its message: the message is on the stack for `stage_scene` only and
/// gone before the grid build, the deepest call.
pub fn load_paper_scene<K: Kernel>(
    planner: &mut CorePlanner<K>,
    heuristic: Heuristic,
) -> Result<(), PlanError> {
    #[inline(never)]
    fn stage<K: Kernel>(planner: &mut CorePlanner<K>, h: Heuristic) -> Result<(), PlanError> {
        planner.stage_scene(&paper_scene(h))
    }
    stage(planner, heuristic)?;
    planner.build_staged()
}

/// Fails unless the planner's grid was built with `heuristic`.
pub fn check_grid<K: Kernel>(
    planner: &CorePlanner<K>,
    heuristic: Heuristic,
) -> Result<(), FwError> {
    if planner.grid().heuristic() == heuristic {
        Ok(())
    } else {
        Err(FwError::WrongGrid)
    }
}

/// A plan's identity in the printed lines.
#[derive(Clone, Copy)]
pub struct Run<'a> {
    /// Scene name.
    pub scene: &'a str,
    /// Seed.
    pub seed: u64,
    /// Preset.
    pub preset: Preset,
    /// `fixed` or `f32` (the names of `host-sim --kernel`).
    pub kernel: &'a str,
}

/// One `PLAN` line (SPEC section 7's four fields first). The length is the planner's exact
/// f64 (the one `host-sim` prints and the hash covers) to 9 decimals, exactly rounded with
/// integer arithmetic (no `core::fmt` float code).
pub fn print_plan(run: &Run<'_>, length: f64, hash: u64, points: usize) {
    print_plan_with(run, length, hash, points, "");
}

/// [`print_plan`] with `more` (e.g. `" objective=arm"`) at the end of the line.
pub fn print_plan_with(run: &Run<'_>, length: f64, hash: u64, points: usize, more: &str) {
    hprintln!(
        "PLAN scene={} seed={} length={} hash={:016x} preset={} algorithm=improved kernel={} waypoints={}{}",
        run.scene,
        run.seed,
        Decimal9(length),
        hash,
        run.preset.name(),
        run.kernel,
        points,
        more
    );
}

/// Smooths the finished plan on `msg` (the scene it was planned on; with `None`, what
/// `stage_smoothing` staged), prints the `SMOOTH` line and fails if the smoothed path is
/// longer than `grid_length` (the smoother never returns a longer path). Leaves the planner
/// loaded, without a plan. Not inlined: the smoothed path (about 0.8 KB) is on the stack only
/// during this call.
#[inline(never)]
pub fn smooth_and_report<K: Kernel>(
    planner: &mut CorePlanner<K>,
    msg: Option<&SceneMsg>,
    run: &Run<'_>,
    grid_length: f64,
) -> Result<(), FwError> {
    let s: SmoothedPath = match msg {
        Some(m) => planner.smooth_best(m),
        None => planner.smooth_staged(),
    }
    .map_err(FwError::Planner)?;
    hprintln!(
        "SMOOTH scene={} seed={} preset={} kernel={} length={} waypoints={} grid_length={}",
        run.scene,
        run.seed,
        run.preset.name(),
        run.kernel,
        Decimal9(s.length()),
        s.points().len(),
        Decimal9(grid_length)
    );
    if s.length() > grid_length || s.points().len() < 2 {
        return Err(FwError::SmoothLonger(run.seed));
    }
    Ok(())
}

/// Stages the smoothing of the finished plan on the paper scene without keeping its
/// message: not inlined, so the message is on the stack only while the scene is rebuilt.
#[inline(never)]
fn stage_paper_smoothing<K: Kernel>(
    planner: &mut CorePlanner<K>,
    heuristic: Heuristic,
) -> Result<(), PlanError> {
    planner.stage_smoothing(&paper_scene(heuristic))
}

/// Runs a started plan to its end.
pub fn run_to_end<K: Kernel>(planner: &mut CorePlanner<K>) -> Result<u32, FwError> {
    let mut steps = 0u32;
    loop {
        steps += 1;
        if planner.step().map_err(FwError::Planner)? {
            return Ok(steps);
        }
        if steps >= MAX_STEPS {
            return Err(FwError::StepLimit);
        }
    }
}

/// Plans seeds 1, 2, 3 for both presets (each on its own grid, as `host-sim plan --preset`
/// builds it) by calling the planner directly, printing a `PLAN` and a `SMOOTH` line each.
/// Returns the seed-1 (hash, exact length) of each preset.
pub fn plan_direct<K: Kernel>(
    planner: &mut CorePlanner<K>,
    kernel: &str,
) -> Result<[Option<(u64, f64)>; 2], FwError> {
    let mut first = [None; 2];
    for (slot, preset) in first.iter_mut().zip(PRESETS) {
        let heuristic = preset.heuristic();
        load_paper_scene(planner, heuristic).map_err(FwError::Planner)?;
        check_grid(planner, heuristic)?;
        for seed in SEEDS {
            let req = PlanRequest {
                seed,
                algorithm: Algorithm::Improved,
                preset,
            };
            planner.start(&req).map_err(FwError::Planner)?;
            run_to_end(planner)?;
            let length = planner.best_length_f64().ok_or(FwError::PlanFailed(seed))?;
            let hash = planner.hash().ok_or(FwError::PlanFailed(seed))?;
            let points = planner.waypoint_count().unwrap_or(0);
            let run = Run {
                scene: "paper",
                seed,
                preset,
                kernel,
            };
            print_plan(&run, length, hash, points);
            if seed == SEEDS[0] {
                *slot = Some((hash, length));
            }
            stage_paper_smoothing(planner, heuristic).map_err(FwError::Planner)?;
            smooth_and_report(planner, None, &run, length)?;
        }
    }
    Ok(first)
}

/// Loads extra scene `s` on its preset's grid. Not inlined: the scene's validation stays off
/// the stack of the grid build.
#[inline(never)]
fn load_extra<K: Kernel>(planner: &mut CorePlanner<K>, s: &ExtraScene) -> Result<(), PlanError> {
    planner.stage_numbers(&s.params, s.obstacles, s.preset.heuristic())?;
    planner.build_staged()
}

/// Plans extra scene `s` and prints its `PLAN` line. Not inlined: one copy for every scene
/// (the list is a constant, which LLVM would otherwise unroll).
#[inline(never)]
fn plan_extra<K: Kernel>(
    planner: &mut CorePlanner<K>,
    s: &ExtraScene,
    kernel: &str,
) -> Result<(), FwError> {
    load_extra(planner, s).map_err(FwError::Planner)?;
    check_grid(planner, s.preset.heuristic())?;
    let req = PlanRequest {
        seed: s.seed,
        algorithm: Algorithm::Improved,
        preset: s.preset,
    };
    planner.start(&req).map_err(FwError::Planner)?;
    run_to_end(planner)?;
    let length = planner
        .best_length_f64()
        .ok_or(FwError::PlanFailed(s.seed))?;
    let hash = planner.hash().ok_or(FwError::PlanFailed(s.seed))?;
    let run = Run {
        scene: s.name,
        seed: s.seed,
        preset: s.preset,
        kernel,
    };
    print_plan(&run, length, hash, planner.waypoint_count().unwrap_or(0));
    Ok(())
}

/// Plans every extra scene of `SPACEARM_FW_SCENES` ([`EXTRA_SCENES`]; none without it) for
/// its file's seed and preset, on the preset's grid, by calling the planner directly: one
/// `PLAN` line each (compared with `host-sim plan` of the same file by
/// `tests/tests/firmware_scenes.rs`). Leaves the planner loaded with the last one. The bench
/// image calls it after its measured segments.
pub fn plan_extra_scenes<K: Kernel>(
    planner: &mut CorePlanner<K>,
    kernel: &str,
) -> Result<(), FwError> {
    EXTRA_SCENES
        .iter()
        .try_for_each(|s| plan_extra(planner, s, kernel))
}

//! `host-sim plan`: one path through a scene (SPEC §7).

use super::ColonyFlags;
use crate::armplan::report::ArmKeys;
use crate::choice::parser;
use crate::cli::CommonFlags;
use crate::error::CliError;
use crate::output::{Finished, Report};
use crate::planner::{
    LargePrepared, Outcome, Prepared, Request, config_for, needs_large, path_is_valid,
    run as run_plan, run_smoothed,
};
use crate::scene_file::SceneFile;
use serde::Serialize;
use spacearm_core::params::{Algorithm, Objective};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// Scene file (TOML, SPEC §1).
    pub scene: PathBuf,
    /// Planner.
    #[arg(long, value_parser = parser::<Algorithm>(), default_value_t = Algorithm::Improved)]
    pub algorithm: Algorithm,
    /// Seed; default: the scene file's `[aco] seed` (else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Also smooth the path off the grid (adds `smoothed_path` and `smoothed_length`;
    /// length objective only).
    #[arg(long)]
    pub smooth: bool,
    /// `length`: the shortest path (the paper's problem); `arm`: the arm planner (arm-aware
    /// grid costs, attitude-scored colony, candidates checked by the arm law's look-ahead).
    /// Default: the scene's `[objective] kind`, else `arm` with a `[workspace]`, else `length`.
    #[arg(long, value_parser = parser::<Objective>())]
    pub objective: Option<Objective>,
    /// Model file of the arm objective (default: models/srs7.toml, else the built-in copy).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Colony options.
    #[command(flatten)]
    pub colony: ColonyFlags,
    /// Output flags.
    #[command(flatten)]
    pub common: CommonFlags,
}

/// The report of `plan`: the SPEC §7 keys first, then the project's own.
#[derive(Clone, Debug, Serialize)]
pub struct PlanReport {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub algorithm: &'static str,
    /// Seed.
    pub seed: u64,
    /// World points, start first, goal last.
    pub path: Vec<[f64; 3]>,
    /// Exact length.
    pub length: f64,
    /// The independent validity check ([`path_is_valid`]).
    pub valid: bool,
    /// Iteration of the best path (0 for the optimum).
    pub best_iteration: u32,
    /// Best length after each iteration (empty for the optimum).
    pub history: Vec<f64>,
    /// SPEC §5 hash, 16 hex digits.
    pub hash: String,
    /// Colony arithmetic (`f64` for the optimum).
    pub kernel: &'static str,
    /// Improved-colony preset (`-` for the other planners).
    pub preset: &'static str,
    /// Heuristic the grid holds.
    pub heuristic: &'static str,
    /// Grid points.
    pub grid_points: u32,
    /// Live grid points.
    pub live_points: u32,
    /// Wall time of the run (ms).
    pub elapsed_ms: f64,
    /// The objective planned for (SPEC §7).
    pub objective: &'static str,
    /// `--objective arm`: the planner's figures, the predicted tracking figures and the
    /// comparison (docs/armplan.md).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmKeys>,
    /// `--smooth`: the smoothed path.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub smoothed: Option<SmoothedKeys>,
    /// Grid dimensions, for the text.
    #[serde(skip)]
    pub dims: [u32; 3],
    /// What the algorithm line of the text says in brackets.
    #[serde(skip)]
    pub detail: String,
}

/// The keys `plan --smooth` adds.
#[derive(Clone, Debug, Serialize)]
pub struct SmoothedKeys {
    /// Smoothed world waypoints (SPEC §7).
    pub smoothed_path: Vec<[f64; 3]>,
    /// Their length (SPEC §7).
    pub smoothed_length: f64,
    /// Distinct candidate paths smoothed.
    pub smoothed_candidates: usize,
    /// Grid-length rank of the candidate the result came from (0 = shortest).
    pub smoothed_from_rank: usize,
    /// Wall time of the smoothing (ms).
    pub smooth_ms: f64,
}

/// Runs `plan`.
pub fn run(a: &PlanArgs) -> Result<Finished<PlanReport>, CliError> {
    let mut file = SceneFile::load(&a.scene)?;
    a.colony.apply(&mut file);
    let seed = a.seed.unwrap_or(file.seed);
    let heuristic = a.colony.heuristic_for(&file);
    if needs_large(&file) {
        let prepared = LargePrepared::of(file, heuristic)?;
        return plan_on(a, &prepared, seed, |_, _| {
            Err(CliError::input(
                "--objective arm: the arm planner takes windows of up to 56 offsets and grids of \
                 up to 65,536 points (use --objective length)",
            ))
        });
    }
    let prepared = Prepared::new(file, heuristic)?;
    plan_on(a, &prepared, seed, |p, req| {
        let model = crate::model_file::load_model(a.model.as_deref()).map_err(CliError::input)?;
        crate::armplan::report::plan_with_report(p, req, &model)
    })
}

/// `plan` on a prepared scene, whichever grid type holds it; `arm` plans the arm objective
/// (only on the narrow grid).
fn plan_on<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    a: &PlanArgs,
    prepared: &Prepared<P, L, W, S, B>,
    seed: u64,
    arm_plan: impl FnOnce(&Prepared<P, L, W, S, B>, &Request) -> Result<(Outcome, ArmKeys), CliError>,
) -> Result<Finished<PlanReport>, CliError> {
    let req = Request {
        method: a.algorithm,
        config: config_for(&prepared.file, a.algorithm),
        kernel: a.colony.kernel,
        seed,
    };
    let objective = a
        .objective
        .unwrap_or_else(|| prepared.file.default_objective());
    if objective == Objective::Arm && a.smooth {
        return Err(CliError::input(
            "--smooth: the arm objective plans grid paths only (use --objective length)",
        ));
    }
    let mut arm = None;
    let (out, smoothed) = if objective == Objective::Arm {
        let (o, k) = arm_plan(prepared, &req)?;
        arm = Some(k);
        (o, None)
    } else if a.smooth {
        let (o, s) = run_smoothed(prepared, &req)?;
        (o, Some(s))
    } else {
        (run_plan(prepared, &req)?, None)
    };
    let is_colony = a.algorithm != Algorithm::Optimal;
    let detail = match a.algorithm {
        Algorithm::Improved => format!(
            "preset {}, {} heuristic, {} kernel, seed {seed}",
            prepared.file.preset.name(),
            prepared.heuristic.name(),
            a.colony.kernel.name()
        ),
        Algorithm::Classic => format!("{} kernel, seed {seed}", a.colony.kernel.name()),
        Algorithm::Optimal => "dynamic programming".to_string(),
    };
    Ok(Finished::report(PlanReport {
        scene: prepared.file.name.clone(),
        algorithm: a.algorithm.name(),
        seed,
        valid: path_is_valid(prepared, &out),
        length: out.length,
        best_iteration: out.best_iteration,
        hash: out.hash_hex(),
        kernel: if is_colony {
            a.colony.kernel.name()
        } else {
            "f64"
        },
        preset: if a.algorithm == Algorithm::Improved {
            prepared.file.preset.name()
        } else {
            "-"
        },
        heuristic: prepared.heuristic.name(),
        grid_points: prepared.stats.points,
        live_points: prepared.stats.live,
        elapsed_ms: out.millis,
        objective: objective.name(),
        arm,
        smoothed: smoothed.map(|s| SmoothedKeys {
            smoothed_path: s.world,
            smoothed_length: s.length,
            smoothed_candidates: s.candidates,
            smoothed_from_rank: s.rank,
            smooth_ms: s.millis,
        }),
        dims: prepared.grid.frame().map_or([0; 3], |f| f.dims()),
        detail,
        path: out.world,
        history: out.history,
    }))
}

impl Report for PlanReport {
    fn text(&self) -> String {
        let mut text = String::new();
        let d = self.dims;
        let _ = writeln!(
            text,
            "scene      {} ({} planes x {} x {} = {} points, {} live)",
            self.scene, d[0], d[1], d[2], self.grid_points, self.live_points
        );
        let _ = writeln!(text, "algorithm  {} ({})", self.algorithm, self.detail);
        let _ = writeln!(text, "objective  {}", self.objective);
        let _ = writeln!(text, "length     {:.4}", self.length);
        if let Some(p) = self.arm.as_ref().and_then(|k| k.arm_prediction.as_ref()) {
            let clear = p
                .min_link_clearance_m
                .map_or("-".to_string(), |c| format!("{:.1} mm", c * 1e3));
            let _ = writeln!(
                text,
                "predicted  base drift {:.3} deg (max {:.3}), min link clearance {clear} (arm law at {} s)",
                p.base_attitude_drift_deg, p.max_base_attitude_drift_deg, p.period_s
            );
        }
        if self.algorithm != Algorithm::Optimal.name() {
            let _ = writeln!(
                text,
                "best found in iteration {} of {}",
                self.best_iteration + 1,
                self.history.len()
            );
        }
        let _ = writeln!(text, "valid      {}", self.valid);
        let _ = writeln!(text, "hash       {}", self.hash);
        let _ = writeln!(text, "path       {}", points_text(&self.path));
        if let Some(s) = &self.smoothed {
            let _ = writeln!(
                text,
                "smoothed   {:.4} ({} waypoints; best of {} distinct paths, from rank {}; {:.3} ms)",
                s.smoothed_length,
                s.smoothed_path.len(),
                s.smoothed_candidates,
                s.smoothed_from_rank + 1,
                s.smooth_ms
            );
            let _ = writeln!(text, "smoothed   {}", points_text(&s.smoothed_path));
        }
        text
    }
}

fn points_text(points: &[[f64; 3]]) -> String {
    let pts: Vec<String> = points
        .iter()
        .map(|p| format!("({}, {}, {})", fmt_num(p[0]), fmt_num(p[1]), fmt_num(p[2])))
        .collect();
    pts.join(" -> ")
}

/// Short, exact-looking coordinates: integers without decimals, others to 4 places.
fn fmt_num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e9 {
        format!("{x:.0}")
    } else {
        format!("{x:.4}")
    }
}

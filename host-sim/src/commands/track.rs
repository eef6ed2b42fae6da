//! `host-sim track`: plan a path through a scene, place it in the arm's workspace, and follow
//! it with the free-floating arm (issues 5, 13, 14; SPEC §6–7): with the length law
//! (`--objective length`) or the arm law (`--objective arm`: every link clear of the
//! obstacles, least base rotation, start posture chosen by look-ahead). The core's
//! [`spacearm_core::tracking`] does the work; this module drives it period by period,
//! records every sample, and reports. With `--plot DIR` it also draws the run
//! ([`crate::plot::track`]): joint angles, end-effector error, base attitude and link
//! clearance over time, with the other objective's run for comparison.
//!
//! The committed image `docs/img/paper-track.png` is made by (from the repository root):
//!
//! ```text
//! cargo run --release -p host-sim -- track scenes/paper.toml --plot docs/img --format png
//! ```

use std::path::PathBuf;

use spacearm_core::kinematics::Model;
use spacearm_core::params::{Algorithm, Heuristic, KernelKind, Objective};
use spacearm_core::tracking::{ArmLawConfig, TrackerConfig};

mod bounds;
mod report;

pub use report::{ArmJson, ReachJson, TrackReport, WorkspaceJson};

use crate::choice::parser;
use crate::cli::CommonFlags;
use crate::commands::plot::{ImageFormat, add_images, file_stem};
use crate::commands::v3;
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::model_file::load_model;
use crate::output::Finished;
use crate::planner::{Prepared, Request, config_for};
use crate::plot::track::{Comparison, TrackFigure};
use crate::scene_file::{SceneFile, Workspace};

pub use crate::tracking::{
    HOME_POSE_DEG, REACH_FRACTION, Summary, TrackRun, TrackSetup, home_pose, track, track_path,
    trajectory_csv,
};

/// Arguments of `track`.
#[derive(clap::Args, Debug)]
pub struct TrackArgs {
    /// Scene file (TOML, SPEC §1, with an optional `[workspace]` table).
    pub scene: PathBuf,
    /// Planner whose path is tracked.
    #[arg(long, value_parser = parser::<Algorithm>(), default_value_t = Algorithm::Improved)]
    pub algorithm: Algorithm,
    /// `length`: follow the point only (the paper's problem, the length law); `arm`: keep
    /// every link clear and the base as still as possible (the arm law). Default: the
    /// scene's `[objective] kind`, else `arm` with a `[workspace]` table, else `length`.
    #[arg(long, value_parser = parser::<Objective>())]
    pub objective: Option<Objective>,
    /// Seed; default: the scene file's `[aco] seed` (else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Model file (default: models/srs7.toml of the repository, else the built-in copy).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Peak end-effector speed along each segment (m/s).
    #[arg(long, default_value_t = 0.05)]
    pub speed: f64,
    /// Control period (s).
    #[arg(long, default_value_t = 0.01)]
    pub dt: f64,
    /// RKMK4 sub-steps of the base per control period.
    #[arg(long, default_value_t = 1)]
    pub substeps: u8,
    /// Time held at the goal after the last segment (s).
    #[arg(long, default_value_t = 2.0)]
    pub hold: f64,
    /// Largest share of the reach bound a waypoint may use (0, 1].
    #[arg(long, default_value_t = REACH_FRACTION)]
    pub reach_fraction: f64,
    /// Write the trajectory (one row per control period) as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw joint angles, end-effector error and base attitude over time into DIR
    /// (created if missing) as `NAME-track.{svg,png}`.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Image formats of `--plot`.
    #[arg(long, value_enum, default_value_t = ImageFormat::Both, requires = "plot")]
    pub format: ImageFormat,
    /// Output flags.
    #[command(flatten)]
    pub common: CommonFlags,
}

/// Runs `track`.
pub fn run(a: &TrackArgs) -> Result<Finished<TrackReport>, CliError> {
    bounds::check_options(a)?;
    if let Some(csv) = &a.csv {
        files::check_output_file(csv)?;
        let model = a
            .model
            .clone()
            .or_else(crate::model_file::find_default_model);
        let mut inputs = vec![("the scene file", a.scene.as_path())];
        inputs.extend(model.as_deref().map(|m| ("the model file", m)));
        files::check_distinct(&[("--csv", csv)], &inputs)?;
    }
    if let Some(dir) = &a.plot {
        files::check_output_dir(dir)?;
    }
    let file = SceneFile::load(&a.scene)?;
    let model = load_model(a.model.as_deref()).map_err(CliError::input)?;
    let seed = a.seed.unwrap_or(file.seed);
    let prepared = Prepared::new(file, Heuristic::Ratio)?;
    let req = Request {
        method: a.algorithm,
        config: config_for(&prepared.file, a.algorithm),
        kernel: KernelKind::Fixed,
        seed,
    };
    let file = &prepared.file;
    let workspace = file.workspace.unwrap_or(Workspace::PAPER);
    let objective = a.objective.unwrap_or_else(|| file.default_objective());
    let mut config = TrackerConfig::<f64>::reference();
    config.speed = a.speed;
    config.dt = a.dt;
    config.substeps = a.substeps;
    if config.gain * config.dt > 1.0 {
        config.gain = 1.0 / config.dt;
    }
    // The arm objective tracks the arm planner's path, the length objective the shortest.
    let (plan, planner) = match objective {
        Objective::Arm => {
            // The arm planner tracks many candidates no longer than 1.10 x the shortest path:
            // its work is bounded by refusing what the length plan's own run would refuse.
            let shortest = crate::planner::run(&prepared, &req)?;
            let probe = TrackSetup {
                model: &model.model,
                shapes: None,
                law: None,
                config,
                hold: a.hold,
                reach_fraction: a.reach_fraction,
            };
            crate::tracking::check_work(&probe, file, &workspace, &shortest.world)?;
            let (placement, obstacles) = crate::armplan::placed(file, &workspace)?;
            let ctx = crate::armplan::ArmContext::new(
                &prepared,
                &model.model,
                &model.shapes,
                placement,
                &obstacles,
                config,
                a.hold,
                file.arm_weights,
            )?;
            let ap = crate::armplan::plan_arm(&prepared, &req, &ctx)?;
            let j = crate::armplan::planner_json(&ap, workspace.scale);
            (ap.outcome, Some(j))
        }
        Objective::Length => (crate::planner::run(&prepared, &req)?, None),
    };
    let law = (objective == Objective::Arm).then(ArmLawConfig::<f64>::reference);
    let setup = TrackSetup {
        model: &model.model,
        shapes: Some(&model.shapes),
        law,
        config,
        hold: a.hold,
        reach_fraction: a.reach_fraction,
    };
    let r = track(&setup, file, &workspace, &plan.world)?;
    let mut files = Outputs::new();
    if let Some(path) = &a.csv {
        files.add(path.clone(), trajectory_csv(&r.samples).into_bytes());
    }
    if let Some(dir) = &a.plot {
        let title = format!(
            "{}: tracking the {} path (seed {seed}) with the {} law, {} samples at {} s",
            file.name,
            a.algorithm.name(),
            objective.name(),
            r.samples.len(),
            config.dt
        );
        let hold_start = (a.hold > 0.0).then_some(r.summary.duration_s - a.hold);
        // The same path with the other objective, for the attitude and clearance panels; a
        // run the other objective refuses is simply not drawn.
        let other_objective = match objective {
            Objective::Arm => Objective::Length,
            Objective::Length => Objective::Arm,
        };
        let other_setup = TrackSetup {
            law: (other_objective == Objective::Arm).then(ArmLawConfig::<f64>::reference),
            ..setup
        };
        let other = track(&other_setup, file, &workspace, &plan.world).ok();
        let label = format!("{} law", other_objective.name());
        let comparison = other.as_ref().map(|o| Comparison {
            label: &label,
            samples: &o.samples,
        });
        let figure = Figure {
            title,
            hold_start,
            other: comparison,
        };
        add_plots(
            &mut files,
            dir,
            &file_stem(&file.name),
            a.format,
            &r,
            &model.model,
            figure,
        )?;
    }
    let plots: Vec<String> = files
        .paths()
        .skip(usize::from(a.csv.is_some()))
        .map(|p| p.display().to_string())
        .collect();
    let fq = r.final_base.orientation.quaternion();
    let report = TrackReport {
        summary: r.summary,
        objective: objective.name(),
        arm: ArmJson::of(&r, law.as_ref()),
        scene: file.name.clone(),
        algorithm: a.algorithm.name(),
        seed,
        model: model.name.clone(),
        workspace: WorkspaceJson {
            scale: workspace.scale,
            origin: workspace.origin,
            rotation: workspace.rotation,
            explicit: file.workspace.is_some(),
        },
        waypoints: r.waypoints.iter().map(v3).collect(),
        reach: ReachJson {
            reach_m: r.reach.reach,
            fraction: a.reach_fraction,
            max_distance_m: r.reach.max_distance,
            min_distance_m: r.reach.min_distance,
        },
        initial_q: r.initial.0.into(),
        initial_solve_iterations: r.initial.1,
        initial_solve_residual_m: r.initial.2,
        final_q: r.final_q.into(),
        final_base_position: v3(&r.final_base.position),
        final_base_quaternion: [fq.w, fq.i, fq.j, fq.k],
        final_end_effector: v3(&r.final_position),
        dt_s: config.dt,
        speed_m_s: config.speed,
        gain_per_s: config.gain,
        path_length_m: plan.length * workspace.scale,
        plots: a.plot.is_some().then_some(plots),
        csv: a.csv.as_ref().map(|p| p.display().to_string()),
        planner,
    };
    Ok(Finished { report, files })
}

/// What the figure shows besides the run: its title, where the hold starts, and the other
/// objective's run.
struct Figure<'a> {
    title: String,
    hold_start: Option<f64>,
    other: Option<Comparison<'a>>,
}

/// Draws the run (and the comparison run, if any) as `DIR/STEM-track.{svg,png}` (as `format`
/// asks) into `files`.
fn add_plots(
    files: &mut Outputs,
    dir: &std::path::Path,
    stem: &str,
    format: ImageFormat,
    r: &TrackRun,
    model: &Model<f64>,
    figure: Figure<'_>,
) -> Result<(), CliError> {
    let what = "tracking figure";
    let fig = TrackFigure::compared(
        figure.title,
        &r.samples,
        &model.params().limits,
        figure.hold_start,
        figure.other,
        Some(r.required_clearance_m),
    )
    .ok_or_else(|| CliError::internal("the run has no samples to plot"))?;
    add_images(files, format, dir, &format!("{stem}-track"), what, &fig)
}

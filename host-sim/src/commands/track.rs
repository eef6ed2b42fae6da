//! `host-sim track`: plan a path through a scene, place it in the arm's workspace, and follow
//! it with the free-floating arm (issue 5, SPEC §6–7). The core's
//! [`spacearm_core::tracking`] does the work; this module drives it period by period,
//! records every sample, and reports. With `--plot DIR` it also draws the run
//! ([`crate::plot::track`]): joint angles, end-effector error and base attitude over time.
//!
//! The committed image `docs/img/paper-track.png` is made by (from the repository root):
//!
//! ```text
//! cargo run --release -p host-sim -- track scenes/paper.toml --plot docs/img --format png
//! ```

use std::fmt::Write as _;
use std::path::PathBuf;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;
use spacearm_core::kinematics::{BasePose, JointVector, Model};
use spacearm_core::params::{Algorithm, Heuristic, KernelKind};
use spacearm_core::tracking::{
    InitialConfig, ReachReport, Sample, Segment, TrackError, Tracker, TrackerConfig, check_reach,
    limit_margin, solve_initial,
};

mod bounds;
mod report;

pub use report::{ReachJson, TrackReport, WorkspaceJson};

use crate::choice::parser;
use crate::cli::CommonFlags;
use crate::commands::plot::{ImageFormat, file_stem};
use crate::commands::v3;
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::model_file::load_model;
use crate::output::Finished;
use crate::planner::{Prepared, Request, config_for};
use crate::plot::track::TrackFigure;
use crate::scene_file::{SceneFile, Workspace};

/// Home pose the initial solve starts from (degrees): shoulder pitched 45° toward +x, elbow
/// bent 70°, wrist pitched 20°, roll joints at 0.
pub const HOME_POSE_DEG: [f64; 7] = [0.0, 45.0, 0.0, 70.0, 0.0, 20.0, 0.0];

/// [`HOME_POSE_DEG`] in radians.
pub fn home_pose() -> JointVector<f64> {
    JointVector::from(HOME_POSE_DEG.map(f64::to_radians))
}

/// Default fraction of the reach bound a waypoint may use.
pub const REACH_FRACTION: f64 = 0.9;

/// Arguments of `track`.
#[derive(clap::Args, Debug)]
pub struct TrackArgs {
    /// Scene file (TOML, SPEC §1, with an optional `[workspace]` table).
    pub scene: PathBuf,
    /// Planner whose path is tracked.
    #[arg(long, value_parser = parser::<Algorithm>(), default_value_t = Algorithm::Improved)]
    pub algorithm: Algorithm,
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

/// Everything one tracking run produced.
#[derive(Clone, Debug)]
pub struct TrackRun {
    /// Waypoints in the inertial frame (m).
    pub waypoints: Vec<Vector3<f64>>,
    /// Reach check.
    pub reach: ReachReport<f64>,
    /// Initial joint angles, solve iterations and residual (m).
    pub initial: (JointVector<f64>, u16, f64),
    /// One sample per control period.
    pub samples: Vec<Sample<f64>>,
    /// Final joint angles.
    pub final_q: JointVector<f64>,
    /// Final base pose.
    pub final_base: BasePose<f64>,
    /// Final end-effector position (m).
    pub final_position: Vector3<f64>,
    /// Summary figures.
    pub summary: Summary,
}

/// The figures of the report; each field is a key of `track --json` (SPEC §7).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Summary {
    /// Largest position error over every sample and the final state (m).
    pub max_position_error_m: f64,
    /// Position error at the end of the hold (m).
    pub final_position_error_m: f64,
    /// Rotation angle between the initial and final base attitude (deg).
    pub base_attitude_drift_deg: f64,
    /// Largest base attitude change seen along the run (deg).
    pub max_base_attitude_drift_deg: f64,
    /// Base CoM displacement at the end (m).
    pub base_position_drift_m: f64,
    /// Smallest joint-limit margin over the run (deg) and its joint.
    pub min_joint_limit_margin_deg: f64,
    /// Joint of the smallest margin (1..=7).
    #[serde(rename = "min_joint_limit_margin_joint")]
    pub min_margin_joint: u8,
    /// Largest momentum residual relative to the momentum scale.
    pub max_momentum_residual: f64,
    /// Largest linear / angular momentum residual (kg·m/s, kg·m²/s).
    pub max_momentum_residual_abs: [f64; 2],
    /// Momentum scale: the largest linear / angular momentum of the arm with the base held.
    pub momentum_scale: [f64; 2],
    /// Largest displacement of the system centre of mass (m): zero linear momentum keeps it.
    pub com_drift_m: f64,
    /// Samples.
    pub samples: usize,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Smallest manipulability of J*'s position rows (m³).
    pub min_manipulability: f64,
    /// Samples with damping active.
    pub damped_samples: usize,
    /// Largest joint rate applied (rad/s).
    #[serde(rename = "max_joint_rate_rad_s")]
    pub max_joint_rate: f64,
    /// Samples where the rate limiter scaled the rates.
    pub rate_limited_samples: usize,
    /// Samples where the angle guard clamped a joint.
    pub guarded_samples: usize,
    /// Rotation of the end-effector between start and end (deg; orientation is free).
    pub end_effector_rotation_deg: f64,
}

fn angle_deg(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b).to_degrees()
}

fn system_com(model: &Model<f64>, base: &BasePose<f64>, q: &JointVector<f64>) -> Vector3<f64> {
    let p = model.params();
    let fk = model.forward(base, q);
    let sum = p
        .links
        .iter()
        .zip(fk.link_coms.iter())
        .fold(fk.base.position * p.base.mass, |s, (l, c)| s + c * l.mass);
    sum / model.total_mass()
}

/// A tracking failure, said about what caused it: the placement about the scene's
/// `[workspace]` line, a setting about the setting, and a failure of the run itself about the
/// run (it depends on the scene's path and on the arm model together).
pub(super) fn core_error(scene: &SceneFile, e: &TrackError) -> CliError {
    match e {
        TrackError::BeyondReach { .. }
        | TrackError::BadPlacement(_)
        | TrackError::NonFiniteWaypoint(_) => scene.workspace_error(&e.to_string()),
        TrackError::BadConfig(_) => CliError::input(e.to_string()),
        _ => CliError::input(format!(
            "{}: tracking this scene's path with the arm model: {e}",
            scene.path.display()
        )),
    }
}

/// Places `path` (scene units) by `workspace`, checks it against `reach_fraction` of the
/// reach, solves the initial configuration from [`HOME_POSE_DEG`] with the base held at the
/// origin, tracks every segment with `config`, and holds `hold` seconds at the goal. The
/// library entry point of `track`; every failure is bad input (exit 2).
#[allow(clippy::too_many_arguments)]
pub fn track_path(
    model: &Model<f64>,
    scene: &SceneFile,
    workspace: &Workspace,
    path: &[[f64; 3]],
    config: &TrackerConfig<f64>,
    hold: f64,
    reach_fraction: f64,
) -> Result<TrackRun, CliError> {
    let placement = workspace.placement().map_err(|e| core_error(scene, &e))?;
    let waypoints: Vec<Vector3<f64>> = path
        .iter()
        .map(|p| placement.to_inertial(&Vector3::from(*p)))
        .collect();
    let base0 = BasePose::identity();
    let reach = check_reach(model, &base0, &waypoints, reach_fraction)
        .map_err(|e| core_error(scene, &e))?;
    bounds::check_samples(scene, &waypoints, config, hold)?;
    let start = *waypoints
        .first()
        .ok_or_else(|| CliError::internal("empty path"))?;
    let init = solve_initial(
        model,
        &base0,
        &home_pose(),
        &start,
        &InitialConfig::reference(),
    )
    .map_err(|e| core_error(scene, &e))?;
    let mut tracker =
        Tracker::new(model, *config, init.q, base0).map_err(|e| core_error(scene, &e))?;
    let mut samples = Vec::new();
    let fail = |e: TrackError| core_error(scene, &e);
    let run_segment = |t: &mut Tracker<'_, f64>, out: &mut Vec<Sample<f64>>| {
        for _ in 0..t.segment_steps() {
            out.push(t.step().map_err(fail)?);
        }
        Ok::<(), CliError>(())
    };
    for w in waypoints.windows(2) {
        tracker.line_to(w[0], w[1]).map_err(fail)?;
        run_segment(&mut tracker, &mut samples)?;
    }
    let goal = *waypoints.last().unwrap_or(&start);
    tracker.set_segment(Segment::hold(goal, hold).map_err(fail)?);
    run_segment(&mut tracker, &mut samples)?;

    let final_q = tracker.q();
    let final_base = tracker.base();
    let fk_end = model.forward(&final_base, &final_q);
    let final_position = fk_end.end_effector.position;
    let fk_start = model.forward(&base0, &init.q);
    let summary = summarise(
        model,
        &samples,
        &base0,
        &init.q,
        (&final_base, &final_q),
        (goal - final_position).norm(),
        fk_start.end_effector.rotation,
        fk_end.end_effector.rotation,
        tracker.time(),
    );
    Ok(TrackRun {
        waypoints,
        reach,
        initial: (init.q, init.iterations, init.residual),
        samples,
        final_q,
        final_base,
        final_position,
        summary,
    })
}

#[allow(clippy::too_many_arguments)]
fn summarise(
    model: &Model<f64>,
    samples: &[Sample<f64>],
    base0: &BasePose<f64>,
    q0: &JointVector<f64>,
    end: (&BasePose<f64>, &JointVector<f64>),
    final_error: f64,
    ee_rot_start: Matrix3<f64>,
    ee_rot_end: Matrix3<f64>,
    duration: f64,
) -> Summary {
    let com0 = system_com(model, base0, q0);
    let mut s = Summary {
        final_position_error_m: final_error,
        max_position_error_m: final_error,
        samples: samples.len(),
        duration_s: duration,
        min_manipulability: f64::INFINITY,
        min_joint_limit_margin_deg: f64::INFINITY,
        ..Summary::default()
    };
    let lin = |v: &nalgebra::Vector6<f64>| Vector3::new(v.x, v.y, v.z).norm();
    let ang = |v: &nalgebra::Vector6<f64>| Vector3::new(v.w, v.a, v.b).norm();
    for x in samples {
        s.max_position_error_m = s.max_position_error_m.max(x.error);
        s.max_base_attitude_drift_deg = s
            .max_base_attitude_drift_deg
            .max(angle_deg(&base0.orientation, &x.base.orientation));
        let m = x.margin.margin.to_degrees();
        if m < s.min_joint_limit_margin_deg {
            s.min_joint_limit_margin_deg = m;
            s.min_margin_joint = x.margin.joint;
        }
        s.momentum_scale[0] = s.momentum_scale[0].max(lin(&x.arm_momentum));
        s.momentum_scale[1] = s.momentum_scale[1].max(ang(&x.arm_momentum));
        s.max_momentum_residual_abs[0] = s.max_momentum_residual_abs[0].max(lin(&x.momentum));
        s.max_momentum_residual_abs[1] = s.max_momentum_residual_abs[1].max(ang(&x.momentum));
        s.com_drift_m = s
            .com_drift_m
            .max((system_com(model, &x.base, &x.q) - com0).norm());
        s.min_manipulability = s.min_manipulability.min(x.manipulability);
        s.damped_samples += usize::from(x.lambda_squared > 0.0);
        s.max_joint_rate = s.max_joint_rate.max(x.qdot.amax());
        s.rate_limited_samples += usize::from(x.rate_scale < 1.0);
        s.guarded_samples += usize::from(x.guarded > 0);
    }
    let (base_end, q_end) = end;
    let m_end = limit_margin(&model.params().limits, q_end);
    if m_end.margin.to_degrees() < s.min_joint_limit_margin_deg {
        s.min_joint_limit_margin_deg = m_end.margin.to_degrees();
        s.min_margin_joint = m_end.joint;
    }
    s.com_drift_m = s
        .com_drift_m
        .max((system_com(model, base_end, q_end) - com0).norm());
    s.base_attitude_drift_deg = angle_deg(&base0.orientation, &base_end.orientation);
    s.max_base_attitude_drift_deg = s.max_base_attitude_drift_deg.max(s.base_attitude_drift_deg);
    s.base_position_drift_m = (base_end.position - base0.position).norm();
    let rel = |r: f64, scale: f64| if scale > 0.0 { r / scale } else { r };
    s.max_momentum_residual = rel(s.max_momentum_residual_abs[0], s.momentum_scale[0])
        .max(rel(s.max_momentum_residual_abs[1], s.momentum_scale[1]));
    let dr = ee_rot_start.transpose() * ee_rot_end;
    let cos = ((dr.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    s.end_effector_rotation_deg = cos.acos().to_degrees();
    s
}

/// The trajectory as CSV: one row per control period, SI units, radians.
pub fn trajectory_csv(samples: &[Sample<f64>]) -> String {
    let mut out = String::from("t");
    for i in 1..=7 {
        let _ = write!(out, ",q{i}");
    }
    for i in 1..=7 {
        let _ = write!(out, ",qdot{i}");
    }
    out += ",base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,ee_x,ee_y,ee_z,ref_x,ref_y,ref_z,\
            error,manipulability,lambda2\n";
    for s in samples {
        let mut row = format!("{}", s.time);
        for v in s.q.iter().chain(s.qdot.iter()) {
            let _ = write!(row, ",{v}");
        }
        let b = &s.base;
        let qb = b.orientation.quaternion();
        for v in [
            b.position.x,
            b.position.y,
            b.position.z,
            qb.w,
            qb.i,
            qb.j,
            qb.k,
            s.position.x,
            s.position.y,
            s.position.z,
            s.reference.x,
            s.reference.y,
            s.reference.z,
            s.error,
            s.manipulability,
            s.lambda_squared,
        ] {
            let _ = write!(row, ",{v}");
        }
        out += &row;
        out.push('\n');
    }
    out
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
    let plan = crate::planner::run(&prepared, &req)?;
    let file = &prepared.file;
    let workspace = file.workspace.unwrap_or(Workspace::PAPER);
    let mut config = TrackerConfig::<f64>::reference();
    config.speed = a.speed;
    config.dt = a.dt;
    config.substeps = a.substeps;
    if config.gain * config.dt > 1.0 {
        config.gain = 1.0 / config.dt;
    }
    let r = track_path(
        &model.model,
        file,
        &workspace,
        &plan.world,
        &config,
        a.hold,
        a.reach_fraction,
    )?;
    let mut files = Outputs::new();
    if let Some(path) = &a.csv {
        files.add(path.clone(), trajectory_csv(&r.samples).into_bytes());
    }
    if let Some(dir) = &a.plot {
        let title = format!(
            "{}: tracking the {} path (seed {seed}), {} samples at {} s",
            file.name,
            a.algorithm.name(),
            r.samples.len(),
            config.dt
        );
        let hold_start = (a.hold > 0.0).then_some(r.summary.duration_s - a.hold);
        let stem = file_stem(&file.name);
        add_plots(
            &mut files,
            dir,
            &stem,
            a.format,
            &r,
            &model.model,
            title,
            hold_start,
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
    };
    Ok(Finished { report, files })
}

/// Draws the run as `DIR/STEM-track.{svg,png}` (as `format` asks) into `files`.
#[allow(clippy::too_many_arguments)]
fn add_plots(
    files: &mut Outputs,
    dir: &std::path::Path,
    stem: &str,
    format: ImageFormat,
    r: &TrackRun,
    model: &Model<f64>,
    title: String,
    hold_start: Option<f64>,
) -> Result<(), CliError> {
    let what = "tracking figure";
    let fig = TrackFigure::of(title, &r.samples, &model.params().limits, hold_start)
        .ok_or_else(|| CliError::internal("the run has no samples to plot"))?;
    if format != ImageFormat::Png {
        let svg = crate::plot::svg(what, &fig)?.into_bytes();
        files.add(dir.join(format!("{stem}-track.svg")), svg);
    }
    if format != ImageFormat::Svg {
        files.add(
            dir.join(format!("{stem}-track.png")),
            crate::plot::png(what, &fig)?,
        );
    }
    Ok(())
}

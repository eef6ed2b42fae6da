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
use std::io::Write as _;
use std::path::PathBuf;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde_json::json;
use spacearm_core::kinematics::{ArmShapes, BasePose, Body, JointVector, Model};
use spacearm_core::tracking::{
    ArmLawConfig, ArmScene, InitialConfig, Placement, ReachReport, Relaxed, Sample, Segment,
    StartChoice, StartConfig, TrackError, Tracker, TrackerConfig, check_reach, choose_start,
    limit_margin, solve_initial,
};

use crate::choice::parser;
use crate::cli::CommonFlags;
use crate::commands::plot::{ImageFormat, file_stem};
use crate::error::CliError;
use crate::model_file::load_model;
use crate::output::{Mode, Report, points_json};
use crate::planner::{Prepared, Request, config_for};
use crate::plot::track::{Comparison, TrackFigure};
use crate::scene_file::{SceneFile, Workspace};
use spacearm_core::params::{Algorithm, Heuristic, KernelKind, Objective};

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

impl TrackArgs {
    /// Output mode.
    pub fn mode(&self) -> Mode {
        self.common.mode()
    }
}

/// Everything one tracking run produced.
#[derive(Clone, Debug)]
pub struct TrackRun {
    /// Waypoints in the inertial frame (m).
    pub waypoints: Vec<Vector3<f64>>,
    /// Reach check.
    pub reach: ReachReport<f64>,
    /// Initial joint angles, solve iterations and residual (m) of the nearest solution.
    pub initial: (JointVector<f64>, u16, f64),
    /// The arm law's choice of start posture (`None` under the length law).
    pub start: Option<StartChoice<f64>>,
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
    /// The clearance every body had to keep (m): the scene's, scaled into the workspace.
    pub required_clearance_m: f64,
}

/// The figures of the report.
#[derive(Clone, Copy, Debug, Default)]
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
    pub max_joint_rate: f64,
    /// Samples where the rate limiter scaled the rates.
    pub rate_limited_samples: usize,
    /// Samples where the angle guard clamped a joint.
    pub guarded_samples: usize,
    /// Rotation of the end-effector between start and end (deg; orientation is free).
    pub end_effector_rotation_deg: f64,
    /// Final base rotation vector in the inertial (= initial base) frame (deg): the split
    /// of the drift by base axis.
    pub base_attitude_drift_axis_deg: [f64; 3],
    /// Smallest body-to-obstacle clearance over every sample (m), with its body, obstacle
    /// (1-based) and time; `None` without obstacles.
    pub min_link_clearance: Option<(f64, Body, u8, f64)>,
    /// Samples where the arm law softened its clearance dampers / dropped its rate bounds.
    pub relaxed_samples: [usize; 2],
    /// Most damper rows in one sample.
    pub max_dampers: u8,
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

fn core_error(scene: &SceneFile, e: &TrackError) -> CliError {
    match e {
        TrackError::BeyondReach { .. } | TrackError::BadPlacement(_) => {
            scene.workspace_error(&e.to_string())
        }
        _ => CliError::input(format!("{}: {e}", scene.path.display())),
    }
}

/// Places `path` (scene units) by `workspace`, checks it against `reach_fraction` of the
/// reach, solves the initial configuration from [`HOME_POSE_DEG`] with the base held at the
/// origin, tracks every segment with `config` and the length law, and holds `hold` seconds
/// at the goal. The library entry point of `track --objective length` without the clearance
/// report; every failure is bad input (exit 2).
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
    let setup = TrackSetup {
        model,
        shapes: None,
        law: None,
        config: *config,
        hold,
        reach_fraction,
    };
    track(&setup, scene, workspace, path)
}

/// What [`track`] runs with.
#[derive(Clone, Copy, Debug)]
pub struct TrackSetup<'a> {
    /// The arm.
    pub model: &'a Model<f64>,
    /// Its collision shapes: with them every body's clearance is measured at every sample.
    pub shapes: Option<&'a ArmShapes<f64>>,
    /// The arm law (needs `shapes`); `None`: the length law.
    pub law: Option<ArmLawConfig<f64>>,
    /// Tracker settings.
    pub config: TrackerConfig<f64>,
    /// Time held at the goal (s).
    pub hold: f64,
    /// Share of the reach a waypoint may use.
    pub reach_fraction: f64,
}

/// [`track_path`] with the options of `setup`: the clearance of every body measured when
/// `setup.shapes` is given, the arm law when `setup.law` is.
pub fn track(
    setup: &TrackSetup<'_>,
    scene: &SceneFile,
    workspace: &Workspace,
    path: &[[f64; 3]],
) -> Result<TrackRun, CliError> {
    let model = setup.model;
    let rot = Matrix3::from_fn(|i, j| workspace.rotation[i][j]);
    let placement = Placement::new_checked(workspace.scale, Vector3::from(workspace.origin), rot)
        .map_err(|e| core_error(scene, &e))?;
    let waypoints: Vec<Vector3<f64>> = path
        .iter()
        .map(|p| placement.to_inertial(&Vector3::from(*p)))
        .collect();
    let base0 = BasePose::identity();
    let reach = check_reach(model, &base0, &waypoints, setup.reach_fraction)
        .map_err(|e| core_error(scene, &e))?;
    let first = *waypoints
        .first()
        .ok_or_else(|| CliError::internal("empty path"))?;
    let init = solve_initial(
        model,
        &base0,
        &home_pose(),
        &first,
        &InitialConfig::reference(),
    )
    .map_err(|e| core_error(scene, &e))?;
    let obstacles = crate::arm::place_obstacles(scene, &placement);
    let required = scene.scene.params().clearance * workspace.scale;
    let arm = match setup.shapes {
        Some(shapes) => Some(
            ArmScene::new_checked(shapes, &obstacles, required)
                .map_err(|e| core_error(scene, &e))?,
        ),
        None => None,
    };
    // The arm law starts from the swivel position its look-ahead predicts best.
    let start = match (&arm, &setup.law) {
        (Some(a), Some(law)) => Some(
            choose_start(
                model,
                &setup.config,
                law,
                a,
                &base0,
                &init.q,
                &waypoints,
                setup.hold,
                &StartConfig::reference(),
            )
            .map_err(|e| core_error(scene, &e))?,
        ),
        _ => None,
    };
    let q0 = start.map_or(init.q, |s| s.q);
    let mut tracker =
        Tracker::new(model, setup.config, q0, base0).map_err(|e| core_error(scene, &e))?;
    if let Some(a) = arm {
        tracker = tracker
            .with_scene(a, setup.law)
            .map_err(|e| core_error(scene, &e))?;
    }
    let mut samples = Vec::new();
    let fail = |e: TrackError| core_error(scene, &e);
    // The arm law may slow down along a segment (it then takes more periods than
    // `segment_steps`); the core refuses a run that stops for good (`Stalled`).
    let run_segment = |t: &mut Tracker<'_, f64>, out: &mut Vec<Sample<f64>>| {
        while !t.segment_finished() {
            out.push(t.step().map_err(fail)?);
        }
        Ok::<(), CliError>(())
    };
    for w in waypoints.windows(2) {
        tracker.line_to(w[0], w[1]).map_err(fail)?;
        run_segment(&mut tracker, &mut samples)?;
    }
    let goal = *waypoints.last().unwrap_or(&first);
    tracker.set_segment(Segment::hold(goal, setup.hold).map_err(fail)?);
    run_segment(&mut tracker, &mut samples)?;

    let final_q = tracker.q();
    let final_base = tracker.base();
    let fk_end = model.forward(&final_base, &final_q);
    let final_position = fk_end.end_effector.position;
    let fk_start = model.forward(&base0, &q0);
    let summary = summarise(
        model,
        &samples,
        &base0,
        &q0,
        (&final_base, &final_q),
        (goal - final_position).norm(),
        fk_start.end_effector.rotation,
        fk_end.end_effector.rotation,
        tracker.time(),
    );
    Ok(TrackRun {
        waypoints,
        reach,
        initial: (q0, init.iterations, init.residual),
        start,
        samples,
        final_q,
        final_base,
        final_position,
        summary,
        required_clearance_m: required,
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
        // The arm law solves with the rate bounds as constraints: a scale within rounding of 1
        // is not a limited sample.
        s.rate_limited_samples += usize::from(x.rate_scale < 1.0 - 1e-9);
        s.guarded_samples += usize::from(x.guarded > 0);
        if let Some(n) = &x.nearest {
            if s.min_link_clearance.is_none_or(|m| n.clearance < m.0) {
                s.min_link_clearance = Some((n.clearance, n.body, n.obstacle + 1, x.time));
            }
        }
        s.relaxed_samples[0] += usize::from(x.relaxed == Relaxed::Clearance);
        s.relaxed_samples[1] += usize::from(x.relaxed == Relaxed::RateBounds);
        s.max_dampers = s.max_dampers.max(x.dampers);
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
    let theta = spacearm_core::tracking::rotation_vector(&base_end.orientation, &base0.orientation);
    s.base_attitude_drift_axis_deg = [theta.x, theta.y, theta.z].map(f64::to_degrees);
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
            error,manipulability,lambda2,min_link_clearance,nearest_body,nearest_obstacle,\
            base_rot_x,base_rot_y,base_rot_z\n";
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
        // Added columns (SPEC §7 allows them after the fixed ones): nearest pair, base
        // rotation vector (rad, inertial). Body 0 is the base, 1..=7 the links.
        match &s.nearest {
            Some(n) => {
                let body = match n.body {
                    Body::Base => 0,
                    Body::Link(i) => i,
                };
                let _ = write!(row, ",{},{body},{}", n.clearance, n.obstacle + 1);
            }
            None => row += ",nan,0,0",
        }
        for v in s.attitude.iter() {
            let _ = write!(row, ",{v}");
        }
        out += &row;
        out.push('\n');
    }
    out
}

fn v3(v: &Vector3<f64>) -> Vec<f64> {
    vec![v.x, v.y, v.z]
}

/// Runs `track`.
pub fn run(a: &TrackArgs) -> Result<Report, CliError> {
    for (name, v) in [("speed", a.speed), ("dt", a.dt)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::input(format!(
                "--{name} must be finite and positive"
            )));
        }
    }
    if !(a.hold.is_finite() && a.hold >= 0.0 && a.hold <= 3600.0) {
        return Err(CliError::input("--hold must be in [0, 3600] s"));
    }
    if let Some(dir) = &a.plot {
        // Before the run: a bad directory fails fast.
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::input(format!("{}: cannot create: {e}", dir.display())))?;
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
    let objective = a.objective.unwrap_or_else(|| file.default_objective());
    let mut config = TrackerConfig::<f64>::reference();
    config.speed = a.speed;
    config.dt = a.dt;
    config.substeps = a.substeps;
    if config.gain * config.dt > 1.0 {
        config.gain = 1.0 / config.dt;
    }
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
    if let Some(path) = &a.csv {
        let mut f = std::fs::File::create(path)
            .map_err(|e| CliError::input(format!("{}: cannot write: {e}", path.display())))?;
        f.write_all(trajectory_csv(&r.samples).as_bytes())
            .map_err(|e| CliError::input(format!("{}: cannot write: {e}", path.display())))?;
    }
    let plots = match &a.plot {
        Some(dir) => {
            let title = format!(
                "{}: tracking the {} path (seed {seed}) with the {} law, {} samples at {} s",
                file.name,
                a.algorithm.name(),
                objective.name(),
                r.samples.len(),
                config.dt
            );
            let hold_start = (a.hold > 0.0).then_some(r.summary.duration_s - a.hold);
            // The same path with the other objective, for the attitude and clearance panels.
            let other_objective = match objective {
                Objective::Arm => Objective::Length,
                Objective::Length => Objective::Arm,
            };
            let other_setup = TrackSetup {
                law: (other_objective == Objective::Arm).then(ArmLawConfig::<f64>::reference),
                ..setup
            };
            // A run the other objective refuses is simply not drawn.
            let other = track(&other_setup, file, &workspace, &plan.world).ok();
            let label = format!("{} law", other_objective.name());
            let comparison = other.as_ref().map(|o| Comparison {
                label: &label,
                samples: &o.samples,
            });
            write_plots(
                dir,
                &file_stem(&file.name),
                a.format,
                &r,
                &model.model,
                title,
                hold_start,
                comparison,
            )?
        }
        None => Vec::new(),
    };
    let s = &r.summary;
    let fq = r.final_base.orientation.quaternion();
    let final_quat = vec![fq.w, fq.i, fq.j, fq.k];
    let waypoints: Vec<[f64; 3]> = r.waypoints.iter().map(|p| [p.x, p.y, p.z]).collect();
    let mut json = json!({
        "max_position_error_m": s.max_position_error_m,
        "final_position_error_m": s.final_position_error_m,
        "base_attitude_drift_deg": s.base_attitude_drift_deg,
        "min_joint_limit_margin_deg": s.min_joint_limit_margin_deg,
        "max_momentum_residual": s.max_momentum_residual,
        "samples": s.samples,
        "scene": file.name,
        "algorithm": a.algorithm.name(),
        "seed": seed,
        "model": model.name,
        "workspace": {
            "scale": workspace.scale,
            "origin": workspace.origin.to_vec(),
            "rotation": workspace.rotation.iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
            "explicit": file.workspace.is_some(),
        },
        "waypoints": points_json(&waypoints),
        "reach": {
            "reach_m": r.reach.reach,
            "fraction": a.reach_fraction,
            "max_distance_m": r.reach.max_distance,
            "min_distance_m": r.reach.min_distance,
        },
        "initial_q": r.initial.0.iter().copied().collect::<Vec<_>>(),
        "initial_solve_iterations": r.initial.1,
        "initial_solve_residual_m": r.initial.2,
        "final_q": r.final_q.iter().copied().collect::<Vec<_>>(),
        "final_base_position": v3(&r.final_base.position),
        "final_base_quaternion": final_quat,
        "final_end_effector": v3(&r.final_position),
        "max_base_attitude_drift_deg": s.max_base_attitude_drift_deg,
        "base_position_drift_m": s.base_position_drift_m,
        "min_joint_limit_margin_joint": s.min_margin_joint,
        "max_momentum_residual_abs": s.max_momentum_residual_abs.to_vec(),
        "momentum_scale": s.momentum_scale.to_vec(),
        "com_drift_m": s.com_drift_m,
        "duration_s": s.duration_s,
        "dt_s": config.dt,
        "speed_m_s": config.speed,
        "gain_per_s": config.gain,
        "min_manipulability": s.min_manipulability,
        "damped_samples": s.damped_samples,
        "max_joint_rate_rad_s": s.max_joint_rate,
        "rate_limited_samples": s.rate_limited_samples,
        "guarded_samples": s.guarded_samples,
        "end_effector_rotation_deg": s.end_effector_rotation_deg,
        "path_length_m": plan.length * workspace.scale,
    });
    let arm = json!({
        "objective": objective.name(),
        "min_link_clearance_m": s.min_link_clearance.map(|m| m.0),
        "min_link_clearance_body": s.min_link_clearance.map(|m| m.1.to_string()),
        "min_link_clearance_obstacle": s.min_link_clearance.map(|m| m.2),
        "min_link_clearance_time_s": s.min_link_clearance.map(|m| m.3),
        "required_clearance_m": r.required_clearance_m,
        "base_attitude_drift_axis_deg": s.base_attitude_drift_axis_deg.to_vec(),
        "clearance_softened_samples": s.relaxed_samples[0],
        "rate_bounds_dropped_samples": s.relaxed_samples[1],
        "max_damper_rows": s.max_dampers,
        "start_posture": r.start.map(|c| json!({
            "swivel_deg": c.swivel.to_degrees(),
            "feasible": c.feasible,
            "predicted_drift_deg": c.predicted_drift.to_degrees(),
            "predicted_min_link_clearance_m": c.predicted_clearance,
            "candidates_clear": c.candidates.0,
            "candidates_feasible": c.candidates.1,
        })),
        "arm_law": law.map(|l| json!({
            "margin_m": l.margin,
            "influence_m": l.influence,
            "damper_time_constant_s": l.time_constant,
            "rate_weight": l.rate_weight,
            "attitude_gain_per_s": l.attitude_gain,
        })),
    });
    if let (Some(obj), Some(add)) = (json.as_object_mut(), arm.as_object()) {
        obj.extend(add.clone());
    }
    if a.plot.is_some() {
        json["plots"] = json!(plots);
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "scene      {} ({} path, seed {seed}, {} waypoints, {:.3} m long), objective {}",
        file.name,
        a.algorithm.name(),
        r.waypoints.len(),
        plan.length * workspace.scale,
        objective.name()
    );
    let _ = writeln!(
        text,
        "workspace  {} m/unit, origin [{:.3}, {:.3}, {:.3}] m{}; waypoints {:.3}-{:.3} m from the shoulder (reach {:.3} m)",
        workspace.scale,
        workspace.origin[0],
        workspace.origin[1],
        workspace.origin[2],
        if file.workspace.is_some() {
            ""
        } else {
            " (default)"
        },
        r.reach.min_distance,
        r.reach.max_distance,
        r.reach.reach
    );
    let qs: Vec<String> = r
        .initial
        .0
        .iter()
        .map(|x| format!("{:.1}", x.to_degrees()))
        .collect();
    match &r.start {
        Some(c) => {
            let _ = writeln!(
                text,
                "initial q  [{}] deg (swivel {:.0} deg from the nearest solution; look-ahead: {} of {} clear starts reach the goal, predicted drift {:.3} deg)",
                qs.join(", "),
                c.swivel.to_degrees(),
                c.candidates.1,
                c.candidates.0,
                c.predicted_drift.to_degrees()
            );
        }
        None => {
            let _ = writeln!(
                text,
                "initial q  [{}] deg ({} iterations, base held)",
                qs.join(", "),
                r.initial.1
            );
        }
    }
    let _ = writeln!(
        text,
        "run        {:.2} s, {} samples at {} s, peak speed {} m/s",
        s.duration_s, s.samples, config.dt, config.speed
    );
    let _ = writeln!(
        text,
        "error      max {:.3e} m along the path, {:.3e} m at the end",
        s.max_position_error_m, s.final_position_error_m
    );
    let _ = writeln!(
        text,
        "joints     min limit margin {:.2} deg (joint {}), max rate {:.4} rad/s, rate-limited {} / guarded {} samples",
        s.min_joint_limit_margin_deg,
        s.min_margin_joint,
        s.max_joint_rate,
        s.rate_limited_samples,
        s.guarded_samples
    );
    let [ax, ay, az] = s.base_attitude_drift_axis_deg;
    let _ = writeln!(
        text,
        "base       attitude drift {:.4} deg (max {:.4}; about x/y/z {ax:.4}/{ay:.4}/{az:.4}), position drift {:.4} m",
        s.base_attitude_drift_deg, s.max_base_attitude_drift_deg, s.base_position_drift_m
    );
    if let Some((m, body, obstacle, t)) = s.min_link_clearance {
        let _ = writeln!(
            text,
            "links      min clearance {:.2} mm ({body}, obstacle {obstacle}, t = {t:.2} s), required {:.2} mm{}",
            m * 1e3,
            r.required_clearance_m * 1e3,
            match objective {
                Objective::Arm => format!(
                    "; dampers softened in {} samples, rate bounds dropped in {}",
                    s.relaxed_samples[0], s.relaxed_samples[1]
                ),
                Objective::Length => " (reported, not enforced)".to_string(),
            }
        );
    }
    let _ = writeln!(
        text,
        "momentum   max residual {:.2e} of scale (P {:.3e} kg m/s, L {:.3e} kg m^2/s); system CoM drift {:.2e} m",
        s.max_momentum_residual, s.momentum_scale[0], s.momentum_scale[1], s.com_drift_m
    );
    let _ = writeln!(
        text,
        "damping    min manipulability {:.4} m^3, damped {} samples",
        s.min_manipulability, s.damped_samples
    );
    if let Some(p) = &a.csv {
        let _ = writeln!(text, "trajectory {}", p.display());
    }
    for f in &plots {
        let _ = writeln!(text, "plot       {f}");
    }
    Ok(Report { json, text })
}

/// Draws the run (and the comparison run `other`, if any) into `dir` (which exists) as
/// `STEM-track.{svg,png}` (as `format` asks); returns the files written.
#[allow(clippy::too_many_arguments)]
fn write_plots(
    dir: &std::path::Path,
    stem: &str,
    format: ImageFormat,
    r: &TrackRun,
    model: &Model<f64>,
    title: String,
    hold_start: Option<f64>,
    other: Option<Comparison<'_>>,
) -> Result<Vec<String>, CliError> {
    let what = "tracking figure";
    let fig = TrackFigure::compared(
        title,
        &r.samples,
        &model.params().limits,
        hold_start,
        other,
        Some(r.required_clearance_m),
    )
    .ok_or_else(|| CliError::internal("the run has no samples to plot"))?;
    let mut images: Vec<(String, Vec<u8>)> = Vec::new();
    if format != ImageFormat::Png {
        images.push((
            format!("{stem}-track.svg"),
            crate::plot::svg(what, &fig)?.into_bytes(),
        ));
    }
    if format != ImageFormat::Svg {
        images.push((format!("{stem}-track.png"), crate::plot::png(what, &fig)?));
    }
    let mut files = Vec::new();
    for (name, bytes) in &images {
        let path = dir.join(name);
        std::fs::write(&path, bytes)
            .map_err(|e| CliError::input(format!("{}: cannot write: {e}", path.display())))?;
        files.push(path.display().to_string());
    }
    Ok(files)
}

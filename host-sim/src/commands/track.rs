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

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use nalgebra::Vector3;
use serde_json::json;
use spacearm_core::kinematics::Model;
use spacearm_core::tracking::{ArmLawConfig, TrackerConfig};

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

impl TrackArgs {
    /// Output mode.
    pub fn mode(&self) -> Mode {
        self.common.mode()
    }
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

//! The report of `track`: its JSON object (SPEC §7) and its text.

use std::fmt::Write as _;

use serde::Serialize;

use spacearm_core::tracking::ArmLawConfig;

use super::{Summary, TrackRun};
use crate::output::Report;

/// The report of `track`: SPEC §7's keys (the [`Summary`], flattened, so that a new figure
/// of the summary is a new key), then the run's setting and end state.
#[derive(Clone, Debug, Serialize)]
pub struct TrackReport {
    /// The summary figures.
    #[serde(flatten)]
    pub summary: Summary,
    /// The objective tracked for (SPEC §7).
    pub objective: &'static str,
    /// Link clearance, start posture and arm-law figures.
    #[serde(flatten)]
    pub arm: ArmJson,
    /// Scene name.
    pub scene: String,
    /// Planner whose path was tracked.
    pub algorithm: &'static str,
    /// Seed of the plan.
    pub seed: u64,
    /// Model name.
    pub model: String,
    /// Where the scene was placed.
    pub workspace: WorkspaceJson,
    /// Waypoints in the inertial frame (m).
    pub waypoints: Vec<[f64; 3]>,
    /// The reach check.
    pub reach: ReachJson,
    /// Initial joint angles (rad).
    pub initial_q: [f64; 7],
    /// Iterations of the initial solve.
    pub initial_solve_iterations: u16,
    /// Its position residual (m).
    pub initial_solve_residual_m: f64,
    /// Final joint angles (rad).
    pub final_q: [f64; 7],
    /// Final base position (m).
    pub final_base_position: [f64; 3],
    /// Final base attitude, w, x, y, z.
    pub final_base_quaternion: [f64; 4],
    /// Final end-effector position (m).
    pub final_end_effector: [f64; 3],
    /// Control period (s).
    pub dt_s: f64,
    /// Peak speed (m/s).
    pub speed_m_s: f64,
    /// Feedback gain (1/s).
    pub gain_per_s: f64,
    /// Length of the tracked path (m).
    pub path_length_m: f64,
    /// The plot files (with `--plot`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plots: Option<Vec<String>>,
    /// The `--csv` file, for the text.
    #[serde(skip)]
    pub csv: Option<String>,
    /// The arm planner's figures (`null` under the length objective, whose path is the
    /// shortest planner's).
    pub planner: Option<serde_json::Value>,
}

/// The arm's figures of the report: every key is present under both objectives (`null` where
/// it does not apply: no obstacles, or the length law).
#[derive(Clone, Debug, Serialize)]
pub struct ArmJson {
    /// Smallest clearance of any body from any obstacle (m).
    pub min_link_clearance_m: Option<f64>,
    /// Its body ("base", "link 5").
    pub min_link_clearance_body: Option<String>,
    /// Its obstacle (1-based).
    pub min_link_clearance_obstacle: Option<u8>,
    /// When (s).
    pub min_link_clearance_time_s: Option<f64>,
    /// The clearance every body had to keep (m).
    pub required_clearance_m: f64,
    /// Samples where the arm law softened its clearance dampers.
    pub clearance_softened_samples: usize,
    /// Samples where it dropped its rate bounds.
    pub rate_bounds_dropped_samples: usize,
    /// The start posture the arm law chose.
    pub start_posture: Option<StartJson>,
    /// The arm law's settings.
    pub arm_law: Option<LawJson>,
}

/// `"start_posture"` of the report.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct StartJson {
    /// Swivel from the nearest solution (deg).
    pub swivel_deg: f64,
    /// Whether the look-ahead reached the goal from it.
    pub feasible: bool,
    /// Predicted final drift (deg).
    pub predicted_drift_deg: f64,
    /// Predicted smallest link clearance (m).
    pub predicted_min_link_clearance_m: f64,
    /// Candidates with a clear start.
    pub candidates_clear: u8,
    /// Candidates whose look-ahead reached the goal.
    pub candidates_feasible: u8,
}

/// `"arm_law"` of the report.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LawJson {
    /// Damper margin (m).
    pub margin_m: f64,
    /// Damper influence distance (m).
    pub influence_m: f64,
    /// Damper time constant (s).
    pub damper_time_constant_s: f64,
    /// Weight of the joint rates.
    pub rate_weight: f64,
    /// Attitude pull (1/s).
    pub attitude_gain_per_s: f64,
}

impl ArmJson {
    /// The figures of `r`, tracked with `law` (`None`: the length law).
    pub fn of(r: &TrackRun, law: Option<&ArmLawConfig<f64>>) -> ArmJson {
        let s = &r.summary;
        let c = s.min_link_clearance;
        ArmJson {
            min_link_clearance_m: c.map(|m| m.0),
            min_link_clearance_body: c.map(|m| m.1.to_string()),
            min_link_clearance_obstacle: c.map(|m| m.2),
            min_link_clearance_time_s: c.map(|m| m.3),
            required_clearance_m: r.required_clearance_m,
            clearance_softened_samples: s.relaxed_samples[0],
            rate_bounds_dropped_samples: s.relaxed_samples[1],
            start_posture: r.start.map(|c| StartJson {
                swivel_deg: c.swivel.to_degrees(),
                feasible: c.feasible,
                predicted_drift_deg: c.predicted_drift.to_degrees(),
                predicted_min_link_clearance_m: c.predicted_clearance,
                candidates_clear: c.candidates.0,
                candidates_feasible: c.candidates.1,
            }),
            arm_law: law.map(|l| LawJson {
                margin_m: l.margin,
                influence_m: l.influence,
                damper_time_constant_s: l.time_constant,
                rate_weight: l.rate_weight,
                attitude_gain_per_s: l.attitude_gain,
            }),
        }
    }
}

/// `"workspace"` of the report.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct WorkspaceJson {
    /// Metres per scene unit.
    pub scale: f64,
    /// Inertial position of the scene origin (m).
    pub origin: [f64; 3],
    /// Scene to inertial rotation, rows.
    pub rotation: [[f64; 3]; 3],
    /// Whether the scene file has a `[workspace]` table.
    pub explicit: bool,
}

/// `"reach"` of the report.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ReachJson {
    /// Reach bound (m).
    pub reach_m: f64,
    /// Share of the bound a waypoint may use.
    pub fraction: f64,
    /// Farthest waypoint from the shoulder (m).
    pub max_distance_m: f64,
    /// Nearest (m).
    pub min_distance_m: f64,
}

impl Report for TrackReport {
    fn text(&self) -> String {
        let (s, w) = (&self.summary, &self.workspace);
        let mut text = String::new();
        let _ = writeln!(
            text,
            "scene      {} ({} path, seed {}, {} waypoints, {:.3} m long), objective {}",
            self.scene,
            self.algorithm,
            self.seed,
            self.waypoints.len(),
            self.path_length_m,
            self.objective
        );
        let _ = writeln!(
            text,
            "workspace  {} m/unit, origin [{:.3}, {:.3}, {:.3}] m{}; waypoints {:.3}-{:.3} m from the shoulder (reach {:.3} m)",
            w.scale,
            w.origin[0],
            w.origin[1],
            w.origin[2],
            if w.explicit { "" } else { " (default)" },
            self.reach.min_distance_m,
            self.reach.max_distance_m,
            self.reach.reach_m
        );
        let qs: Vec<String> = self
            .initial_q
            .iter()
            .map(|x| format!("{:.1}", x.to_degrees()))
            .collect();
        match &self.arm.start_posture {
            Some(c) => {
                let _ = writeln!(
                    text,
                    "initial q  [{}] deg (swivel {:.0} deg from the nearest solution; look-ahead: {} of {} clear starts reach the goal, predicted drift {:.3} deg)",
                    qs.join(", "),
                    c.swivel_deg,
                    c.candidates_feasible,
                    c.candidates_clear,
                    c.predicted_drift_deg
                );
            }
            None => {
                let _ = writeln!(
                    text,
                    "initial q  [{}] deg ({} iterations, base held)",
                    qs.join(", "),
                    self.initial_solve_iterations
                );
            }
        }
        let _ = writeln!(
            text,
            "run        {:.2} s, {} samples at {} s, peak speed {} m/s",
            s.duration_s, s.samples, self.dt_s, self.speed_m_s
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
        if let Some(line) = self.arm.clearance_line(self.objective) {
            text += &line;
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
        if let Some(p) = &self.csv {
            let _ = writeln!(text, "trajectory {p}");
        }
        for f in self.plots.iter().flatten() {
            let _ = writeln!(text, "plot       {f}");
        }
        text
    }
}

impl ArmJson {
    /// The text line of the link clearance (none without obstacles).
    fn clearance_line(&self, objective: &str) -> Option<String> {
        let (m, body, obstacle, t) = (
            self.min_link_clearance_m?,
            self.min_link_clearance_body.as_deref()?,
            self.min_link_clearance_obstacle?,
            self.min_link_clearance_time_s?,
        );
        let how = if objective == "arm" {
            format!(
                "; dampers softened in {} samples, rate bounds dropped in {}",
                self.clearance_softened_samples, self.rate_bounds_dropped_samples
            )
        } else {
            " (reported, not enforced)".to_string()
        };
        Some(format!(
            "links      min clearance {:.2} mm ({body}, obstacle {obstacle}, t = {t:.2} s), required {:.2} mm{how}\n",
            m * 1e3,
            self.required_clearance_m * 1e3
        ))
    }
}

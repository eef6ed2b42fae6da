//! The report of `track`: its JSON object (SPEC §7) and its text.

use std::fmt::Write as _;

use serde::Serialize;

use super::Summary;
use crate::output::Report;

/// The report of `track`: SPEC §7's keys (the [`Summary`], flattened, so that a new figure
/// of the summary is a new key), then the run's setting and end state.
#[derive(Clone, Debug, Serialize)]
pub struct TrackReport {
    /// The summary figures.
    #[serde(flatten)]
    pub summary: Summary,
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
            "scene      {} ({} path, seed {}, {} waypoints, {:.3} m long)",
            self.scene,
            self.algorithm,
            self.seed,
            self.waypoints.len(),
            self.path_length_m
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
        let _ = writeln!(
            text,
            "initial q  [{}] deg ({} iterations, base held)",
            qs.join(", "),
            self.initial_solve_iterations
        );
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
        let _ = writeln!(
            text,
            "base       attitude drift {:.4} deg (max {:.4}), position drift {:.4} m",
            s.base_attitude_drift_deg, s.max_base_attitude_drift_deg, s.base_position_drift_m
        );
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

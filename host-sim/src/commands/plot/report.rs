//! The report of `plot`: its JSON object and its text.

use crate::output::Report;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The report of `plot`.
#[derive(Clone, Debug, Serialize)]
pub struct PlotReport {
    /// The files written, in order.
    pub files: Vec<String>,
    /// Scene name.
    pub scene: String,
    /// Seed of the drawn paths.
    pub seed: u64,
    /// Runs per colony of the convergence figure.
    pub runs: u64,
    /// The grid optimum's length.
    pub optimum: f64,
    /// The drawn paths, by planner, and the smoothed optimum.
    pub paths: PlotPaths,
    /// The convergence curves' final values, by colony.
    pub convergence: BTreeMap<&'static str, ConvergenceEnd>,
    /// The text's length lines, in drawing order.
    #[serde(skip)]
    pub lines: Vec<(&'static str, f64)>,
}

/// `"paths"` of the report.
#[derive(Clone, Debug, Serialize)]
pub struct PlotPaths {
    /// One entry per drawn planner, in drawing order.
    #[serde(flatten)]
    pub planners: BTreeMap<&'static str, DrawnPath>,
    /// The optimum smoothed off the grid (when the optimum is drawn).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smoothed: Option<SmoothedPath>,
}

/// A drawn path.
#[derive(Clone, Debug, Serialize)]
pub struct DrawnPath {
    /// Length.
    pub length: f64,
    /// SPEC §5 hash.
    pub hash: String,
    /// The independent validity check.
    pub valid: bool,
}

/// The smoothed optimum.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SmoothedPath {
    /// Length.
    pub length: f64,
    /// Waypoints.
    pub waypoints: usize,
}

/// A convergence curve's last iteration.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ConvergenceEnd {
    /// Iterations drawn.
    pub iterations: usize,
    /// Mean best length after the last iteration.
    pub final_mean: Option<f64>,
    /// Lowest.
    pub final_min: Option<f64>,
    /// Highest.
    pub final_max: Option<f64>,
}

impl Report for PlotReport {
    fn text(&self) -> String {
        let mut text = String::new();
        for (m, o) in &self.lines {
            let _ = writeln!(text, "{m:<9} length {o:.4}");
        }
        for f in &self.files {
            let _ = writeln!(text, "wrote {f}");
        }
        text
    }
}

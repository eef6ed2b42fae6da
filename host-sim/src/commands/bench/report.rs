//! What `bench` reports: the figures per colony, the optimum, the smoothed paths, and the
//! Table-5 table the text, CSV and Markdown forms come from.

use crate::convergence::Convergence;
use crate::output::Report;
use crate::planner::Outcome;
use crate::stats::Summary;
use crate::table::{Column, Format, Table};
use serde::Serialize;
use spacearm_core::params::Algorithm;
use std::fmt::Write as _;

/// The two colonies' entries of a JSON object, in SPEC order.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Colonies<T> {
    /// The improved colony.
    pub improved: T,
    /// The classic colony.
    pub classic: T,
}

/// The report of `bench`: SPEC §7's keys, then the project's own.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// Scene name.
    pub scene: String,
    /// The objective benchmarked (SPEC §7): always `length` (module docs).
    pub objective: &'static str,
    /// Runs per colony.
    pub runs: u64,
    /// The grid optimum's length.
    pub optimum: f64,
    /// SPEC §7 STATS of each colony.
    pub algorithms: Colonies<Summary>,
    /// Time of the optimum (fastest of five, ms).
    pub optimum_time_ms: f64,
    /// Grid build time (ms).
    pub grid_build_ms: f64,
    /// Bytes of the grid: what this scene's tables fill, and the grid type's capacity.
    pub grid_bytes: GridBytes,
    /// Colony arithmetic.
    pub kernel: &'static str,
    /// Improved-colony preset.
    pub preset: &'static str,
    /// Heuristic the grid holds.
    pub heuristic: &'static str,
    /// rayon worker threads.
    pub threads: usize,
    /// Smoothed lengths beside the grid lengths.
    pub smoothed: SmoothedBench,
    /// Iterations run, when each run found its best, reinitialisations (issue 19).
    pub convergence: Colonies<Convergence>,
    /// Grid points and live points, for the text.
    #[serde(skip)]
    pub points: (u32, u32),
    /// The Table-5 table, for the text.
    #[serde(skip)]
    pub table: Table,
}

/// `"grid_bytes"`: the grid's memory (`Grid::used_bytes`, `Grid::memory_bytes`).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct GridBytes {
    /// Filled by this scene's build.
    pub used: usize,
    /// The grid type's whole capacity (what the host allocates).
    pub capacity: usize,
}

/// `"smoothed"`: every run's path smoothed off the grid.
#[derive(Clone, Debug, Serialize)]
pub struct SmoothedBench {
    /// Distinct candidate paths smoothed per colony run.
    pub candidates: usize,
    /// Per planner.
    pub algorithms: SmoothedAlgorithms,
}

/// The planners' smoothed figures.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SmoothedAlgorithms {
    /// The improved colony.
    pub improved: SmoothedStats,
    /// The classic colony.
    pub classic: SmoothedStats,
    /// The optimum.
    pub optimal: SmoothedOptimum,
}

/// Smoothed lengths of one colony's runs.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SmoothedStats {
    /// Mean length.
    pub mean: f64,
    /// Shortest.
    pub min: f64,
    /// Longest.
    pub max: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Mean smoothing time (ms).
    pub mean_smooth_ms: f64,
    /// Mean time of planning plus smoothing (ms).
    pub mean_total_ms: f64,
}

/// The optimum, smoothed.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SmoothedOptimum {
    /// Length.
    pub length: f64,
    /// Smoothing time (ms).
    pub smooth_ms: f64,
    /// Optimum plus smoothing (ms).
    pub total_ms: f64,
}

/// The Table-5 table: one row per colony, then the optimum (deterministic: one length, no
/// spread, optimal by definition). The text report, `--csv` and `--markdown` all come from it.
pub fn bench_table(rows: &[(Algorithm, Summary)], opt: &Outcome) -> Table {
    let mut table = Table::new(
        "algorithm",
        "algorithm",
        vec![
            Column::new("mean", "mean", Format::Fixed(4)),
            Column::new("best", "best", Format::Fixed(4)),
            Column::new("worst", "worst", Format::Fixed(4)),
            Column::new("std", "std", Format::Fixed(4)),
            Column::new("optimal_share", "optimal", Format::Percent),
            Column::new("ms_per_run", "ms/run", Format::Fixed(3)),
        ],
    );
    for (m, s) in rows {
        let cells = [s.mean, s.min, s.max, s.std, s.optimal_share, s.mean_time_ms];
        table.push(m.name(), cells.into_iter().map(Some).collect());
    }
    let o = opt.length;
    let cells = [o, o, o, 0.0, 1.0, opt.millis];
    table.push("optimum", cells.into_iter().map(Some).collect());
    table
}

impl Report for BenchReport {
    fn text(&self) -> String {
        let mut t = String::new();
        let _ = writeln!(
            t,
            "scene {}: {} points ({} live), {} grid built in {:.1} ms; {} runs per colony (seeds 1..={}), {} kernel, improved preset {}",
            self.scene,
            self.points.0,
            self.points.1,
            self.heuristic,
            self.grid_build_ms,
            self.runs,
            self.runs,
            self.kernel,
            self.preset
        );
        let _ = writeln!(
            t,
            "grid memory: {} bytes filled by this scene, {} bytes of grid type capacity",
            self.grid_bytes.used, self.grid_bytes.capacity
        );
        let _ = writeln!(t);
        t.push_str(&self.table.text());
        let _ = writeln!(t);
        let _ = writeln!(
            t,
            "smoothed off the grid (colonies: best of the {} shortest distinct paths of each run)",
            self.smoothed.candidates
        );
        let _ = writeln!(
            t,
            "{:<10} {:>9} {:>9} {:>9} {:>8} {:>9} {:>9}",
            "algorithm", "mean", "best", "worst", "std", "ms/smooth", "ms/total"
        );
        let s = &self.smoothed.algorithms;
        for (name, s) in [("improved", &s.improved), ("classic", &s.classic)] {
            let _ = writeln!(
                t,
                "{:<10} {:>9.4} {:>9.4} {:>9.4} {:>8.4} {:>9.3} {:>9.3}",
                name, s.mean, s.min, s.max, s.std, s.mean_smooth_ms, s.mean_total_ms
            );
        }
        let o = &s.optimal;
        let _ = writeln!(
            t,
            "{:<10} {:>9.4} {:>9} {:>9} {:>8} {:>9.3} {:>9.3}",
            "optimum", o.length, "-", "-", "-", o.smooth_ms, o.total_ms
        );
        let _ = writeln!(t, "\n{}\n{}", Convergence::TITLE, Convergence::HEADER);
        let c = &self.convergence;
        for (name, c) in [("improved", &c.improved), ("classic", &c.classic)] {
            let _ = writeln!(t, "{}", c.row(name));
        }
        t
    }
}

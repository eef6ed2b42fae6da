//! `host-sim bench`: the paper's Table 5 on a defined grid (SPEC §7). Run r uses seed r.
//!
//! Runs go through rayon in parallel; results are collected in seed order, so the
//! statistics do not depend on thread timing (only `mean_time_ms` does).

use super::ColonyFlags;
use crate::cli::CommonFlags;
use crate::convergence::Convergence;
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::limits;
use crate::output::{Finished, Report};
use crate::planner::{
    LargePrepared, Outcome, Prepared, Request, SmoothOutcome, config_for, needs_large, run_smoothed,
};
use crate::scene_file::SceneFile;
use crate::stats::Summary;
use crate::table::{Column, Format, Table};
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde::Serialize;
use spacearm_core::params::Algorithm;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Scene file (TOML, SPEC §1).
    pub scene: PathBuf,
    /// Runs per colony; run r uses seed r.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub runs: u64,
    /// Only `length` (the paper's Table 5, the default of `bench`): the arm objective's
    /// planner is run and measured by `plan`/`track --objective arm` (docs/armplan.md).
    #[arg(long, value_parser = crate::choice::parser::<spacearm_core::params::Objective>())]
    pub objective: Option<spacearm_core::params::Objective>,
    /// Colony options.
    #[command(flatten)]
    pub colony: ColonyFlags,
    /// Also write the table as CSV (full precision, shares as 0..1) to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Also write the table as a Markdown table to FILE.
    #[arg(long, value_name = "FILE")]
    pub markdown: Option<PathBuf>,
    /// Output flags.
    #[command(flatten)]
    pub common: CommonFlags,
}

/// One run's figures: grid length and time, smoothed length and smoothing time. Only these
/// are kept, so memory does not grow with the paths and histories of `--runs` runs.
#[derive(Clone, Copy, Debug)]
struct RunFigures {
    length: f64,
    millis: f64,
    smoothed: f64,
    smooth_millis: f64,
    convergence: Convergence,
}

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

/// Runs `bench`.
pub fn run(a: &BenchArgs) -> Result<Finished<BenchReport>, CliError> {
    if a.objective == Some(spacearm_core::params::Objective::Arm) {
        return Err(CliError::input(
            "bench --objective arm is not supported: bench measures the length objective; \
             the arm planner is measured by plan/track --objective arm",
        ));
    }
    let outputs: Vec<(&str, &Path)> = [("--csv", &a.csv), ("--markdown", &a.markdown)]
        .into_iter()
        .filter_map(|(what, p)| p.as_deref().map(|p| (what, p)))
        .collect();
    for (_, path) in &outputs {
        files::check_output_file(path)?;
    }
    files::check_distinct(&outputs, &[("the scene file", &a.scene)])?;
    let mut file = SceneFile::load(&a.scene)?;
    a.colony.apply(&mut file);
    let heuristic = a.colony.heuristic_for(&file);
    if needs_large(&file) {
        bench_on(a, &LargePrepared::of(file, heuristic)?)
    } else {
        bench_on(a, &Prepared::new(file, heuristic)?)
    }
}

/// `bench` on a prepared scene, whichever grid type holds it.
fn bench_on<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    a: &BenchArgs,
    p: &Prepared<P, L, W, S, B>,
) -> Result<Finished<BenchReport>, CliError> {
    let configs = [Algorithm::Improved, Algorithm::Classic].map(|m| config_for(&p.file, m));
    limits::check_colony_work(p, &configs, a.runs, "--runs")?;
    let (optimal, optimal_smoothed) = timed_optimum(p)?;
    let bar = a.common.mode().progress(2 * a.runs, "runs");
    let mut grid = Vec::new();
    let mut smoothed = Vec::new();
    let mut convergence = Vec::new();
    for method in [Algorithm::Improved, Algorithm::Classic] {
        let figures = batch(p, method, a, &bar)?;
        let runs: Vec<(f64, f64)> = figures.iter().map(|f| (f.length, f.millis)).collect();
        let no_runs = || CliError::internal("no runs");
        grid.push(Summary::of(&runs, optimal.length).ok_or_else(no_runs)?);
        let c = Convergence::mean(figures.iter().map(|f| f.convergence));
        convergence.push(c.ok_or_else(no_runs)?);
        let smooth: Vec<(f64, f64)> = figures
            .iter()
            .map(|f| (f.smoothed, f.smooth_millis))
            .collect();
        let total = figures
            .iter()
            .map(|f| f.millis + f.smooth_millis)
            .sum::<f64>()
            / figures.len().max(1) as f64;
        let s = Summary::of(&smooth, optimal_smoothed.length).ok_or_else(no_runs)?;
        smoothed.push(SmoothedStats {
            mean: s.mean,
            min: s.min,
            max: s.max,
            std: s.std,
            mean_smooth_ms: s.mean_time_ms,
            mean_total_ms: total,
        });
    }
    bar.finish_and_clear();
    let rows = [
        (Algorithm::Improved, grid[0]),
        (Algorithm::Classic, grid[1]),
    ];
    let table = bench_table(&rows, &optimal);
    let mut files = Outputs::new();
    if let Some(csv) = &a.csv {
        files.add(csv.clone(), table.csv().into_bytes());
    }
    if let Some(md) = &a.markdown {
        files.add(md.clone(), table.markdown().into_bytes());
    }
    let report = BenchReport {
        scene: p.file.name.clone(),
        objective: spacearm_core::params::Objective::Length.name(),
        runs: a.runs,
        optimum: optimal.length,
        algorithms: Colonies {
            improved: grid[0],
            classic: grid[1],
        },
        optimum_time_ms: optimal.millis,
        grid_build_ms: p.build_ms,
        grid_bytes: GridBytes {
            used: p.grid.used_bytes(),
            capacity: std::mem::size_of::<spacearm_core::grid::Grid<P, L, W, S, B>>(),
        },
        kernel: a.colony.kernel.name(),
        preset: p.file.preset.name(),
        heuristic: p.heuristic.name(),
        threads: rayon::current_num_threads(),
        convergence: Colonies {
            improved: convergence[0],
            classic: convergence[1],
        },
        smoothed: SmoothedBench {
            candidates: crate::planner::SMOOTH_CANDIDATES,
            algorithms: SmoothedAlgorithms {
                improved: smoothed[0],
                classic: smoothed[1],
                optimal: SmoothedOptimum {
                    length: optimal_smoothed.length,
                    smooth_ms: optimal_smoothed.millis,
                    total_ms: optimal.millis + optimal_smoothed.millis,
                },
            },
        },
        points: (p.stats.points, p.stats.live),
        table,
    };
    Ok(Finished { report, files })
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

/// The optimum and its smoothed path, each timed over a few repetitions (both are fast
/// and deterministic).
fn timed_optimum<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    p: &Prepared<P, L, W, S, B>,
) -> Result<(Outcome, SmoothOutcome), CliError> {
    let req = Request {
        method: Algorithm::Optimal,
        config: p.file.improved,
        kernel: Default::default(),
        seed: 0,
    };
    let (mut best, mut smooth) = run_smoothed(p, &req)?;
    for _ in 0..4 {
        let (again, again_s) = run_smoothed(p, &req)?;
        best.millis = best.millis.min(again.millis);
        smooth.millis = smooth.millis.min(again_s.millis);
    }
    Ok((best, smooth))
}

fn batch<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    p: &Prepared<P, L, W, S, B>,
    method: Algorithm,
    a: &BenchArgs,
    bar: &ProgressBar,
) -> Result<Vec<RunFigures>, CliError> {
    let config = config_for(&p.file, method);
    (1..=a.runs)
        .into_par_iter()
        .map(|seed| {
            let req = Request {
                method,
                config,
                kernel: a.colony.kernel,
                seed,
            };
            let out = run_smoothed(p, &req).map(|(o, s)| RunFigures {
                length: o.length,
                millis: o.millis,
                smoothed: s.length,
                smooth_millis: s.millis,
                convergence: Convergence::of_run(&o),
            });
            bar.inc(1);
            out
        })
        .collect()
}

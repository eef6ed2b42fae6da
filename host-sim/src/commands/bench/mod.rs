//! `host-sim bench`: the paper's Table 5 on a defined grid (SPEC §7). Run r uses seed r.
//!
//! Runs go through rayon in parallel; results are collected in seed order, so the
//! statistics do not depend on thread timing (only `mean_time_ms` does).

mod report;

pub use report::{
    BenchReport, Colonies, GridBytes, SmoothedAlgorithms, SmoothedBench, SmoothedOptimum,
    SmoothedStats, bench_table,
};

use super::ColonyFlags;
use crate::cli::CommonFlags;
use crate::convergence::Convergence;
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::limits;
use crate::output::Finished;
use crate::planner::{
    LargePrepared, Outcome, Prepared, Request, SmoothOutcome, config_for, needs_large, run_smoothed,
};
use crate::scene_file::SceneFile;
use crate::stats::Summary;
use indicatif::ProgressBar;
use rayon::prelude::*;
use spacearm_core::params::Algorithm;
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

//! `host-sim plot`: SVG and PNG figures of a scene's paths and of the colonies' convergence.
//!
//! The README's two images are made by (from the repository root):
//!
//! ```text
//! cargo run --release -p host-sim -- plot scenes/paper.toml --runs 100 --format png --out docs/img
//! ```
//!
//! which writes `docs/img/paper-scene.png` and `docs/img/paper-convergence.png`. Rerun it
//! and commit the images whenever planning results change.
//!
//! Files, for a scene named NAME, in `--out` (created if missing):
//! - `NAME-scene.{svg,png}`: obstacles by their hull edges, start (S) and goal (G), the
//!   paths of the selected planners for `--seed`, in an oblique 3D view and the top (x–y)
//!   and side (x–z) projections.
//! - `NAME-convergence.{svg,png}` (when a colony is selected): best length after each
//!   iteration, mean over `--runs` runs with seeds 1..=N and their min–max band, and the
//!   grid optimum as a horizontal line.

mod report;

pub use report::{ConvergenceEnd, DrawnPath, PlotPaths, PlotReport, SmoothedPath};

use super::ColonyFlags;
use crate::choice::{Selection, selection};
use crate::cli::CommonFlags;
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::limits;
use crate::output::Finished;
use crate::planner::{
    Outcome, Prepared, Request, SmoothOutcome, config_for, path_is_valid, run as run_plan,
    run_smoothed,
};
use crate::plot::convergence::{ConvergenceFigure, CurveSum};
use crate::plot::scene::{PathLine, SceneFigure, hull_edges};
use crate::plot::{self, CLASSIC, Figure, IMPROVED, OPTIMAL, SMOOTHED};
use crate::scene_file::SceneFile;
use rayon::prelude::*;
use spacearm_core::params::Algorithm;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `--format` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ImageFormat {
    /// SVG and PNG.
    Both,
    /// SVG only.
    Svg,
    /// PNG only.
    Png,
}

/// Arguments of `plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// Scene file (TOML, SPEC §1).
    pub scene: PathBuf,
    /// Planners to draw.
    #[arg(long, value_parser = selection::<Algorithm>(), default_value_t = Selection::All)]
    pub algorithm: Selection<Algorithm>,
    /// Seed of the drawn paths; default: the scene file's `[aco] seed` (else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Runs per colony for the convergence figure; run r uses seed r.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    pub runs: u64,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR", default_value = "plots")]
    pub out: PathBuf,
    /// Image formats to write.
    #[arg(long, value_enum, default_value_t = ImageFormat::Both)]
    pub format: ImageFormat,
    /// Colony options.
    #[command(flatten)]
    pub colony: ColonyFlags,
    /// Output flags.
    #[command(flatten)]
    pub common: CommonFlags,
}

fn color_of(m: Algorithm) -> plotters::style::RGBColor {
    match m {
        Algorithm::Improved => IMPROVED,
        Algorithm::Classic => CLASSIC,
        Algorithm::Optimal => OPTIMAL,
    }
}

/// Seeds run in parallel at a time for the convergence figure; their histories are folded
/// into the curves before the next chunk, so memory does not grow with `--runs`.
const CHUNK: u64 = 64;

/// Runs `plot`.
pub fn run(a: &PlotArgs) -> Result<Finished<PlotReport>, CliError> {
    files::check_output_dir(&a.out)?;
    let mut file = SceneFile::load(&a.scene)?;
    a.colony.apply(&mut file);
    let seed = a.seed.unwrap_or(file.seed);
    let heuristic = a.colony.heuristic_for(&file);
    let p = Prepared::new(file, heuristic)?;
    let methods = a.algorithm.chosen();
    let colonies: Vec<Algorithm> = methods
        .iter()
        .copied()
        .filter(|m| *m != Algorithm::Optimal)
        .collect();
    let configs: Vec<_> = colonies.iter().map(|&m| config_for(&p.file, m)).collect();
    limits::check_colony_work(&p, &configs, a.runs + 1, "--runs")?;
    let optimum = run_plan(&p, &request(&p, Algorithm::Optimal, a, 0))?;
    // The optimum's path smoothed off the grid (issue 8), drawn with the optimum.
    let smoothed = if methods.contains(&Algorithm::Optimal) {
        Some(run_smoothed(&p, &request(&p, Algorithm::Optimal, a, 0))?.1)
    } else {
        None
    };
    let bar = a
        .common
        .mode()
        .progress(colonies.len() as u64 * a.runs, "runs");
    let mut paths = Vec::new();
    for &m in &methods {
        let out = if m == Algorithm::Optimal {
            optimum.clone()
        } else {
            run_plan(&p, &request(&p, m, a, seed))?
        };
        paths.push((m, out));
    }
    let mut curves = Vec::new();
    for &m in &colonies {
        let mut sum = CurveSum::default();
        for first in (1..=a.runs).step_by(CHUNK as usize) {
            let last = (first + CHUNK - 1).min(a.runs);
            let histories: Vec<Vec<f64>> = (first..=last)
                .into_par_iter()
                .map(|s| {
                    let out = run_plan(&p, &request(&p, m, a, s));
                    bar.inc(1);
                    out.map(|o| o.history)
                })
                .collect::<Result<_, _>>()?;
            histories.iter().for_each(|h| sum.add(h));
        }
        curves.push((m, sum));
    }
    bar.finish_and_clear();

    let name = &p.file.name;
    let stem = file_stem(name);
    let scene_fig = scene_figure(&p, seed, &paths, smoothed.as_ref());
    let mut files = Outputs::new();
    add_images(
        &mut files,
        a.format,
        &a.out,
        &format!("{stem}-scene"),
        "scene figure",
        &scene_fig,
    )?;
    let mut convergence = BTreeMap::new();
    if !curves.is_empty() {
        let mut drawn = Vec::new();
        for (m, sum) in &curves {
            let label = format!("{} (mean, min–max)", m.name());
            let curve = sum
                .curve(label, color_of(*m))
                .ok_or_else(|| CliError::internal(format!("{} runs have no history", m.name())))?;
            convergence.insert(
                m.name(),
                ConvergenceEnd {
                    iterations: curve.mean.len(),
                    final_mean: curve.mean.last().copied(),
                    final_min: curve.min.last().copied(),
                    final_max: curve.max.last().copied(),
                },
            );
            drawn.push(curve);
        }
        let fig = ConvergenceFigure {
            title: format!(
                "{name}: best length per iteration, mean and min–max of {} runs (seeds 1..={})",
                a.runs, a.runs
            ),
            curves: drawn,
            optimum: Some((
                optimum.length,
                format!("optimal  L = {:.4}", optimum.length),
            )),
        };
        add_images(
            &mut files,
            a.format,
            &a.out,
            &format!("{stem}-convergence"),
            "convergence figure",
            &fig,
        )?;
    }
    let mut lines: Vec<(&'static str, f64)> =
        paths.iter().map(|(m, o)| (m.name(), o.length)).collect();
    lines.extend(smoothed.as_ref().map(|s| ("smoothed", s.length)));
    let report = PlotReport {
        files: files.paths().map(|f| f.display().to_string()).collect(),
        scene: name.clone(),
        seed,
        runs: a.runs,
        optimum: optimum.length,
        paths: PlotPaths {
            planners: paths
                .iter()
                .map(|(m, o)| {
                    let drawn = DrawnPath {
                        length: o.length,
                        hash: o.hash_hex(),
                        valid: path_is_valid(&p, o),
                    };
                    (m.name(), drawn)
                })
                .collect(),
            smoothed: smoothed.as_ref().map(|s| SmoothedPath {
                length: s.length,
                waypoints: s.world.len(),
            }),
        },
        convergence,
        lines,
    };
    Ok(Finished { report, files })
}

fn request(p: &Prepared, method: Algorithm, a: &PlotArgs, seed: u64) -> Request {
    Request {
        method,
        config: config_for(&p.file, method),
        kernel: a.colony.kernel,
        seed,
    }
}

fn scene_figure(
    p: &Prepared,
    seed: u64,
    paths: &[(Algorithm, Outcome)],
    smoothed: Option<&SmoothOutcome>,
) -> SceneFigure {
    let params = p.file.scene.params();
    let obstacles = p.file.scene.obstacles();
    let preset = if paths.iter().any(|(m, _)| *m == Algorithm::Improved) {
        format!(", improved preset {}", p.file.preset.name())
    } else {
        String::new()
    };
    SceneFigure {
        title: format!("{}: planned paths, seed {seed}{preset}", p.file.name),
        min: params.bounds_min,
        max: params.bounds_max,
        obstacles: obstacles.iter().map(|o| hull_edges(&o.shape)).collect(),
        vertices: obstacles
            .iter()
            .map(|o| o.shape.vertices().iter().map(|v| [v.x, v.y, v.z]).collect())
            .collect(),
        start: params.start,
        goal: params.goal,
        paths: paths
            .iter()
            .map(|(m, o)| PathLine {
                label: format!("{}  L = {:.4}", m.name(), o.length),
                color: color_of(*m),
                points: o.world.clone(),
            })
            .chain(smoothed.map(|s| PathLine {
                label: format!("smoothed  L = {:.4}", s.length),
                color: SMOOTHED,
                points: s.world.clone(),
            }))
            .collect(),
    }
}

/// Writes `fig` as `DIR/STEM.svg` and/or `DIR/STEM.png`, as `format` asks, into `files`
/// (SVG first): the one image writer of `plot`, `track --plot` and `simulate --plot`.
pub(crate) fn add_images(
    files: &mut Outputs,
    format: ImageFormat,
    dir: &Path,
    stem: &str,
    what: &str,
    fig: &impl Figure,
) -> Result<(), CliError> {
    if format != ImageFormat::Png {
        let svg = plot::svg(what, fig)?.into_bytes();
        files.add(dir.join(format!("{stem}.svg")), svg);
    }
    if format != ImageFormat::Svg {
        files.add(dir.join(format!("{stem}.png")), plot::png(what, fig)?);
    }
    Ok(())
}

/// A scene name made safe as a file name.
pub(crate) fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "scene".to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::file_stem;

    #[test]
    fn file_stems_are_safe() {
        assert_eq!(file_stem("paper"), "paper");
        assert_eq!(file_stem("a/b c"), "a_b_c");
        assert_eq!(file_stem(""), "scene");
    }
}

//! `host-sim verify`: determinism and golden hashes.
//!
//! Every scene under `--scenes`, every planner (improved with every preset, classic,
//! optimal), both colony kernels and seeds 1..=N run twice; the two runs must agree bit
//! for bit. Each preset runs on its own grid (paper: ratio heuristic, tuned and robust:
//! detour), the classic colony on both; robust, on the grid tuned already had, adds only its
//! improved runs. Then each result is compared with `--golden/<scene>.txt`, one
//! line per run: `<heuristic> <method> <kernel> <preset> <seed> <length> <hash>`, matched by
//! its first five fields, so goldens blessed with more seeds check a run with fewer (the
//! lines of higher seeds are counted as not checked). `--bless` writes those files from the
//! code's own output, so a change of behaviour shows up as a diff in review.
//!
//! Every scene is loaded and its work bounded before the first run; a golden file is named
//! after its scene's `name` (which the scene loader restricts to a plain file name), two
//! scenes with one name are refused, and `--bless` writes every golden file or none.

mod golden;

pub use golden::Golden;

use crate::cli::CommonFlags;
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::limits::{self, MAX_SCENES};
use crate::output::{Finished, Report};
use crate::planner::{Prepared, Request, run as run_plan};
use crate::scene_file::SceneFile;
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde::Serialize;
use spacearm_core::colony::ColonyConfig;
use spacearm_core::params::{Algorithm, KernelKind, Preset};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The presets verify runs, in golden-line order.
const PRESETS: [Preset; 3] = [Preset::Paper, Preset::Tuned, Preset::Robust];

/// Arguments of `verify`.
#[derive(clap::Args, Debug)]
pub struct VerifyArgs {
    /// Directory of scene files (`*.toml`).
    #[arg(long, default_value = "scenes")]
    pub scenes: PathBuf,
    /// Directory of golden files.
    #[arg(long, default_value = "tests/golden")]
    pub golden: PathBuf,
    /// Seeds 1..=N per colony.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub seeds: u64,
    /// Write the golden files instead of comparing.
    #[arg(long)]
    pub bless: bool,
    /// Output flags.
    #[command(flatten)]
    pub common: CommonFlags,
}

/// One planner configuration to verify.
#[derive(Clone, Copy)]
struct Case {
    method: Algorithm,
    kernel: KernelKind,
    preset: Preset,
    seed: u64,
}

/// The report of `verify`.
#[derive(Clone, Debug, Serialize)]
pub struct VerifyReport {
    /// One entry per scene, in file-name order.
    pub scenes: Vec<SceneStatus>,
    /// Seeds 1..=N per colony.
    pub seeds: u64,
}

/// The verdict on one scene.
#[derive(Clone, Debug, Serialize)]
pub struct SceneStatus {
    /// Scene name.
    pub scene: String,
    /// Runs compared (each run twice).
    pub runs: usize,
    /// `ok` or `blessed`.
    pub status: &'static str,
    /// Golden lines of seeds above `--seeds`, not checked by this run.
    pub unchecked: usize,
    /// The golden file.
    pub golden: String,
}

impl Report for VerifyReport {
    fn text(&self) -> String {
        let mut text = String::new();
        for s in &self.scenes {
            let _ = write!(
                text,
                "{:<8} {} ({} runs, each twice, identical",
                s.status, s.golden, s.runs
            );
            if s.unchecked > 0 {
                let _ = write!(
                    text,
                    "; {} golden lines of higher seeds not checked",
                    s.unchecked
                );
            }
            let _ = writeln!(text, ")");
        }
        text
    }
}

/// A scene file, loaded and named, before any run.
struct Entry {
    path: PathBuf,
    name: String,
    golden: PathBuf,
}

/// Runs `verify`.
pub fn run(a: &VerifyArgs) -> Result<Finished<VerifyReport>, CliError> {
    if a.bless {
        files::check_output_dir(&a.golden)?;
    }
    let entries = entries(a)?;
    let per_scene: usize = PRESETS.iter().map(|&p| cases(p, a.seeds).len()).sum();
    let bar = a
        .common
        .mode()
        .progress(entries.len() as u64 * 2 * per_scene as u64, "runs");
    let mut scenes = Vec::new();
    let mut files = Outputs::new();
    for e in &entries {
        let mut lines = Vec::new();
        for preset in PRESETS {
            let p = Prepared::new(SceneFile::load(&e.path)?, preset.heuristic())?;
            lines.extend(golden_lines(&p, preset, a.seeds, &bar)?);
        }
        let (status, unchecked) = if a.bless {
            files.add(e.golden.clone(), golden_text(&lines).into_bytes());
            ("blessed", 0)
        } else {
            ("ok", Golden::load(&e.golden)?.compare(&lines, a.seeds)?)
        };
        scenes.push(SceneStatus {
            scene: e.name.clone(),
            runs: lines.len(),
            status,
            unchecked,
            golden: e.golden.display().to_string(),
        });
    }
    bar.finish_and_clear();
    Ok(Finished {
        report: VerifyReport {
            scenes,
            seeds: a.seeds,
        },
        files,
    })
}

/// Loads every scene once, refuses two scenes of one name, and bounds the work, all before
/// the first run.
fn entries(a: &VerifyArgs) -> Result<Vec<Entry>, CliError> {
    let mut entries: Vec<Entry> = Vec::new();
    let mut work = 0.0;
    for path in scene_files(&a.scenes)? {
        let file = SceneFile::load(&path)?;
        if let Some(other) = entries.iter().find(|e| e.name == file.name) {
            return Err(CliError::input(format!(
                "{} and {} are both named {:?}: each scene's golden file is named after it",
                other.path.display(),
                path.display(),
                file.name
            )));
        }
        let per_seed: f64 = PRESETS
            .iter()
            .map(|&preset| {
                let improved =
                    limits::candidates_per_run(&file.scene, &ColonyConfig::improved(preset));
                // Robust shares tuned's grid and adds no classic runs (`cases`).
                let classic = if preset == Preset::Robust {
                    0.0
                } else {
                    limits::candidates_per_run(&file.scene, &ColonyConfig::classic())
                };
                // Two kernels, each run twice.
                4.0 * (improved + classic)
            })
            .sum();
        work += per_seed * a.seeds as f64;
        let golden = a.golden.join(format!("{}.txt", file.name));
        if a.bless && golden.exists() {
            files::check_output_file(&golden)?;
        }
        entries.push(Entry {
            golden,
            name: file.name,
            path,
        });
    }
    limits::check_candidates(work, &a.scenes.display().to_string(), "--seeds")?;
    Ok(entries)
}

fn scene_files(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let rd = std::fs::read_dir(dir)
        .map_err(|e| CliError::input(format!("{}: cannot read directory: {e}", dir.display())))?;
    let mut out: Vec<PathBuf> = Vec::new();
    for entry in rd {
        let p = entry
            .map_err(|e| CliError::input(format!("{}: cannot read directory: {e}", dir.display())))?
            .path();
        if p.extension().is_some_and(|x| x == "toml") {
            if out.len() == MAX_SCENES {
                return Err(CliError::input(format!(
                    "{}: more than {MAX_SCENES} *.toml scenes",
                    dir.display()
                )));
            }
            out.push(p);
        }
    }
    out.sort();
    if out.is_empty() {
        return Err(CliError::input(format!(
            "{}: no *.toml scenes",
            dir.display()
        )));
    }
    Ok(out)
}

/// The runs on the grid of `preset`: the optimum, then both colonies in both kernels. A
/// preset whose grid an earlier preset already had (robust, on tuned's detour grid) adds
/// only its improved runs, so that every earlier line stays as it was.
fn cases(preset: Preset, seeds: u64) -> Vec<Case> {
    let shared = preset == Preset::Robust;
    let mut v = Vec::new();
    if !shared {
        v.push(Case {
            method: Algorithm::Optimal,
            kernel: KernelKind::Fixed,
            preset,
            seed: 0,
        });
    }
    let methods: &[Algorithm] = if shared {
        &[Algorithm::Improved]
    } else {
        &[Algorithm::Improved, Algorithm::Classic]
    };
    for kernel in [KernelKind::Fixed, KernelKind::Float] {
        for &method in methods {
            for seed in 1..=seeds {
                v.push(Case {
                    method,
                    kernel,
                    preset,
                    seed,
                });
            }
        }
    }
    v
}

/// Runs every case twice, checks the pair is identical, returns the golden lines in order.
fn golden_lines(
    p: &Prepared,
    preset: Preset,
    seeds: u64,
    bar: &ProgressBar,
) -> Result<Vec<String>, CliError> {
    cases(preset, seeds)
        .into_par_iter()
        .map(|c| {
            let config = match c.method {
                Algorithm::Classic => ColonyConfig::classic(),
                _ => ColonyConfig::improved(c.preset),
            };
            let req = Request {
                method: c.method,
                config,
                kernel: c.kernel,
                seed: c.seed,
            };
            let (first, second) = (run_plan(p, &req)?, run_plan(p, &req)?);
            bar.inc(1);
            let preset = if c.method == Algorithm::Improved {
                c.preset.name()
            } else {
                "-"
            };
            let kernel = if c.method == Algorithm::Optimal {
                "-"
            } else {
                c.kernel.name()
            };
            let line = format!(
                "{} {} {kernel} {preset} {} {:.17e} {}",
                p.heuristic.name(),
                c.method.name(),
                c.seed,
                first.length,
                first.hash_hex()
            );
            if !first.same_bits(&second) {
                return Err(CliError::failed(format!(
                    "{}: not deterministic: {line}",
                    p.file.name
                )));
            }
            Ok(line)
        })
        .collect()
}

fn golden_text(lines: &[String]) -> String {
    format!(
        "# golden results: heuristic method kernel preset seed length hash (written by host-sim verify --bless)\n{}\n",
        lines.join("\n")
    )
}

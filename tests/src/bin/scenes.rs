//! Random scene sets (issue 19): write them as scene files, or measure a colony on them.
//!
//! ```text
//! cargo run --release -p spacearm-tests --bin scenes -- write --set held-out --out /tmp/scenes
//! cargo run --release -p spacearm-tests --bin scenes -- colony --set tuning --runs 10 q0=0.9
//! ```

use clap::{Parser, Subcommand, ValueEnum};
use spacearm_tests::evaluate::{self, SceneResult, Setup};
use spacearm_tests::scene_sets::{self, Family, Generated};
use std::path::PathBuf;
use std::process::ExitCode;

/// Random scene sets: the tuning set and the held-out set.
#[derive(Parser)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the scenes of a set as scene TOML files (SPEC §1), one per scene.
    Write {
        /// Which scenes.
        #[command(flatten)]
        pick: Pick,
        /// Directory to write `<family>-<seed>.toml` into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run one improved-colony configuration on every scene, seeds 1..=runs, against the DP.
    Colony {
        /// Which scenes.
        #[command(flatten)]
        pick: Pick,
        /// Seeds per scene.
        #[arg(long, default_value_t = 10)]
        runs: u64,
        /// Print the per-scene table as Markdown.
        #[arg(long)]
        markdown: bool,
        /// Overrides: preset=paper|tuned|robust heuristic=ratio|detour lambda= q0= decay= rho= restart_after= stop_after= ...
        overrides: Vec<String>,
    },
}

#[derive(clap::Args)]
struct Pick {
    /// The seed set.
    #[arg(long, value_enum, default_value_t = SetChoice::Tuning)]
    set: SetChoice,
    /// Only this family.
    #[arg(long)]
    family: Option<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum SetChoice {
    /// Seeds the defaults are settled on.
    Tuning,
    /// Seeds kept for judging.
    HeldOut,
    /// The first held-out seeds, looked at once while choosing the mechanisms (retired).
    FirstHeldOut,
}

impl Pick {
    fn scenes(&self) -> Result<Vec<Generated>, String> {
        let seeds = match self.set {
            SetChoice::Tuning => scene_sets::TUNING,
            SetChoice::HeldOut => scene_sets::HELD_OUT,
            SetChoice::FirstHeldOut => scene_sets::FIRST_HELD_OUT,
        };
        let family = match &self.family {
            Some(f) => Some(Family::parse(f).ok_or(format!("unknown family {f}"))?),
            None => None,
        };
        let all = scene_sets::set(seeds.clone());
        let want = 2 * (seeds.end() - seeds.start() + 1) as usize;
        if all.len() != want {
            return Err(format!("only {} of {want} scenes generated", all.len()));
        }
        Ok(all
            .into_iter()
            .filter(|g| family.is_none_or(|f| g.family == f))
            .collect())
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("scenes: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Write { pick, out } => {
            std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
            for g in pick.scenes()? {
                let path = out.join(format!("{}.toml", g.name));
                std::fs::write(&path, scene_sets::to_toml(&g))
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                println!("{}", path.display());
            }
            Ok(())
        }
        Command::Colony {
            pick,
            runs,
            markdown,
            overrides,
        } => {
            let mut setup = Setup::preset(Default::default());
            for o in &overrides {
                setup.apply(o)?;
            }
            setup.config.validate().map_err(|e| e.to_string())?;
            let results = evaluate::colony(&pick.scenes()?, &setup, 1..=runs)?;
            print_colony(&results, &overrides, markdown);
            Ok(())
        }
    }
}

fn print_colony(results: &[SceneResult], overrides: &[String], markdown: bool) {
    if markdown {
        println!(
            "| scene | grid optimum | mean | mean / optimum | worst / optimum | optimal | best found at (mean iteration) | iterations run |"
        );
        println!("|---|---|---|---|---|---|---|---|");
    }
    for r in results {
        let n = r.runs.len();
        if markdown {
            println!(
                "| {} | {:.4} | {:.4} | {:.5} | {:.5} | {}/{n} | {:.1} | {:.1} |",
                r.name,
                r.optimum,
                r.mean_of(|x| x.length),
                r.mean_ratio(),
                r.worst_ratio(),
                r.optimal_runs(),
                r.mean_of(|x| f64::from(x.found_at)),
                r.mean_of(|x| f64::from(x.iterations)),
            );
        } else {
            println!(
                "{:<14} opt {:>8.4} mean {:.5} worst {:.5} optimal {:>3}/{n} found@ {:>5.1} its {:>5.1} {:>6.2} ms",
                r.name,
                r.optimum,
                r.mean_ratio(),
                r.worst_ratio(),
                r.optimal_runs(),
                r.mean_of(|x| f64::from(x.found_at)),
                r.mean_of(|x| f64::from(x.iterations)),
                r.mean_of(|x| x.ms),
            );
        }
    }
    let runs: usize = results.iter().map(|r| r.runs.len()).sum();
    let optimal: usize = results.iter().map(SceneResult::optimal_runs).sum();
    let worst = results
        .iter()
        .map(SceneResult::mean_ratio)
        .fold(0.0, f64::max);
    let over = results.iter().filter(|r| r.mean_ratio() > 1.005).count();
    let mean = results.iter().map(SceneResult::mean_ratio).sum::<f64>() / results.len() as f64;
    let ms = results.iter().map(|r| r.mean_of(|x| x.ms)).sum::<f64>() / results.len() as f64;
    let its = results
        .iter()
        .map(|r| r.mean_of(|x| f64::from(x.iterations)))
        .sum::<f64>()
        / results.len() as f64;
    let sep = if markdown { "\n" } else { "" };
    println!(
        "{sep}{}: {} scenes, mean ratio {mean:.5}, worst scene mean {worst:.5}, scenes over 1.005: {over}, optimal {optimal}/{runs} ({:.1}%), {its:.1} iterations, {ms:.2} ms/run",
        if overrides.is_empty() {
            "default".to_string()
        } else {
            overrides.join(" ")
        },
        results.len(),
        100.0 * optimal as f64 / runs.max(1) as f64,
    );
}

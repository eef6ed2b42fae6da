//! Argument parsing and dispatch: nothing here does the work.

use crate::commands;
use crate::error::CliError;
use crate::output::{Mode, fail, finish};
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// spacearm host simulator: plan, benchmark and verify obstacle-avoidance paths.
#[derive(Parser, Debug)]
#[command(
    name = "host-sim",
    version,
    about,
    long_about = None,
    after_help = "Every command takes --json (one JSON object on stdout, nothing else there) and \
--quiet (no progress bars).\nExit codes: 0 ok, 1 failed check or internal error, 2 bad input.\n\n\
Examples:\n  host-sim plan scenes/paper.toml --json\n  host-sim bench scenes/paper.toml --runs 100 \
--markdown table5.md\n  host-sim plot scenes/paper.toml --out plots\n  host-sim verify\n  \
host-sim <COMMAND> --help"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Plan one path through a scene.
    #[command(
        after_help = "Examples:\n  host-sim plan scenes/paper.toml\n  host-sim plan scenes/paper.toml --algorithm classic --seed 7 --json\n  host-sim plan scenes/paper.toml --algorithm optimal"
    )]
    Plan(commands::plan::PlanArgs),
    /// Run many seeds of every colony and compare with the optimum (the paper's Table 5).
    #[command(
        after_help = "Examples:\n  host-sim bench scenes/paper.toml --runs 100\n  host-sim bench scenes/paper.toml --runs 20 --kernel f32 --json\n  host-sim bench scenes/paper.toml --runs 100 --csv table5.csv --markdown table5.md"
    )]
    Bench(commands::bench::BenchArgs),
    /// Print the robot model (modified DH, SI units; SPEC §7).
    #[command(after_help = "Examples:\n  host-sim model\n  host-sim model --json")]
    Model(commands::model::ModelArgs),
    /// Kinematics at one state: r_e, R_e, Jm, Jb, Hb, Hbm, J*, base twist per joint rate.
    #[command(
        after_help = "Examples:\n  host-sim kinematics --q 0.1,0.2,0.3,0.4,0.5,0.6,0.7\n  host-sim kinematics --q 0,0.5,0,1,0,0.5,0 --base-quat 1,0,0,0 --json"
    )]
    Kinematics(commands::kinematics::KinematicsArgs),
    /// Check determinism on every scene and compare with the golden hashes.
    #[command(
        after_help = "Examples:\n  host-sim verify\n  host-sim verify --bless   # rewrite tests/golden from the code's own output"
    )]
    Verify(commands::verify::VerifyArgs),
    /// Draw the scene with its planned paths, and the colonies' convergence (SVG and PNG).
    #[command(
        after_help = "Examples:\n  host-sim plot scenes/paper.toml                      # plots/paper-{scene,convergence}.{svg,png}\n  host-sim plot scenes/paper.toml --algorithm improved --seed 7 --out /tmp/plots\n  host-sim plot scenes/paper.toml --runs 100 --format png --out docs/img   # the README images\n  host-sim plot scenes/paper.toml --runs 5 --json -q"
    )]
    Plot(commands::plot::PlotArgs),
    /// Follow a planned path with the free-floating arm: J* tracking, joint limits, base drift.
    #[command(
        after_help = "Examples:\n  host-sim track scenes/paper.toml\n  host-sim track scenes/paper.toml --json --csv paper-track.csv\n  host-sim track scenes/paper.toml --plot plots              # plots/paper-track.{svg,png}\n  host-sim track scenes/paper.toml --plot docs/img --format png   # the committed docs/img/paper-track.png"
    )]
    Track(commands::track::TrackArgs),
    /// Closed loop against moving obstacles (SPEC §8): replan every period, or plan once.
    #[command(
        after_help = "Examples:\n  host-sim simulate scenes/moving/crossing.toml\n  host-sim simulate scenes/moving/crossing.toml --no-replan --json\n  host-sim simulate scenes/moving/crossing.toml --plot plots     # plots/crossing-motion.{svg,png}"
    )]
    Simulate(commands::simulate::SimulateArgs),
}

/// Parses the command line, runs the command, prints, and returns the exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version, on stdout: a write error is exit code 1 as everywhere.
            return match e
                .print()
                .and_then(|()| std::io::Write::flush(&mut std::io::stdout()))
            {
                Ok(()) => ExitCode::SUCCESS,
                Err(err) => fail(
                    Mode::default(),
                    &CliError::write(format!("cannot write to stdout: {err}")),
                ),
            };
        }
        Err(e) => {
            // A usage error: one line (exit 2), and the JSON error object under --json.
            let json = std::env::args().any(|a| a == "--json");
            let mode = Mode { json, quiet: false };
            return fail(mode, &CliError::input(one_line(&e.to_string())));
        }
    };
    // One path for every command: a report and its files, `finish` writes and prints.
    match &cli.command {
        Command::Plan(a) => finish(a.common.mode(), commands::plan::run(a)),
        Command::Bench(a) => finish(a.common.mode(), commands::bench::run(a)),
        Command::Verify(a) => finish(a.common.mode(), commands::verify::run(a)),
        Command::Plot(a) => finish(a.common.mode(), commands::plot::run(a)),
        Command::Model(a) => finish(a.common.mode(), commands::model::run(a)),
        Command::Kinematics(a) => finish(a.common.mode(), commands::kinematics::run(a)),
        Command::Track(a) => finish(a.common.mode(), commands::track::run(a)),
        Command::Simulate(a) => finish(a.common.mode(), commands::simulate::run(a)),
    }
}

/// Clap's message up to its usage block, on one line.
fn one_line(text: &str) -> String {
    let parts: Vec<&str> = text
        .lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    parts.join(" ").trim_start_matches("error: ").to_string()
}

/// Flags every command shares.
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct CommonFlags {
    /// Print one JSON object on stdout and nothing else there.
    #[arg(long)]
    pub json: bool,
    /// No progress bars.
    #[arg(long, short)]
    pub quiet: bool,
}

impl CommonFlags {
    /// The output mode.
    pub fn mode(&self) -> Mode {
        Mode {
            json: self.json,
            quiet: self.quiet,
        }
    }
}

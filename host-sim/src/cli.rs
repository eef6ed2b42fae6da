//! Argument parsing and dispatch: nothing here does the work.

use crate::commands;
use crate::output::{Mode, finish};
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// spacearm host simulator: plan, benchmark and verify obstacle-avoidance paths.
#[derive(Parser, Debug)]
#[command(name = "host-sim", version, about, long_about = None)]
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
        after_help = "Examples:\n  host-sim bench scenes/paper.toml --runs 100\n  host-sim bench scenes/paper.toml --runs 20 --kernel f32 --json"
    )]
    Bench(commands::bench::BenchArgs),
    /// Check determinism on every scene and compare with the golden hashes.
    #[command(
        after_help = "Examples:\n  host-sim verify\n  host-sim verify --bless   # rewrite tests/golden from the code's own output"
    )]
    Verify(commands::verify::VerifyArgs),
}

/// Parses the command line, runs the command, prints, and returns the exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Command::Plan(a) => finish(a.mode(), commands::plan::run(a)),
        Command::Bench(a) => finish(a.mode(), commands::bench::run(a)),
        Command::Verify(a) => finish(a.mode(), commands::verify::run(a)),
    }
}

/// Flags every command shares.
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct CommonFlags {
    /// Print one JSON object on stdout and nothing else there.
    #[arg(long)]
    pub json: bool,
    /// No progress bars or informational lines.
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

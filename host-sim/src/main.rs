//! host-sim: the simulator's command-line front end.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use host_sim::commands::{self, kinematics::KinematicsArgs, model::ModelArgs};

/// spacearm host simulator.
#[derive(Parser, Debug)]
#[command(name = "host-sim", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the robot model (modified DH, SI units).
    Model(ModelArgs),
    /// Kinematics at one state: r_e, R_e, Jm, Jb, Hb, Hbm, J*, base twist per qdot.
    Kinematics(KinematicsArgs),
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

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help / --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Usage error: one line, and the JSON error object under --json.
            let json = std::env::args().any(|a| a == "--json");
            return commands::emit(json, Err(one_line(&e.to_string())));
        }
    };
    match &cli.command {
        Command::Model(a) => commands::emit(a.json, commands::model::run(a)),
        Command::Kinematics(a) => commands::emit(a.json, commands::kinematics::run(a)),
    }
}

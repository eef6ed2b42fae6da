//! `host-sim`: see the library crate for the commands.

fn main() -> std::process::ExitCode {
    host_sim::cli::main()
}

//! `host-sim`: see the library crate for the commands.
#![forbid(unsafe_code)]

fn main() -> std::process::ExitCode {
    host_sim::cli::main()
}

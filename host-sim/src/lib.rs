//! host-sim as a library: the subcommands and the model-file loader, so that the binary
//! stays a thin clap front end and tests can call the same code.

pub mod commands;
pub mod model_file;

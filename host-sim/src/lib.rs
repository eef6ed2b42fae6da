//! # host-sim
//!
//! The host simulator of spacearm: a thin command line over library code (ripgrep-style).
//! [`cli`] parses arguments and dispatches; each command in [`commands`] does its work
//! through [`planner`] (grids and runs), [`scene_file`] (TOML scenes) and [`model_file`]
//! (the robot model), within the bounds of [`limits`], and returns a report that
//! [`output`] prints and files that [`files`] writes whole or not at all. Every named option
//! value (algorithm, kernel, heuristic, preset) is the core's ([`choice`]). The JSON printed
//! with `--json` is an interface (SPEC §7).
#![forbid(unsafe_code)]

pub mod armplan;
pub mod choice;
pub mod cli;
pub mod commands;
pub mod convergence;
pub mod error;
pub mod exact;
pub mod files;
pub mod limits;
pub mod model_file;
pub mod output;
pub mod planner;
pub mod plot;
pub mod scene_file;
pub mod scene_motion;
pub mod simulate;
pub mod stats;
pub mod table;
pub mod tracking;

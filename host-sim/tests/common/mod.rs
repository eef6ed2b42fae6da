//! Helpers shared by the plot tests that run the real binary.
#![allow(dead_code)] // each test file uses a subset

use std::path::Path;
use std::process::{Command, Output};

/// The paper scene file, as an argument.
pub fn paper() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes/paper.toml")
        .display()
        .to_string()
}

/// Runs `host-sim` with `args`.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_host-sim"))
        .args(args)
        .output()
        .expect("run host-sim")
}

/// Number of `<tag ...>` elements whose attributes contain `attr`.
pub fn count(svg: &str, tag: &str, attr: &str) -> usize {
    svg.split(&format!("<{tag} "))
        .skip(1)
        .filter(|rest| rest.split('>').next().is_some_and(|a| a.contains(attr)))
        .count()
}

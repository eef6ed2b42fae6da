//! The bounds every command checks before it starts (issue 16): no single argument or file
//! may make a command run for hours or fill the memory. A command over a bound is refused
//! with exit code 2 and one line naming the bound and what to change.
//!
//! The figures quoted are from the development machine (release build); see
//! `docs/robustness.md` for the commands that measured them.

use crate::error::CliError;
use crate::planner::Prepared;
use spacearm_core::colony::ColonyConfig;
use spacearm_core::frame::Frame;
use spacearm_core::scene::Scene;

/// Largest scene or model file read (1 MiB). A scene holds at most 16 obstacles of 16
/// vertices (a few kilobytes); the TOML parser needs about 80 times a file's size in memory,
/// so 1 MiB costs about 90 MB and 0.3 s, where 30 MB cost 2.4 GB.
pub const MAX_INPUT_BYTES: u64 = 1 << 20;

/// Largest golden file read (8 MiB): `verify --seeds 1000` writes about 0.6 MB per scene.
pub const MAX_GOLDEN_BYTES: u64 = 8 << 20;

/// Most scene files `verify` takes from one directory.
pub const MAX_SCENES: usize = 256;

/// Most control periods one `track` run records (about 17 times the paper scene's 5,703 at
/// the default settings). Each sample is about 0.5 kB in memory and a CSV row about 0.7 kB.
pub const MAX_TRACK_SAMPLES: u64 = 100_000;

/// Most base integrations (samples × `--substeps`) of one `track` run.
pub const MAX_TRACK_SUBSTEPS: u64 = 2_000_000;

/// Most colony candidate evaluations (ants × iterations × moves × window offsets, summed
/// over every run) one command may ask for: about 2.5 minutes of one core at the paper
/// scene's rate (1.96 million per 3 ms run). `bench --runs 10000` on the paper scene asks for
/// 4e10.
pub const MAX_CANDIDATES: f64 = 1e11;

/// Candidate evaluations of one colony run with `config` on the grid of `scene`.
pub fn candidates_per_run(scene: &Scene, config: &ColonyConfig) -> f64 {
    // A scene that passed validation always has a frame; 0 moves if not.
    let moves = Frame::new(scene.params()).map_or(0, |f| f.dims()[0].saturating_sub(1));
    let w = scene.params().window;
    let offsets = (2.0 * f64::from(w[0]) + 1.0) * (2.0 * f64::from(w[1]) + 1.0);
    f64::from(config.ants) * f64::from(config.iterations) * f64::from(moves) * offsets
}

/// Refuses `runs` colony runs per configuration of `configs` on `p` when together they
/// would evaluate more than [`MAX_CANDIDATES`] candidates; `what` names the option to lower.
pub fn check_colony_work<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
    configs: &[ColonyConfig],
    runs: u64,
    what: &str,
) -> Result<(), CliError> {
    let per_round: f64 = configs
        .iter()
        .map(|c| candidates_per_run(&p.file.scene, c))
        .sum();
    check_candidates(
        per_round * runs as f64,
        &p.file.path.display().to_string(),
        what,
    )
}

/// Refuses a command whose colony runs would evaluate `total` candidates, more than
/// [`MAX_CANDIDATES`]; `subject` starts the message, `what` names the option to lower.
pub fn check_candidates(total: f64, subject: &str, what: &str) -> Result<(), CliError> {
    if total > MAX_CANDIDATES {
        return Err(CliError::input(format!(
            "{subject}: the runs would evaluate {total:.2e} colony candidates, more than the \
             {MAX_CANDIDATES:.0e} allowed: lower {what}, or the scene's [aco] ants or iterations"
        )));
    }
    Ok(())
}

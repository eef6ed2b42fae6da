//! The arm colony's runs: the core's colony stepped under the arm score, every distinct
//! best path and the last iteration's ants kept as candidates.

use spacearm_core::colony::{ColonyError, Kernel};
use spacearm_core::params::Algorithm;

use super::HostArmCosts;
use crate::error::CliError;
use crate::planner::{Prepared, Request};

/// One arm colony run.
pub(super) struct ColonyRun {
    /// Distinct paths met (every best-so-far, then the last iteration's ants).
    pub met: Vec<Vec<u8>>,
    /// The best score after each iteration.
    pub history: Vec<f64>,
    /// The best path's iteration.
    pub best_iteration: u32,
    /// The run's own result: its best-scored path at the end (what the firmware's
    /// `PLAN … objective=arm` line reports), empty if it found none.
    pub best: Vec<u8>,
}

type ArmColonyOf<K> = spacearm_core::colony::Colony<
    K,
    { spacearm_core::reference::HOST_POINTS },
    { spacearm_core::reference::HOST_MOVES },
    { spacearm_core::reference::HOST_ANTS },
    { spacearm_core::reference::HOST_ITERATIONS },
>;

/// The arm colony's run: every distinct best path (after each iteration) and the last
/// iteration's ants, the history and the best path's iteration.
pub(super) fn arm_colony<K: Kernel>(
    p: &Prepared,
    method: Algorithm,
    req: &Request,
    costs: &HostArmCosts,
) -> Result<ColonyRun, CliError> {
    let mut colony = Box::new(ArmColonyOf::<K>::new());
    let mut config = req.config;
    config.algorithm = method;
    let bad = |e: ColonyError| CliError::input(format!("{}: {e}", p.file.path.display()));
    colony.start(&p.grid, &config, req.seed).map_err(bad)?;
    let mut met: Vec<Vec<u8>> = Vec::new();
    loop {
        let progress = colony.step_arm(&p.grid, costs).map_err(bad)?;
        if let Some(b) = colony.best() {
            if !met.iter().any(|m| m == b.moves) {
                met.push(b.moves.to_vec());
            }
        }
        if progress.done {
            break;
        }
    }
    for a in colony.ant_paths() {
        if !met.iter().any(|m| m == a) {
            met.push(a.to_vec());
        }
    }
    Ok(ColonyRun {
        best: colony.best().map_or_else(Vec::new, |b| b.moves.to_vec()),
        best_iteration: colony.best().map_or(0, |b| b.iteration),
        history: colony.history().to_vec(),
        met,
    })
}

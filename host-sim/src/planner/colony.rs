//! One colony run on a prepared scene: the run loop, its progress and its population.

use super::*;

/// What a colony run gives besides the wall time.
pub(super) struct ColonyRun {
    pub(super) path: HostPath,
    pub(super) best_iteration: u32,
    pub(super) history: Vec<f64>,
    pub(super) iterations: u32,
    pub(super) restarts: u32,
    pub(super) millis_to_best: Option<f64>,
}

type HostColonyOf<K, const P: usize> = spacearm_core::colony::Colony<
    K,
    P,
    { spacearm_core::reference::HOST_MOVES },
    { spacearm_core::reference::HOST_ANTS },
    { spacearm_core::reference::HOST_ITERATIONS },
>;

/// Steps a colony to its end, timing the iteration that found the best path; returns the
/// run and when it started (after the colony's storage was allocated).
pub(super) fn colony_run<
    K: Kernel,
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
    method: Algorithm,
    req: &Request,
    population: Option<&mut Vec<Vec<u8>>>,
) -> Result<(ColonyRun, Instant), CliError>
where
    HostColonyOf<K, P>: Send,
{
    // 0.3 MB on a HostGrid, 4-8 MB on a LargeGrid: on the heap, not on a rayon worker's
    // stack.
    let mut colony = boxed(HostColonyOf::<K, P>::new)?;
    let t = Instant::now();
    let mut config = req.config;
    config.algorithm = method;
    let bad = |e: spacearm_core::colony::ColonyError| {
        CliError::input(format!("{}: {e}", p.file.path.display()))
    };
    colony.start(&p.grid, &config, req.seed).map_err(bad)?;
    let mut millis_to_best = None;
    let mut epochs: Vec<Vec<u8>> = Vec::new();
    loop {
        let progress = colony.step(&p.grid).map_err(bad)?;
        let found = colony.best().map(|b| b.iteration + 1) == Some(progress.iteration);
        if found {
            millis_to_best = Some(t.elapsed().as_secs_f64() * 1e3);
        }
        if population.is_some() {
            collect_epoch_best(&colony, &p.grid, &mut epochs);
        }
        if progress.done {
            break;
        }
    }
    let best = colony
        .best()
        .ok_or_else(|| CliError::internal("a finished run has no best path"))?;
    let best_iteration = best.iteration;
    let path: HostPath = colony
        .best_path(&p.grid)
        .ok_or_else(|| CliError::internal("the best path is not a valid grid path"))?;
    if let Some(pop) = population {
        pop.clear();
        pop.push(best.moves.to_vec());
        pop.extend(epochs);
        pop.extend(colony.ant_paths().map(<[u8]>::to_vec));
    }
    let run = ColonyRun {
        path,
        best_iteration,
        history: colony.history().to_vec(),
        iterations: colony.history().len() as u32,
        restarts: colony.restarts(),
        millis_to_best,
    };
    Ok((run, t))
}

/// Keeps the best path of each pheromone epoch (the colony's distinct best paths across
/// reinitialisations): the current epoch's best replaces the last entry while the epoch
/// lasts, and a new epoch starts a new entry.
fn collect_epoch_best<
    K: Kernel,
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    colony: &HostColonyOf<K, P>,
    grid: &Grid<P, L, W, S, B>,
    epochs: &mut Vec<Vec<u8>>,
) {
    let Some(e) = colony.epoch_best(grid) else {
        return;
    };
    let epoch = colony.restarts() as usize;
    if epochs.len() <= epoch {
        epochs.push(e.moves.to_vec());
    } else if let Some(last) = epochs.last_mut() {
        last.clear();
        last.extend_from_slice(e.moves);
    }
}

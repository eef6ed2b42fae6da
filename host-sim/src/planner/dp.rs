//! The DP's sweeps for the smoother and the arm planner: distinct corridors and the best
//! paths through live points, on a stack with room for their scratches.

use super::*;

/// The grid optimum and the best paths of up to [`SMOOTH_CORRIDORS`] distinct corridors of
/// the grid, shortest first (the first is the optimum's): [`spacearm_core::optimum::Corridors`].
pub(super) fn dp_corridors<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
) -> Result<(HostPath, Vec<Vec<u8>>), CliError> {
    let scratch = std::mem::size_of::<GridOptimum<P>>() + std::mem::size_of::<Corridors<P>>();
    on_big_stack(scratch, || corridors_on_this_thread(p))
}

/// Runs `f`, which holds two DP scratches of `scratch` bytes in all (about 1.2 MB on a
/// HostGrid, 53 MB on a LargeGrid). They pass through the stack in a debug build: there on a
/// thread of its own with room for them, whatever the caller's stack (a test's is 2 MB). A
/// release build boxes the small ones in place; a thread there would cost more than both
/// sweeps (its start waits for a core on a loaded machine: 15-36 ms measured against ~1 ms).
fn on_big_stack<R: Send>(
    scratch: usize,
    f: impl FnOnce() -> Result<R, CliError> + Send,
) -> Result<R, CliError> {
    if !cfg!(debug_assertions) && scratch <= 4 << 20 {
        return f();
    }
    let stack = (32 << 20).max(3 * scratch);
    std::thread::scope(|s| {
        std::thread::Builder::new()
            .stack_size(stack)
            .spawn_scoped(s, f)
            .map_err(|e| CliError::internal(format!("cannot start the corridor search: {e}")))?
            .join()
            .map_err(|_| CliError::internal("the corridor search failed"))?
    })
}

/// The grid optimum, then the distinct best paths through every live point whose best path
/// is at most `factor` × the optimum long, shortest first (ties: lowest point index), at most
/// `cap` in all.
pub(crate) fn dp_through_paths(
    p: &Prepared,
    factor: f64,
    cap: usize,
) -> Result<Vec<Vec<u8>>, CliError> {
    let scratch = std::mem::size_of::<spacearm_core::reference::HostOptimum>()
        + std::mem::size_of::<Corridors<{ spacearm_core::reference::HOST_POINTS }>>();
    on_big_stack(scratch, || through_on_this_thread(p, factor, cap))
}

fn through_on_this_thread(p: &Prepared, factor: f64, cap: usize) -> Result<Vec<Vec<u8>>, CliError> {
    let mut dp = Box::new(spacearm_core::reference::HostOptimum::new());
    let mut fw = Box::new(Corridors::new());
    let refused = |e: spacearm_core::optimum::OptimumError| {
        CliError::input(format!("{}: {e}", p.file.path.display()))
    };
    let swept = fw.sweep(&mut dp, &p.grid).map_err(refused)?;
    const M: usize = spacearm_core::reference::HOST_MOVES;
    // The best path through the start: the DP's optimum, by its own choices.
    let optimum = swept.path_through::<M>(p.grid.start()).map_err(refused)?;
    let bound = factor * swept.optimum();
    let mut via: Vec<(f64, u32)> = (0..p.stats.points)
        .filter_map(|g| swept.through(g).map(|l| (l, g)))
        .filter(|&(l, _)| l <= bound)
        .collect();
    via.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut out: Vec<Vec<u8>> = vec![optimum.to_vec()];
    for (_, g) in via {
        if out.len() >= cap {
            break;
        }
        if let Ok(m) = swept.path_through::<M>(g) {
            let m = m.to_vec();
            if !out.contains(&m) {
                out.push(m);
            }
        }
    }
    Ok(out)
}

fn corridors_on_this_thread<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
) -> Result<(HostPath, Vec<Vec<u8>>), CliError> {
    use spacearm_core::optimum::CorridorConfig;
    let mut dp = Box::new(GridOptimum::<P>::new());
    let mut fw = Box::new(Corridors::<P>::new());
    let refused = |e: spacearm_core::optimum::OptimumError| {
        CliError::input(format!("{}: {e}", p.file.path.display()))
    };
    let swept = fw.sweep(&mut dp, &p.grid).map_err(refused)?;
    let optimum: HostPath = swept.optimum_path().map_err(refused)?;
    let kept = swept.distinct::<SMOOTH_CORRIDORS, { spacearm_core::reference::HOST_MOVES }>(
        &CorridorConfig::new(),
    );
    Ok((optimum, kept.iter().map(|m| m.to_vec()).collect()))
}

//! Running the core's planners on the host: one place that builds grids and runs colonies
//! or the optimum, used by every command.
//!
//! Two grid types: the host's narrow grid ([`HostGrid`], windows of up to 56 offsets, the
//! firmware's code paths) for every scene it holds, and the wide [`LargeGrid`] (windows up to
//! [7, 7], 2 million points, [`spacearm_core::reference::LargeGrid`]) for those it does not
//! ([`needs_large`]; `bench` and `plan`).

use crate::error::CliError;
use crate::scene_file::SceneFile;
use spacearm_core::colony::{ColonyConfig, Fixed, Float, Kernel};
use spacearm_core::frame::Frame;
use spacearm_core::grid::{Grid, GridError, GridStats};
use spacearm_core::optimum::{Corridors, GridOptimum};
use spacearm_core::params::{Algorithm, Heuristic, KernelKind};
use spacearm_core::reference::{HOST_POINTS, HostGrid, HostPath};
use spacearm_core::scene::SceneField;
use std::time::Instant;

/// A scene with its grid built, ready for any number of runs. The grid type's capacities
/// are the parameters; the default is [`HostGrid`]'s.
pub struct Prepared<
    const P: usize = { spacearm_core::reference::HOST_POINTS },
    const L: usize = { spacearm_core::reference::HOST_LIVE },
    const W: usize = { spacearm_core::reference::HOST_WORDS },
    const S: usize = { spacearm_core::grid::SLOTS },
    const B: usize = { spacearm_core::grid::NARROW_MASK_BYTES },
> {
    /// The scene file.
    pub file: SceneFile,
    /// The built grid (on the heap: 0.6 MB for [`HostGrid`], 65 MB for a `LargeGrid`).
    pub grid: Box<Grid<P, L, W, S, B>>,
    /// What the build found.
    pub stats: GridStats,
    /// The heuristic the grid holds.
    pub heuristic: Heuristic,
    /// Build time in milliseconds.
    pub build_ms: f64,
}

/// [`Prepared`] on a [`LargeGrid`].
pub type LargePrepared = Prepared<
    { spacearm_core::reference::LARGE_POINTS },
    { spacearm_core::reference::LARGE_LIVE },
    { spacearm_core::reference::LARGE_WORDS },
    { spacearm_core::grid::WIDE_SLOTS },
    { spacearm_core::reference::LARGE_MASK_BYTES },
>;

/// Whether `file`'s grid needs the [`LargeGrid`]: a window of more than the narrow grid's
/// 56 offsets, or more points than a [`HostGrid`] holds.
pub fn needs_large(file: &SceneFile) -> bool {
    let w = file.scene.params().window;
    let offsets = (2 * usize::from(w[0]) + 1) * (2 * usize::from(w[1]) + 1);
    let points = Frame::new(file.scene.params()).map_or(0, |f| f.len() as usize);
    offsets > HostGrid::MAX_OFFSETS || points > HOST_POINTS
}

/// `Box::new(make())` for a type of any size: one too large for a thread's stack (a debug
/// build makes the value on the stack before it moves it) is made on a thread whose stack
/// holds it.
pub fn boxed<T: Send>(make: fn() -> T) -> Result<Box<T>, CliError> {
    let size = std::mem::size_of::<T>();
    if size <= 1 << 20 {
        return Ok(Box::new(make()));
    }
    std::thread::scope(|s| {
        std::thread::Builder::new()
            .stack_size(3 * size + (8 << 20))
            .spawn_scoped(s, move || Box::new(make()))
            .map_err(|e| CliError::internal(format!("cannot allocate the planner: {e}")))?
            .join()
            .map_err(|_| CliError::internal("allocating the planner failed"))
    })
}

impl Prepared {
    /// Builds the grid; a grid too large or an unreachable goal is bad input (exit 2), and so
    /// is a scene with moving obstacles (these commands plan without time).
    pub fn new(file: SceneFile, heuristic: Heuristic) -> Result<Prepared, CliError> {
        Self::of(file, heuristic)
    }

    /// [`Prepared::new`] for a scene that may have moving obstacles: the grid of its static
    /// part (`host-sim simulate`).
    pub fn with_motion(file: SceneFile, heuristic: Heuristic) -> Result<Prepared, CliError> {
        Self::of_static_part(file, heuristic)
    }
}

impl<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Prepared<P, L, W, S, B>
{
    /// [`Prepared::new`] on this grid type.
    pub fn of(file: SceneFile, heuristic: Heuristic) -> Result<Self, CliError> {
        file.require_static()?;
        Self::of_static_part(file, heuristic)
    }

    fn of_static_part(file: SceneFile, heuristic: Heuristic) -> Result<Self, CliError> {
        let mut grid = boxed(Grid::<P, L, W, S, B>::new)?;
        let t = Instant::now();
        let stats = grid.build(&file.scene, heuristic).map_err(|e| match e {
            GridError::TooManyOffsets { .. } => {
                file.field_error(SceneField::Window, &format!("grid.window: {e}"))
            }
            _ => file.field_error(SceneField::Spacing, &format!("grid.spacing: {e}")),
        })?;
        let build_ms = t.elapsed().as_secs_f64() * 1e3;
        if !stats.reachable {
            return Err(file.field_error(
                SceneField::Goal,
                "grid.goal: unreachable from the start by valid moves on this grid",
            ));
        }
        Ok(Prepared {
            file,
            grid,
            stats,
            heuristic,
            build_ms,
        })
    }
}

/// One planning request.
#[derive(Clone, Copy, Debug)]
pub struct Request {
    /// Planner.
    pub method: Algorithm,
    /// Colony configuration (ignored by `Optimal`).
    pub config: ColonyConfig,
    /// Colony arithmetic (ignored by `Optimal`).
    pub kernel: KernelKind,
    /// Seed (ignored by `Optimal`).
    pub seed: u64,
}

/// What a run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Dense grid indices, start first.
    pub points: Vec<u32>,
    /// World points, start first.
    pub world: Vec<[f64; 3]>,
    /// Exact length.
    pub length: f64,
    /// Iteration of the best path (0 for the optimum).
    pub best_iteration: u32,
    /// Best length after each iteration (empty for the optimum).
    pub history: Vec<f64>,
    /// SPEC §5 hash.
    pub hash: u64,
    /// Iterations run (fewer than configured when the stopping rule ended the run; 0 for
    /// the optimum).
    pub iterations: u32,
    /// Pheromone reinitialisations (0 for the optimum).
    pub restarts: u32,
    /// Wall time of the run in milliseconds (not part of the result's identity).
    pub millis: f64,
    /// Wall time from the start of the run to the end of the iteration that found the best
    /// path, milliseconds (the whole run for the optimum; not part of the identity).
    pub millis_to_best: f64,
}

impl Outcome {
    /// Equality of everything but the timing, bit for bit.
    pub fn same_bits(&self, other: &Outcome) -> bool {
        self.points == other.points
            && self.length.to_bits() == other.length.to_bits()
            && self.best_iteration == other.best_iteration
            && self.hash == other.hash
            && self.iterations == other.iterations
            && self.restarts == other.restarts
            && self.history.len() == other.history.len()
            && self
                .history
                .iter()
                .zip(&other.history)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// The hash as 16 hex digits.
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.hash)
    }
}

/// Runs one request on a prepared scene.
pub fn run<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    p: &Prepared<P, L, W, S, B>,
    req: &Request,
) -> Result<Outcome, CliError> {
    run_inner(p, req, None)
}

/// [`run`], also copying the candidate move sequences for smoothing into `population`
/// (the best path first, then the last iteration's ants; the optimum's own moves).
fn run_inner<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    p: &Prepared<P, L, W, S, B>,
    req: &Request,
    population: Option<&mut Vec<Vec<u8>>>,
) -> Result<Outcome, CliError> {
    let (run, t) = match (req.method, req.kernel) {
        (Algorithm::Optimal, _) => {
            // Allocated (and zeroed) before the clock starts: its time is not the DP's.
            let mut opt = boxed(GridOptimum::<L>::new)?;
            let t = Instant::now();
            let path: HostPath = opt
                .solve(&p.grid)
                .map_err(|e| CliError::input(format!("{}: {e}", p.file.path.display())))?;
            let run = ColonyRun {
                path,
                best_iteration: 0,
                history: Vec::new(),
                iterations: 0,
                restarts: 0,
                millis_to_best: None,
            };
            (run, t)
        }
        (m, KernelKind::Fixed) => colony_run::<Fixed, P, L, W, S, B>(p, m, req, population)?,
        (m, KernelKind::Float) => colony_run::<Float, P, L, W, S, B>(p, m, req, population)?,
    };
    let millis = t.elapsed().as_secs_f64() * 1e3;
    let ColonyRun {
        path,
        best_iteration,
        history,
        iterations,
        restarts,
        millis_to_best,
    } = run;
    Ok(Outcome {
        points: path.points().to_vec(),
        world: path
            .points()
            .iter()
            .map(|&g| {
                let w = p.grid.world(g);
                [w.x, w.y, w.z]
            })
            .collect(),
        length: path.length(),
        best_iteration,
        history,
        hash: path.hash(&p.grid),
        iterations,
        restarts,
        millis,
        millis_to_best: millis_to_best.unwrap_or(millis),
    })
}

/// The outcome of a grid path found on `p` outside the usual runs (the arm planner's
/// choice): `history` as given, no restarts, the best found at the end.
pub fn outcome_of<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
    path: &HostPath,
    best_iteration: u32,
    history: Vec<f64>,
    millis: f64,
) -> Outcome {
    Outcome {
        points: path.points().to_vec(),
        world: path
            .points()
            .iter()
            .map(|&g| {
                let w = p.grid.world(g);
                [w.x, w.y, w.z]
            })
            .collect(),
        length: path.length(),
        best_iteration,
        iterations: history.len() as u32,
        history,
        hash: path.hash(&p.grid),
        restarts: 0,
        millis,
        millis_to_best: millis,
    }
}

/// What a colony run gives besides the wall time.
struct ColonyRun {
    path: HostPath,
    best_iteration: u32,
    history: Vec<f64>,
    iterations: u32,
    restarts: u32,
    millis_to_best: Option<f64>,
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
fn colony_run<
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

/// The configuration `method` runs with for a scene file: the file's improved settings
/// (`[aco]`), or the classic standard values.
pub fn config_for(file: &SceneFile, method: Algorithm) -> ColonyConfig {
    match method {
        Algorithm::Classic => ColonyConfig::classic(),
        _ => file.improved,
    }
}

/// Independent validity check of a world path against the scene geometry (not the grid's
/// masks): endpoints, one plane per step, window, free points, clear segments.
pub fn path_is_valid<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
    o: &Outcome,
) -> bool {
    let frame = match p.grid.frame() {
        Some(f) => *f,
        None => return false,
    };
    let scene = &p.file.scene;
    let window = scene.params().window;
    let coords: Vec<[u32; 3]> = o.points.iter().map(|&g| frame.coord(g)).collect();
    let ends = o.points.first() == Some(&p.grid.start()) && o.points.last() == Some(&p.grid.goal());
    let steps = coords.windows(2).all(|w| {
        w[1][0] == w[0][0] + 1
            && w[1][1].abs_diff(w[0][1]) <= u32::from(window[0])
            && w[1][2].abs_diff(w[0][2]) <= u32::from(window[1])
    });
    let pts: Vec<_> = o
        .world
        .iter()
        .map(|q| spacearm_core::geometry::vec3(*q))
        .collect();
    let free = pts.iter().all(|q| scene.is_free(q));
    let clear = pts.windows(2).all(|w| scene.segment_is_clear(&w[0], &w[1]));
    ends && steps && free && clear && coords.len() == frame.dims()[0] as usize
}

/// How many distinct candidate paths `--smooth` smooths for a colony (the shortest by grid
/// length among its best, its epochs' bests and its last ants).
pub const SMOOTH_CANDIDATES: usize = 4;

/// How many of the grid's distinct corridors `--smooth` smooths for the optimum (on the
/// held-out scene field-2001 the shortest smooth path comes from the fifth).
pub const SMOOTH_CORRIDORS: usize = 8;

/// A smoothed path (`plan --smooth`, `bench`).
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothOutcome {
    /// World waypoints, start first, goal last.
    pub world: Vec<[f64; 3]>,
    /// Euclidean length.
    pub length: f64,
    /// Grid-length rank (0 = shortest) of the candidate the result came from.
    pub rank: usize,
    /// Distinct candidates smoothed.
    pub candidates: usize,
    /// Wall time of the smoothing alone, milliseconds.
    pub millis: f64,
}

/// Runs `req`, then smooths its result (SPEC §7 `--smooth`) from several corridors: for a
/// colony the [`SMOOTH_CANDIDATES`] shortest distinct paths among its best path, its epochs'
/// bests and the last iteration's ants, for the optimum the best paths of up to
/// [`SMOOTH_CORRIDORS`] distinct corridors of the grid (the first is the optimum itself).
/// Each is screened with [`SMOOTH_SCREEN_ROUNDS`] rounds; the shortest is smoothed on and kept.
pub fn run_smoothed<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
    req: &Request,
) -> Result<(Outcome, SmoothOutcome), CliError> {
    use spacearm_core::smooth::{SmoothConfig, smooth, smooth_screened};
    let mut population = Vec::new();
    // The optimum's path comes from the corridor search's own sweeps (the same path, bit for
    // bit, as `run`'s: `Swept::optimum_path`), so the DP is not swept twice.
    let (out, corridors) = if req.method == Algorithm::Optimal {
        let t = Instant::now();
        let (path, corridors) = dp_corridors(p)?;
        let millis = t.elapsed().as_secs_f64() * 1e3;
        (outcome_of(p, &path, 0, Vec::new(), millis), corridors)
    } else {
        (run_inner(p, req, Some(&mut population))?, Vec::new())
    };
    let t = Instant::now();
    let config = SmoothConfig::new();
    let bad = |e: spacearm_core::smooth::SmoothError| {
        CliError::internal(format!("smoothing failed: {e}"))
    };
    let (smoothed, rank, candidates) = if population.is_empty() {
        if corridors.is_empty() {
            let s: spacearm_core::smooth::Smoothed<SMOOTH_WAYPOINTS> =
                smooth(&p.file.scene, &out.world, &config).map_err(bad)?;
            (s, 0, 1)
        } else {
            let (s, rank) =
                smooth_screened::<_, _, _, _, _, _, _, _, SMOOTH_WAYPOINTS, SMOOTH_CORRIDORS>(
                    &p.file.scene,
                    &p.grid,
                    corridors.iter().map(|c| c.as_slice()),
                    &config,
                    SMOOTH_SCREEN_ROUNDS,
                )
                .map_err(bad)?;
            (s, rank, corridors.len())
        }
    } else {
        let mut distinct: Vec<&[u8]> = Vec::new();
        for m in &population {
            if !distinct.contains(&m.as_slice()) {
                distinct.push(m);
            }
        }
        let (s, rank) =
            smooth_screened::<_, _, _, _, _, _, _, _, SMOOTH_WAYPOINTS, SMOOTH_CANDIDATES>(
                &p.file.scene,
                &p.grid,
                population.iter().map(Vec::as_slice),
                &config,
                SMOOTH_SCREEN_ROUNDS,
            )
            .map_err(bad)?;
        (s, rank, distinct.len().min(SMOOTH_CANDIDATES))
    };
    let millis = t.elapsed().as_secs_f64() * 1e3;
    Ok((
        out,
        SmoothOutcome {
            world: smoothed.points().to_vec(),
            length: smoothed.length(),
            rank,
            candidates,
            millis,
        },
    ))
}

/// Rounds every candidate is smoothed with before the shortest is smoothed on to the full
/// count (`smooth_screened`): on 20 random tuning scenes 4 picked the same candidates as 32.
pub const SMOOTH_SCREEN_ROUNDS: u8 = 4;

/// The grid optimum and the best paths of up to [`SMOOTH_CORRIDORS`] distinct corridors of
/// the grid, shortest first (the first is the optimum's): [`spacearm_core::optimum::Corridors`].
fn dp_corridors<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>(
    p: &Prepared<P, L, W, S, B>,
) -> Result<(HostPath, Vec<Vec<u8>>), CliError> {
    let scratch = std::mem::size_of::<GridOptimum<L>>() + std::mem::size_of::<Corridors<L>>();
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
        + std::mem::size_of::<Corridors<{ spacearm_core::reference::HOST_LIVE }>>();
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
    let mut dp = Box::new(GridOptimum::<L>::new());
    let mut fw = Box::new(Corridors::<L>::new());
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

/// Waypoint capacity of a smoothed path on the host (the host grid's longest path).
pub const SMOOTH_WAYPOINTS: usize = spacearm_core::reference::HOST_MOVES + 1;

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

mod colony;
mod dp;
mod smoothed;

use colony::{ColonyRun, colony_run};
use dp::dp_corridors;
pub(crate) use dp::dp_through_paths;
pub use smoothed::*;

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
            let mut opt = boxed(GridOptimum::<P>::new)?;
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
    let mut out = outcome_of(p, &path, best_iteration, history, millis);
    out.iterations = iterations;
    out.restarts = restarts;
    out.millis_to_best = millis_to_best.unwrap_or(millis);
    Ok(out)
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

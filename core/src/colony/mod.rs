//! Colony layer: the improved ant colony (SPEC §3) and the classic Ant System (SPEC §4).
//!
//! A [`Colony`] owns its pheromone array and ant paths (capacity in the type, `const fn
//! new()` so it can be a `static`) and borrows the [`Grid`] on each call, smoltcp-style:
//! [`Colony::start`] validates once, [`Colony::step`] runs exactly one iteration (all ants,
//! then the pheromone update: bounded work per call), and the best path so far is always
//! readable. [`Colony::run`] steps to the end.
//!
//! Under the arm objective ([`ArmCosts`], [`Colony::step_arm`]) the same walks are ranked and
//! rewarded by the arm score: length + the caller's per-point costs + the composed predicted
//! base rotation (`arm.rs`).
//!
//! Capacities: `P` grid points (as the grid), `N` moves per path (planes − 1), `A` ants,
//! `I` iterations of history. The arithmetic is the [`Kernel`] parameter: [`Fixed`] for
//! flight, [`Float`] as the reference.

mod argmax;
mod arm;
mod candidates;
mod config;
mod detour;
mod error;
mod iteration;
mod kernel;
mod pheromone;
#[cfg(feature = "reference-walk")]
mod reference_walk;
mod restart;
mod targets;
mod timed;
mod timed_iteration;
#[cfg(test)]
mod timed_tests;
#[cfg(test)]
mod tuned_tests;
mod walk;
mod wheel;
mod wide;

pub use crate::params::{Algorithm, Preset};
pub use arm::{ArmCosts, ArmCostsError, angle as rotation_angle, compose as compose_rotation};
pub use config::{ColonyConfig, ConfigError, MIN_TAU_RATIO, PHEROMONE_SCALE};
pub use error::{Best, ColonyError, Progress};
pub use kernel::{Fixed, Float, Kernel, Prepared};
#[cfg(feature = "reference-walk")]
pub use reference_walk::{
    Census, PlainArithmetic, PlainFixed, PlainFloat, detour_x, first_max, linear_roulette,
};
pub use timed::{HOLDS, TimedAnts, TimedConfig};

use crate::grid::{Grid, Heuristic};
use crate::path::{GridPath, exact_length};
use iteration::Begun;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro128PlusPlus;

/// The narrow grid's table slots and mask bytes: the arm and timed walks run on narrow
/// grids only and name them in their turbofish.
const NS: usize = crate::grid::SLOTS;
const NB: usize = crate::grid::NARROW_MASK_BYTES;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Idle,
    Running,
    Done,
}

/// An ant colony over a grid of `P` points, with paths of up to `N` moves, `A` ants and `I`
/// iterations, in the arithmetic of `K`.
#[derive(Clone, Debug)]
pub struct Colony<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize> {
    tau: [K::Tau; P],
    paths: [[u8; N]; A],
    lens: [K::Length; A],
    best_moves: [u8; N],
    best_len: K::Length,
    best_exact: f64,
    best_iter: u32,
    has_best: bool,
    /// The best path since the last (re)initialisation of the pheromone (an *epoch*): what
    /// the global update reinforces. Without reinitialisation it is the run's best.
    epoch_moves: [u8; N],
    epoch_len: K::Length,
    epoch_iter: u32,
    has_epoch: bool,
    /// Reinitialisations so far in this run.
    restarts: u32,
    history: [f64; I],
    iter: u32,
    moves: usize,
    points: u32,
    config: ColonyConfig,
    consts: K::Consts,
    literal: bool,
    heuristic: Heuristic,
    consts_beta_one: bool,
    q0_threshold: u64,
    rng: Option<Xoshiro128PlusPlus>,
    generation: u32,
    state: State,
    /// Whether `step` walks by the reference (only during [`Colony::reference_step`]).
    #[cfg(feature = "reference-walk")]
    reference: bool,
    /// The reference's decisions so far ([`Colony::take_census`]).
    #[cfg(feature = "reference-walk")]
    census: reference_walk::Census,
}

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// An idle colony; `const` so it can be a `static`, and all-zero bytes so that a
    /// `static` lands in `.bss` rather than in flash.
    pub const fn new() -> Self {
        Colony {
            tau: [K::TAU_ZERO; P],
            paths: [[0; N]; A],
            lens: [K::LEN_ZERO; A],
            best_moves: [0; N],
            best_len: K::LEN_ZERO,
            best_exact: 0.0,
            best_iter: 0,
            has_best: false,
            epoch_moves: [0; N],
            epoch_len: K::LEN_ZERO,
            epoch_iter: 0,
            has_epoch: false,
            restarts: 0,
            history: [0.0; I],
            iter: 0,
            moves: 0,
            points: 0,
            config: ColonyConfig::IDLE,
            consts: K::CONSTS_ZERO,
            literal: false,
            heuristic: Heuristic::Ratio,
            consts_beta_one: false,
            q0_threshold: 0,
            rng: None,
            generation: 0,
            state: State::Idle,
            #[cfg(feature = "reference-walk")]
            reference: false,
            #[cfg(feature = "reference-walk")]
            census: reference_walk::Census::ZERO,
        }
    }

    /// Bytes of RAM this colony type occupies.
    pub const fn memory_bytes() -> usize {
        core::mem::size_of::<Self>()
    }

    /// Validates the configuration against the grid and the capacities, seeds the random
    /// source (`Xoshiro128PlusPlus::seed_from_u64(seed)`) and resets the pheromone.
    pub fn start<const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        config: &ColonyConfig,
        seed: u64,
    ) -> Result<(), ColonyError> {
        self.state = State::Idle;
        config.validate().map_err(ColonyError::Config)?;
        let frame = grid.frame().ok_or(ColonyError::GridNotBuilt)?;
        let straight = (frame.world(frame.goal()) - frame.world(frame.start())).norm();
        config.check_scale(straight).map_err(ColonyError::Config)?;
        if !grid.is_reachable() {
            return Err(ColonyError::Unreachable);
        }
        if usize::from(config.ants) > A {
            return Err(ColonyError::TooManyAnts);
        }
        if usize::from(config.iterations) > I {
            return Err(ColonyError::TooManyIterations);
        }
        let moves = frame.dims()[0] as usize - 1;
        if moves > N || frame.len() as usize > P {
            return Err(ColonyError::GridTooLarge);
        }
        self.consts = K::prepare(config, straight, grid.offsets());
        let tau0 = K::tau0(&self.consts);
        self.tau.iter_mut().for_each(|t| *t = tau0);
        self.config = *config;
        self.moves = moves;
        self.points = frame.len();
        self.literal = grid.heuristic() == Heuristic::Product;
        self.heuristic = grid.heuristic();
        self.consts_beta_one = config.beta == 1;
        self.q0_threshold = libm::round(config.q0 * 4_294_967_296.0) as u64;
        self.rng = Some(Xoshiro128PlusPlus::seed_from_u64(seed));
        self.generation = grid.generation();
        self.reset_run();
        Ok(())
    }

    /// Runs one iteration: every ant walks start to goal, then the pheromone update.
    pub fn step<const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Result<Progress, ColonyError> {
        let mut rng = match self.begin_iteration(grid)? {
            Begun::Finished(progress) => return Ok(progress),
            Begun::Walk(rng) => rng,
        };
        #[cfg(not(feature = "reference-walk"))]
        let walked = self.walk_all(grid, &mut rng);
        #[cfg(feature = "reference-walk")]
        let walked = if self.reference && Grid::<P, L, W, S, B>::NARROW {
            self.reference_walk_all(grid, &mut rng)
        } else {
            self.walk_all(grid, &mut rng)
        };
        self.rng = Some(rng);
        walked?;
        self.update_pheromone(grid);
        self.count_iteration();
        if self.state == State::Running {
            if self.converged() {
                self.state = State::Done;
            } else if self.stagnant() {
                self.reinitialise();
            }
        }
        Ok(self.progress())
    }

    /// Steps until the configured number of iterations is done, or the stopping rule
    /// ([`ColonyConfig::stop_after`]) ends the run.
    pub fn run<const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Result<Progress, ColonyError> {
        let mut last = self.step(grid)?;
        for _ in 1..self.config.iterations {
            if last.done {
                break;
            }
            last = self.step(grid)?;
        }
        Ok(last)
    }

    /// The best path so far (none before the first iteration).
    pub fn best(&self) -> Option<Best<'_>> {
        self.has_best.then(|| Best {
            moves: self.best_moves.get(..self.moves).unwrap_or(&[]),
            length: self.best_exact,
            iteration: self.best_iter,
        })
    }

    /// The best path so far as grid points; `M` must hold planes points.
    pub fn best_path<
        const M: usize,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Option<GridPath<M>> {
        GridPath::from_moves(grid, self.best()?.moves)
    }

    /// Best exact length after each completed iteration.
    pub fn history(&self) -> &[f64] {
        self.history.get(..self.iter as usize).unwrap_or(&[])
    }

    /// The configuration of the current run.
    pub fn config(&self) -> &ColonyConfig {
        &self.config
    }

    /// Whether the run is finished.
    pub fn is_done(&self) -> bool {
        self.state == State::Done
    }

    /// The best path since the last pheromone (re)initialisation, the one the global update
    /// reinforces (none right after a reinitialisation). Across reinitialisations these are
    /// the colony's distinct best paths, for post-processing such as smoothing.
    pub fn epoch_best<const L: usize, const W: usize, const S: usize, const B: usize>(
        &self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Option<Best<'_>> {
        let moves = self.epoch_moves.get(..self.moves).unwrap_or(&[]);
        self.has_epoch.then(|| Best {
            moves,
            length: exact_length(grid, moves),
            iteration: self.epoch_iter,
        })
    }

    /// Pheromone reinitialisations so far in this run ([`ColonyConfig::restart_after`]).
    pub fn restarts(&self) -> u32 {
        self.restarts
    }

    /// The move sequences of the latest iteration's ants, in ant order (empty before the
    /// first iteration). Read-only, for post-processing such as smoothing the best few
    /// distinct paths of the population (see [`crate::smooth`]).
    pub fn ant_paths(&self) -> impl Iterator<Item = &[u8]> + '_ {
        let ants = if self.iter == 0 {
            0
        } else {
            usize::from(self.config.ants).min(A)
        };
        self.paths
            .iter()
            .take(ants)
            .map(|p| p.get(..self.moves).unwrap_or(&[]))
    }

    fn progress(&self) -> Progress {
        Progress {
            iteration: self.iter,
            done: self.state == State::Done,
            best_length: self.best_exact,
        }
    }

    /// Records ant `a`'s path as the epoch's best when it is strictly shorter than that, and
    /// as the run's best when it is strictly shorter than that too.
    fn offer_best<const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        a: usize,
    ) {
        self.offer(a, |moves| exact_length(grid, moves));
    }

    /// [`Self::offer_best`] with the exact figure `exact` gives for the moves of a new best;
    /// returns whether the run's best changed. Inlined, so that the static run compiles as it
    /// did before the timed runs shared it.
    #[inline(always)]
    pub(super) fn offer(&mut self, a: usize, exact: impl FnOnce(&[u8]) -> f64) -> bool {
        let Some(&len) = self.lens.get(a) else {
            return false;
        };
        let shorter = |than: K::Length| len.partial_cmp(&than) == Some(core::cmp::Ordering::Less);
        // The run's best is never longer than the epoch's, so this also rules it out.
        if self.has_epoch && !shorter(self.epoch_len) {
            return false;
        }
        // One length for every slice below, so that the copies provably cannot mismatch
        // (`scripts/panic-check.sh`).
        let n = self.moves;
        let Some(src) = self.paths.get(a).and_then(|p| p.get(..n)) else {
            return false;
        };
        if let Some(dst) = self.epoch_moves.get_mut(..n) {
            dst.copy_from_slice(src);
        }
        self.epoch_len = len;
        self.epoch_iter = self.iter;
        self.has_epoch = true;
        if self.has_best && !shorter(self.best_len) {
            return false;
        }
        let Some(dst) = self.best_moves.get_mut(..n) else {
            return false;
        };
        dst.copy_from_slice(src);
        self.best_len = len;
        self.best_exact = exact(dst);
        self.best_iter = self.iter;
        self.has_best = true;
        true
    }
}

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize> Default
    for Colony<K, P, N, A, I>
{
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests;

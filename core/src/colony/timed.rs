//! The colonies in time, against moving obstacles (SPEC §8), from any live point and bucket.
//!
//! An ant of a timed run starts at rest at its origin at a bucket and carries its time: each
//! decision is the static decision (the same move rule, weights and pheromone) over the
//! moves of the point's mask that the [`Dynamic`] test finds safe when they depart now, so
//! the hot loop's weighing is untouched. A decision may hold first, for one of [`HOLDS`]
//! buckets: as exploration with probability `hold_share` (when that hold is safe and leaves
//! a safe move), and always when no move is safe now, taking the shortest hold that is safe
//! and unblocks a move. The holds of one path are bounded by `max_hold`. An ant that can
//! neither move nor hold safely is dropped from the iteration: it is never a best path and
//! deposits nothing (the pheromone of the points it passed keeps its local updates).
//!
//! An ant's fitness is its time from the plan's start to its arrival at the goal, as the
//! length the arm covers in that time at full speed (`t·v/1.875`), so that a plan without
//! holds and rests would weigh its length, and the pheromone scale is the static one. The
//! best path's exact figure ([`super::Best::length`]) is that time in seconds.
//!
//! A timed run starts cold ([`Colony::start_timed`]: pheromone reset) or warm
//! ([`Colony::restart_timed`]: pheromone, random stream and configuration kept, a new origin,
//! bucket and iteration count): the warm replan of the closed loop.

use super::walk::rule;
use super::wheel::Wheel;
use super::{Colony, ColonyConfig, ColonyError, Kernel, State};
use super::{NB, NS};
use crate::grid::Grid;
use crate::motion::{Dynamic, TimedPlan};
use rand_core::Rng;
use rand_xoshiro::Xoshiro128PlusPlus;

/// The holds a decision may take, in buckets (a quarter, half, one, two and four times a
/// straight move of one plane spacing: `motion::BUCKETS_PER_STEP` is 16).
pub const HOLDS: [u8; 5] = [4, 8, 16, 32, 64];

/// How a timed run holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedConfig {
    /// Probability of an exploratory hold at a decision, in [0, 1].
    pub hold_share: f64,
    /// Most buckets one path may hold in total.
    pub max_hold: u16,
}

impl TimedConfig {
    /// An exploratory hold at one decision in 20; at most 256 buckets (16 straight moves'
    /// time) of holds per path.
    pub const DEFAULT: TimedConfig = TimedConfig {
        hold_share: 0.05,
        max_hold: 256,
    };
}

impl Default for TimedConfig {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The per-ant state of a timed run that the static colony does not keep: origin, start
/// bucket, each ant's holds, which ants finished. Caller-owned, like the colony.
#[derive(Clone, Debug)]
pub struct TimedAnts<const A: usize, const N: usize> {
    pub(super) origin: u32,
    pub(super) start: u32,
    pub(super) holds: [[u8; N]; A],
    pub(super) best_holds: [u8; N],
    pub(super) finished: u64,
    pub(super) dropped: u32,
    hold_threshold: u32,
    max_hold: u32,
    /// The next ant of the iteration in progress (0: none in progress).
    pub(super) next: u8,
}

impl<const A: usize, const N: usize> TimedAnts<A, N> {
    const FITS: () = assert!(A <= 64, "a timed run has at most 64 ants");

    /// Empty; `const` so it can be a `static`.
    pub const fn new() -> Self {
        let () = Self::FITS;
        TimedAnts {
            origin: 0,
            start: 0,
            holds: [[0; N]; A],
            best_holds: [0; N],
            finished: 0,
            dropped: 0,
            hold_threshold: 0,
            max_hold: 0,
            next: 0,
        }
    }

    /// The origin of the current run.
    pub fn origin(&self) -> u32 {
        self.origin
    }

    /// The start bucket of the current run.
    pub fn start(&self) -> u32 {
        self.start
    }

    /// Ants dropped in the latest iteration.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    fn configure(&mut self, c: &TimedConfig) -> Result<(), ColonyError> {
        if !(0.0..=1.0).contains(&c.hold_share) {
            return Err(ColonyError::Holds);
        }
        let t = libm::round(c.hold_share * 4_294_967_296.0);
        self.hold_threshold = if t >= 4_294_967_295.0 {
            u32::MAX
        } else {
            t as u32
        };
        self.max_hold = u32::from(c.max_hold);
        Ok(())
    }
}

impl<const A: usize, const N: usize> Default for TimedAnts<A, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// Starts a cold timed run from `origin` at bucket `start`: [`Colony::start`] (configuration
    /// checks, seed, pheromone reset), then the run retargeted to the origin.
    #[allow(clippy::too_many_arguments)]
    pub fn start_timed<const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        config: &ColonyConfig,
        seed: u64,
        timed: &TimedConfig,
        ants: &mut TimedAnts<A, N>,
        origin: u32,
        start: u32,
    ) -> Result<(), ColonyError> {
        self.start(grid, config, seed)?;
        let r = ants
            .configure(timed)
            .and_then(|()| self.retarget(grid, ants, origin, start));
        if r.is_err() {
            self.state = State::Idle;
        }
        r
    }

    /// A warm replan: keeps the pheromone, the random stream and the configuration, and runs
    /// `iterations` iterations from `origin` at bucket `start`.
    pub fn restart_timed<const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        ants: &mut TimedAnts<A, N>,
        origin: u32,
        start: u32,
        iterations: u16,
    ) -> Result<(), ColonyError> {
        if self.state == State::Idle || self.rng.is_none() {
            return Err(ColonyError::NotStarted);
        }
        if grid.generation() != self.generation {
            self.state = State::Idle;
            return Err(ColonyError::GridChanged);
        }
        if iterations == 0 {
            return Err(ColonyError::Config(super::ConfigError::Iterations));
        }
        if usize::from(iterations) > I {
            return Err(ColonyError::TooManyIterations);
        }
        self.config.iterations = iterations;
        self.retarget(grid, ants, origin, start)
    }

    fn retarget<const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        ants: &mut TimedAnts<A, N>,
        origin: u32,
        start: u32,
    ) -> Result<(), ColonyError> {
        let frame = grid.frame().ok_or(ColonyError::GridNotBuilt)?;
        let plane = frame.coord(origin)[0];
        let planes = frame.dims()[0];
        if !grid.is_live(origin) || origin == grid.goal() || plane + 1 >= planes {
            return Err(ColonyError::Origin);
        }
        let moves = (planes - 1 - plane) as usize;
        if moves > N {
            return Err(ColonyError::Origin);
        }
        let straight = (grid.world(grid.goal()) - grid.world(origin)).norm();
        self.consts = K::prepare(&self.config, straight, grid.offsets());
        self.moves = moves;
        self.reset_run();
        ants.origin = origin;
        ants.start = start;
        ants.finished = 0;
        ants.dropped = 0;
        ants.next = 0;
        Ok(())
    }

    /// The best timed plan so far.
    pub fn best_timed<const M: usize>(&self, ants: &TimedAnts<A, N>) -> Option<TimedPlan<M>> {
        let best = self.best()?;
        let mut plan = TimedPlan::new(ants.origin, ants.start);
        for (&o, &h) in best.moves.iter().zip(ants.best_holds.iter()) {
            plan.push(u16::from(h), o)?;
        }
        Some(plan)
    }

    /// One ant's timed walk; `Some(arrival time)` at the goal, `None` when it was dropped.
    pub(super) fn walk_timed<
        D: Dynamic,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
        const RULE: u8,
    >(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        rng: &mut Xoshiro128PlusPlus,
        a: usize,
        wheel: &mut Wheel<K>,
        ants: &mut TimedAnts<A, N>,
    ) -> Result<Option<f64>, ColonyError> {
        let improved = RULE != rule::CLASSIC;
        let explore = dynamic.is_active() && ants.hold_threshold > 0;
        let timing = *dynamic.timing();
        let (mut at, mut k, mut held) = (ants.origin, ants.start, 0u32);
        let mut arrival = timing.at(k);
        for m in 0..self.moves {
            let statics = grid.mask(at);
            if statics == 0 {
                return Err(ColonyError::Stuck);
            }
            let mut hold = 0u32;
            if explore && rng.next_u32() < ants.hold_threshold {
                let pick = (rng.next_u32() % HOLDS.len() as u32) as usize;
                let j = u32::from(HOLDS.get(pick).copied().unwrap_or(HOLDS[0]));
                if held + j <= ants.max_hold && dynamic.hold_is_safe(grid, at, k, k + j) {
                    hold = j;
                }
            }
            let mut mask = dynamic.safe_moves(grid, at, k.saturating_add(hold), statics);
            if mask == 0 {
                for j in HOLDS.iter().map(|&j| u32::from(j)).filter(|&j| j > hold) {
                    if held + j > ants.max_hold || !dynamic.hold_is_safe(grid, at, k, k + j) {
                        break;
                    }
                    mask = dynamic.safe_moves(grid, at, k + j, statics);
                    if mask != 0 {
                        hold = j;
                        break;
                    }
                }
            }
            if mask == 0 {
                return Ok(None);
            }
            let o = if improved {
                self.choose_improved::<_, L, W, { NS }, { NB }, RULE>(grid, rng, at, mask, wheel)
            } else {
                self.choose_classic(grid, rng, at, mask, wheel)
            };
            if let Some(slot) = self.paths.get_mut(a).and_then(|p| p.get_mut(m)) {
                *slot = o as u8;
            }
            if let Some(slot) = ants.holds.get_mut(a).and_then(|p| p.get_mut(m)) {
                *slot = hold as u8;
            }
            held += hold;
            let leave = k.saturating_add(hold);
            arrival = timing.at(leave) + timing.duration(grid.offsets(), o);
            k = leave.saturating_add(timing.buckets(o));
            at = grid.target(at, o);
            if improved {
                if let Some(t) = self.tau.get_mut(at as usize) {
                    *t = K::local_update(&self.consts, *t);
                }
            }
        }
        Ok(Some(arrival))
    }
}

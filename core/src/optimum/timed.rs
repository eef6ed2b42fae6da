//! The time-expanded optimum: the earliest arrival at the goal against moving obstacles.
//!
//! A state is a live point and a bucket, "at rest at `g` from bucket `k`". From it the arm
//! may hold one bucket (to `(g, k + 1)`, if that rest is safe) or move by a feasible offset
//! whose unit is safe (to `(t, k + n(o))`, or into the goal at `k·Δ + T(o)`). Every plan whose
//! departures are on the bucket grid is a path of this graph, so a forward sweep bucket by
//! bucket over the reachable states, which stops once the buckets are later than the
//! earliest goal arrival found, is exact for that family: the least arrival time of any plan
//! with departures on the bucket grid within the horizon, with holds of any number of
//! buckets. The timed colonies plan in a subfamily (holds from `colony::HOLDS`), so this is
//! their yardstick. Reachability is one bit per state in caller-supplied words; the plan is
//! recovered by walking back from the goal through reached states, retesting each step.

use super::OptimumError;
use crate::grid::Grid;
use crate::motion::{Dynamic, TimedPlan};
use heapless::Vec;

/// Scratch of the time-expanded optimum: one bit per (live point, bucket of the horizon).
#[derive(Debug)]
pub struct TimedOptimum<'a> {
    bits: &'a mut [u32],
}

/// What the forward sweep found: the last unit into the goal.
#[derive(Clone, Copy)]
struct Finish {
    at: u32,
    k: u32,
    o: u8,
    arrival: f64,
}

impl<'a> TimedOptimum<'a> {
    /// Scratch in `bits` (see [`TimedOptimum::words_for`]).
    pub fn new(bits: &'a mut [u32]) -> Self {
        TimedOptimum { bits }
    }

    /// Words needed for `live` live points over `horizon` buckets.
    pub const fn words_for(live: usize, horizon: usize) -> usize {
        (live * horizon).div_ceil(32)
    }

    /// The earliest-arrival plan from `origin` at rest from bucket `start`, looking at most
    /// `horizon` buckets ahead, and its arrival time at the goal (s).
    pub fn solve<const P: usize, const L: usize, const W: usize, D: Dynamic, const N: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        origin: u32,
        start: u32,
        horizon: u32,
    ) -> Result<(TimedPlan<N>, f64), OptimumError> {
        let live = grid.stats().live;
        if grid.frame().is_none() {
            return Err(OptimumError::GridNotBuilt);
        }
        if !grid.is_live(origin) || origin == grid.goal() {
            return Err(OptimumError::Origin);
        }
        let need = Self::words_for(live as usize, horizon as usize);
        let bits = self
            .bits
            .get_mut(..need)
            .ok_or(OptimumError::ScratchTooSmall)?;
        bits.iter_mut().for_each(|w| *w = 0);
        let mut sweep = Sweep {
            grid,
            dynamic,
            bits,
            live,
            start,
            horizon,
        };
        sweep.set(origin, start);
        let finish = sweep.forward(origin)?;
        let plan = sweep.back(origin, finish)?;
        Ok((plan, finish.arrival))
    }
}

struct Sweep<'s, 'g, const P: usize, const L: usize, const W: usize, D> {
    grid: &'g Grid<P, L, W>,
    dynamic: &'g D,
    bits: &'s mut [u32],
    live: u32,
    start: u32,
    horizon: u32,
}

impl<const P: usize, const L: usize, const W: usize, D: Dynamic> Sweep<'_, '_, P, L, W, D> {
    fn slot(&self, g: u32, k: u32) -> Option<usize> {
        let r = self.grid.rank(g)?;
        let dk = k.checked_sub(self.start).filter(|d| *d < self.horizon)?;
        Some(dk as usize * self.live as usize + r as usize)
    }

    fn set(&mut self, g: u32, k: u32) {
        if let Some(i) = self.slot(g, k) {
            if let Some(w) = self.bits.get_mut(i / 32) {
                *w |= 1 << (i % 32);
            }
        }
    }

    fn reached(&self, g: u32, k: u32) -> bool {
        self.slot(g, k)
            .and_then(|i| self.bits.get(i / 32).map(|w| w >> (i % 32) & 1 == 1))
            .unwrap_or(false)
    }

    /// Buckets in time order, the reached states of each in dense order.
    fn forward(&mut self, origin: u32) -> Result<Finish, OptimumError> {
        let (grid, t) = (self.grid, *self.dynamic.timing());
        let frame = grid.frame().ok_or(OptimumError::GridNotBuilt)?;
        let first = frame.plane_range(frame.coord(origin)[0]).start;
        let goal = grid.goal();
        let mut best: Option<Finish> = None;
        for k in self.start..self.start.saturating_add(self.horizon) {
            if best.is_some_and(|b| t.at(k) >= b.arrival) {
                break;
            }
            for g in first..frame.len() {
                if g == goal || !self.reached(g, k) {
                    continue;
                }
                if self.dynamic.hold_is_safe(grid, g, k, k + 1) {
                    self.set(g, k + 1);
                }
                let mut m = self.dynamic.safe_moves(grid, g, k, grid.mask(g));
                while m != 0 {
                    let o = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let to = grid.target(g, o);
                    if to == goal {
                        let arrival = t.at(k) + t.duration(grid.offsets(), o);
                        if best.is_none_or(|b| arrival < b.arrival) {
                            best = Some(Finish {
                                at: g,
                                k,
                                o: o as u8,
                                arrival,
                            });
                        }
                    } else {
                        self.set(to, k.saturating_add(t.buckets(o)));
                    }
                }
            }
        }
        best.ok_or(OptimumError::Unreachable)
    }

    /// The plan to `finish`, walked back through reached states: at each state the hold from
    /// the bucket before if that state was reached and the rest is safe, else the first
    /// offset (lowest) whose safe unit leads here from a reached state.
    fn back<const N: usize>(
        &self,
        origin: u32,
        finish: Finish,
    ) -> Result<TimedPlan<N>, OptimumError> {
        let (grid, t) = (self.grid, *self.dynamic.timing());
        // Units in reverse: (hold before the move, offset).
        let mut rev: Vec<(u16, u8), N> = Vec::new();
        let (mut at, mut k, mut o, mut hold) = (finish.at, finish.k, finish.o, 0u16);
        // Each step goes one bucket back at least: bounded by the horizon.
        for _ in 0..=self.horizon {
            if at == origin && k == self.start {
                rev.push((hold, o)).map_err(|_| OptimumError::PathTooLong)?;
                let mut plan = TimedPlan::new(origin, self.start);
                for &(h, o) in rev.iter().rev() {
                    plan.push(h, o).ok_or(OptimumError::PathTooLong)?;
                }
                return Ok(plan);
            }
            if k > self.start
                && self.reached(at, k - 1)
                && self.dynamic.hold_is_safe(grid, at, k - 1, k)
            {
                k -= 1;
                hold = hold.saturating_add(1);
                continue;
            }
            rev.push((hold, o)).map_err(|_| OptimumError::PathTooLong)?;
            hold = 0;
            let (from, kk, oo) = self
                .predecessor(at, k, &t)
                .ok_or(OptimumError::Unreachable)?;
            (at, k, o) = (from, kk, oo);
        }
        Err(OptimumError::Unreachable)
    }

    /// A reached state from which a safe unit arrives at rest at `at` at bucket `k`.
    fn predecessor(&self, at: u32, k: u32, t: &crate::motion::Timing) -> Option<(u32, u32, u8)> {
        let grid = self.grid;
        let offsets = grid.offsets();
        for o in 0..offsets.count() {
            let from = at.wrapping_sub(offsets.delta(o) as u32);
            let bit = 1u64 << o;
            let Some(kk) = k.checked_sub(t.buckets(o)) else {
                continue;
            };
            if grid.mask(from) & bit == 0 || grid.target(from, o) != at || !self.reached(from, kk) {
                continue;
            }
            if self.dynamic.safe_moves(grid, from, kk, bit) != 0 {
                return Some((from, kk, o as u8));
            }
        }
        None
    }
}

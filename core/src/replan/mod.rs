//! The closed loop of SPEC §8: at every update, what is committed, where and when the warm
//! replan starts, and what the arm does when no new plan is ready.
//!
//! The loop owns the plan being executed ([`Closed::plan`]). At an update at time `t`
//! ([`Closed::cut`]) the unit the arm is in is committed: a move (with its rest to the next
//! bucket) runs to its end; a hold is interruptible at the next bucket boundary. The planner
//! needs `latency` seconds (its bounded work, e.g. one colony iteration per control period),
//! so the new plan may depart no earlier than the first bucket after `t + latency`: a unit
//! of the previous plan that departs before that is committed too, if the update still finds
//! it safe. The waypoint where the committed part ends is the replan's origin, at rest there
//! from bucket `rest`; if the replan is ready only after the previous plan's departure from
//! there, the arm holds for it and the loop counts a late replan. Units that start before
//! the next update (bucket `guard_before`) are committed before the planner hears of the
//! obstacles again, so every test of this update is made with the surprise guard up to then
//! (`motion::Movers::guard`, set by the caller before the cut).
//!
//! [`Closed::adopt`] takes the planner's result: checked again as it will be executed (the
//! wait for the replan included); if there is none or it fails, the rest of the previous plan
//! if it is still safe by the new prediction, else holding at the origin until the next
//! update (counted; unsafe if even that hold is not safe, which is counted too).

use crate::grid::Grid;
use crate::motion::{Dynamic, MotionError, TimedPlan, Timing, Waypoint};

mod colony;
mod session;
mod slice;

pub use colony::{ColonyRun, ColonySlices, latency};
pub use session::Session;
pub use slice::{Outcome, Phase, SessionError, Slice, SlicePlanner, Update};

/// The loop's numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopConfig {
    /// Seconds between updates (`[replan] period`).
    pub period: f64,
    /// Seconds from an update until the replan's plan is ready.
    pub latency: f64,
    /// Largest velocity change an obstacle may make between updates without notice
    /// (`[replan] surprise`, scene units per second): the guard's growth.
    pub surprise: f64,
}

impl LoopConfig {
    /// Checks every number: a positive finite period, finite non-negative latency and
    /// surprise.
    pub fn new_checked(period: f64, latency: f64, surprise: f64) -> Result<Self, MotionError> {
        if !(period.is_finite() && period > 0.0 && latency.is_finite() && latency >= 0.0) {
            return Err(MotionError::BadPeriod);
        }
        if !(surprise.is_finite() && surprise >= 0.0) {
            return Err(MotionError::BadSurprise);
        }
        Ok(LoopConfig {
            period,
            latency,
            surprise,
        })
    }
}

/// What the planner is asked for at an update.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Request {
    /// Where the new plan starts (the end of the committed part).
    pub origin: u32,
    /// The bucket from which the arm is at rest there.
    pub rest: u32,
    /// The first bucket the new plan may depart at (`rest`, or later when the replan is late).
    pub start: u32,
    /// Units departing before this bucket are guarded against surprises.
    pub guard_before: u32,
}

/// What [`Closed::adopt`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Adopted {
    /// The new plan.
    Replanned,
    /// No usable new plan: the rest of the previous one, still safe.
    KeptOld,
    /// Neither: holding at the origin until the next update.
    Held,
}

/// Counts over a closed-loop run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoopStats {
    /// Updates that replanned.
    pub replans: u32,
    /// Replans not ready by the previous plan's departure from their origin: the arm held
    /// for them.
    pub late: u32,
    /// Updates that kept the previous plan.
    pub kept: u32,
    /// Updates that held at the origin.
    pub held: u32,
    /// Adopted plans or holds that the new prediction does not find safe.
    pub unsafe_units: u32,
}

/// The closed loop over plans of up to `N` moves.
#[derive(Clone, Debug)]
pub struct Closed<const N: usize> {
    plan: TimedPlan<N>,
    arrived: f64,
    config: LoopConfig,
    cut: Option<(usize, Request)>,
    stats: LoopStats,
}

impl<const N: usize> Closed<N> {
    /// The loop from the plan made before `t = 0` (`None`: holding at `origin`).
    pub fn new(first: Option<TimedPlan<N>>, origin: u32, config: LoopConfig) -> Self {
        Closed {
            plan: first.unwrap_or(TimedPlan::new(origin, 0)),
            arrived: 0.0,
            config,
            cut: None,
            stats: LoopStats::default(),
        }
    }

    /// The plan being executed.
    pub fn plan(&self) -> &TimedPlan<N> {
        &self.plan
    }

    /// The counts so far.
    pub fn stats(&self) -> LoopStats {
        self.stats
    }

    /// The loop's numbers.
    pub fn config(&self) -> &LoopConfig {
        &self.config
    }

    /// Whether the arm is already on the plan's last move at time `t` (nothing is left to
    /// replan; it arrives at the plan's end).
    pub fn is_final<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        timing: &Timing,
        t: f64,
    ) -> bool {
        let n = self.plan.moves().len();
        n > 0
            && self
                .plan
                .waypoints(grid, timing)
                .nth(n - 1)
                .is_some_and(|w| w.depart <= t)
    }

    /// The bucket before which units are guarded, for an update at time `t`: the next
    /// update's (set it with `Movers::guard` before [`Closed::cut`]).
    pub fn guard_before(&self, timing: &Timing, t: f64) -> u32 {
        timing.bucket_at_or_after(t + self.config.period)
    }

    /// The update at time `t` (`dynamic` predicting from it, guarded up to
    /// [`Closed::guard_before`]): commits the unit in progress, and the units after it that
    /// depart before the replan is ready while `dynamic` still finds them safe; says what to
    /// plan. `None` when the arm is on its last move.
    pub fn cut<const P: usize, const L: usize, const W: usize, D: Dynamic>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        t: f64,
    ) -> Option<Request> {
        self.cut = None;
        let timing = dynamic.timing();
        let n = self.plan.moves().len();
        let now = timing.bucket_at_or_after(t);
        let ready = timing.bucket_at_or_after(t + self.config.latency);
        let mut found = None;
        for (i, w) in self.plan.waypoints(grid, timing).enumerate() {
            if i >= n {
                found = Some((i, w));
                break;
            }
            if t >= w.depart {
                continue; // departed before the update
            }
            // Not departed yet: the arm is (or will be) here. Commit its unit too if it
            // departs before the replan is ready and is still safe.
            found = Some((i, w));
            let from = w.rest.max(now);
            if w.leave >= ready || !self.unit_is_safe(grid, dynamic, i, from, w.leave) {
                break;
            }
        }
        let (i, w) = found?;
        if i >= n && n > 0 {
            return None; // on (or committed to) the last move
        }
        let rest = w.rest.max(now);
        let req = Request {
            origin: w.point,
            rest,
            start: rest.max(ready),
            guard_before: self.guard_before(timing, t),
        };
        self.stats.replans += 1;
        // Late: the arm must wait past the previous plan's own departure for the replan.
        if i < n && req.start > w.leave {
            self.stats.late += 1;
        }
        self.cut = Some((i, req));
        Some(req)
    }

    /// Whether unit `i` of the plan, resting at its waypoint from bucket `from` and
    /// departing at `leave`, is safe by `dynamic`.
    fn unit_is_safe<const P: usize, const L: usize, const W: usize, D: Dynamic>(
        &self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        i: usize,
        from: u32,
        leave: u32,
    ) -> bool {
        let Some(&o) = self.plan.moves().get(i) else {
            return false;
        };
        let Some(w) = self.plan.waypoints(grid, dynamic.timing()).nth(i) else {
            return false;
        };
        let bit = 1u64 << (o & 63);
        dynamic.hold_is_safe(grid, w.point, from, leave)
            && dynamic.safe_moves(grid, w.point, leave, bit) != 0
    }

    /// The waypoints the latest [`Closed::cut`] fixed, the plan's origin first (with its true
    /// arrival time) and the cut's origin excluded; nothing before a cut.
    pub fn committed<'a, const P: usize, const L: usize, const W: usize>(
        &'a self,
        grid: &'a Grid<P, L, W>,
        timing: &'a Timing,
    ) -> impl Iterator<Item = Waypoint> + 'a {
        let upto = self.cut.map_or(0, |(i, _)| i);
        self.waypoints(grid, timing).take(upto)
    }

    /// Every waypoint of the current plan, its origin with its true arrival time.
    pub fn waypoints<'a, const P: usize, const L: usize, const W: usize>(
        &'a self,
        grid: &'a Grid<P, L, W>,
        timing: &'a Timing,
    ) -> impl Iterator<Item = Waypoint> + 'a {
        let arrived = self.arrived;
        self.plan
            .waypoints(grid, timing)
            .enumerate()
            .map(move |(i, mut w)| {
                if i == 0 {
                    w.arrive = arrived;
                }
                w
            })
    }

    /// Takes the planner's plan for the latest cut (one from the request's origin at its
    /// `start`), or falls back (see the module docs).
    pub fn adopt<const P: usize, const L: usize, const W: usize, D: Dynamic>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        new: Option<&TimedPlan<N>>,
    ) -> Adopted {
        let timing = *dynamic.timing();
        let Some((i, req)) = self.cut.take() else {
            return Adopted::KeptOld;
        };
        let origin_arrival = self
            .waypoints(grid, &timing)
            .nth(i)
            .map_or(self.arrived, |w| w.arrive);
        let old = self.plan.tail(grid, &timing, i);
        let candidates = [
            new.filter(|p| p.origin() == req.origin && p.start() == req.start)
                .and_then(|p| waited(p, req.rest, req.start)),
            old.and_then(|p| delayed(&p, grid, &timing, req.rest, req.start)),
        ];
        self.arrived = origin_arrival;
        for (k, c) in candidates.into_iter().enumerate() {
            if let Some(p) = c.filter(|p| p.is_valid(grid, dynamic)) {
                self.plan = p;
                if k == 0 {
                    return Adopted::Replanned;
                }
                self.stats.kept += 1;
                return Adopted::KeptOld;
            }
        }
        self.stats.held += 1;
        if !dynamic.hold_is_safe(
            grid,
            req.origin,
            req.rest,
            req.guard_before.max(req.rest + 1),
        ) {
            self.stats.unsafe_units += 1;
        }
        self.plan = TimedPlan::new(req.origin, req.rest);
        Adopted::Held
    }
}

/// A stable digest of an executed motion, so that two tools can compare one: 64-bit FNV-1a
/// over every waypoint's arrival and departure times and world coordinates, as the
/// little-endian bytes of their IEEE-754 bits, in order.
#[derive(Default)]
pub struct LogHash(fnv::FnvHasher);

impl Clone for LogHash {
    /// The same digest so far (FNV-1a's state is its current value).
    fn clone(&self) -> Self {
        LogHash(fnv::FnvHasher::with_key(self.finish()))
    }
}

impl core::fmt::Debug for LogHash {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "LogHash({:016x})", self.finish())
    }
}

impl LogHash {
    /// The digest of nothing.
    pub fn new() -> Self {
        LogHash(fnv::FnvHasher::default())
    }

    /// Adds one waypoint.
    pub fn add(&mut self, arrive: f64, depart: f64, point: [f64; 3]) {
        use core::hash::Hasher;
        for x in [arrive, depart, point[0], point[1], point[2]] {
            self.0.write(&x.to_bits().to_le_bytes());
        }
    }

    /// The digest so far.
    pub fn finish(&self) -> u64 {
        core::hash::Hasher::finish(&self.0)
    }
}

/// `p` (starting at bucket `start`) preceded by the wait from `rest`: the same plan from
/// `rest`, its first hold longer by `start − rest`.
fn waited<const N: usize>(p: &TimedPlan<N>, rest: u32, start: u32) -> Option<TimedPlan<N>> {
    let extra = u16::try_from(start.checked_sub(rest)?).ok()?;
    let mut out = TimedPlan::new(p.origin(), rest);
    for (j, (&o, &h)) in p.moves().iter().zip(p.holds()).enumerate() {
        out.push(if j == 0 { h.checked_add(extra)? } else { h }, o)?;
    }
    Some(out)
}

/// The previous plan's tail `p` (at rest at its origin from its own bucket) departing no
/// earlier than `start`, as a plan from `rest`.
fn delayed<const N: usize, const P: usize, const L: usize, const W: usize>(
    p: &TimedPlan<N>,
    grid: &Grid<P, L, W>,
    timing: &Timing,
    rest: u32,
    start: u32,
) -> Option<TimedPlan<N>> {
    let leave = p.waypoints(grid, timing).next()?.leave.max(start);
    let hold = u16::try_from(leave.checked_sub(rest)?).ok()?;
    let mut out = TimedPlan::new(p.origin(), rest);
    for (j, (&o, &h)) in p.moves().iter().zip(p.holds()).enumerate() {
        out.push(if j == 0 { hold } else { h }, o)?;
    }
    Some(out)
}

#[cfg(test)]
mod session_tests;
#[cfg(test)]
mod tests;

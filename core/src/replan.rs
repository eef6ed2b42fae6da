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
mod tests {
    use super::*;
    use crate::geometry::{ConvexPolyhedron, vec3};
    use crate::grid::Heuristic;
    use crate::motion::{MoverState, Movers};
    use crate::reference::SmallGrid;
    use crate::scene::{MainAxis, Scene, SceneParams};

    extern crate std;
    use std::boxed::Box;

    fn setup() -> (Box<SmallGrid>, Movers<2, 28>, u8) {
        let p = SceneParams {
            main_axis: MainAxis::X,
            bounds_min: [0.0; 3],
            bounds_max: [6.0, 4.0, 4.0],
            spacing: [1.0; 3],
            window: [1, 1],
            clearance: 0.0,
            start: [0.0, 2.0, 2.0],
            goal: [6.0, 2.0, 2.0],
        };
        let mut g = Box::new(SmallGrid::new());
        g.build(&Scene::<1>::new_checked(p, &[]).unwrap(), Heuristic::Ratio)
            .unwrap();
        let mut m = Movers::new();
        m.bind(&*g, 1.0).unwrap();
        let straight = (0..g.offsets().count())
            .find(|&o| g.offsets().step(o) == (0, 0))
            .unwrap() as u8;
        (g, m, straight)
    }

    fn line(g: &SmallGrid, o: u8) -> TimedPlan<8> {
        let mut p = TimedPlan::new(g.start(), 0);
        for _ in 0..6 {
            p.push(0, o).unwrap();
        }
        p
    }

    #[test]
    fn an_update_commits_the_move_in_progress_and_interrupts_a_hold() {
        let (g, m, o) = setup();
        let t = *m.timing();
        let cfg = LoopConfig::new_checked(1.0, 0.2, 0.0).unwrap();
        let mut c = Closed::new(Some(line(&g, o)), g.start(), cfg);
        // 16 buckets per move: at t = 1 s the arm is on its first move, which ends at
        // bucket 16 (1.875 s); the replan is ready long before.
        let r = c.cut(&*g, &m, 1.0).unwrap();
        assert_eq!(
            (r.origin, r.rest, r.start),
            (g.target(g.start(), usize::from(o)), 16, 16)
        );
        assert_eq!(r.guard_before, t.bucket_at_or_after(2.0));
        assert_eq!(c.committed(&*g, &t).count(), 1);
        // No plan: the rest of the old one is kept.
        assert_eq!(c.adopt(&*g, &m, None), Adopted::KeptOld);
        assert_eq!(c.plan().moves().len(), 5);
        // At 3.7 s the arm is about to arrive at waypoint 1 of this plan (bucket 32, 3.75 s),
        // before the replan is ready (3.9 s): its next move departs then and is still safe,
        // so it is committed too and the replan starts at the waypoint after.
        let r = c.cut(&*g, &m, 3.7).unwrap();
        assert_eq!((r.rest, r.start), (48, 48));
        assert_eq!(c.stats().late, 0);
        assert_eq!(c.committed(&*g, &t).count(), 2);
        let mut wait = TimedPlan::<8>::new(r.origin, r.start);
        for _ in 0..3 {
            wait.push(2, o).unwrap();
        }
        assert_eq!(c.adopt(&*g, &m, Some(&wait)), Adopted::Replanned);
        assert_eq!(c.plan().holds(), &[2, 2, 2]);
        // On the last move there is nothing to replan.
        let last = c.plan().waypoints(&*g, &t).nth(2).unwrap();
        assert!(c.is_final(&*g, &t, last.depart) && c.cut(&*g, &m, last.depart).is_none());
        assert_eq!(c.stats().replans, 2);
    }

    #[test]
    fn a_unit_the_update_finds_unsafe_is_not_committed_and_the_arm_waits_for_the_replan() {
        let (g, mut m, o) = setup();
        // A cube on the line at x = 3 (still): the move from x = 2 to x = 3 is unsafe.
        let mut v = std::vec::Vec::new();
        for i in 0..8 {
            let s = |b: i32| if i >> b & 1 == 0 { -0.3 } else { 0.3 };
            v.push([3.0 + s(0), 2.0 + s(1), 2.0 + s(2)]);
        }
        m.push(&ConvexPolyhedron::from_vertices(&v).unwrap())
            .unwrap();
        m.predict(3.7, &[MoverState::STILL]).unwrap();
        let t = *m.timing();
        let cfg = LoopConfig::new_checked(1.0, 0.2, 0.0).unwrap();
        let mut c = Closed::new(Some(line(&g, o)), g.start(), cfg);
        let r = c.cut(&*g, &m, 3.7).unwrap();
        assert_eq!(g.world(r.origin).x, 2.0);
        assert_eq!((r.rest, r.start), (32, t.bucket_at_or_after(3.9)));
        assert_eq!(c.stats().late, 1);
    }

    #[test]
    fn an_unsafe_plan_is_refused_and_the_arm_holds() {
        let (g, mut m, o) = setup();
        // A slab sweeping down the line towards the start.
        let slab = ConvexPolyhedron::from_vertices(&[
            [4.0, 0.0, 0.0],
            [4.5, 0.0, 0.0],
            [4.0, 4.0, 0.0],
            [4.5, 4.0, 0.0],
            [4.0, 0.0, 4.0],
            [4.5, 0.0, 4.0],
            [4.0, 4.0, 4.0],
            [4.5, 4.0, 4.0],
        ])
        .unwrap();
        m.push(&slab).unwrap();
        m.predict(
            0.5,
            &[MoverState {
                shift: [0.0; 3],
                velocity: [-0.2, 0.0, 0.0],
            }],
        )
        .unwrap();
        let t = *m.timing();
        let cfg = LoopConfig::new_checked(1.0, 0.0, 0.0).unwrap();
        let mut c = Closed::new(Some(line(&g, o)), g.start(), cfg);
        let r = c.cut(&*g, &m, 0.5).unwrap();
        let tail = c.plan().tail(&*g, &t, 1).unwrap();
        assert!(!tail.is_valid(&*g, &m));
        assert_eq!(c.adopt(&*g, &m, Some(&tail)), Adopted::Held);
        assert_eq!((c.plan().origin(), c.plan().start()), (r.origin, r.rest));
        assert_eq!(c.stats().held, 1);
        let _ = vec3([0.0; 3]);
    }
}

//! A moving plan: waypoints on the grid with their times.
//!
//! A [`TimedPlan`] starts at rest at `origin` from bucket `start`. Unit `i` holds at its
//! waypoint for `holds[i]` buckets, then moves by offset `moves[i]`: departing at bucket
//! `d_i`, arriving at `d_i·Δ + T(o_i)` and at rest from bucket `d_i + n(o_i)`, where the next
//! unit begins. The plan's last move ends at the goal; its arrival there is the plan's time.

use super::{Dynamic, Timing};
use crate::grid::Grid;
use core::hash::Hasher;
use heapless::Vec;

/// One waypoint of a plan with its times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// Dense grid index.
    pub point: u32,
    /// Arrival time (s); for the origin, the time its rest began (`start`).
    pub arrive: f64,
    /// Departure time (s); for the last waypoint, its arrival.
    pub depart: f64,
    /// Bucket from which the arm is at rest here.
    pub rest: u32,
    /// Bucket of the departure (for the last waypoint, its `rest`).
    pub leave: u32,
}

/// A plan of up to `N` moves, each after a hold.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedPlan<const N: usize> {
    origin: u32,
    start: u32,
    moves: Vec<u8, N>,
    holds: Vec<u16, N>,
}

impl<const N: usize> TimedPlan<N> {
    /// An empty plan at rest at `origin` from bucket `start`.
    pub const fn new(origin: u32, start: u32) -> Self {
        TimedPlan {
            origin,
            start,
            moves: Vec::new(),
            holds: Vec::new(),
        }
    }

    /// Appends a unit: hold `hold` buckets, then move by offset `o`. `None` when full.
    pub fn push(&mut self, hold: u16, o: u8) -> Option<()> {
        if self.moves.len() >= N {
            return None;
        }
        self.moves.push(o).ok()?;
        self.holds.push(hold).ok()
    }

    /// Where the plan starts.
    pub fn origin(&self) -> u32 {
        self.origin
    }

    /// The bucket at which the plan starts (at rest at the origin).
    pub fn start(&self) -> u32 {
        self.start
    }

    /// The offsets of the moves.
    pub fn moves(&self) -> &[u8] {
        &self.moves
    }

    /// The holds before each move (buckets).
    pub fn holds(&self) -> &[u16] {
        &self.holds
    }

    /// The waypoints with their times, origin first.
    pub fn waypoints<'a, const P: usize, const L: usize, const W: usize>(
        &'a self,
        grid: &'a Grid<P, L, W>,
        timing: &'a Timing,
    ) -> impl Iterator<Item = Waypoint> + 'a {
        let mut at = self.origin;
        let mut rest = self.start;
        let mut arrive = timing.at(self.start);
        let n = self.moves.len();
        (0..=n).map(move |i| {
            let here = at;
            let (Some(&o), Some(&h)) = (self.moves.get(i), self.holds.get(i)) else {
                return Waypoint {
                    point: here,
                    arrive,
                    depart: arrive,
                    rest,
                    leave: rest,
                };
            };
            let o = usize::from(o);
            let leave = rest.saturating_add(u32::from(h));
            let wp = Waypoint {
                point: here,
                arrive,
                depart: timing.at(leave),
                rest,
                leave,
            };
            arrive = timing.at(leave) + timing.duration(grid.offsets(), o);
            rest = leave.saturating_add(timing.buckets(o));
            at = grid.target(here, o);
            wp
        })
    }

    /// The last waypoint (the goal, for a complete plan).
    pub fn end<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        timing: &Timing,
    ) -> Waypoint {
        let mut last = Waypoint {
            point: self.origin,
            arrive: timing.at(self.start),
            depart: timing.at(self.start),
            rest: self.start,
            leave: self.start,
        };
        for w in self.waypoints(grid, timing) {
            last = w;
        }
        last
    }

    /// Whether every move is a feasible move of the grid, the plan ends at the goal, and
    /// every hold and unit is safe under `dynamic`.
    pub fn is_valid<const P: usize, const L: usize, const W: usize, D: Dynamic>(
        &self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
    ) -> bool {
        let timing = dynamic.timing();
        let mut at = self.origin;
        let mut k = self.start;
        for (&o, &h) in self.moves.iter().zip(self.holds.iter()) {
            let bit = 1u64 << (o & 63);
            let leave = k.saturating_add(u32::from(h));
            if grid.mask(at) & bit == 0
                || !dynamic.hold_is_safe(grid, at, k, leave)
                || dynamic.safe_moves(grid, at, leave, bit) == 0
            {
                return false;
            }
            k = leave.saturating_add(timing.buckets(usize::from(o)));
            at = grid.target(at, usize::from(o));
        }
        at == grid.goal() && !self.moves.is_empty()
    }

    /// The plan from its waypoint `i` on (its rest there starting at that waypoint's `rest`).
    pub fn tail<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        timing: &Timing,
        i: usize,
    ) -> Option<TimedPlan<N>> {
        let w = self.waypoints(grid, timing).nth(i)?;
        let mut out = TimedPlan::new(w.point, w.rest);
        for (&o, &h) in self.moves.iter().zip(self.holds.iter()).skip(i) {
            out.push(h, o)?;
        }
        Some(out)
    }

    /// A stable digest of the plan: 64-bit FNV-1a over the origin's and every move's grid
    /// coordinates (plane, row, column as little-endian `u32`), the start bucket and every
    /// hold (little-endian `u32`), so that two tools can compare plans.
    pub fn hash<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
    ) -> u64 {
        let mut h = fnv::FnvHasher::default();
        h.write(&self.start.to_le_bytes());
        let mut at = self.origin;
        for c in grid.coord(at) {
            h.write(&c.to_le_bytes());
        }
        for (&o, &hold) in self.moves.iter().zip(self.holds.iter()) {
            h.write(&u32::from(hold).to_le_bytes());
            at = grid.target(at, usize::from(o));
            for c in grid.coord(at) {
                h.write(&c.to_le_bytes());
            }
        }
        h.finish()
    }
}

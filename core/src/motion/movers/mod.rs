//! The moving obstacles as the planner sees them: each one's inflated solid at its place of
//! `t = 0`, and from the latest update its place and velocity at the update's time, from
//! which it is predicted to translate at that velocity ([`Movers::predict`]).
//!
//! [`Movers`] is the [`Dynamic`] test the timed colony and the time-expanded optimum use.
//! Per decision it first compares one box (the decision's point and window, over the time of
//! its longest move) with each obstacle's swept box; only an obstacle that box meets is
//! tested per candidate, by its own box first and then exactly (`sweep`), slice by slice of
//! the quintic law. Before each of these steps the `f32` certificates of `motion::fast`
//! answer what they can (on the target's single-precision FPU); every verdict stays the
//! exact test's (`dynamic.rs`).

mod dynamic;

use super::fast::Fast;
use super::sweep::{Rect, rect_hits};
use super::{MotionError, Timing};
use crate::geometry::{Aabb, ConvexPolyhedron, Plane, Vec3};
use crate::grid::Grid;
use heapless::Vec;

/// Time slices of a move for the exact test: the progress of the quintic law at `τ = k/4`.
pub(super) const SLICE_S: [f64; 5] = [0.0, 0.103_515_625, 0.5, 0.896_484_375, 1.0];

/// One moving obstacle's inflated solid at its place of `t = 0`, with at most `F` faces.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape<const F: usize> {
    faces: Vec<Plane, F>,
    bounds: Aabb,
}

impl<const F: usize> Shape<F> {
    /// The faces and bounds of an inflated solid (`Obstacle::inflated`).
    pub fn of<const SV: usize, const SF: usize>(
        solid: &ConvexPolyhedron<SV, SF>,
    ) -> Result<Self, MotionError> {
        let mut faces = Vec::new();
        for f in solid.faces() {
            faces.push(*f).map_err(|_| MotionError::TooManyFaces)?;
        }
        Ok(Shape {
            faces,
            bounds: *solid.bounds(),
        })
    }

    /// The face planes.
    pub fn faces(&self) -> &[Plane] {
        &self.faces
    }

    /// The solid's box at its place of `t = 0`.
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// Closed containment of `p` after a translation by `shift`.
    pub fn contains(&self, p: &Vec3, shift: &Vec3) -> bool {
        let q = p - shift;
        self.faces.iter().all(|f| f.signed_distance(&q) <= 0.0)
    }
}

/// What an update says of one moving obstacle: where it is (its displacement from its place
/// of `t = 0`) and how fast it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoverState {
    /// Displacement from the place of `t = 0` at the update's time.
    pub shift: [f64; 3],
    /// Velocity (scene units per second).
    pub velocity: [f64; 3],
}

impl MoverState {
    /// At its place of `t = 0`, standing still.
    pub const STILL: MoverState = MoverState {
        shift: [0.0; 3],
        velocity: [0.0; 3],
    };
}

/// Up to `M` moving obstacles of up to `F` faces each, with their predicted motion.
#[derive(Clone, Debug)]
pub struct Movers<const M: usize, const F: usize> {
    shapes: Vec<Shape<F>, M>,
    states: [MoverState; M],
    t_ref: f64,
    growth: f64,
    guard_before: u32,
    guard_period: f64,
    timing: Timing,
    axes: [Vec3; 3],
    reach: Aabb,
    generation: Option<u32>,
    fast: Fast<M, F>,
    /// Units the certificates settled and units left to the exact test (tests only).
    #[cfg(test)]
    pub(in crate::motion) tally: core::cell::Cell<[u64; 2]>,
}

impl<const M: usize, const F: usize> Movers<M, F> {
    const FITS: () = assert!(M <= 32, "at most 32 moving obstacles (one bit each)");

    /// None, unbound; `const` so it can be a `static`.
    pub const fn new() -> Self {
        let () = Self::FITS;
        Movers {
            shapes: Vec::new(),
            states: [MoverState::STILL; M],
            t_ref: 0.0,
            growth: 0.0,
            guard_before: 0,
            guard_period: 0.0,
            timing: Timing::new(),
            axes: [Vec3::new(0.0, 0.0, 0.0); 3],
            // All zero bits until `bind` (only read after it): a `static` of it is in .bss.
            reach: Aabb {
                min: Vec3::new(0.0, 0.0, 0.0),
                max: Vec3::new(0.0, 0.0, 0.0),
            },
            generation: None,
            fast: Fast::new(),
            #[cfg(test)]
            tally: core::cell::Cell::new([0; 2]),
        }
    }

    /// Binds to a built grid: the timing of its moves at `speed` and the box of its window's
    /// moves. Shapes and predictions are kept.
    pub fn bind<const P: usize, const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        speed: f64,
    ) -> Result<(), MotionError> {
        self.generation = None;
        let frame = grid.frame().ok_or(MotionError::NotBound)?;
        let h = frame.step();
        self.timing = Timing::of(grid.offsets(), h[0], speed)?;
        let [e0, e1, e2] = frame.axes();
        self.axes = [e0 * h[0], e1 * h[1], e2 * h[2]];
        let mut reach = Aabb::empty();
        for o in 0..grid.offsets().count() {
            let (dj, dk) = grid.offsets().step(o);
            reach.grow(&self.displacement(dj, dk));
        }
        let tol = Vec3::repeat(1e-9 * (1.0 + reach.extent()));
        self.reach = Aabb {
            min: reach.min.inf(&Vec3::zeros()) - tol,
            max: reach.max.sup(&Vec3::zeros()) + tol,
        };
        let origin = frame.world([0, 0, 0]);
        let (axes, reach) = (self.axes, self.reach);
        self.fast
            .bind(&origin, &axes, &reach, frame.dims(), &self.shapes);
        // The predictions are kept: the f32 image's too.
        let n = self.shapes.len();
        if let Some(states) = self.states.get(..n) {
            self.fast.predict(states);
        }
        for o in 0..grid.offsets().count() {
            self.fast
                .set_duration(o, self.timing.duration(grid.offsets(), o));
        }
        self.generation = Some(grid.generation());
        Ok(())
    }

    /// Removes every moving obstacle.
    pub fn clear(&mut self) {
        self.shapes.clear();
    }

    /// Adds a moving obstacle: its inflated solid at its place of `t = 0`, standing still
    /// there until the next [`Movers::predict`].
    pub fn push<const SV: usize, const SF: usize>(
        &mut self,
        inflated: &ConvexPolyhedron<SV, SF>,
    ) -> Result<(), MotionError> {
        let shape = Shape::of(inflated)?;
        let i = self.shapes.len();
        self.shapes
            .push(shape)
            .map_err(|_| MotionError::TooManyMovers)?;
        if let Some(s) = self.states.get_mut(i) {
            *s = MoverState::STILL;
        }
        if let Some(s) = self.shapes.get(i) {
            self.fast.set_shape(i, s);
        }
        Ok(())
    }

    /// Number of moving obstacles.
    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// The shapes, in order.
    pub fn shapes(&self) -> &[Shape<F>] {
        &self.shapes
    }

    /// Whether [`Self::predict`] would take the update at time `t` with `states`: one state
    /// per moving obstacle, a finite non-negative time, finite shifts and velocities. A caller
    /// that must refuse before it changes anything checks here first.
    pub fn check_update(&self, t: f64, states: &[MoverState]) -> Result<(), MotionError> {
        if states.len() != self.shapes.len() {
            return Err(MotionError::StateCount);
        }
        if !t.is_finite() || t < 0.0 {
            return Err(MotionError::BadTime);
        }
        if states.iter().any(|s| {
            !(crate::geometry::is_finite3(&s.shift) && crate::geometry::is_finite3(&s.velocity))
        }) {
            return Err(MotionError::NonFiniteVelocity);
        }
        Ok(())
    }

    /// An update at time `t`: one state per moving obstacle, in order. From now on each is
    /// predicted at `shift + velocity·(t' − t)` at time `t'`. Clears the guard.
    pub fn predict(&mut self, t: f64, states: &[MoverState]) -> Result<(), MotionError> {
        self.check_update(t, states)?;
        for (slot, s) in self.states.iter_mut().zip(states) {
            *slot = *s;
        }
        self.fast.predict(states);
        self.t_ref = t;
        self.growth = 0.0;
        self.guard_before = 0;
        self.guard_period = 0.0;
        Ok(())
    }

    /// The guard against surprises. Units that start before bucket `before` (the next
    /// update's) are tested with every solid grown by `growth·(t' − t)` at time `t'` (`t` the
    /// update's time), so that an obstacle whose velocity changes by at most `growth` after
    /// the update still misses them. A later unit will be tested so by the update before it
    /// starts, at most `period` before it: it is tested now with the solids grown by
    /// `growth·(t' − t0 + period)` (`t0` its departure), so that a plan does not lead where
    /// that update will refuse every move.
    pub fn guard(&mut self, growth: f64, before: u32, period: f64) -> Result<(), MotionError> {
        if !(growth.is_finite() && growth >= 0.0) {
            return Err(MotionError::BadSurprise);
        }
        if !(period.is_finite() && period >= 0.0) {
            return Err(MotionError::BadPeriod);
        }
        self.growth = growth;
        self.guard_before = before;
        self.guard_period = period;
        Ok(())
    }

    /// The time of the latest update.
    pub fn reference_time(&self) -> f64 {
        self.t_ref
    }

    /// The latest update's states.
    pub fn states(&self) -> &[MoverState] {
        self.states.get(..self.shapes.len()).unwrap_or(&[])
    }

    /// Whether `p` is inside (or on) any moving obstacle at its predicted place at time `t`.
    pub fn contains_at(&self, p: &Vec3, t: f64) -> bool {
        self.shapes
            .iter()
            .zip(self.states.iter())
            .any(|(s, st)| s.contains(p, &self.predicted_shift(st, t)))
    }

    fn predicted_shift(&self, st: &MoverState, t: f64) -> Vec3 {
        crate::geometry::vec3(st.shift) + crate::geometry::vec3(st.velocity) * (t - self.t_ref)
    }

    fn displacement(&self, dj: i32, dk: i32) -> Vec3 {
        self.axes[0] + self.axes[1] * f64::from(dj) + self.axes[2] * f64::from(dk)
    }

    fn bound_to<const P: usize, const L: usize, const W: usize>(&self, g: &Grid<P, L, W>) -> bool {
        self.generation == Some(g.generation()) && g.frame().is_some()
    }

    /// The guard of a unit departing at bucket `k`, relative time `tau0`.
    fn guard_at(&self, k: u32, tau0: f64) -> Guard {
        let base = if k < self.guard_before {
            0.0
        } else {
            tau0 - self.guard_period
        };
        Guard {
            growth: self.growth,
            base,
        }
    }

    /// Bit `i` set when obstacle `i` (one of `only`)'s swept box over relative times `tau`
    /// meets the box of `lo..hi` (world, before the obstacle's shift).
    fn near(&self, only: u32, lo: &Vec3, hi: &Vec3, tau: [f64; 2], guard: Guard) -> u32 {
        let mut bits = 0u32;
        for (i, (s, st)) in self.shapes.iter().zip(self.states.iter()).enumerate() {
            if only >> (i & 31) & 1 == 0 {
                continue;
            }
            let w = crate::geometry::vec3(st.velocity);
            let shift = crate::geometry::vec3(st.shift);
            let (w0, w1) = (w * tau[0], w * tau[1]);
            let m = Vec3::repeat(guard.at(tau[1]));
            let min = s.bounds.min + shift + w0.inf(&w1) - m;
            let max = s.bounds.max + shift + w0.sup(&w1) + m;
            let meets = lo.x <= max.x
                && lo.y <= max.y
                && lo.z <= max.z
                && hi.x >= min.x
                && hi.y >= min.y
                && hi.z >= min.z;
            bits |= u32::from(meets) << (i & 31);
        }
        bits
    }

    /// Whether `unit` touches an obstacle of `near`.
    fn unit_hits(&self, near: u32, unit: &Unit) -> bool {
        let (a, u) = (&unit.a, &unit.u);
        let b = a + u;
        let (lo, hi) = (a.inf(&b), a.sup(&b));
        let bits = self.near(near, &lo, &hi, [unit.tau0, unit.tau_end], unit.guard);
        for (i, (s, st)) in self.shapes.iter().zip(self.states.iter()).enumerate() {
            if bits >> (i & 31) & 1 == 0 {
                continue;
            }
            let w = crate::geometry::vec3(st.velocity);
            let rel = a - crate::geometry::vec3(st.shift);
            let whole = Rect {
                s: [0.0, 1.0],
                tau: [unit.tau0, unit.tau_end],
            };
            if !rect_hits(&s.faces, &w, &rel, u, whole, unit.guard.at(unit.tau_end)) {
                continue;
            }
            if unit.dur <= 0.0 {
                return true; // at rest the whole rectangle is the exact set
            }
            let ends = SLICE_S.iter().zip(SLICE_S.iter().skip(1));
            for (k, (&s0, &s1)) in ends.enumerate() {
                let lo_t = unit.tau0 + unit.dur * (k as f64) * 0.25;
                let hi_t = if k == 3 {
                    unit.tau_end
                } else {
                    unit.tau0 + unit.dur * ((k + 1) as f64) * 0.25
                };
                let slice = Rect {
                    s: [s0, s1],
                    tau: [lo_t, hi_t],
                };
                if rect_hits(&s.faces, &w, &rel, u, slice, unit.guard.at(hi_t)) {
                    return true;
                }
            }
        }
        false
    }
}

/// One unit of a plan in relative time: a move from `a` to `a + u` departing at `tau0`,
/// taking `dur`, then at rest until `tau_end` (a hold: `u = 0`, `dur = 0`).
struct Unit {
    a: Vec3,
    u: Vec3,
    tau0: f64,
    dur: f64,
    tau_end: f64,
    guard: Guard,
}

/// A unit's guard: the solids grow by `growth·(τ − base)` at relative time `τ` (never by
/// less than 0).
#[derive(Clone, Copy)]
struct Guard {
    growth: f64,
    base: f64,
}

impl Guard {
    #[inline]
    fn at(&self, tau: f64) -> f64 {
        self.growth * (tau - self.base).max(0.0)
    }
}

impl<const M: usize, const F: usize> Default for Movers<M, F> {
    fn default() -> Self {
        Self::new()
    }
}

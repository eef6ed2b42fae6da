//! `f32` certificates for the moving-obstacle test of [`super::Movers`]: on a Cortex-M4F the
//! exact test runs in software `f64` (tens of instructions per operation), so most units
//! are answered here in single precision, and only those too close to call go on to the
//! exact test. A certificate says *clear* or *hit* only when the exact test would say the
//! same of this obstacle and this unit, so every verdict of [`super::Movers`] stays the
//! exact test's, bit for bit.
//!
//! # Why a certificate agrees with the exact test
//!
//! Read every `f64` number the exact test uses (face normals `n` and offsets `d`, the
//! update's shift `s` and velocity `w`, the grid's origin and scaled axes, the bucket
//! quantum, the move durations, the update time) as an exact real. The exact test
//! (`Movers::unit_hits`) of a unit from `a` to `a + u` over relative times `[τ0, τ1]`
//! against one obstacle, guard `m(τ)`, finds it
//!
//! - *clear* when the decision's box (`a` plus the box of every window move) misses the
//!   obstacle's box swept over `[τ0, τmax]` and grown by `m(τmax)` (`Movers::near`);
//! - *clear* when one face has, over the whole parameter rectangle `[0, 1] × [τ0, τ1]`, the
//!   value `v = min(n·u, 0) + min(β·τ0, β·τ1) + n·(a − s) − d − m(τ1) > 0`, `β = −n·w`
//!   (`sweep::rect_hits`'s early exit: the whole rectangle outside one face), or when every
//!   one of the four time slices (progress `[s_k, s_k+1]` of the quintic law, times
//!   `[τ0 + kT/4, …]`, guard at the slice's end) has such a face;
//! - *hit* when the end at rest, `a + u` at `τ1` (the corner `(1, τ1)` of the whole rectangle
//!   and of the last slice), has every face value below 0 and lies inside the obstacle's
//!   box at `τ1` grown by `m(τ1)`: the box pre-test passes, no face can exit early (its
//!   smallest value is at most the corner's), and the clip keeps that corner (a vertex
//!   inside a half-plane is kept unchanged), so both rectangles are found touching. (The
//!   box test matters: a solid grown face by face reaches past its box grown by `m`.)
//!
//! Each computed value of either test is a sum of a few products of the inputs, each term
//! at most `S` in magnitude: `S = W + U + D + B + |s|₁ + (|w|₁ + g)·T`, with `W` bounding
//! every world coordinate term of the grid (`|world(0)|₁ + Σ dims_i·|axis_i|₁`; the general
//! frame's origin is a grid point, so its terms are bounded too), `U` the window's longest
//! displacement (the box of the window's moves, `l1(min) + l1(max)`), `D` and `B` the
//! largest face offset and box coordinate, `g` the guard's growth and `T` the sum of the
//! magnitudes of the times involved (relative and absolute). The `f64` test computes with
//! at most a few dozen roundings of `2^-53` relative error on terms bounded by `S`: within
//! `2^-45·S` of the real value. The `f32` computation here rounds its inputs once
//! (relative `2^-24`) and makes at most about 25 roundings on any term: within `64·2^-24·S`
//! (more than twice the sum). So an `f32` value above `E = 2^-17·S` (`128·2^-24·S`, again
//! more than the sum of both errors, with room for the rounding of `E` itself) means the
//! real value is above `2^-45·S`, so the `f64` value is above 0 (and one below `−E` that
//! it is below 0): the exact test answers the same. A value that is not finite compares
//! false: no certificate.
//!
//! `fast_tests.rs` (`the_f32_filter_never_changes_a_verdict`, a property test) compares the
//! filtered test with the exact one on random units, faces through grid points among them;
//! `the_f32_filter_settles_most_units_and_defers_the_close_ones` counts what each decides.

mod unit;

use super::movers::{MoverState, Shape};
use crate::geometry::{Aabb, MAX_FACES, Vec3};
use crate::grid::SLOTS;

/// `E = MARGIN·S` (module docs).
const MARGIN: f32 = 1.0 / 131_072.0;

/// [`super::movers::SLICE_S`] (dyadic fractions: exact in `f32`).
pub(in crate::motion) const SLICE_S32: [f32; 5] = [0.0, 53.0 / 512.0, 0.5, 459.0 / 512.0, 1.0];

/// What a certificate says of one obstacle and one unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Verdict {
    /// The exact test finds the obstacle clear of the unit.
    Clear,
    /// The exact test finds the unit touching the obstacle.
    Hit,
    /// Too close to call: the exact test decides.
    Unsure,
}

/// One face in `f32`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Face32 {
    n: [f32; 3],
    d: f32,
    /// `n·axis_i`: the face value's change per grid step along axis `i`.
    c: [f32; 3],
    /// `−n·w` of the latest update.
    beta: f32,
}

impl Face32 {
    const ZERO: Face32 = Face32 {
        n: [0.0; 3],
        d: 0.0,
        c: [0.0; 3],
        beta: 0.0,
    };
}

/// The `f32` image of the moving obstacles, their latest update and the grid's geometry.
#[derive(Clone, Debug)]
pub(super) struct Fast<const M: usize, const F: usize> {
    faces: [[Face32; F]; M],
    /// Faces of each obstacle a certificate may use (0: face certificates off, for a solid
    /// with more faces than the exact test clips with).
    count: [u8; M],
    lo: [[f32; 3]; M],
    hi: [[f32; 3]; M],
    shift: [[f32; 3]; M],
    w: [[f32; 3]; M],
    /// `D + B` per obstacle, then `D + B + |s|₁` and `|w|₁` of the latest update.
    solid: [f64; M],
    mag: [f32; M],
    wsum: [f32; M],
    axes64: [Vec3; 3],
    axes: [[f32; 3]; 3],
    origin: [f32; 3],
    reach_lo: [f32; 3],
    reach_hi: [f32; 3],
    /// `W + U`.
    grid_mag: f32,
    /// Whether [`Fast::bind`] ran (before it, no certificate).
    bound: bool,
    /// Each window move's duration (the quintic law's `T`).
    durations: [f32; SLOTS],
}

/// One decision (or hold) in `f32`: where, when, and its error bound.
#[derive(Clone, Copy, Debug)]
pub(super) struct At32 {
    a: [f32; 3],
    tau0: f32,
    /// The end of the decision's time range (the longest move's, or the hold's).
    tau1: f32,
    quantum: f32,
    growth: f32,
    base: f32,
    /// `T` of the module docs.
    times: f32,
}

/// What [`Fast::at`] needs in `f64`: relative times, the guard, the absolute time scale.
pub(super) struct When {
    pub tau0: f64,
    pub tau1: f64,
    pub quantum: f64,
    pub growth: f64,
    pub base: f64,
    /// The largest absolute time involved (`|t(k_end)| + |t_ref|`).
    pub absolute: f64,
}

#[inline]
fn f(v: &Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Component `x` of `v` (NaN, which no certificate passes, when out of range).
#[inline]
fn get(v: &[f32; 3], x: usize) -> f32 {
    v.get(x).copied().unwrap_or(f32::NAN)
}

#[inline]
fn dot(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn l1(v: &Vec3) -> f64 {
    v.x.abs() + v.y.abs() + v.z.abs()
}

impl<const M: usize, const F: usize> Fast<M, F> {
    pub(super) const fn new() -> Self {
        Fast {
            faces: [[Face32::ZERO; F]; M],
            count: [0; M],
            lo: [[0.0; 3]; M],
            hi: [[0.0; 3]; M],
            shift: [[0.0; 3]; M],
            w: [[0.0; 3]; M],
            solid: [0.0; M],
            mag: [0.0; M],
            wsum: [0.0; M],
            axes64: [Vec3::new(0.0, 0.0, 0.0); 3],
            axes: [[0.0; 3]; 3],
            origin: [0.0; 3],
            reach_lo: [0.0; 3],
            reach_hi: [0.0; 3],
            grid_mag: 0.0,
            bound: false,
            durations: [0.0; SLOTS],
        }
    }

    /// The grid's geometry: world point of grid coordinates 0, the scaled axes, the box of
    /// the window's moves, the grid's dimensions; then every shape's face steps again.
    pub(super) fn bind(
        &mut self,
        origin: &Vec3,
        axes: &[Vec3; 3],
        reach: &Aabb,
        dims: [u32; 3],
        shapes: &[Shape<F>],
    ) {
        self.axes64 = *axes;
        self.axes = [f(&axes[0]), f(&axes[1]), f(&axes[2])];
        self.origin = f(origin);
        self.reach_lo = f(&reach.min);
        self.reach_hi = f(&reach.max);
        let w = l1(origin)
            + axes
                .iter()
                .zip(dims)
                .map(|(a, n)| f64::from(n) * l1(a))
                .sum::<f64>();
        let u = l1(&reach.min) + l1(&reach.max);
        let m = w + u;
        self.grid_mag = if m.is_finite() {
            m as f32
        } else {
            f32::INFINITY
        };
        self.bound = true;
        for (i, s) in shapes.iter().enumerate() {
            self.set_shape(i, s);
        }
    }

    /// The duration of window move `o` (`Timing::duration`).
    pub(super) fn set_duration(&mut self, o: usize, seconds: f64) {
        if let Some(d) = self.durations.get_mut(o) {
            *d = seconds as f32;
        }
    }

    /// [`Fast::set_duration`]'s.
    #[inline]
    pub(super) fn duration(&self, o: usize) -> f32 {
        self.durations.get(o & (SLOTS - 1)).copied().unwrap_or(0.0)
    }

    /// Shape `i` (standing still at its place of `t = 0` until the next update).
    pub(super) fn set_shape(&mut self, i: usize, shape: &Shape<F>) {
        let axes = self.axes64;
        let (Some(slots), Some(count)) = (self.faces.get_mut(i), self.count.get_mut(i)) else {
            return;
        };
        let mut dmax = 0.0f64;
        for (slot, p) in slots.iter_mut().zip(shape.faces()) {
            *slot = Face32 {
                n: f(&p.normal),
                d: p.offset as f32,
                c: axes.map(|a| p.normal.dot(&a) as f32),
                beta: 0.0,
            };
            dmax = dmax.max(p.offset.abs());
        }
        let n = shape.faces().len();
        *count = if n <= MAX_FACES && n <= F { n as u8 } else { 0 };
        let b = shape.bounds();
        let bmag = b.min.abs().sup(&b.max.abs());
        let solid = dmax + bmag.x + bmag.y + bmag.z;
        if let (Some(lo), Some(hi), Some(m)) = (
            self.lo.get_mut(i),
            self.hi.get_mut(i),
            self.solid.get_mut(i),
        ) {
            *lo = f(&b.min);
            *hi = f(&b.max);
            *m = solid;
        }
        self.predict_one(i, &MoverState::STILL);
    }

    /// An update: each obstacle's shift and velocity, in order.
    pub(super) fn predict(&mut self, states: &[MoverState]) {
        for (i, st) in states.iter().enumerate() {
            self.predict_one(i, st);
        }
    }

    fn predict_one(&mut self, i: usize, st: &MoverState) {
        let (s, w) = (
            crate::geometry::vec3(st.shift),
            crate::geometry::vec3(st.velocity),
        );
        let finite = |x: f64| {
            if x.is_finite() {
                x as f32
            } else {
                f32::INFINITY
            }
        };
        let w32 = f(&w);
        if let Some(slots) = self.faces.get_mut(i) {
            for slot in slots.iter_mut() {
                slot.beta = -dot(&slot.n, &w32);
            }
        }
        let solid = self.solid.get(i).copied().unwrap_or(f64::INFINITY);
        if let (Some(ss), Some(ww), Some(mag), Some(wsum)) = (
            self.shift.get_mut(i),
            self.w.get_mut(i),
            self.mag.get_mut(i),
            self.wsum.get_mut(i),
        ) {
            *ss = f(&s);
            *ww = w32;
            *mag = finite(solid + l1(&s));
            *wsum = finite(l1(&w));
        }
    }

    /// A decision at grid coordinates `c` over the times of `when`.
    #[inline]
    pub(super) fn at(&self, c: [u32; 3], when: &When) -> At32 {
        let [i, j, k] = c.map(|x| x as f32);
        let [e0, e1, e2] = &self.axes;
        let o = &self.origin;
        let a =
            core::array::from_fn(|x| get(o, x) + i * get(e0, x) + j * get(e1, x) + k * get(e2, x));
        let (tau0, tau1, base) = (when.tau0 as f32, when.tau1 as f32, when.base as f32);
        At32 {
            a,
            tau0,
            tau1,
            quantum: when.quantum as f32,
            growth: when.growth as f32,
            base,
            times: tau0.abs() + tau1.abs() + base.abs() + when.absolute.abs() as f32,
        }
    }

    /// `E` for obstacle `i` at decision `d` (infinite when any bound is not finite).
    #[inline]
    fn error(&self, i: usize, d: &At32) -> f32 {
        let (mag, wsum) = (
            self.mag.get(i).copied().unwrap_or(f32::INFINITY),
            self.wsum.get(i).copied().unwrap_or(f32::INFINITY),
        );
        let e = MARGIN * (self.grid_mag + mag + (wsum + d.growth) * d.times);
        if self.bound && e < f32::MAX {
            e
        } else {
            f32::INFINITY
        }
    }

    /// Obstacle `i`'s box corners at its place of `t = 0`, shift and velocity.
    fn motion(&self, i: usize) -> Option<[&[f32; 3]; 4]> {
        Some([
            self.lo.get(i)?,
            self.hi.get(i)?,
            self.shift.get(i)?,
            self.w.get(i)?,
        ])
    }

    /// Whether obstacle `i`'s box swept over `[τ0, τ1]` and grown by the guard certainly
    /// misses the box of `d`'s point (plus the window's moves when `moves`).
    pub(super) fn box_clear(&self, i: usize, d: &At32, moves: bool) -> bool {
        let Some([lo, hi, s, w]) = self.motion(i) else {
            return false;
        };
        let e = self.error(i, d);
        let m = d.growth * (d.tau1 - d.base).max(0.0);
        (0..3).any(|x| {
            let (w0, w1) = (get(w, x) * d.tau0, get(w, x) * d.tau1);
            let min = get(lo, x) + get(s, x) + w0.min(w1) - m;
            let max = get(hi, x) + get(s, x) + w0.max(w1) + m;
            let (r0, r1) = if moves {
                (get(&self.reach_lo, x), get(&self.reach_hi, x))
            } else {
                (0.0, 0.0)
            };
            let a = get(&d.a, x);
            a + r0 - max > e || min - (a + r1) > e
        })
    }

    /// The time-independent part of every face value of obstacle `i` at `d`:
    /// `n·(a − s) − d`, into `out`; returns the faces a certificate may use.
    pub(super) fn faces_at(&self, i: usize, d: &At32, out: &mut [f32; F]) -> usize {
        let (Some(faces), Some(&n), Some(s)) =
            (self.faces.get(i), self.count.get(i), self.shift.get(i))
        else {
            return 0;
        };
        let n = usize::from(n);
        for (v, p) in out.iter_mut().zip(faces.iter().take(n)) {
            *v = dot(&p.n, &d.a) - dot(&p.n, s) - p.d;
        }
        n
    }
}

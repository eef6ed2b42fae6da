//! The window-aware lower bound `Q*` of the remaining length that
//! [`Heuristic::Detour`](super::Heuristic::Detour) uses, computed once per point at build time.

use super::Offsets;
use crate::frame::{Frame, GridCoord};

/// Window-aware lower bound of the length from grid point `from` to `goal`: no sequence of
/// `n` window moves (one per remaining plane) whose row and column steps sum to the goal's
/// offset is shorter, obstacles or not. The exact minimum is an integer program; this is its
/// Lagrangian (weak-duality) bound, which is valid for any multipliers `(u, v)`:
///
/// `Σ D(o_m) >= u·Δj + v·Δk + n · min_o (D(o) − u·a(o) − v·b(o))`
///
/// with `(a(o), b(o))` the row and column steps of offset `o`. The multipliers are the slopes
/// of the plane through the move lengths at the three lattice steps around the mean step
/// `(Δj/n, Δk/n)`, inside the window (its piecewise-linear interpolation: moves spread evenly,
/// larger row steps with larger column steps); when that plane supports all window lengths the bound equals
/// that interpolation, and otherwise the `min` lowers it, so it never overestimates; the
/// result is the larger of this and the straight-line distance (also a lower bound). On a
/// cubic grid it is the exact obstacle-free minimum (unit tests check it against brute force,
/// and its consistency, `Q*(p) <= D + Q*(next)`, on every move of the paper grid; should a
/// bound fall short of consistency elsewhere, the colony clamps rather than misreads). One
/// pass over the window per point, once, at build time. `0` on or past the goal's plane.
pub(crate) fn remaining_lower_bound<const S: usize>(
    offsets: &Offsets<S>,
    frame: &Frame,
    from: GridCoord,
    goal: GridCoord,
) -> f64 {
    let n = goal[0].saturating_sub(from[0]);
    let (dj, dk) = (goal[1].abs_diff(from[1]), goal[2].abs_diff(from[2]));
    moves_lower_bound(offsets, n, dj, dk, frame.step())
}

/// [`remaining_lower_bound`] for `n` moves of steps `h` summing to `(dj, dk)`.
pub(crate) fn moves_lower_bound<const S: usize>(
    offsets: &Offsets<S>,
    n: u32,
    dj: u32,
    dk: u32,
    h: [f64; 3],
) -> f64 {
    LowerBounds::new().bound(offsets, n, dj, dk, h)
}

/// Slots of the [`LowerBounds`] cache: a [3, 3] window has at most 18 lattice cells and
/// triangles (larger windows may miss, which costs time, never bits). 18 × 32 B of stack.
const CACHED: usize = 18;

/// [`moves_lower_bound`] with what repeats between the points of one grid computed once:
/// the window's half-widths and, per lattice cell of the mean step, the multipliers and the
/// minimum over the window (the same operations in the same order: the same bits).
pub(crate) struct LowerBounds {
    window: Option<(u32, u32)>,
    /// (cell key, u, v, min over the window); the key packs the cell's row and column and
    /// the triangle ([`cell_key`]).
    cells: [(u32, f64, f64, f64); CACHED],
    used: usize,
}

impl LowerBounds {
    /// An empty cache, for one grid's offsets and spacing.
    pub(crate) const fn new() -> Self {
        LowerBounds {
            window: None,
            cells: [(u32::MAX, 0.0, 0.0, 0.0); CACHED],
            used: 0,
        }
    }

    /// The bound of [`moves_lower_bound`]; `offsets` and `h` must be the same on every call.
    pub(crate) fn bound<const S: usize>(
        &mut self,
        offsets: &Offsets<S>,
        n: u32,
        dj: u32,
        dk: u32,
        h: [f64; 3],
    ) -> f64 {
        if n == 0 || offsets.count() == 0 {
            return 0.0;
        }
        // The lattice cell of the mean step, kept inside the window (at its edge the mean
        // step is the cell's upper corner), so that the plane is fitted to moves the window
        // allows.
        let (wa, wb) = *self.window.get_or_insert_with(|| half_widths(offsets));
        let qj = (dj / n).min(wa.saturating_sub(1));
        let qk = (dk / n).min(wb.saturating_sub(1));
        let (rj, rk) = (dj.saturating_sub(n * qj), dk.saturating_sub(n * qk));
        let upper = rj >= rk;
        let key = cell_key(qj, qk, upper);
        let (u, v, g) = match self.cells.iter().find(|c| c.0 == key) {
            Some(&(_, u, v, g)) => (u, v, g),
            None => {
                let (u, v) = multipliers(qj, qk, upper, h);
                let g = window_min(offsets, u, v);
                if let Some(slot) = self.cells.get_mut(self.used % CACHED) {
                    *slot = (key, u, v, g);
                }
                self.used = self.used.wrapping_add(1);
                (u, v, g)
            }
        };
        let dual = u * f64::from(dj) + v * f64::from(dk) + f64::from(n) * g;
        // The straight line is the continuous relaxation's bound; keep the larger.
        let (x, y, z) = (
            f64::from(n) * h[0],
            f64::from(dj) * h[1],
            f64::from(dk) * h[2],
        );
        dual.max(libm::sqrt(x * x + y * y + z * z))
    }
}

/// One key per lattice cell and triangle (cells below 2^15 on each axis: windows are far
/// smaller); `u32::MAX` is never a key.
fn cell_key(qj: u32, qk: u32, upper: bool) -> u32 {
    (qj & 0x7fff) << 16 | (qk & 0x7fff) << 1 | u32::from(upper)
}

/// The largest row and column steps of the window.
fn half_widths<const S: usize>(offsets: &Offsets<S>) -> (u32, u32) {
    let (mut wa, mut wb) = (0u32, 0u32);
    for o in 0..offsets.count() {
        let (a, b) = offsets.step(o);
        wa = wa.max(a.unsigned_abs());
        wb = wb.max(b.unsigned_abs());
    }
    (wa, wb)
}

/// The slopes `(u, v)` of the plane through the move lengths at the corners of the upper
/// (`upper`) or lower triangle of lattice cell `(qj, qk)`. Inlined, as it was before the
/// callers became generic over the table slots (outlined, the narrow grid's build measured
/// 0.8 M more instructions on the M4F: the one large build function is allocated anew).
#[inline(always)]
fn multipliers(qj: u32, qk: u32, upper: bool, h: [f64; 3]) -> (f64, f64) {
    let f = |a: u32, b: u32| {
        let (y, z) = (f64::from(a) * h[1], f64::from(b) * h[2]);
        libm::sqrt(h[0] * h[0] + y * y + z * z)
    };
    if upper {
        // Triangle (qj, qk), (qj+1, qk), (qj+1, qk+1).
        let u = f(qj + 1, qk) - f(qj, qk);
        (u, f(qj + 1, qk + 1) - f(qj + 1, qk))
    } else {
        // Triangle (qj, qk), (qj, qk+1), (qj+1, qk+1).
        let v = f(qj, qk + 1) - f(qj, qk);
        (f(qj + 1, qk + 1) - f(qj, qk + 1), v)
    }
}

/// `min_o (D(o) − u·a(o) − v·b(o))` over the window.
fn window_min<const S: usize>(offsets: &Offsets<S>, u: f64, v: f64) -> f64 {
    let mut g = f64::INFINITY;
    for o in 0..offsets.count() {
        let (a, b) = offsets.step(o);
        g = g.min(offsets.exact(o) - u * f64::from(a) - v * f64::from(b));
    }
    g
}

//! The window's move offsets and their per-offset tables, computed once per grid.
//!
//! A move's length depends only on its offset `(dj, dk)`, never on where it starts, so
//! lengths (exact `f64`, `f32`, and fixed point) and the distance part of the heuristic are
//! tables of at most [`MAX_OFFSETS`] entries (for [`super::Heuristic::Detour`], the move's
//! length as a log-domain code, see [`Offsets::detour`]). This is what keeps square roots out of the
//! colony's hot loop.

use crate::frame::Frame;
use crate::params::MAX_OFFSETS;

/// Table slots per offset table of a narrow grid: 64, so that an offset taken from a mask
/// bit (`o & 63`) is provably in bounds and the hot loop carries no bounds checks.
pub const SLOTS: usize = 64;

/// Table slots of a wide grid's offsets ([`Offsets<WIDE_SLOTS>`]): a path stores each move
/// as a byte, so no window may have more offsets than a byte numbers.
pub const WIDE_SLOTS: usize = 256;

/// Fractional bits of fixed-point lengths: a length `L` is stored as `L / d_max · 2^32`.
pub const LENGTH_FRAC_BITS: u32 = 32;

/// Per-offset tables of one grid, `S` slots each (a power of two from 64 to
/// [`WIDE_SLOTS`]; 64 by default, the narrow grid's).
#[derive(Clone, Copy, Debug)]
pub struct Offsets<const S: usize = SLOTS> {
    count: u8,
    dj: [i8; S],
    dk: [i8; S],
    delta: [i32; S],
    exact: [f64; S],
    single: [f32; S],
    fixed: [u64; S],
    inv_len: [u16; S],
    len_ratio: [u16; S],
    detour: [u16; S],
    rel: [u8; S],
    rel_ok: bool,
    d_max: f64,
}

/// Points a decision's window slice spans: see [`Offsets::window`].
pub(crate) const WINDOW_SPAN: usize = 256;

impl<const S: usize> Offsets<S> {
    const SLOTS_OK: () = assert!(
        S.is_power_of_two() && S >= SLOTS && S <= WIDE_SLOTS,
        "Offsets<S> needs S a power of two in 64..=256"
    );

    /// All-zero tables (no offsets): the state before a grid is built.
    pub const fn new() -> Self {
        let () = Self::SLOTS_OK;
        Offsets {
            count: 0,
            dj: [0; S],
            dk: [0; S],
            delta: [0; S],
            exact: [0.0; S],
            single: [0.0; S],
            fixed: [0; S],
            inv_len: [0; S],
            len_ratio: [0; S],
            detour: [0; S],
            rel: [0; S],
            rel_ok: false,
            // Zero, so that an unbuilt grid is all-zero bytes (it lands in .bss, not flash).
            d_max: 0.0,
        }
    }

    /// Most offsets these tables hold: [`MAX_OFFSETS`] for the narrow grid (its 7-byte
    /// mask), one less than the slots for a wide one (a byte counts them).
    pub const CAPACITY: usize = if S == SLOTS { MAX_OFFSETS } else { S - 1 };

    /// Tables for `window` on `frame`. The grid guarantees `(2a+1)(2b+1) <= CAPACITY`.
    #[cfg(test)]
    pub(crate) fn build(frame: &Frame, window: [u16; 2]) -> Self {
        let mut t = Offsets::new();
        t.rebuild(frame, window);
        t
    }

    /// Tables for `window` on `frame`, built in place: the tables are 2 KB, which a
    /// microcontroller's stack should not carry as a temporary. The grid guarantees
    /// `(2a+1)(2b+1) <= CAPACITY`.
    pub(crate) fn rebuild(&mut self, frame: &Frame, window: [u16; 2]) {
        *self = Offsets::new();
        let t = self;
        let (wa, wb) = (i32::from(window[0]), i32::from(window[1]));
        let [_, rows, cols] = frame.dims();
        let h = frame.step();
        let plane = (rows * cols) as i32;
        let mut n = 0usize;
        let mut d_min = f64::INFINITY;
        t.d_max = 0.0;
        for dj in -wa..=wa {
            for dk in -wb..=wb {
                if n >= Self::CAPACITY {
                    break;
                }
                let (a, b) = (f64::from(dj) * h[1], f64::from(dk) * h[2]);
                let d = libm::sqrt(h[0] * h[0] + a * a + b * b);
                set(&mut t.dj, n, dj as i8);
                set(&mut t.dk, n, dk as i8);
                set(&mut t.delta, n, plane + dj * cols as i32 + dk);
                set(&mut t.exact, n, d);
                set(&mut t.single, n, d as f32);
                d_min = d_min.min(d);
                t.d_max = t.d_max.max(d);
                n += 1;
            }
        }
        t.count = n as u8;
        t.set_rel();
        if n > 0 {
            t.d_max = t.exact.iter().take(n).fold(0.0, |m, d| m.max(*d));
        }
        let scale = libm::ldexp(1.0, LENGTH_FRAC_BITS as i32) / t.d_max;
        for o in 0..n {
            let d = t.exact.get(o).copied().unwrap_or(t.d_max);
            set(&mut t.fixed, o, libm::round(d * scale) as u64);
            set(&mut t.inv_len, o, quantize_ratio(d_min / d));
            set(&mut t.len_ratio, o, quantize_ratio(d / t.d_max));
        }
    }

    /// Fills [`Offsets::window`]'s table: each offset's delta less the first one's, when
    /// all of them fit a byte (a window spanning fewer than [`WINDOW_SPAN`] points).
    fn set_rel(&mut self) {
        let d0 = self.delta(0);
        let mut ok = self.count > 0 && d0 >= 0;
        for o in 0..self.count() {
            match u8::try_from(self.delta(o) - d0) {
                Ok(r) => set(&mut self.rel, o, r),
                Err(_) => ok = false,
            }
        }
        self.rel_ok = ok;
    }

    /// For windows spanning fewer than [`WINDOW_SPAN`] points (the paper scene's: 133):
    /// the first offset's delta and every offset's distance from it, so that a decision
    /// can take one fixed-size slice of the point tables and index it by a byte, with no
    /// bounds check per candidate. `None` for wider windows.
    #[inline]
    pub(crate) fn window(&self) -> Option<(i32, &[u8; SLOTS])> {
        let rel = self.rel.first_chunk::<SLOTS>().filter(|_| S == SLOTS)?;
        self.rel_ok.then_some((self.delta(0), rel))
    }

    /// Number of offsets in the window.
    #[inline]
    pub fn count(&self) -> usize {
        usize::from(self.count)
    }

    /// Row and column step of offset `o`.
    #[inline]
    pub fn step(&self, o: usize) -> (i32, i32) {
        (
            i32::from(self.dj.get(o & (S - 1)).copied().unwrap_or(0)),
            i32::from(self.dk.get(o & (S - 1)).copied().unwrap_or(0)),
        )
    }

    /// Dense-index difference of offset `o` (next plane included).
    #[inline]
    pub fn delta(&self, o: usize) -> i32 {
        self.delta.get(o & (S - 1)).copied().unwrap_or(0)
    }

    /// Exact move length of offset `o`.
    #[inline]
    pub fn exact(&self, o: usize) -> f64 {
        self.exact.get(o & (S - 1)).copied().unwrap_or(0.0)
    }

    /// Move length of offset `o` in `f32` (the reference kernel).
    #[inline]
    pub fn single(&self, o: usize) -> f32 {
        self.single.get(o & (S - 1)).copied().unwrap_or(0.0)
    }

    /// Move length of offset `o` in fixed point: `D(o)/D_max` with [`LENGTH_FRAC_BITS`]
    /// fractional bits, so at most 2^32 (the colony's length sums rely on it).
    #[inline]
    pub fn fixed(&self, o: usize) -> u64 {
        self.fixed.get(o & (S - 1)).copied().unwrap_or(0)
    }

    /// `d_min / D(o)` in Q16 (at most 65535): the distance part of η = S / (D·Q).
    #[inline]
    pub fn inv_len(&self, o: usize) -> u16 {
        self.inv_len.get(o & (S - 1)).copied().unwrap_or(0)
    }

    /// `D(o) / d_max` in Q16: the distance part of the paper's literal H = D·S·Q.
    #[inline]
    pub fn len_ratio(&self, o: usize) -> u16 {
        self.len_ratio.get(o & (S - 1)).copied().unwrap_or(0)
    }

    /// Fills the [`Offsets::detour`] table for sharpness `lambda` (e-folds per plane step
    /// `h0`); all zero when `lambda` is `None`.
    pub(crate) fn set_detour(&mut self, lambda: Option<f64>, h0: f64) {
        for o in 0..self.count() {
            let code = match lambda {
                Some(l) => detour_code(l * self.exact(o) / h0),
                None => 0,
            };
            set(&mut self.detour, o, code);
        }
    }

    /// For [`super::Heuristic::Detour`] grids: the move length `D(o)` as a log-domain code,
    /// `round(λ·D(o)/h0 · 64/ln 2)` (see [`detour_code`]), so that `2^(−code/64)` is
    /// `e^(−λ·D/h0)`. 0 on other grids.
    #[inline]
    pub fn detour(&self, o: usize) -> u16 {
        self.detour.get(o & (S - 1)).copied().unwrap_or(0)
    }

    /// The whole [`Offsets::delta`] table: the colony's candidate loop indexes it with a
    /// mask bit (`o & 63`), so it needs no per-call accessor.
    #[inline]
    pub(crate) fn delta_table(&self) -> &[i32; SLOTS] {
        self.delta.first_chunk().unwrap_or(&[0; SLOTS])
    }

    /// The distance factor table of a heuristic: [`Offsets::len_ratio`] for the literal
    /// product, [`Offsets::inv_len`] otherwise.
    #[inline]
    pub(crate) fn factor_table(&self, literal: bool) -> &[u16; SLOTS] {
        let t = if literal {
            &self.len_ratio
        } else {
            &self.inv_len
        };
        t.first_chunk().unwrap_or(&[0; SLOTS])
    }

    /// The whole [`Offsets::detour`] table.
    #[inline]
    pub(crate) fn detour_table(&self) -> &[u16; SLOTS] {
        self.detour.first_chunk().unwrap_or(&[0; SLOTS])
    }

    /// Converts a fixed-point length back to world units.
    pub fn fixed_to_world(&self, len: u64) -> f64 {
        libm::ldexp(len as f64, -(LENGTH_FRAC_BITS as i32)) * self.d_max
    }

    /// Converts a world length to fixed point (rounded; saturates at `u64::MAX`).
    pub fn world_to_fixed(&self, len: f64) -> u64 {
        if self.d_max <= 0.0 {
            return 0;
        }
        let v = libm::round(libm::ldexp(len / self.d_max, LENGTH_FRAC_BITS as i32));
        if v >= 1.8e19 {
            u64::MAX
        } else {
            v.max(0.0) as u64
        }
    }
}

impl<const S: usize> Default for Offsets<S> {
    fn default() -> Self {
        Self::new()
    }
}

/// A ratio in (0, 1] as Q16, at least 1 so that a feasible move never weighs zero.
#[inline(never)] // build time only: one copy (flash on the boards)
pub(crate) fn quantize_ratio(x: f64) -> u16 {
    let v = libm::round(x * 65535.0);
    if v >= 65535.0 {
        u16::MAX
    } else if v >= 1.0 {
        v as u16
    } else {
        1
    }
}

/// Units of a log-domain weight code per halving of the weight: a code `c` stands for the
/// factor `2^(−c/64)`.
pub const DETOUR_CODE_PER_HALVING: u32 = 64;

/// The log-domain code of the factor `e^(−x)` (`x >= 0` e-folds): `round(x·64/ln 2)`, modulo
/// 2^16 (the colony only ever takes differences of nearby codes, in wrapping arithmetic), and
/// never 0, so that 0 keeps meaning "not live" in the η table (the bump is 1/64 halving).
#[inline(never)] // build time only: one copy (flash on the boards)
pub fn detour_code(x: f64) -> u16 {
    let v =
        libm::round(x.max(0.0) * (f64::from(DETOUR_CODE_PER_HALVING) / core::f64::consts::LN_2));
    let c = if v.is_finite() && v < 1.8e19 {
        (v as u64 & 0xFFFF) as u16
    } else {
        0
    };
    c.max(1)
}

fn set<T: Copy>(arr: &mut [T], i: usize, v: T) {
    if let Some(slot) = arr.get_mut(i) {
        *slot = v;
    }
}

//! Grid layer: the static, fixed-capacity layered grid the colonies walk on.
//!
//! Built once per scene ([`Grid::build`]) into storage the caller owns (a `static` on the
//! target). After the build every table the colonies need is ready, so planning does no
//! geometry, no floating point and no square roots:
//!
//! - **live points**: free, reachable from the start by valid moves, and able to reach the
//!   goal (a backward reachability pass prunes dead ends, so no ant is ever stuck);
//! - **move masks**: for each live point, one bit per window offset whose move is valid and
//!   lands on a live point. Only live points get a mask (7 bytes each), addressed by the rank
//!   of the point in a live-point bitmap; this halves the memory of the paper scene;
//! - **η** (`u16`, one per grid point, 0 = not live): the point-dependent part of the
//!   heuristic, S/Q for the default η = S/(D·Q) or S·Q for the paper's literal H = D·S·Q,
//!   normalised to Q16; for [`Heuristic::Detour`], a log-domain code of S·e^(−λ·Q*).
//!   The distance part D lives in the per-offset [`Offsets`] tables.
//!
//! Capacities are const generics: `P` grid points, `L` live points, `W = ⌈P/32⌉` bitmap
//! words (checked at compile time), and the window's: `S` offset-table slots and `B` mask
//! bytes per live point. The default, `S = 64, B = 7`, is the *narrow* grid the firmware
//! keeps (at most [`MAX_OFFSETS`] = 56 offsets, a window of [3, 3]); a *wide* grid
//! ([`WideGrid`]-style: `S` = [`WIDE_SLOTS`], `B` up to 32) holds up to `8·B` offsets (a
//! byte per move: at most 255), for the host. Narrow code paths are chosen by the constants
//! (`B == 7`), so a narrow grid compiles to the code it had before wide grids existed. A
//! scene that does not fit is a [`GridError`].

mod build;
#[cfg(test)]
mod detour_tests;
mod error;
mod lower_bound;
mod offsets;

pub(crate) use offsets::quantize_ratio;

pub use crate::params::{Heuristic, MAX_OFFSETS};
pub use build::probe::FilterCounts;
pub use error::GridError;
pub(crate) use offsets::WINDOW_SPAN;
pub use offsets::{
    DETOUR_CODE_PER_HALVING, LENGTH_FRAC_BITS, Offsets, SLOTS, WIDE_SLOTS, detour_code,
};

use crate::frame::{Frame, GridCoord};
use crate::geometry::Vec3;

/// Default sharpness λ of [`Heuristic::Detour`], in e-folds of weight per plane step of extra
/// length: a move that adds 1/3 step to the estimated path length weighs e^(−1) ≈ 0.37 as
/// much. On the paper scene every λ from 2 to 8 gives the optimum in 100 of 100 runs with the
/// tuned preset; 3 is the middle of that range in log scale (`examples/tune.rs`).
pub const DETOUR_LAMBDA: f64 = 3.0;

/// Largest accepted λ for [`Grid::build_detour`].
pub const DETOUR_LAMBDA_MAX: f64 = 16.0;

/// What a build found, for logs and reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridStats {
    /// Grid points (planes × rows × columns).
    pub points: u32,
    /// Points outside every inflated obstacle and inside the bounds.
    pub free: u32,
    /// Live points (see the module docs).
    pub live: u32,
    /// Whether the start can reach the goal at all.
    pub reachable: bool,
}

/// The layered grid with capacity for `P` points, `L` live points, `W` bitmap words, `S`
/// offset-table slots and `B` mask bytes per live point (see the module docs).
#[derive(Clone, Debug)]
pub struct Grid<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize = SLOTS,
    const B: usize = NARROW_MASK_BYTES,
> {
    frame: Option<Frame>,
    heuristic: Heuristic,
    lambda: f64,
    offsets: Offsets<S>,
    live_bits: [u32; W],
    live_rank: [u32; W],
    masks: [[u8; B]; L],
    eta: [u16; P],
    stats: GridStats,
    filter: FilterCounts,
    generation: u32,
}

/// Mask bytes per live point of the narrow grid: 56 offsets.
pub const NARROW_MASK_BYTES: usize = 7;

/// Mask words of a wide grid's decision: [`WIDE_SLOTS`] bits.
pub const WIDE_WORDS: usize = WIDE_SLOTS / 64;

impl<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Grid<P, L, W, S, B>
{
    const CAPACITY_OK: () = assert!(
        W * 32 >= P && P > 0 && P <= u32::MAX as usize && L <= u32::MAX as usize,
        "Grid<P, L, W> needs W >= ceil(P / 32)"
    );
    const WINDOW_OK: () = assert!(
        (S == SLOTS && B == NARROW_MASK_BYTES) || (S == WIDE_SLOTS && B > 8 && B <= 32),
        "Grid needs S = 64, B = 7 (narrow) or S = 256, B in 9..=32 (wide)"
    );

    /// Whether this is the narrow grid type (the firmware's): its code paths are the ones
    /// tuned for the Cortex-M4.
    pub const NARROW: bool = B == NARROW_MASK_BYTES;

    /// Most window offsets this grid type holds.
    pub const MAX_OFFSETS: usize = if Self::NARROW {
        MAX_OFFSETS
    } else {
        let bits = 8 * B;
        if bits < WIDE_SLOTS {
            bits
        } else {
            WIDE_SLOTS - 1
        }
    };

    /// An empty grid; `const` so it can be a `static`.
    pub const fn new() -> Self {
        let () = Self::CAPACITY_OK;
        let () = Self::WINDOW_OK;
        Grid {
            frame: None,
            heuristic: Heuristic::Ratio,
            lambda: 0.0,
            offsets: Offsets::new(),
            live_bits: [0; W],
            live_rank: [0; W],
            masks: [[0; B]; L],
            eta: [0; P],
            stats: GridStats {
                points: 0,
                free: 0,
                live: 0,
                reachable: false,
            },
            filter: FilterCounts {
                moves_filtered: 0,
                moves_exact: 0,
                points_filtered: 0,
                points_exact: 0,
                bounds_exact: 0,
            },
            generation: 0,
        }
    }

    /// Bytes of RAM this grid type occupies (its whole capacity).
    pub const fn memory_bytes() -> usize {
        core::mem::size_of::<Self>()
    }

    /// Bytes of this grid's tables that the last build filled: η of every point, the live
    /// bitmap and its ranks, the mask of every live point, and the offset tables (what a grid
    /// sized for exactly this scene would take; [`Grid::memory_bytes`] is the capacity's).
    pub fn used_bytes(&self) -> usize {
        let points = self.stats.points as usize;
        2 * points
            + 8 * points.div_ceil(32)
            + B * self.stats.live as usize
            + core::mem::size_of::<Offsets<S>>()
    }

    /// The frame of the last successful build.
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// The heuristic the η table holds.
    pub fn heuristic(&self) -> Heuristic {
        self.heuristic
    }

    /// The sharpness λ of a [`Heuristic::Detour`] grid (`None` for the other heuristics).
    pub fn detour_lambda(&self) -> Option<f64> {
        (self.heuristic == Heuristic::Detour).then_some(self.lambda)
    }

    /// The window-aware lower bound `Q*` of the remaining length from point `g` to the goal
    /// that [`Heuristic::Detour`] uses (any heuristic; 0 before a build). Build-time code:
    /// `f64` and square roots, not for a hot loop.
    pub fn lower_bound_to_goal(&self, g: u32) -> f64 {
        match self.frame {
            Some(f) => lower_bound::remaining_lower_bound(
                &self.offsets,
                &f,
                f.coord(g),
                f.coord(self.goal()),
            ),
            None => 0.0,
        }
    }

    /// Counts from the last build.
    pub fn stats(&self) -> GridStats {
        self.stats
    }

    /// How often the last build's geometric tests went to the exact `f64` test (the `f32`
    /// filter decides the rest with the same verdict: `geometry::filter`).
    pub fn filter_counts(&self) -> FilterCounts {
        self.filter
    }

    /// Changes on every build; colonies use it to notice a rebuilt grid.
    pub fn generation(&self) -> u32 {
        self.generation
    }

    /// The per-offset tables.
    #[inline]
    pub fn offsets(&self) -> &Offsets<S> {
        &self.offsets
    }

    /// Number of planes (0 before a build).
    pub fn planes(&self) -> u32 {
        self.frame.map_or(0, |f| f.dims()[0])
    }

    /// Dense index of the start point.
    pub fn start(&self) -> u32 {
        self.frame.and_then(|f| f.index(f.start())).unwrap_or(0)
    }

    /// Dense index of the goal point.
    pub fn goal(&self) -> u32 {
        self.frame.and_then(|f| f.index(f.goal())).unwrap_or(0)
    }

    /// Whether a valid path from start to goal exists (found by the reachability passes).
    pub fn is_reachable(&self) -> bool {
        self.frame.is_some() && self.stats.reachable
    }

    /// Whether dense point `g` is live.
    #[inline]
    pub fn is_live(&self, g: u32) -> bool {
        self.eta(g) != 0
    }

    /// The η entry of point `g` (0 when the point is not live): Q16 for
    /// [`Heuristic::Ratio`] and [`Heuristic::Product`], the log-domain code of
    /// [`Heuristic::Detour`] otherwise.
    #[inline]
    pub fn eta(&self, g: u32) -> u16 {
        self.eta.get(g as usize).copied().unwrap_or(0)
    }

    /// The whole η table, indexed by dense point (see [`Grid::eta`]).
    #[inline]
    pub(crate) fn eta_table(&self) -> &[u16; P] {
        &self.eta
    }

    /// Feasible moves from live point `g`: bit `o` set when offset `o` is valid and lands on
    /// a live point. 0 for points that are not live and for the goal. On a wide grid, the
    /// first 64 offsets only: [`Grid::mask_words`] has them all.
    #[inline]
    pub fn mask(&self, g: u32) -> u64 {
        if Self::NARROW {
            self.narrow_mask(g)
        } else {
            self.mask_words(g)[0]
        }
    }

    /// [`Grid::mask`] of a narrow grid: its 7 mask bytes.
    #[inline]
    fn narrow_mask(&self, g: u32) -> u64 {
        let Some(r) = self.rank(g) else { return 0 };
        match self
            .masks
            .get(r as usize)
            .and_then(|b| b.first_chunk::<7>())
        {
            // Two overlapping 32-bit words (bytes 0-3 and 3-6): two loads on a 32-bit core.
            Some(b) => {
                let lo = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                let hi = u32::from_le_bytes([b[3], b[4], b[5], b[6]]) >> 8;
                u64::from(lo) | u64::from(hi) << 32
            }
            None => 0,
        }
    }

    /// Feasible moves from live point `g`, every offset: bit `o % 64` of word `o / 64` (on a
    /// narrow grid, word 0 is [`Grid::mask`] and the rest are 0).
    #[inline]
    pub fn mask_words(&self, g: u32) -> [u64; WIDE_WORDS] {
        let mut out = [0u64; WIDE_WORDS];
        if Self::NARROW {
            out[0] = self.narrow_mask(g);
            return out;
        }
        let Some(b) = self.rank(g).and_then(|r| self.masks.get(r as usize)) else {
            return out;
        };
        for (w, chunk) in out.iter_mut().zip(b.chunks(8)) {
            let mut bytes = [0u8; 8];
            bytes.iter_mut().zip(chunk).for_each(|(d, s)| *d = *s);
            *w = u64::from_le_bytes(bytes);
        }
        out
    }

    /// Whether offset `o` is a feasible move from `g` (see [`Grid::mask_words`]).
    #[inline]
    pub fn has_move(&self, g: u32, o: usize) -> bool {
        if Self::NARROW {
            return o < 64 && self.mask(g) & (1u64 << (o & 63)) != 0;
        }
        self.mask_words(g)
            .get(o / 64)
            .is_some_and(|w| w >> (o % 64) & 1 == 1)
    }

    /// Calls `f` for every feasible move from `g`, lowest offset first.
    #[inline]
    pub fn for_each_move(&self, g: u32, mut f: impl FnMut(usize)) {
        let mut bits = |base: usize, mut m: u64| {
            while m != 0 {
                f(base + m.trailing_zeros() as usize);
                m &= m - 1;
            }
        };
        if Self::NARROW {
            bits(0, self.narrow_mask(g));
            return;
        }
        for (w, word) in self.mask_words(g).into_iter().enumerate() {
            bits(64 * w, word);
        }
    }

    /// Target of offset `o` from `g` (wrapping; meaningful when the mask bit is set).
    #[inline]
    pub fn target(&self, g: u32, o: usize) -> u32 {
        g.wrapping_add_signed(self.offsets.delta(o))
    }

    /// Grid coordinates of dense point `g`.
    pub fn coord(&self, g: u32) -> GridCoord {
        self.frame.map_or([0; 3], |f| f.coord(g))
    }

    /// World position of dense point `g`.
    pub fn world(&self, g: u32) -> Vec3 {
        self.frame.map_or(Vec3::zeros(), |f| f.world(f.coord(g)))
    }

    /// Index of `g` among the live points, when it is live: the slot of its per-live-point
    /// data (masks here, costs in the optimum).
    #[inline]
    pub fn rank(&self, g: u32) -> Option<u32> {
        let w = (g >> 5) as usize;
        let bits = *self.live_bits.get(w)?;
        let below = bits & ((1u32 << (g & 31)) - 1);
        let here = (bits >> (g & 31)) & 1;
        (here == 1).then(|| self.live_rank.get(w).copied().unwrap_or(0) + below.count_ones())
    }
}

impl<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize> Default
    for Grid<P, L, W, S, B>
{
    fn default() -> Self {
        Self::new()
    }
}

/// Bitmap words needed for `points` grid points: the `W` of `Grid<P, L, W>`.
pub const fn words_for(points: usize) -> usize {
    points.div_ceil(32)
}

#[cfg(test)]
mod tests;

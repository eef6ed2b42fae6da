//! The window of one live point, for the forward pass: its clear moves, the live points they
//! make, and its safety factor.

use super::{Ctx, FREE, Flags, LIVE, REACH};
use crate::frame::GridCoord;
use crate::grid::WIDE_WORDS;

/// A set of window offsets, one bit each: a `u64` on the narrow grid (the code it always
/// had), words on a wide one.
pub(super) trait MoveBits: Copy {
    /// No offset.
    const EMPTY: Self;
    /// Adds offset `o`.
    fn add(&mut self, o: usize);
    /// The offsets of `self` that land on a live point from `g`.
    fn live<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize, const S: usize>(
        self,
        flags: &Fl,
        ctx: &Ctx<'_, O, V, F, S>,
        g: u32,
    ) -> Self;
    /// Stores the set in a live point's mask bytes.
    fn store(self, dst: &mut [u8]);
    /// Loads the set from a live point's mask bytes.
    fn load(src: &[u8]) -> Self;
}

impl MoveBits for u64 {
    const EMPTY: Self = 0;
    #[inline(always)]
    fn add(&mut self, o: usize) {
        *self |= 1 << o;
    }
    #[inline(always)]
    fn live<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize, const S: usize>(
        self,
        flags: &Fl,
        ctx: &Ctx<'_, O, V, F, S>,
        g: u32,
    ) -> Self {
        live_moves(flags, ctx, g, self, 0)
    }
    #[inline(always)]
    fn store(self, dst: &mut [u8]) {
        if let Some(m) = dst.first_chunk_mut::<7>() {
            let b = self.to_le_bytes();
            *m = [b[0], b[1], b[2], b[3], b[4], b[5], b[6]];
        }
    }
    #[inline(always)]
    fn load(src: &[u8]) -> Self {
        src.first_chunk::<7>().map_or(0, |m| {
            u64::from_le_bytes([m[0], m[1], m[2], m[3], m[4], m[5], m[6], 0])
        })
    }
}

impl MoveBits for [u64; WIDE_WORDS] {
    const EMPTY: Self = [0; WIDE_WORDS];
    fn add(&mut self, o: usize) {
        if let Some(w) = self.get_mut(o / 64) {
            *w |= 1 << (o % 64);
        }
    }
    fn live<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize, const S: usize>(
        self,
        flags: &Fl,
        ctx: &Ctx<'_, O, V, F, S>,
        g: u32,
    ) -> Self {
        let mut out = self;
        for (w, word) in out.iter_mut().enumerate() {
            *word = live_moves(flags, ctx, g, *word, 64 * w);
        }
        out
    }
    fn store(self, dst: &mut [u8]) {
        for (chunk, w) in dst.chunks_mut(8).zip(self) {
            chunk
                .iter_mut()
                .zip(w.to_le_bytes())
                .for_each(|(d, b)| *d = b);
        }
    }
    fn load(src: &[u8]) -> Self {
        let mut out = Self::EMPTY;
        for (w, chunk) in out.iter_mut().zip(src.chunks(8)) {
            let mut b = [0u8; 8];
            b.iter_mut().zip(chunk).for_each(|(d, s)| *d = *s);
            *w = u64::from_le_bytes(b);
        }
        out
    }
}

/// The window of live point `g` at `c`, with `slab` the plane's obstacles. Marks [`LIVE`]
/// every [`REACH`] target of a clear move; returns the clear moves to free points (bit `o`
/// for offset `o`) and the safety factor S = (Num − UNum) / Num over the window in the next
/// plane (Num: window points inside the bounds; UNum: those not free or not reached by a
/// valid move). Every move is tested once.
pub(super) fn of<
    M: MoveBits,
    Fl: Flags + ?Sized,
    const O: usize,
    const V: usize,
    const F: usize,
    const S: usize,
>(
    flags: &mut Fl,
    ctx: &Ctx<'_, O, V, F, S>,
    g: u32,
    c: GridCoord,
    slab: u64,
) -> (M, f64) {
    let (mut num, mut reached, mut clear) = (0u32, 0u32, M::EMPTY);
    let mut moves = ctx.probe.at(c, slab);
    for o in 0..ctx.offsets.count() {
        let Some((t, tc)) = ctx.target(g, c, o) else {
            continue;
        };
        if !ctx.probe.in_bounds(tc) {
            continue;
        }
        num += 1;
        let f = flags.get(t);
        if f & FREE == 0 || !moves.clear(tc) {
            continue;
        }
        reached += 1;
        clear.add(o);
        if f & REACH != 0 && f & LIVE == 0 {
            flags.set(t, LIVE);
        }
    }
    let s = if num == 0 {
        0.0
    } else {
        f64::from(reached) / f64::from(num)
    };
    (clear, s)
}

/// The clear moves of `clear` from `g` that land on a live point (bit `o` for offset
/// `base + o`).
#[inline(always)]
fn live_moves<
    Fl: Flags + ?Sized,
    const O: usize,
    const V: usize,
    const F: usize,
    const S: usize,
>(
    flags: &Fl,
    ctx: &Ctx<'_, O, V, F, S>,
    g: u32,
    clear: u64,
    base: usize,
) -> u64 {
    let (mut bits, mut out) = (clear, 0u64);
    while bits != 0 {
        let o = bits.trailing_zeros();
        bits &= bits - 1;
        let t = g.wrapping_add_signed(ctx.offsets.delta(base + o as usize));
        if flags.get(t) & LIVE != 0 {
            out |= 1 << o;
        }
    }
    out
}

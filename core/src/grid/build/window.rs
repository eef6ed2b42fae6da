//! The window of one live point, for the forward pass: its clear moves, the live points they
//! make, and its safety factor.

use super::{Ctx, FREE, Flags, LIVE, REACH};
use crate::frame::GridCoord;

/// The window of live point `g` at `c`, with `slab` the plane's obstacles. Marks [`LIVE`]
/// every [`REACH`] target of a clear move; returns the clear moves to free points (bit `o`
/// for offset `o`) and the safety factor S = (Num − UNum) / Num over the window in the next
/// plane (Num: window points inside the bounds; UNum: those not free or not reached by a
/// valid move). Every move is tested once.
pub(super) fn of<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize>(
    flags: &mut Fl,
    ctx: &Ctx<'_, O, V, F>,
    g: u32,
    c: GridCoord,
    slab: u64,
) -> (u64, f64) {
    let (mut num, mut reached, mut clear) = (0u32, 0u32, 0u64);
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
        clear |= 1 << o;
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

/// The clear moves of `clear` from `g` that land on a live point (bit `o` for offset `o`).
pub(super) fn live_moves<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize>(
    flags: &Fl,
    ctx: &Ctx<'_, O, V, F>,
    g: u32,
    clear: u64,
) -> u64 {
    let (mut bits, mut out) = (clear, 0u64);
    while bits != 0 {
        let o = bits.trailing_zeros();
        bits &= bits - 1;
        let t = g.wrapping_add_signed(ctx.offsets.delta(o as usize));
        if flags.get(t) & LIVE != 0 {
            out |= 1 << o;
        }
    }
    out
}

//! The window of one live point: its feasible moves and its safety factor, for pass 5.

use super::{Ctx, FREE, Flags, LIVE};
use crate::frame::GridCoord;

/// The window of live point `g` at `c`: calls `feasible(o)` for every offset `o` whose move
/// is valid and lands on a live point, and returns the safety factor S = (Num − UNum) / Num
/// over the window in the next plane (Num: window points inside the bounds; UNum: those not
/// free or not reached by a valid move). `slab` is the plane's obstacles.
pub(super) fn of<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize>(
    flags: &Fl,
    ctx: &Ctx<'_, O, V, F>,
    g: u32,
    c: GridCoord,
    slab: u64,
    mut feasible: impl FnMut(usize),
) -> f64 {
    let (mut num, mut reached) = (0u32, 0u32);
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
        if f & LIVE != 0 {
            feasible(o);
        }
    }
    if num == 0 {
        0.0
    } else {
        f64::from(reached) / f64::from(num)
    }
}

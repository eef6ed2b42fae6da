//! Pass 3: goal-reaching points reachable from the start, plane by plane forwards.

use super::{Ctx, Flags, LIVE, REACH};

/// Marks [`LIVE`] the start (if it reaches the goal) and every [`REACH`] point with a clear
/// move from a point marked before it.
pub(super) fn mark<Fl: Flags + ?Sized, const O: usize, const V: usize, const F: usize>(
    flags: &mut Fl,
    ctx: &Ctx<'_, O, V, F>,
    start: u32,
) {
    if flags.get(start) & REACH == 0 {
        return;
    }
    flags.set(start, LIVE);
    let last = ctx.frame.dims()[0] - 1;
    for i in 0..last {
        let slab = ctx.probe.slab(i);
        for g in ctx.frame.plane_range(i) {
            if flags.get(g) & LIVE == 0 {
                continue;
            }
            let c = ctx.frame.coord(g);
            let mut moves = ctx.probe.at(c, slab);
            for o in 0..ctx.offsets.count() {
                let Some((t, tc)) = ctx.target(g, c, o) else {
                    continue;
                };
                let f = flags.get(t);
                if f & REACH != 0 && f & LIVE == 0 && moves.clear(tc) {
                    flags.set(t, LIVE);
                }
            }
        }
    }
}

//! Pass 2: points that reach the goal, plane by plane backwards.

use super::{Ctx, FREE, Flags, REACH};

/// Marks [`REACH`] every free point with a clear move to a point marked before it (the goal
/// first).
pub(super) fn mark<
    Fl: Flags + ?Sized,
    const O: usize,
    const V: usize,
    const F: usize,
    const S: usize,
>(
    flags: &mut Fl,
    ctx: &Ctx<'_, O, V, F, S>,
    goal: u32,
) {
    if flags.get(goal) & FREE != 0 {
        flags.set(goal, REACH);
    }
    let last = ctx.frame.dims()[0] - 1;
    for i in (0..last).rev() {
        let slab = ctx.probe.slab(i);
        for g in ctx.frame.plane_range(i) {
            if flags.get(g) & FREE == 0 {
                continue;
            }
            let c = ctx.frame.coord(g);
            let mut moves = ctx.probe.at(c, slab);
            let reaches = (0..ctx.offsets.count()).any(|o| {
                ctx.target(g, c, o)
                    .is_some_and(|(t, tc)| flags.get(t) & REACH != 0 && moves.clear(tc))
            });
            if reaches {
                flags.set(g, REACH);
            }
        }
    }
}

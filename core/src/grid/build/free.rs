//! Pass 1: free points (inside the bounds, outside every inflated obstacle).

use super::{Ctx, FREE, Flags};

/// Marks every free point [`FREE`] (and clears every other flag); returns how many.
pub(super) fn mark<
    Fl: Flags + ?Sized,
    const O: usize,
    const V: usize,
    const F: usize,
    const S: usize,
>(
    flags: &mut Fl,
    ctx: &Ctx<'_, O, V, F, S>,
) -> u32 {
    let mut n = 0;
    for g in 0..ctx.frame.len() {
        let free = ctx.probe.is_free(ctx.frame.coord(g));
        flags.put(g, if free { FREE } else { 0 });
        n += u32::from(free);
    }
    n
}

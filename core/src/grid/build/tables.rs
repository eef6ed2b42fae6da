//! Pass 5 of the dense grid: the move masks and η, plane by plane forwards. Plane `i`'s
//! flags become η only after they were read, while plane `i+1`'s flags (the targets) are
//! still intact.

use super::eta::Eta;
use super::{Ctx, LIVE, window};
use crate::grid::{Grid, Heuristic};

impl<const P: usize, const L: usize, const W: usize> Grid<P, L, W> {
    pub(super) fn fill_tables<const O: usize, const V: usize, const F: usize>(
        &mut self,
        ctx: &Ctx<'_, O, V, F>,
        goal: u32,
        h: Heuristic,
        lambda: f64,
    ) {
        let planes = ctx.frame.dims()[0];
        let mut eta = Eta::new(&ctx.frame, h, lambda);
        for i in 0..planes {
            let slab = if i + 1 < planes { ctx.probe.slab(i) } else { 0 };
            for g in ctx.frame.plane_range(i) {
                let flags = self.eta.get(g as usize).copied().unwrap_or(0);
                if flags & LIVE == 0 {
                    if let Some(e) = self.eta.get_mut(g as usize) {
                        *e = 0;
                    }
                    continue;
                }
                let c = ctx.frame.coord(g);
                let (mut mask, mut safety) = (0u64, 1.0);
                if g != goal {
                    safety = window::of(self.eta.as_slice(), ctx, g, c, slab, |o| mask |= 1 << o);
                }
                if let Some(r) = self.rank(g) {
                    if let Some(m) = self.masks.get_mut(r as usize) {
                        let b = mask.to_le_bytes();
                        *m = [b[0], b[1], b[2], b[3], b[4], b[5], b[6]];
                    }
                }
                let value = eta.of(&ctx.frame, &ctx.offsets, c, safety);
                if let Some(e) = self.eta.get_mut(g as usize) {
                    *e = value;
                }
            }
        }
    }
}

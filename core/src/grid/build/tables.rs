//! Passes 3-5 of the dense grid in one forward sweep, plane by plane: the live points, their
//! ranks, their move masks and η. A plane's live set is final when the sweep reaches it (only
//! moves from the plane before make a point live), and the next plane's once the plane is
//! done; so every move is tested once, and a plane's masks keep only the moves to live points
//! in a second look at the plane. A point's flags become η only after they were read, while
//! the next plane's flags (the targets) are still intact.

use super::eta::Eta;
use super::window::{self, MoveBits};
use super::{Ctx, Flags, LIVE, REACH};
use crate::grid::{Grid, GridError, Heuristic};

impl<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Grid<P, L, W, S, B>
{
    /// Fills the live bitmap and ranks, the masks and η; returns how many points are live.
    /// `M` holds a point's moves during the sweep (`u64` on the narrow grid).
    pub(super) fn fill_tables<M: MoveBits, const O: usize, const V: usize, const F: usize>(
        &mut self,
        ctx: &Ctx<'_, O, V, F, S>,
        (start, goal): (u32, u32),
        h: Heuristic,
        lambda: f64,
    ) -> Result<u32, GridError> {
        self.live_bits.iter_mut().for_each(|w| *w = 0);
        if Flags::get(self.eta.as_slice(), start) & REACH != 0 {
            Flags::set(self.eta.as_mut_slice(), start, LIVE);
        }
        let planes = ctx.frame.dims()[0];
        let mut eta = Eta::new(&ctx.frame, h, lambda);
        let mut live = 0u32;
        for i in 0..planes {
            let slab = if i + 1 < planes { ctx.probe.slab(i) } else { 0 };
            let first = live;
            for g in ctx.frame.plane_range(i) {
                if g & 31 == 0 {
                    if let Some(r) = self.live_rank.get_mut((g >> 5) as usize) {
                        *r = live;
                    }
                }
                if Flags::get(self.eta.as_slice(), g) & LIVE == 0 {
                    Flags::put(self.eta.as_mut_slice(), g, 0);
                    continue;
                }
                if let Some(w) = self.live_bits.get_mut((g >> 5) as usize) {
                    *w |= 1 << (g & 31);
                }
                let c = ctx.frame.coord(g);
                let (clear, safety) =
                    window::of::<M, _, O, V, F, S>(self.eta.as_mut_slice(), ctx, g, c, slab);
                let (clear, safety) = if g == goal {
                    (M::EMPTY, 1.0)
                } else {
                    (clear, safety)
                };
                self.put_mask(live, clear);
                live += 1;
                let value = eta.of(&ctx.frame, &ctx.offsets, c, safety);
                Flags::put(self.eta.as_mut_slice(), g, value);
            }
            self.keep_live_moves::<M, O, V, F>(ctx, i, first);
        }
        for r in self
            .live_rank
            .iter_mut()
            .skip(ctx.frame.len().div_ceil(32) as usize)
        {
            *r = live;
        }
        if live as usize > L {
            return Err(GridError::TooManyLivePoints {
                needed: live,
                capacity: L as u32,
            });
        }
        Ok(live)
    }

    /// The second look at plane `i` (whose first live point has rank `first`): its masks
    /// keep the moves to live points of the next plane, now final.
    fn keep_live_moves<M: MoveBits, const O: usize, const V: usize, const F: usize>(
        &mut self,
        ctx: &Ctx<'_, O, V, F, S>,
        i: u32,
        first: u32,
    ) {
        let mut r = first;
        for g in ctx.frame.plane_range(i) {
            if !self.live_bit(g) {
                continue;
            }
            let clear: M = self.stored_mask(r);
            let moves = clear.live(self.eta.as_slice(), ctx, g);
            self.put_mask(r, moves);
            r += 1;
        }
    }

    fn live_bit(&self, g: u32) -> bool {
        self.live_bits
            .get((g >> 5) as usize)
            .is_some_and(|w| w >> (g & 31) & 1 == 1)
    }

    fn put_mask<M: MoveBits>(&mut self, r: u32, mask: M) {
        if let Some(m) = self.masks.get_mut(r as usize) {
            mask.store(m);
        }
    }

    fn stored_mask<M: MoveBits>(&self, r: u32) -> M {
        self.masks.get(r as usize).map_or(M::EMPTY, |m| M::load(m))
    }
}

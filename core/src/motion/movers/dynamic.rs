//! The [`Dynamic`] test of [`Movers`]: the `f32` certificates first (`motion::fast`), then
//! the exact test for what they leave. Each function has a `FILTER` parameter: without it,
//! the exact test alone (the reference `fast_tests.rs` compares the filtered test with).

use super::{Guard, Movers, Unit};
use crate::geometry::Vec3;
use crate::grid::Grid;
use crate::law;
use crate::motion::fast::{At32, Verdict, When};
use crate::motion::{Dynamic, Timing};

impl<const M: usize, const F: usize> Dynamic for Movers<M, F> {
    fn timing(&self) -> &Timing {
        &self.timing
    }

    fn is_active(&self) -> bool {
        !self.shapes.is_empty()
    }

    fn safe_moves<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        at: u32,
        k: u32,
        mask: u64,
    ) -> u64 {
        self.moves_safe::<true, P, L, W>(grid, at, k, mask)
    }

    fn hold_is_safe<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        at: u32,
        k0: u32,
        k1: u32,
    ) -> bool {
        self.hold_safe::<true, P, L, W>(grid, at, k0, k1)
    }
}

/// Iterates the set bits of `bits`, lowest first.
fn each_bit(mut bits: u32) -> impl Iterator<Item = usize> {
    core::iter::from_fn(move || {
        (bits != 0).then(|| {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            i
        })
    })
}

impl<const M: usize, const F: usize> Movers<M, F> {
    /// Counts units for the tests' census (nothing outside tests).
    #[inline]
    fn count(&self, _settled: u32, _exact: u32) {
        #[cfg(test)]
        {
            let [a, b] = self.tally.get();
            self.tally
                .set([a + u64::from(_settled), b + u64::from(_exact)]);
        }
    }

    /// One bit per moving obstacle.
    fn all(&self) -> u32 {
        match self.shapes.len() {
            n @ 0..32 => (1u32 << n) - 1,
            _ => u32::MAX,
        }
    }

    /// The `f32` image of a unit departing at bucket `k` (relative `tau0`) and ending by
    /// bucket `k_end` (relative `tau1`), for the certificates.
    fn fast_at(&self, c: [u32; 3], tau: [f64; 2], k_end: u32, guard: Guard) -> At32 {
        let when = When {
            tau0: tau[0],
            tau1: tau[1],
            quantum: self.timing.quantum(),
            growth: guard.growth,
            base: guard.base,
            absolute: self.timing.at(k_end) + self.t_ref.abs(),
        };
        self.fast.at(c, &when)
    }

    /// [`Dynamic::safe_moves`]; without `FILTER` the exact test alone (the reference the
    /// filter is tested against), with it the `f32` certificates first. Not inlined: one
    /// copy however many walks call it (the firmware's flash).
    pub(in crate::motion) fn moves_safe<
        const FILTER: bool,
        const P: usize,
        const L: usize,
        const W: usize,
    >(
        &self,
        grid: &Grid<P, L, W>,
        at: u32,
        k: u32,
        mask: u64,
    ) -> u64 {
        if self.shapes.is_empty() || mask == 0 {
            return mask;
        }
        let Some(frame) = grid.frame().filter(|_| self.bound_to(grid)) else {
            return 0;
        };
        let t = &self.timing;
        let tau0 = t.at(k) - self.t_ref;
        let guard = self.guard_at(k, tau0);
        let k_end = k.saturating_add(t.longest());
        let tau_max = t.at(k_end) - self.t_ref;
        let mut maybe = self.all();
        let mut fast = None;
        if FILTER {
            let d = self.fast_at(frame.coord(at), [tau0, tau_max], k_end, guard);
            maybe = each_bit(maybe)
                .filter(|&i| !self.fast.box_clear(i, &d, true))
                .fold(0, |b, i| b | 1 << i);
            if maybe == 0 {
                self.count(mask.count_ones(), 0);
                return mask;
            }
            fast = Some(d);
        }
        let a = grid.world(at);
        let (lo, hi) = (a + self.reach.min, a + self.reach.max);
        let near = self.near(maybe, &lo, &hi, [tau0, tau_max], guard);
        if near == 0 {
            if FILTER {
                self.count(0, mask.count_ones());
            }
            return mask;
        }
        let mut values = [[0.0f32; F]; M];
        let mut counts = [0usize; M];
        if let Some(d) = &fast {
            for i in each_bit(near) {
                if let (Some(v), Some(n)) = (values.get_mut(i), counts.get_mut(i)) {
                    *n = self.fast.faces_at(i, d, v);
                }
            }
        }
        let mut safe = mask;
        let mut bits = mask;
        while bits != 0 {
            let o = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let mut left = near;
            if let Some(d) = &fast {
                let (step, n, dur) = (grid.offsets().step(o), t.buckets(o), self.fast.duration(o));
                let mut hit = false;
                for i in each_bit(near) {
                    let v = values.get(i).zip(counts.get(i));
                    let v = v.and_then(|(v, &n)| v.get(..n)).unwrap_or(&[]);
                    match self.fast.move_verdict(i, d, v, step, n, dur) {
                        Verdict::Clear => left &= !(1 << i),
                        Verdict::Hit => {
                            hit = true;
                            break;
                        }
                        Verdict::Unsure => {}
                    }
                }
                if hit {
                    safe &= !(1u64 << o);
                    self.count(1, 0);
                    continue;
                }
                if left == 0 {
                    self.count(1, 0);
                    continue;
                }
                self.count(0, 1);
            }
            let u = grid.world(grid.target(at, o)) - a;
            let dur = law::duration(grid.offsets().exact(o), t.speed());
            let tau_end = t.at(k.saturating_add(t.buckets(o))) - self.t_ref;
            let unit = Unit {
                a,
                u,
                tau0,
                dur,
                tau_end,
                guard,
            };
            if self.unit_hits(left, &unit) {
                safe &= !(1u64 << o);
            }
        }
        safe
    }

    /// [`Dynamic::hold_is_safe`], with or without the `f32` certificates (as
    /// [`Movers::moves_safe`]).
    pub(in crate::motion) fn hold_safe<
        const FILTER: bool,
        const P: usize,
        const L: usize,
        const W: usize,
    >(
        &self,
        grid: &Grid<P, L, W>,
        at: u32,
        k0: u32,
        k1: u32,
    ) -> bool {
        if self.shapes.is_empty() || k1 <= k0 {
            return true;
        }
        let Some(frame) = grid.frame().filter(|_| self.bound_to(grid)) else {
            return false;
        };
        let tau0 = self.timing.at(k0) - self.t_ref;
        let tau1 = self.timing.at(k1) - self.t_ref;
        let guard = self.guard_at(k0, tau0);
        let mut maybe = self.all();
        if FILTER {
            let d = self.fast_at(frame.coord(at), [tau0, tau1], k1, guard);
            let mut v = [0.0f32; F];
            maybe = each_bit(maybe)
                .filter(|&i| {
                    if self.fast.box_clear(i, &d, false) {
                        return false;
                    }
                    let n = self.fast.faces_at(i, &d, &mut v);
                    !self.fast.hold_clear(i, &d, v.get(..n).unwrap_or(&[]))
                })
                .fold(0, |b, i| b | 1 << i);
            if maybe == 0 {
                self.count(1, 0);
                return true;
            }
            self.count(0, 1);
        }
        let a = grid.world(at);
        let near = self.near(maybe, &a, &a, [tau0, tau1], guard);
        let unit = Unit {
            a,
            u: Vec3::zeros(),
            tau0,
            dur: 0.0,
            tau_end: tau1,
            guard,
        };
        !self.unit_hits(near, &unit)
    }
}

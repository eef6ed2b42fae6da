//! The hot loop: one ant's walk from start to goal, and the transition rules.
//!
//! Per move: read the current point's feasible-move mask, weigh each candidate from
//! integer tables (τ of the target, η of the target, the offset's distance factor),
//! pick one (greedy argmax with probability q0, else roulette wheel), add the offset's
//! length, apply the local update. No floating point in the [`super::Fixed`] kernel, no
//! square roots or divisions in either. Every loop is bounded: moves by the plane count,
//! candidates by the mask's popcount (at most [`MAX_OFFSETS`]).
//!
//! On a [`Heuristic::Detour`] grid the candidate's weight is τ·2^(−x/64), where
//! `x = (d(o) + c(t) − c(here)) mod 2^16 + DETOUR_BIAS` from the log-domain codes of the
//! offset and of the target and current points: the same τ·η, divided by a factor that is
//! common to all candidates of the decision (so eqs. 9–10 pick exactly as with τ·η).

use super::{Algorithm, Colony, ColonyError, Kernel};
use crate::grid::{DETOUR_CODE_PER_HALVING, Grid, Heuristic, MAX_OFFSETS};
use rand_core::Rng;

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// All ants of one iteration, each offered as the new best when it is shorter.
    pub(super) fn walk_all<R: Rng, const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
    ) -> Result<(), ColonyError> {
        for a in 0..usize::from(self.config.ants).min(A) {
            self.walk(grid, rng, a)?;
            self.offer_best(grid, a);
        }
        Ok(())
    }

    fn walk<R: Rng, const L: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        a: usize,
    ) -> Result<(), ColonyError> {
        let improved = self.config.algorithm == Algorithm::Improved;
        let mut at = grid.start();
        let mut len = K::LEN_ZERO;
        // Cleared once per ant, not per decision: a roulette only reads what it wrote.
        let mut wheel = Wheel::<K>::new();
        for m in 0..self.moves {
            let mask = grid.mask(at);
            if mask == 0 {
                return Err(ColonyError::Stuck);
            }
            let o = if improved {
                self.choose_improved(grid, rng, at, mask, &mut wheel)
            } else {
                self.choose_classic(grid, rng, at, mask, &mut wheel)
            };
            if let Some(slot) = self.paths.get_mut(a).and_then(|p| p.get_mut(m)) {
                *slot = o as u8;
            }
            at = grid.target(at, o);
            len = K::len_add(len, K::move_len(grid.offsets(), o));
            if improved {
                if let Some(t) = self.tau.get_mut(at as usize) {
                    *t = K::local_update(&self.consts, *t);
                }
            }
        }
        if let Some(l) = self.lens.get_mut(a) {
            *l = len;
        }
        Ok(())
    }

    #[inline]
    fn tau_at(&self, g: u32) -> K::Tau {
        self.tau.get(g as usize).copied().unwrap_or(K::TAU_ZERO)
    }

    /// The log-domain weight code of moving from `at` by `o` to `t` on a
    /// [`Heuristic::Detour`] grid, times β.
    #[inline]
    fn detour_x<const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        here: u16,
        t: u32,
        o: usize,
    ) -> u32 {
        let rel = grid
            .offsets()
            .detour(o)
            .wrapping_add(grid.eta(t))
            .wrapping_sub(here) as i16;
        // Not negative on a consistent bound (see DETOUR_BIAS); clamped if it were.
        let x = (i32::from(rel) + DETOUR_BIAS).max(0) as u32;
        if self.consts_beta_one {
            x
        } else {
            x.wrapping_mul(u32::from(self.config.beta))
        }
    }

    #[inline]
    fn factor<const L: usize, const W: usize>(&self, grid: &Grid<P, L, W>, o: usize) -> u16 {
        if self.literal {
            grid.offsets().len_ratio(o)
        } else {
            grid.offsets().inv_len(o)
        }
    }

    /// Eq. (10): with probability q0 the largest τ·η (ties to the lowest offset), else the
    /// roulette wheel of eq. (9).
    fn choose_improved<R: Rng, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        at: u32,
        mask: u64,
        wheel: &mut Wheel<K>,
    ) -> usize {
        let greedy = u64::from(rng.next_u32()) < self.q0_threshold;
        if self.heuristic == Heuristic::Detour {
            let here = grid.eta(at);
            let weigh = |o: usize| {
                let t = grid.target(at, o);
                K::detour_weight(self.tau_at(t), self.detour_x(grid, here, t, o))
            };
            return if greedy {
                argmax::<K>(mask, weigh)
            } else {
                roulette::<K, R>(mask, rng, wheel, weigh)
            };
        }
        let weigh = |o: usize| {
            let t = grid.target(at, o);
            if self.consts_beta_one {
                K::weight(self.tau_at(t), grid.eta(t), self.factor(grid, o))
            } else {
                K::classic_weight(
                    &self.consts,
                    self.tau_at(t),
                    grid.eta(t),
                    self.factor(grid, o),
                )
            }
        };
        if greedy {
            argmax::<K>(mask, weigh)
        } else {
            roulette::<K, R>(mask, rng, wheel, weigh)
        }
    }

    /// Ant System: roulette wheel over τ^α·η^β (α = 1).
    fn choose_classic<R: Rng, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        at: u32,
        mask: u64,
        wheel: &mut Wheel<K>,
    ) -> usize {
        if self.heuristic == Heuristic::Detour {
            let here = grid.eta(at);
            return roulette::<K, R>(mask, rng, wheel, |o| {
                let t = grid.target(at, o);
                K::detour_weight(self.tau_at(t), self.detour_x(grid, here, t, o))
            });
        }
        roulette::<K, R>(mask, rng, wheel, |o| {
            let t = grid.target(at, o);
            K::classic_weight(
                &self.consts,
                self.tau_at(t),
                grid.eta(t),
                self.factor(grid, o),
            )
        })
    }
}

/// Added to every detour code difference so that it is never negative: the difference is
/// `λ·(D + Q*(t) − Q*(here)) + ln S(here) − ln S(t)` in code units, where the first term is
/// at least 0 (the lower bound is consistent) and the second at least `ln S(here) >=
/// −ln(MAX_OFFSETS)` ≈ −5.8 halvings, plus at most 3 units of rounding. The bias, 6 halvings,
/// only scales all weights of a decision alike (by 2^(−6), far above the weight floor).
const DETOUR_BIAS: i32 = 6 * DETOUR_CODE_PER_HALVING as i32;

/// Calls `f` for every set bit of `mask`, lowest first. Two 32-bit halves: the 64-bit
/// bit tricks cost twice as much on a 32-bit core. At most 64 calls.
#[inline(always)]
fn for_each_bit(mask: u64, mut f: impl FnMut(usize)) {
    let mut lo = mask as u32;
    while lo != 0 {
        f(lo.trailing_zeros() as usize);
        lo &= lo - 1;
    }
    let mut hi = (mask >> 32) as u32;
    while hi != 0 {
        f(32 + hi.trailing_zeros() as usize);
        hi &= hi - 1;
    }
}

/// The set offset with the largest weight; ties go to the lowest offset.
#[inline]
fn argmax<K: Kernel>(mask: u64, weigh: impl Fn(usize) -> K::Weight) -> usize {
    let mut best_o = mask.trailing_zeros() as usize;
    let mut best_w = K::WEIGHT_ZERO;
    for_each_bit(mask, |o| {
        let w = weigh(o);
        if w > best_w {
            best_w = w;
            best_o = o;
        }
    });
    best_o
}

/// Roulette wheel: candidate `c` is drawn with probability weight(c) / Σ weights. A
/// zero-weight candidate is never drawn; if every weight is zero, the lowest offset.
#[inline]
fn roulette<K: Kernel, R: Rng>(
    mask: u64,
    rng: &mut R,
    wheel: &mut Wheel<K>,
    weigh: impl Fn(usize) -> K::Weight,
) -> usize {
    let Wheel { offs, cum } = wheel;
    let mut n = 0usize;
    let mut sum = K::WEIGHT_ZERO;
    for_each_bit(mask, |o| {
        sum = K::add(sum, weigh(o));
        if let (Some(slot), Some(c)) = (offs.get_mut(n), cum.get_mut(n)) {
            *slot = o as u8;
            *c = sum;
            n += 1;
        }
    });
    let first = mask.trailing_zeros() as usize;
    if sum.partial_cmp(&K::WEIGHT_ZERO) != Some(core::cmp::Ordering::Greater) {
        return first;
    }
    let r = K::draw(sum, rng);
    let pick = cum.iter().take(n).position(|c| *c > r);
    match pick {
        Some(i) => offs.get(i).map_or(first, |o| usize::from(*o)),
        // Only reachable through f32 rounding (r == sum): take the last positive weight.
        None => last_positive::<K>(offs, cum, n).unwrap_or(first),
    }
}

/// The roulette wheel's candidates and running sums, reused across one ant's decisions.
struct Wheel<K: Kernel> {
    offs: [u8; MAX_OFFSETS],
    cum: [K::Weight; MAX_OFFSETS],
}

impl<K: Kernel> Wheel<K> {
    fn new() -> Self {
        Wheel {
            offs: [0; MAX_OFFSETS],
            cum: [K::WEIGHT_ZERO; MAX_OFFSETS],
        }
    }
}

fn last_positive<K: Kernel>(
    offs: &[u8; MAX_OFFSETS],
    cum: &[K::Weight; MAX_OFFSETS],
    n: usize,
) -> Option<usize> {
    let mut prev = K::WEIGHT_ZERO;
    let mut found = None;
    for (o, c) in offs.iter().zip(cum.iter()).take(n) {
        if *c > prev {
            found = Some(usize::from(*o));
        }
        prev = *c;
    }
    found
}

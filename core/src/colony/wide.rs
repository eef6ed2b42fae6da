//! The walk on a wide grid (more offsets than the narrow grid's 56: the host's large
//! windows). The same decisions as [`super::walk`], made in plain loops over the set bits
//! of every mask word, lowest offset first: the greedy choice is the first largest weight,
//! the roulette the first candidate whose running sum exceeds the draw, the running sums
//! added in offset order (as the narrow wheel's), so that on a window both can hold the
//! two walks choose the same moves (`tests/tests/wide_grid.rs` runs both and compares).
//! Not shaped for a Cortex-M: no firmware links a wide grid.

use super::detour::Detour;
use super::walk::rule;
use super::{Colony, ColonyError, Kernel};
use crate::grid::{Grid, Heuristic, WIDE_WORDS};
use rand_core::Rng;

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// One ant's walk on a wide grid under rule `rule`.
    pub(super) fn walk_wide<
        R: Rng,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        rng: &mut R,
        a: usize,
        rule: u8,
    ) -> Result<(), ColonyError> {
        let improved = rule != rule::CLASSIC;
        let mut at = grid.start();
        let mut len = K::LEN_ZERO;
        for m in 0..self.moves {
            let mask = grid.mask_words(at);
            if mask.iter().all(|w| *w == 0) {
                return Err(ColonyError::Stuck);
            }
            let o = self.decide_wide(grid, rng, at, &mask, rule);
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

    /// One decision at `at`: eq. (10) for the improved rules (the greedy draw first), the
    /// roulette of eq. (9) for the Ant System; weights as [`super::walk`] weighs them.
    fn decide_wide<R: Rng, const L: usize, const W: usize, const S: usize, const B: usize>(
        &self,
        grid: &Grid<P, L, W, S, B>,
        rng: &mut R,
        at: u32,
        mask: &[u64; WIDE_WORDS],
        rule: u8,
    ) -> usize {
        let greedy = rule != rule::CLASSIC && u64::from(rng.next_u32()) < self.q0_threshold;
        let offsets = grid.offsets();
        let target = |o: usize| {
            let t = at.wrapping_add_signed(offsets.delta(o));
            match self.tau.get(t as usize) {
                Some(tau) => (*tau, grid.eta(t)),
                None => (K::TAU_ZERO, 0),
            }
        };
        let factor = |o: usize| {
            if self.literal {
                offsets.len_ratio(o)
            } else {
                offsets.inv_len(o)
            }
        };
        let classic = |o: usize| {
            let (tau, eta) = target(o);
            K::classic_weight(&self.consts, tau, eta, factor(o))
        };
        if self.heuristic == Heuristic::Detour && rule != rule::BETA {
            let detour = Detour::new(grid, at, self.config.beta);
            let weigh = |o: usize| {
                let (tau, eta) = target(o);
                K::detour_weight(tau, detour.x_with::<false>(eta, offsets.detour(o)))
            };
            return if greedy {
                first_max(mask, K::WEIGHT_ZERO, weigh)
            } else {
                linear_roulette::<K, R>(mask, rng, |o| K::drawable(weigh(o)))
            };
        }
        if rule == rule::RATIO {
            let weigh = |o: usize| {
                let (tau, eta) = target(o);
                K::weight(tau, eta, factor(o))
            };
            return if greedy {
                first_max(mask, K::WEIGHT_ZERO, weigh)
            } else {
                linear_roulette::<K, R>(mask, rng, |o| K::widen(weigh(o)))
            };
        }
        if greedy {
            first_max(mask, K::SUM_ZERO, classic)
        } else {
            linear_roulette::<K, R>(mask, rng, classic)
        }
    }
}

/// Calls `f` for every set offset of `mask`, lowest first.
fn for_each_set(mask: &[u64; WIDE_WORDS], mut f: impl FnMut(usize)) {
    for (w, word) in mask.iter().enumerate() {
        let mut m = *word;
        while m != 0 {
            f(64 * w + m.trailing_zeros() as usize);
            m &= m - 1;
        }
    }
}

/// The lowest set offset of `mask`.
fn first_set(mask: &[u64; WIDE_WORDS]) -> usize {
    let mut first = None;
    for_each_set(mask, |o| {
        first.get_or_insert(o);
    });
    first.unwrap_or(0)
}

/// The set offset with the largest weight, ties to the lowest (weights not above `zero`
/// leave the lowest set offset).
fn first_max<Wt: PartialOrd + Copy>(
    mask: &[u64; WIDE_WORDS],
    zero: Wt,
    weigh: impl Fn(usize) -> Wt,
) -> usize {
    let mut best = (zero, first_set(mask));
    for_each_set(mask, |o| {
        let w = weigh(o);
        if w > best.0 {
            best = (w, o);
        }
    });
    best.1
}

/// Roulette over the set offsets of `mask`: the first whose running sum exceeds the draw;
/// the last positive weight if rounding leaves none; the lowest offset if every weight is
/// zero. Two passes (the total, then the pick) recompute the same sums in the same order.
fn linear_roulette<K: Kernel, R: Rng>(
    mask: &[u64; WIDE_WORDS],
    rng: &mut R,
    weigh: impl Fn(usize) -> K::Sum,
) -> usize {
    let mut total = K::SUM_ZERO;
    for_each_set(mask, |o| total = K::add(total, weigh(o)));
    if total.partial_cmp(&K::SUM_ZERO) != Some(core::cmp::Ordering::Greater) {
        return first_set(mask);
    }
    let r = K::draw(total, rng);
    let (mut sum, mut picked, mut last_rise) = (K::SUM_ZERO, None, None);
    for_each_set(mask, |o| {
        let next = K::add(sum, weigh(o));
        if next > sum {
            last_rise = Some(o);
        }
        sum = next;
        if picked.is_none() && sum > r {
            picked = Some(o);
        }
    });
    picked.or(last_rise).unwrap_or_else(|| first_set(mask))
}

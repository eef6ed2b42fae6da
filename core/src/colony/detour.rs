//! The log-domain weight code of a candidate on a [`Heuristic::Detour`](crate::params::Heuristic::Detour) grid.

use super::candidates::Candidate;
use super::kernel::DETOUR_X_MAX;
use crate::grid::{DETOUR_CODE_PER_HALVING, Grid, SLOTS};

/// The log-domain weight code of a move on a [`Heuristic::Detour`] grid, times β:
/// `x = (d(o) + c(t) − c(here) + DETOUR_BIAS) mod 2^16` as a signed difference, clamped to
/// `[0, DETOUR_X_MAX]`.
#[derive(Clone, Copy)]
pub(super) struct Detour<'a> {
    codes: &'a [u16; SLOTS],
    /// `c(here) − DETOUR_BIAS`, so that each candidate costs one subtraction.
    base: u16,
    beta: u32,
}

impl<'a> Detour<'a> {
    #[inline(always)]
    pub(super) fn new<
        const P: usize,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        grid: &'a Grid<P, L, W, S, B>,
        at: u32,
        beta: u8,
    ) -> Self {
        Detour {
            codes: grid.offsets().detour_table(),
            base: grid.eta(at).wrapping_sub(DETOUR_BIAS),
            beta: u32::from(beta),
        }
    }

    /// The code of candidate `c` with target code `eta`; `ONE`: β is known to be 1.
    #[inline(always)]
    pub(super) fn x<const ONE: bool>(&self, eta: u16, c: Candidate) -> u32 {
        self.x_with::<ONE>(eta, c.of(self.codes).unwrap_or(0))
    }

    /// [`Detour::x`] for an offset whose detour code is `d` (the wide walk's).
    #[inline(always)]
    pub(super) fn x_with<const ONE: bool>(&self, eta: u16, d: u16) -> u32 {
        // The point codes wrap (mod 2^16), so only their difference is taken modulo 2^16;
        // the offset's code is small (below 2^13: λ·D/h0 of one move) and added after, so
        // that a far worse target clamps high rather than wrapping round to the best
        // weight (a subtraction and a sign-extending add).
        let rel = i32::from(eta.wrapping_sub(self.base) as i16) + i32::from(d);
        // Not negative on a consistent bound (see DETOUR_BIAS); clamped if it were (a
        // saturation, no branch).
        let x = rel.clamp(0, DETOUR_X_MAX as i32) as u32;
        if ONE || self.beta == 1 {
            x
        } else {
            x.saturating_mul(self.beta).min(DETOUR_X_MAX)
        }
    }
}

/// Added to every detour code difference so that it is never negative: the difference is
/// `λ·(D + Q*(t) − Q*(here)) + ln S(here) − ln S(t)` in code units, where the first term is
/// at least 0 (the lower bound is consistent) and the second at least `ln S(here) >=
/// −ln(MAX_OFFSETS)` ≈ −5.8 halvings, plus at most 3 units of rounding. The bias, 6 halvings,
/// only scales all weights of a decision alike (by 2^(−6), far above the weight floor).
pub(super) const DETOUR_BIAS: u16 = 6 * DETOUR_CODE_PER_HALVING as u16;

#[cfg(test)]
mod tests {
    use super::super::candidates::for_each_candidate;
    use super::*;

    fn x_of(eta: u16, base: u16, code: u16, beta: u32) -> u32 {
        let codes = [code; SLOTS];
        let detour = Detour {
            codes: &codes,
            base,
            beta,
        };
        let mut x = None;
        for_each_candidate(1 << 40, |c| x = Some(detour.x::<false>(eta, c)));
        x.unwrap_or(u32::MAX)
    }

    #[test]
    fn the_detour_code_difference_wraps_only_between_point_codes() {
        // Plain difference, and across the 2^16 wrap of the point codes.
        assert_eq!(x_of(500, 200, 100, 1), 400);
        assert_eq!(x_of(10, 65_000, 100, 1), 546 + 100);
        // A target far worse than the current point clamps high (weight ~0): the offset's
        // code must not carry the sum past i16 and wrap it round to "best".
        assert_eq!(x_of(32_700, 0, 100, 1), DETOUR_X_MAX);
        // Better than the bias allows: clamped at 0.
        assert_eq!(x_of(0, 300, 100, 1), 0);
        // β scales the code, and the clamp still holds.
        assert_eq!(x_of(500, 200, 100, 3), 1200);
        assert_eq!(x_of(1500, 200, 100, 3), DETOUR_X_MAX);
    }
}

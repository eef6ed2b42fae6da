//! The hot loop: one ant's walk from start to goal, and the transition rules.
//!
//! Per move: read the current point's feasible-move mask, weigh each candidate from
//! integer tables (τ of the target, η of the target, the offset's distance factor),
//! pick one (greedy argmax with probability q0, else roulette wheel), add the offset's
//! length, apply the local update. No floating point in the [`super::Fixed`] kernel, no
//! square roots or divisions in either. Every loop is bounded: moves by the plane count,
//! candidates by the mask's popcount (at most [`MAX_OFFSETS`](crate::grid::MAX_OFFSETS)).
//!
//! On a [`Heuristic::Detour`] grid the candidate's weight is τ·2^(−x/64), where
//! `x = ((c(t) − c(here) + DETOUR_BIAS) mod 2^16) + d(o)`, clamped to `[0, DETOUR_X_MAX]`,
//! from the log-domain codes of the target and current points and of the offset: the same
//! τ·η, divided by a factor that is common to all candidates of the decision (so eqs. 9–10
//! pick exactly as with τ·η).
//!
//! Why it is shaped as it is (instruction counts on a Cortex-M4F, issue 4): the move rule
//! is a constant of the walk (one loop per rule, no per-move test of the configuration); a
//! decision takes its tables out once ([`Window`]: one 256-point slice of τ and of η
//! indexed by a byte, so no candidate needs a bounds check; [`Tables`] otherwise); argmax
//! and roulette are functions of their own, not inlined, so that their loops keep the
//! table addresses in registers; candidates come in two mask halves that read their own
//! table halves ([`super::candidates`]); weights are `u32` (one register, one compare);
//! the roulette keeps running sums at the candidates' offsets ([`super::wheel`]).

use super::candidates::{Candidate, for_each_candidate};
use super::kernel::DETOUR_X_MAX;
use super::wheel::{Wheel, roulette};
use super::{Algorithm, Colony, ColonyError, Kernel};
use crate::grid::{DETOUR_CODE_PER_HALVING, Grid, Heuristic, SLOTS, WINDOW_SPAN};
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
        // Cleared once per iteration, not per decision: a roulette only reads what it wrote.
        let mut wheel = Wheel::<K>::new();
        let rule = self.rule();
        for a in 0..usize::from(self.config.ants).min(A) {
            match rule {
                rule::RATIO => self.walk::<R, L, W, { rule::RATIO }>(grid, rng, a, &mut wheel),
                rule::DETOUR => self.walk::<R, L, W, { rule::DETOUR }>(grid, rng, a, &mut wheel),
                rule::BETA => self.walk::<R, L, W, { rule::BETA }>(grid, rng, a, &mut wheel),
                _ => self.walk::<R, L, W, { rule::CLASSIC }>(grid, rng, a, &mut wheel),
            }?;
            self.offer_best(grid, a);
        }
        Ok(())
    }

    /// The [`rule`] of this run's configuration.
    fn rule(&self) -> u8 {
        if self.config.algorithm != Algorithm::Improved {
            rule::CLASSIC
        } else if self.heuristic == Heuristic::Detour {
            rule::DETOUR
        } else if !self.consts_beta_one {
            rule::BETA
        } else {
            rule::RATIO
        }
    }

    /// One ant's walk under rule `RULE` (a constant: each rule gets a loop of its own).
    fn walk<R: Rng, const L: usize, const W: usize, const RULE: u8>(
        &mut self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        a: usize,
        wheel: &mut Wheel<K>,
    ) -> Result<(), ColonyError> {
        let improved = RULE != rule::CLASSIC;
        let mut at = grid.start();
        let mut len = K::LEN_ZERO;
        for m in 0..self.moves {
            let mask = grid.mask(at);
            if mask == 0 {
                return Err(ColonyError::Stuck);
            }
            let o = if improved {
                self.choose_improved::<R, L, W, RULE>(grid, rng, at, mask, wheel)
            } else {
                self.choose_classic(grid, rng, at, mask, wheel)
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

    /// The tables one decision reads, taken out of the grid and the colony once so that
    /// the candidate loop keeps their addresses in registers.
    #[inline(always)]
    fn tables<'a, const L: usize, const W: usize>(
        &'a self,
        grid: &'a Grid<P, L, W>,
        at: u32,
    ) -> Tables<'a, K> {
        let from = at as usize;
        Tables {
            tau: self.tau.get(from..).unwrap_or(&[]),
            eta: grid.eta_table().get(from..).unwrap_or(&[]),
            delta: grid.offsets().delta_table(),
        }
    }

    /// The decision's [`Window`], when the grid's window is narrow enough and the slice
    /// from `at` fits the tables (all but the last plane or so).
    #[inline(always)]
    fn window<'a, const L: usize, const W: usize>(
        &'a self,
        grid: &'a Grid<P, L, W>,
        at: u32,
    ) -> Option<Window<'a, K>> {
        let (d0, rel) = grid.offsets().window()?;
        // Wrapping: a window starting before point 0 wraps past the tables' end and fails
        // the slice below like one ending past it.
        let from = at.wrapping_add_signed(d0) as usize;
        let to = from.checked_add(WINDOW_SPAN)?;
        Some(Window {
            tau: self.tau.get(from..to)?.try_into().ok()?,
            eta: grid.eta_table().get(from..to)?.try_into().ok()?,
            rel,
        })
    }

    /// Eq. (10): with probability q0 the largest τ·η (ties to the lowest offset), else the
    /// roulette wheel of eq. (9).
    #[inline(always)]
    fn choose_improved<R: Rng, const L: usize, const W: usize, const RULE: u8>(
        &self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        at: u32,
        mask: u64,
        wheel: &mut Wheel<K>,
    ) -> usize {
        let greedy = u64::from(rng.next_u32()) < self.q0_threshold;
        if RULE == rule::BETA {
            return roulette_or_argmax_classic(self, grid, rng, at, mask, wheel, greedy);
        }
        match self.window(grid, at) {
            Some(w) => self.improved_on::<R, _, L, W, RULE>(grid, rng, at, mask, wheel, greedy, w),
            None => {
                let t = self.tables(grid, at);
                self.improved_on::<R, _, L, W, RULE>(grid, rng, at, mask, wheel, greedy, t)
            }
        }
    }

    /// [`Colony::choose_improved`] through the targets `tables` gives.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn improved_on<R: Rng, T: Targets<K>, const L: usize, const W: usize, const RULE: u8>(
        &self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        at: u32,
        mask: u64,
        wheel: &mut Wheel<K>,
        greedy: bool,
        tables: T,
    ) -> usize {
        if RULE == rule::DETOUR {
            // The roulette's loop needs a register more than the argmax's (its running sum
            // takes two): with β = 1 a constant, the test of β and β's register go (issue
            // 4: 29 instructions per candidate, was 34). The argmax keeps the test, which
            // LLVM hoists out of its loop; specialised, its loop measured worse.
            return if greedy {
                argmax::<K>(
                    mask,
                    self.detour_weigher::<T, L, W, false>(grid, at, tables),
                )
            } else if T::HOT && self.consts_beta_one {
                let weigh = self.detour_weigher::<T, L, W, true>(grid, at, tables);
                roulette::<K, R>(mask, rng, wheel, move |c| K::drawable(weigh(c)))
            } else {
                let weigh = self.detour_weigher::<T, L, W, false>(grid, at, tables);
                roulette::<K, R>(mask, rng, wheel, move |c| K::drawable(weigh(c)))
            };
        }
        let factor = grid.offsets().factor_table(self.literal);
        let weigh = move |c: Candidate| {
            let (tau, eta) = tables.target(c);
            K::weight(tau, eta, c.of(factor).unwrap_or(0))
        };
        if greedy {
            argmax::<K>(mask, weigh)
        } else {
            roulette::<K, R>(mask, rng, wheel, move |c| K::widen(weigh(c)))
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
        let tables = self.tables(grid, at);
        if self.heuristic == Heuristic::Detour {
            let weigh = self.detour_weigher::<_, L, W, false>(grid, at, tables);
            return roulette::<K, R>(mask, rng, wheel, move |c| K::drawable(weigh(c)));
        }
        roulette::<K, R>(mask, rng, wheel, self.classic_weigher(grid, tables))
    }

    /// The detour weight of each offset of the decision at `at` (what the argmax compares;
    /// a roulette draws on its [`Kernel::drawable`]). `ONE`: β is known to be 1.
    #[inline(always)]
    fn detour_weigher<'a, T: Targets<K> + 'a, const L: usize, const W: usize, const ONE: bool>(
        &self,
        grid: &'a Grid<P, L, W>,
        at: u32,
        tables: T,
    ) -> impl Fn(Candidate) -> K::Weight + Copy + 'a {
        let detour = Detour::new(grid, at, self.config.beta);
        move |c: Candidate| {
            let (tau, eta) = tables.target(c);
            K::detour_weight(tau, detour.x::<ONE>(eta, c))
        }
    }

    /// The classic weight τ·(η·f)^β of each offset of a decision on a ratio or product grid.
    #[inline(always)]
    fn classic_weigher<'a, T: Targets<K> + 'a, const L: usize, const W: usize>(
        &'a self,
        grid: &'a Grid<P, L, W>,
        tables: T,
    ) -> impl Fn(Candidate) -> K::Sum + Copy + 'a {
        let factor = grid.offsets().factor_table(self.literal);
        let consts = &self.consts;
        move |c: Candidate| {
            let (tau, eta) = tables.target(c);
            K::classic_weight(consts, tau, eta, c.of(factor).unwrap_or(0))
        }
    }
}

/// How a run picks its moves, fixed for the whole run and given to the walk as a constant,
/// so that each rule has a walk loop of its own and no move tests which rule applies
/// (issue 4: about 14 instructions per move on a Cortex-M4).
mod rule {
    /// Improved, β = 1, ratio or product grid: τ·⌊η·f⌋.
    pub(super) const RATIO: u8 = 0;
    /// Improved on a detour grid (any β).
    pub(super) const DETOUR: u8 = 1;
    /// Improved, β ≠ 1, ratio or product grid: the classic weight.
    pub(super) const BETA: u8 = 2;
    /// Ant System.
    pub(super) const CLASSIC: u8 = 3;
}

/// An improved decision with β ≠ 1 on a ratio or product grid: the classic weight
/// τ·(η·f)^β, greedy or by roulette. Rare and slower; kept out of the common loop.
fn roulette_or_argmax_classic<
    K: Kernel,
    R: Rng,
    const P: usize,
    const N: usize,
    const A: usize,
    const I: usize,
    const L: usize,
    const W: usize,
>(
    colony: &Colony<K, P, N, A, I>,
    grid: &Grid<P, L, W>,
    rng: &mut R,
    at: u32,
    mask: u64,
    wheel: &mut Wheel<K>,
    greedy: bool,
) -> usize {
    let weigh = colony.classic_weigher(grid, colony.tables(grid, at));
    if greedy {
        argmax_by::<K::Sum>(mask, K::SUM_ZERO, weigh)
    } else {
        roulette::<K, R>(mask, rng, wheel, weigh)
    }
}

/// The tables of one decision from point `at`: τ and η from `at` on, so that a target's
/// index is the offset's delta itself (positive for every set mask bit: a move goes to the
/// next plane).
struct Tables<'a, K: Kernel> {
    tau: &'a [K::Tau],
    eta: &'a [u16],
    delta: &'a [i32; SLOTS],
}

// Manual, not derived: a derive would ask `K: Copy`, and only the references are copied.
impl<K: Kernel> Clone for Window<'_, K> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<K: Kernel> Copy for Window<'_, K> {}
impl<K: Kernel> Clone for Tables<'_, K> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<K: Kernel> Copy for Tables<'_, K> {}

/// Where a decision reads its candidates' τ and η.
trait Targets<K: Kernel>: Copy {
    /// Whether most decisions read through these targets, so that a loop specialised for
    /// β = 1 earns its flash.
    const HOT: bool;

    /// τ and η of the target of candidate `c`.
    fn target(&self, c: Candidate) -> (K::Tau, u16);
}

/// The fast [`Targets`]: one slice of [`WINDOW_SPAN`] points of τ and of η, from the
/// decision's first window point, indexed by a byte ([`crate::grid::Offsets::window`]), so
/// no candidate needs a bounds check.
struct Window<'a, K: Kernel> {
    tau: &'a [K::Tau; WINDOW_SPAN],
    eta: &'a [u16; WINDOW_SPAN],
    rel: &'a [u8; SLOTS],
}

impl<K: Kernel> Targets<K> for Window<'_, K> {
    const HOT: bool = true;

    #[inline(always)]
    fn target(&self, c: Candidate) -> (K::Tau, u16) {
        let r = usize::from(c.of(self.rel).unwrap_or(0));
        at::<K>(self.tau, self.eta, r)
    }
}

impl<K: Kernel> Targets<K> for Tables<'_, K> {
    const HOT: bool = false;

    /// τ and η of the target of candidate `c`; τ = 0 and η = 0 off the grid (never for a
    /// set mask bit of a built grid).
    #[inline(always)]
    fn target(&self, c: Candidate) -> (K::Tau, u16) {
        let t = c.of(self.delta).unwrap_or(-1) as usize;
        at::<K>(self.tau, self.eta, t)
    }
}

/// τ and η at index `i` of a decision's tables; τ = 0 and η = 0 past their ends.
#[inline(always)]
fn at<K: Kernel>(tau: &[K::Tau], eta: &[u16], i: usize) -> (K::Tau, u16) {
    match (tau.get(i), eta.get(i)) {
        (Some(tau), Some(eta)) => (*tau, *eta),
        _ => (K::TAU_ZERO, 0),
    }
}

/// The log-domain weight code of a move on a [`Heuristic::Detour`] grid, times β:
/// `x = (d(o) + c(t) − c(here) + DETOUR_BIAS) mod 2^16` as a signed difference, clamped to
/// `[0, DETOUR_X_MAX]`.
#[derive(Clone, Copy)]
struct Detour<'a> {
    codes: &'a [u16; SLOTS],
    /// `c(here) − DETOUR_BIAS`, so that each candidate costs one subtraction.
    base: u16,
    beta: u32,
}

impl<'a> Detour<'a> {
    #[inline(always)]
    fn new<const P: usize, const L: usize, const W: usize>(
        grid: &'a Grid<P, L, W>,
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
    fn x<const ONE: bool>(&self, eta: u16, c: Candidate) -> u32 {
        let d = c.of(self.codes).unwrap_or(0);
        // The point codes wrap (mod 2^16), so only their difference is taken modulo 2^16;
        // the offset's code is small (below 2^13: λ·D/h0 of one move) and added after, so
        // that a far worse target clamps high rather than wrapping round to the best
        // weight. A subtraction and one `sxtah` on a Cortex-M4.
        let rel = i32::from(eta.wrapping_sub(self.base) as i16) + i32::from(d);
        // Not negative on a consistent bound (see DETOUR_BIAS); clamped if it were. One
        // `usat` on a Cortex-M.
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
const DETOUR_BIAS: u16 = 6 * DETOUR_CODE_PER_HALVING as u16;

/// The set offset with the largest weight; ties go to the lowest offset.
#[inline(always)]
fn argmax<K: Kernel>(mask: u64, weigh: impl Fn(Candidate) -> K::Weight) -> usize {
    argmax_by::<K::Weight>(mask, K::WEIGHT_ZERO, weigh)
}

/// [`argmax`] over any ordered weight, starting from `zero`. Not inlined: a loop of its own
/// gets registers of its own (inlined into the walk, its table addresses spilled).
#[inline(never)]
fn argmax_by<Wt: PartialOrd + Copy>(mask: u64, zero: Wt, weigh: impl Fn(Candidate) -> Wt) -> usize {
    let mut best = (zero, mask.trailing_zeros() as usize);
    for_each_candidate(mask, |c| {
        let w = weigh(c);
        if w > best.0 {
            best = (w, c.offset());
        }
    });
    best.1
}

#[cfg(test)]
mod tests {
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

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
//! Why it is shaped as it is (issue 4; today's instruction counts, per call and per
//! candidate, are in `docs/perf.md`, which `scripts/perf-doc.sh` regenerates): the move rule
//! is a constant of the walk (one loop per rule, no per-move test of the configuration); a
//! decision takes its tables out once ([`super::targets`]: one 256-point slice of τ and of
//! η indexed by a byte, so no candidate needs a bounds check, or the tables); argmax
//! and roulette are functions of their own, not inlined, so that their loops keep the
//! table addresses in registers; candidates come in two mask halves that read their own
//! table halves ([`super::candidates`]); weights are `u32` (one register, one compare);
//! the roulette keeps running sums at the candidates' offsets ([`super::wheel`]).
//!
//! For all that shaping there is a plain version of every decision to check it against:
//! `reference_walk.rs` (feature `reference-walk`, `Colony::reference_step`), and
//! `tests/tests/reference_walk.rs` requires the two to choose the same move every time.

use super::argmax::{argmax, argmax_by};
use super::candidates::Candidate;
use super::detour::Detour;
use super::targets::Targets;
use super::wheel::{Wheel, roulette};
use super::{Algorithm, Colony, ColonyError, Kernel};
use crate::grid::{Grid, Heuristic};
use rand_core::Rng;

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// All ants of one iteration, each offered as the new best when it is shorter.
    pub(super) fn walk_all<
        R: Rng,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
        rng: &mut R,
    ) -> Result<(), ColonyError> {
        // Cleared once per iteration, not per decision: a roulette only reads what it wrote.
        let mut wheel = Wheel::<K>::new();
        let rule = self.rule();
        if !Grid::<P, L, W, S, B>::NARROW {
            for a in 0..usize::from(self.config.ants).min(A) {
                self.walk_wide(grid, rng, a, rule)?;
                self.offer_best(grid, a);
            }
            return Ok(());
        }
        for a in 0..usize::from(self.config.ants).min(A) {
            match rule {
                rule::RATIO => {
                    self.walk::<R, L, W, S, B, { rule::RATIO }>(grid, rng, a, &mut wheel)
                }
                rule::DETOUR => {
                    self.walk::<R, L, W, S, B, { rule::DETOUR }>(grid, rng, a, &mut wheel)
                }
                rule::BETA => self.walk::<R, L, W, S, B, { rule::BETA }>(grid, rng, a, &mut wheel),
                _ => self.walk::<R, L, W, S, B, { rule::CLASSIC }>(grid, rng, a, &mut wheel),
            }?;
            self.offer_best(grid, a);
        }
        Ok(())
    }

    /// The [`rule`] of this run's configuration.
    pub(super) fn rule(&self) -> u8 {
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
    pub(super) fn walk<
        R: Rng,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
        const RULE: u8,
    >(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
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
                self.choose_improved::<R, L, W, S, B, RULE>(grid, rng, at, mask, wheel)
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

    /// Eq. (10): with probability q0 the largest τ·η (ties to the lowest offset), else the
    /// roulette wheel of eq. (9).
    #[inline(always)]
    pub(super) fn choose_improved<
        R: Rng,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
        const RULE: u8,
    >(
        &self,
        grid: &Grid<P, L, W, S, B>,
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
            Some(w) => {
                self.improved_on::<R, _, L, W, S, B, RULE>(grid, rng, at, mask, wheel, greedy, w)
            }
            None => {
                let t = self.tables(grid, at);
                self.improved_on::<R, _, L, W, S, B, RULE>(grid, rng, at, mask, wheel, greedy, t)
            }
        }
    }

    /// [`Colony::choose_improved`] through the targets `tables` gives.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn improved_on<
        R: Rng,
        T: Targets<K>,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
        const RULE: u8,
    >(
        &self,
        grid: &Grid<P, L, W, S, B>,
        rng: &mut R,
        at: u32,
        mask: u64,
        wheel: &mut Wheel<K>,
        greedy: bool,
        tables: T,
    ) -> usize {
        if RULE == rule::DETOUR {
            // The roulette's loop needs a register more than the argmax's (its running sum
            // takes two): with β = 1 a constant, the test of β and β's register go, and
            // no table address is spilled in the loop. The argmax keeps the test, which
            // LLVM hoists out of its loop; specialised, its loop measured worse (issue 4).
            return if greedy {
                argmax::<K>(
                    mask,
                    self.detour_weigher::<T, L, W, S, B, false>(grid, at, tables),
                )
            } else if T::HOT && self.consts_beta_one {
                let weigh = self.detour_weigher::<T, L, W, S, B, true>(grid, at, tables);
                roulette::<K, R>(mask, rng, wheel, move |c| K::drawable(weigh(c)))
            } else {
                let weigh = self.detour_weigher::<T, L, W, S, B, false>(grid, at, tables);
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
    pub(super) fn choose_classic<
        R: Rng,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &self,
        grid: &Grid<P, L, W, S, B>,
        rng: &mut R,
        at: u32,
        mask: u64,
        wheel: &mut Wheel<K>,
    ) -> usize {
        let tables = self.tables(grid, at);
        if self.heuristic == Heuristic::Detour {
            let weigh = self.detour_weigher::<_, L, W, S, B, false>(grid, at, tables);
            return roulette::<K, R>(mask, rng, wheel, move |c| K::drawable(weigh(c)));
        }
        roulette::<K, R>(mask, rng, wheel, self.classic_weigher(grid, tables))
    }

    /// The detour weight of each offset of the decision at `at` (what the argmax compares;
    /// a roulette draws on its [`Kernel::drawable`]). `ONE`: β is known to be 1.
    #[inline(always)]
    fn detour_weigher<
        'a,
        T: Targets<K> + 'a,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
        const ONE: bool,
    >(
        &self,
        grid: &'a Grid<P, L, W, S, B>,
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
    fn classic_weigher<
        'a,
        T: Targets<K> + 'a,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &'a self,
        grid: &'a Grid<P, L, W, S, B>,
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
/// so that each rule has a walk loop of its own and no move tests which rule applies.
pub(super) mod rule {
    /// Improved, β = 1, ratio or product grid: τ·⌊η·f⌋.
    pub(in crate::colony) const RATIO: u8 = 0;
    /// Improved on a detour grid (any β).
    pub(in crate::colony) const DETOUR: u8 = 1;
    /// Improved, β ≠ 1, ratio or product grid: the classic weight.
    pub(in crate::colony) const BETA: u8 = 2;
    /// Ant System.
    pub(in crate::colony) const CLASSIC: u8 = 3;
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
    const S: usize,
    const B: usize,
>(
    colony: &Colony<K, P, N, A, I>,
    grid: &Grid<P, L, W, S, B>,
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

//! A plain reference of one ant's decision, to check the fast walk against, decision by
//! decision (feature `reference-walk`: off by default, never in a firmware build).
//!
//! [`Colony::reference_step`] is [`Colony::step`] with every ant's walk made here. A decision
//! at point `here`:
//!
//! 1. the candidates are the set bits `o` of `grid.mask(here)`, lowest offset first, with
//!    target `t = grid.target(here, o)`;
//! 2. an improved decision draws one `u32` and is greedy when it is below round(q0·2^32);
//!    a classic decision draws nothing here;
//! 3. each candidate's weight comes from the colony's τ(t) and the grid's public tables
//!    ([`Grid::eta`], [`Offsets::inv_len`] or [`Offsets::len_ratio`], [`Offsets::detour`]):
//!    on a [`Heuristic::Detour`] grid τ·2^(−x/64) with the code `x` of [`detour_x`];
//!    otherwise, improved with β = 1, τ·η·f; otherwise (classic, or β ≠ 1) τ·(η·f)^β;
//! 4. greedy: the first candidate of largest weight ([`first_max`]: ties go to the lowest
//!    offset); else a linear roulette ([`linear_roulette`]) over the weights (on a detour
//!    grid over the weights floored at the fixed kernel's 1), which draws once when the
//!    total is positive.
//!
//! The arithmetic is the kernel's definition written plainly ([`PlainArithmetic`]): for
//! [`Fixed`](super::Fixed) in `u64`/`u128` with explicit floor divisions and the 2^(−k/64)
//! fractions computed from `libm::exp2` (no table); for [`Float`](super::Float) every product
//! formed exactly in `f64` (at most 24 + 24 significant bits) and rounded once to `f32`, which
//! is what one `f32` multiplication gives, and sums as `f32` additions in candidate order.
//! Nothing of the fast walk (`walk.rs`, `targets.rs`, `detour.rs`, `candidates.rs`,
//! `argmax.rs`, `wheel.rs`, the kernels' weights and draws) is called. Shared with it are the
//! bookkeeping around the decisions: the move's length and the local update (the kernel's),
//! the offer of each ant as the best, and everything [`Colony::step`] does after the walks.

mod arithmetic;

pub use arithmetic::{PlainArithmetic, PlainFixed, PlainFloat};

use super::detour::DETOUR_BIAS;
use super::kernel::DETOUR_X_MAX;
use super::{Algorithm, Colony, ColonyConfig, ColonyError, Kernel, Progress};
use crate::grid::{Grid, Offsets};
use crate::params::Heuristic;
use heapless::Vec;
use rand_core::Rng;

/// The detour code of a move from a point of code `here` to one of code `there` by an offset
/// of code `d`: `c(t) − c(here) + DETOUR_BIAS` taken modulo 2^16 into [−2^15, 2^15) (point
/// codes wrap), plus `d`, clamped to `[0, DETOUR_X_MAX]`, times β, clamped again.
pub fn detour_x(here: u16, there: u16, d: u16, beta: u32) -> u32 {
    let wrapped = (i64::from(there) - i64::from(here) + i64::from(DETOUR_BIAS)).rem_euclid(1 << 16);
    let diff = if wrapped >= 1 << 15 {
        wrapped - (1 << 16)
    } else {
        wrapped
    };
    let max = i64::from(DETOUR_X_MAX);
    let x = (diff + i64::from(d)).clamp(0, max);
    u32::try_from((x * i64::from(beta)).min(max)).unwrap_or(DETOUR_X_MAX)
}

/// The offset of the first largest weight: a later candidate wins only when strictly
/// heavier, so ties go to the lowest offset. `None` without candidates.
pub fn first_max<T: PartialOrd + Copy>(candidates: &[(u8, T)]) -> Option<u8> {
    let mut best = *candidates.first()?;
    for &(o, w) in candidates {
        if w > best.1 {
            best = (o, w);
        }
    }
    Some(best.0)
}

/// Roulette by a linear scan: with running sums S_i of the slices, the first candidate with
/// S_i > r for one draw `r` in `[0, total)`. A total that is not positive draws nothing and
/// takes the lowest offset; a draw that reaches the total (`f32` rounding) takes the last
/// candidate whose slice is not empty. `None` without candidates.
pub fn linear_roulette<A: PlainArithmetic, R: Rng>(
    candidates: &[(u8, A::Value)],
    rng: &mut R,
) -> Option<u8> {
    let lowest = candidates.first()?.0;
    let total = candidates.iter().fold(A::ZERO, |s, c| A::add(s, c.1));
    if total.partial_cmp(&A::ZERO) != Some(core::cmp::Ordering::Greater) {
        return Some(lowest);
    }
    let r = A::draw(total, rng);
    let (mut sum, mut last_nonempty) = (A::ZERO, lowest);
    for &(o, w) in candidates {
        let next = A::add(sum, w);
        if next > r {
            return Some(o);
        }
        if next > sum {
            last_nonempty = o;
        }
        sum = next;
    }
    Some(last_nonempty)
}

/// How a run weighs its candidates (fixed for the run, as in the fast walk).
#[derive(Clone, Copy, Debug)]
enum Weighing {
    /// τ·η·f (improved, β = 1, ratio or product grid).
    Ratio,
    /// τ·(η·f)^β (classic, or improved with β ≠ 1, on a ratio or product grid).
    Power(u8),
    /// τ·2^(−x/64) with x of [`detour_x`] (detour grid, any colony and β).
    Detour(u32),
}

impl Weighing {
    fn of(config: &ColonyConfig, heuristic: Heuristic) -> Weighing {
        let improved = config.algorithm == Algorithm::Improved;
        if heuristic == Heuristic::Detour {
            Weighing::Detour(u32::from(config.beta))
        } else if improved && config.beta == 1 {
            Weighing::Ratio
        } else {
            Weighing::Power(config.beta)
        }
    }
}

/// Counts of the reference's decisions ([`Colony::take_census`]): since both walks make the
/// same decisions, the fast walk's too (the instruction-count analysis of
/// `scripts/perf-doc.sh` divides by them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Census {
    /// Greedy decisions.
    pub greedy: u64,
    /// Their candidates.
    pub greedy_candidates: u64,
    /// Roulette decisions.
    pub roulette: u64,
    /// Their candidates.
    pub roulette_candidates: u64,
    /// Decisions of an improved colony with β = 1 or on a detour grid (the rules that read
    /// their candidates through a window slice when they can) whose window slice fits: the
    /// fast walk reads their candidates through it.
    pub windowed: u64,
}

impl Census {
    /// No decisions.
    pub const ZERO: Census = Census {
        greedy: 0,
        greedy_candidates: 0,
        roulette: 0,
        roulette_candidates: 0,
        windowed: 0,
    };

    fn count(&mut self, greedy: bool, candidates: usize, windowed: bool) {
        let n = candidates as u64;
        if greedy {
            self.greedy += 1;
            self.greedy_candidates += n;
        } else {
            self.roulette += 1;
            self.roulette_candidates += n;
        }
        self.windowed += u64::from(windowed);
    }
}

/// What every decision of one run needs besides the point.
struct Rules<'g, const P: usize, const L: usize, const W: usize, const S: usize, const B: usize> {
    grid: &'g Grid<P, L, W, S, B>,
    weighing: Weighing,
    improved: bool,
    /// round(q0·2^32): greedy when the decision's `u32` is below it.
    greedy_below: u64,
    /// The distance factor table: `len_ratio` on a product grid, else `inv_len`.
    literal: bool,
}

impl<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Rules<'_, P, L, W, S, B>
{
    /// Whether the fast walk reads the candidates of a decision at `here` through its window
    /// slice of `points` points of τ and η (`targets.rs`): a rule that uses one, a window
    /// narrow enough, and the slice inside the tables.
    fn windowed(&self, here: u32, points: usize) -> bool {
        let rule_uses_it = self.improved && !matches!(self.weighing, Weighing::Power(_));
        let fits = self.grid.offsets().window().is_some_and(|(d0, _)| {
            let from = here.wrapping_add_signed(d0) as usize;
            from.checked_add(crate::grid::WINDOW_SPAN)
                .is_some_and(|to| to <= points)
        });
        rule_uses_it && fits
    }
}

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// [`Colony::step`] with every ant's decisions made by the plain reference of this module
    /// instead of the fast walk; the same random draws, so a run of `reference_step`s equals a
    /// run of `step`s exactly when every decision agrees.
    pub fn reference_step<const L: usize, const W: usize, const S: usize, const B: usize>(
        &mut self,
        grid: &Grid<P, L, W, S, B>,
    ) -> Result<Progress, ColonyError> {
        self.reference = true;
        let result = self.step(grid);
        self.reference = false;
        result
    }

    /// All ants of one iteration, by the reference (called by `step` under `reference`).
    pub(super) fn reference_walk_all<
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
        let rules = Rules {
            grid,
            weighing: Weighing::of(&self.config, grid.heuristic()),
            improved: self.config.algorithm == Algorithm::Improved,
            greedy_below: libm::round(self.config.q0 * 4_294_967_296.0) as u64,
            literal: grid.heuristic() == Heuristic::Product,
        };
        for a in 0..usize::from(self.config.ants).min(A) {
            let mut at = grid.start();
            let mut len = K::LEN_ZERO;
            for m in 0..self.moves {
                let (o, greedy, candidates) = self.reference_decision(&rules, rng, at)?;
                self.census.count(greedy, candidates, rules.windowed(at, P));
                if let Some(slot) = self.paths.get_mut(a).and_then(|p| p.get_mut(m)) {
                    *slot = o;
                }
                at = grid.target(at, usize::from(o));
                len = K::len_add(len, K::move_len(grid.offsets(), usize::from(o)));
                if rules.improved {
                    if let Some(t) = self.tau.get_mut(at as usize) {
                        *t = K::local_update(&self.consts, *t);
                    }
                }
            }
            if let Some(l) = self.lens.get_mut(a) {
                *l = len;
            }
            self.offer_best(grid, a);
        }
        Ok(())
    }

    /// One decision at `here`, steps 1–4 of the module docs: the offset, whether it was
    /// greedy, and the number of candidates.
    fn reference_decision<
        R: Rng,
        const L: usize,
        const W: usize,
        const S: usize,
        const B: usize,
    >(
        &self,
        rules: &Rules<'_, P, L, W, S, B>,
        rng: &mut R,
        here: u32,
    ) -> Result<(u8, bool, usize), ColonyError> {
        let grid = rules.grid;
        let greedy = rules.improved && u64::from(rng.next_u32()) < rules.greedy_below;
        let mask = grid.mask(here);
        let mut weights: Vec<(u8, <K::Plain as PlainArithmetic>::Value), 64> = Vec::new();
        for o in 0..64u8 {
            if mask >> o & 1 == 0 {
                continue;
            }
            let w = self.plain_weight(rules, here, usize::from(o));
            let slice = match (greedy, rules.weighing) {
                (false, Weighing::Detour(_)) => K::Plain::slice(w),
                _ => w,
            };
            weights.push((o, slice)).map_err(|_| ColonyError::Stuck)?;
        }
        let chosen = if greedy {
            first_max(&weights)
        } else {
            linear_roulette::<K::Plain, R>(&weights, rng)
        };
        let o = chosen.ok_or(ColonyError::Stuck)?;
        Ok((o, greedy, weights.len()))
    }

    /// What the reference's decisions have been since the last call (or since the colony
    /// was made), and a fresh count.
    pub fn take_census(&mut self) -> Census {
        core::mem::replace(&mut self.census, Census::ZERO)
    }

    /// The weight of offset `o` from `here` (step 3).
    fn plain_weight<const L: usize, const W: usize, const S: usize, const B: usize>(
        &self,
        rules: &Rules<'_, P, L, W, S, B>,
        here: u32,
        o: usize,
    ) -> <K::Plain as PlainArithmetic>::Value {
        let (grid, offsets): (_, &Offsets<S>) = (rules.grid, rules.grid.offsets());
        let t = grid.target(here, o);
        let tau = self.tau.get(t as usize).copied().unwrap_or(K::TAU_ZERO);
        let eta = grid.eta(t);
        let factor = if rules.literal {
            offsets.len_ratio(o)
        } else {
            offsets.inv_len(o)
        };
        match rules.weighing {
            Weighing::Ratio => K::Plain::ratio(tau, eta, factor),
            Weighing::Power(beta) => K::Plain::power(tau, eta, factor, beta),
            Weighing::Detour(beta) => {
                let x = detour_x(grid.eta(here), eta, offsets.detour(o), beta);
                K::Plain::detour(tau, x)
            }
        }
    }
}

#[cfg(test)]
mod tests;

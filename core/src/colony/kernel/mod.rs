//! The colony's arithmetic: one trait, two kernels.
//!
//! [`Fixed`] is the flight kernel: pheromone in Q16 (`u16`, 65535 = τmax), a candidate's
//! weight in `u32` (one register on a 32-bit core), roulette sums and lengths in `u64`
//! (lengths in fixed point [`crate::grid::LENGTH_FRAC_BITS`]). Its hot loop is
//! integer multiplies, adds and shifts: bit-exact and fast on an FPU-less Cortex-M3.
//! [`Float`] is the same algorithm in `f32`, the reference it is measured against. Both
//! read the same integer η and distance tables from the grid, so they differ only in the
//! arithmetic of weights, draws, pheromone updates and length sums.
//!
//! On a [`crate::grid::Heuristic::Detour`] grid the weight is `τ·2^(−x/64)` for a log-domain
//! code `x` ([`Kernel::detour_weight`]): [`Fixed`] multiplies τ by one of 64 Q16 fractions and
//! shifts right by `x/64`; [`Float`] does the same in `f32` with `scalbnf`.

mod fixed;
mod float;

use super::config::ColonyConfig;
use crate::grid::Offsets;
use crate::params::KernelKind;
use rand_core::Rng;

/// Constants a kernel prepares once per run from the configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prepared<T, L> {
    /// τ0.
    pub tau0: T,
    /// Lower clamp of τ.
    pub tau_min: T,
    /// Upper clamp of τ.
    pub tau_max: T,
    /// Keep factor of the local update, 1 − ς.
    pub keep_local: L,
    /// Weight of the new value in the global update / evaporation, ρ.
    pub rho: L,
    /// Numerator of the deposit: Δτ = numerator / L.
    pub deposit: L,
    /// Classic β.
    pub beta: u8,
}

impl<T: Copy, L: Copy> Prepared<T, L> {
    /// Every constant `t` or `l`, β 0: the constants before any run (all zero bits).
    pub const fn filled(t: T, l: L) -> Self {
        Prepared {
            tau0: t,
            tau_min: t,
            tau_max: t,
            keep_local: l,
            rho: l,
            deposit: l,
            beta: 0,
        }
    }
}

/// Arithmetic of a colony run.
pub trait Kernel {
    /// Pheromone of one point.
    type Tau: Copy + PartialEq + core::fmt::Debug;
    /// Weight of one candidate of the improved rule (what the greedy argmax compares).
    type Weight: Copy + PartialOrd + core::fmt::Debug;
    /// Running sum of a roulette wheel, and a classic candidate's weight.
    type Sum: Copy + PartialOrd + core::fmt::Debug;
    /// Path length accumulator.
    type Length: Copy + PartialOrd + core::fmt::Debug;
    /// Per-run constants.
    type Consts: Copy + core::fmt::Debug;
    /// Which kernel this is.
    const KIND: KernelKind;
    /// Kernel name for reports ("fixed" or "f32"): the name of [`Kernel::KIND`].
    const NAME: &'static str = Self::KIND.name();
    /// Placeholder pheromone (storage before a run starts).
    const TAU_ZERO: Self::Tau;
    /// The empty length.
    const LEN_ZERO: Self::Length;
    /// The zero weight.
    const WEIGHT_ZERO: Self::Weight;
    /// The empty sum.
    const SUM_ZERO: Self::Sum;
    /// Constants before any run.
    const CONSTS_ZERO: Self::Consts;
    /// The reference walk's plain version of this kernel's arithmetic.
    #[cfg(feature = "reference-walk")]
    type Plain: super::PlainArithmetic<Tau = Self::Tau>;

    /// Prepares the constants; `lower_bound` is the straight-line length |SG|.
    fn prepare<const S: usize>(
        cfg: &ColonyConfig,
        lower_bound: f64,
        offsets: &Offsets<S>,
    ) -> Self::Consts;
    /// τ0.
    fn tau0(c: &Self::Consts) -> Self::Tau;
    /// Improved weight τ·η·f (α = β = 1), `eta` and `factor` in Q16 ([`Fixed`]:
    /// τ·⌊η·f/2^16⌋, so that it fits 32 bits).
    fn weight(tau: Self::Tau, eta: u16, factor: u16) -> Self::Weight;
    /// Detour weight τ·2^(−x/64) ([`crate::grid::Heuristic::Detour`]); `x` already holds
    /// the factor β of a β ≠ 1 configuration. The greedy argmax compares it as it is; a
    /// roulette draws on [`Kernel::drawable`] of it.
    fn detour_weight(tau: Self::Tau, x: u32) -> Self::Weight;
    /// A detour weight as a roulette slice: never 0 in [`Fixed`] (at least 1, as the Q16
    /// tables' floor), so that every feasible candidate stays drawable.
    fn drawable(w: Self::Weight) -> Self::Sum;
    /// Classic weight τ·(η·f)^β.
    fn classic_weight(c: &Self::Consts, tau: Self::Tau, eta: u16, factor: u16) -> Self::Sum;
    /// A weight as a summand.
    fn widen(w: Self::Weight) -> Self::Sum;
    /// Running sum of weights.
    fn add(a: Self::Sum, b: Self::Sum) -> Self::Sum;
    /// A uniform draw in `[0, sum)`.
    fn draw<R: Rng>(sum: Self::Sum, rng: &mut R) -> Self::Sum;
    /// Length of offset `o`.
    fn move_len<const S: usize>(offsets: &Offsets<S>, o: usize) -> Self::Length;
    /// Length sum.
    fn len_add(a: Self::Length, b: Self::Length) -> Self::Length;
    /// A world length (scene units, `>= 0`) in this kernel's length units: a timed ant's
    /// fitness, and the arm objective's extra score ([`super::ArmCosts`]) added to a walk's
    /// length.
    fn world_len<const S: usize>(offsets: &Offsets<S>, len: f64) -> Self::Length;
    /// Local update τ ← max((1 − ς)·τ, τmin).
    fn local_update(c: &Self::Consts, tau: Self::Tau) -> Self::Tau;
    /// Δτ = numerator / length (global target K / L_best, or an ant's Q / L_k).
    fn deposit_for(c: &Self::Consts, len: Self::Length) -> Self::Tau;
    /// Global update τ ← clamp((1 − ρ)·τ + ρ·Δ).
    fn global_update(c: &Self::Consts, tau: Self::Tau, delta: Self::Tau) -> Self::Tau;
    /// Evaporation τ ← max((1 − ρ)·τ, τmin).
    fn evaporate(c: &Self::Consts, tau: Self::Tau) -> Self::Tau;
    /// Deposit τ ← min(τ + Δ, τmax).
    fn add_deposit(c: &Self::Consts, tau: Self::Tau, delta: Self::Tau) -> Self::Tau;
}

/// The fixed-point flight kernel.
#[derive(Clone, Copy, Debug)]
pub enum Fixed {}

/// The `f32` reference kernel.
#[derive(Clone, Copy, Debug)]
pub enum Float {}

const ONE_Q16: u32 = 1 << 16;

/// Largest detour code a weight is computed for: 32 halvings less one unit. Beyond it the
/// [`Fixed`] weight is its floor of 1 anyway (τ < 2^16, so τ·2^(−32) < 1), so the colony
/// clamps codes here and the kernel's shift stays below 32.
pub const DETOUR_X_MAX: u32 = 32 * 64 - 1;

/// `2^(−k/64)` in Q16 for k = 0..63 (`round(65536·2^(−k/64))`): the fractional part of a
/// log-domain weight code.
const EXP2_FRAC_Q16: [u32; 64] = [
    65536, 64830, 64132, 63441, 62757, 62081, 61413, 60751, 60097, 59449, 58809, 58176, 57549,
    56929, 56316, 55709, 55109, 54515, 53928, 53347, 52773, 52204, 51642, 51085, 50535, 49991,
    49452, 48920, 48393, 47871, 47356, 46846, 46341, 45842, 45348, 44859, 44376, 43898, 43425,
    42958, 42495, 42037, 41584, 41136, 40693, 40255, 39821, 39392, 38968, 38548, 38133, 37722,
    37316, 36914, 36516, 36123, 35734, 35349, 34968, 34591, 34219, 33850, 33486, 33125,
];

fn q16(x: f64) -> u32 {
    libm::round(x.clamp(0.0, 1.0) * f64::from(ONE_Q16)) as u32
}

fn tau_q16(x: f64) -> u16 {
    crate::grid::quantize_ratio(x)
}

/// Scale of the classic pheromone: the largest steady state, ants·Q / (ρ·|SG|).
fn classic_cap(cfg: &ColonyConfig, lower_bound: f64) -> f64 {
    f64::from(cfg.ants) * cfg.deposit / (cfg.rho * lower_bound)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fraction_table_is_its_formula() {
        for (k, f) in EXP2_FRAC_Q16.iter().enumerate() {
            let want = libm::round(65536.0 * libm::exp2(-(k as f64) / 64.0)) as u32;
            assert_eq!(*f, want, "k = {k}");
        }
    }
}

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

use super::config::ColonyConfig;
use crate::grid::Offsets;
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
    /// Kernel name for reports ("fixed" or "f32").
    const NAME: &'static str;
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

    /// Prepares the constants; `lower_bound` is the straight-line length |SG|.
    fn prepare(cfg: &ColonyConfig, lower_bound: f64, offsets: &Offsets) -> Self::Consts;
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
    fn move_len(offsets: &Offsets, o: usize) -> Self::Length;
    /// Length sum.
    fn len_add(a: Self::Length, b: Self::Length) -> Self::Length;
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

impl Kernel for Fixed {
    type Tau = u16;
    type Weight = u32;
    type Sum = u64;
    type Length = u64;
    type Consts = Prepared<u16, u64>;
    const NAME: &'static str = "fixed";
    const TAU_ZERO: u16 = 0;
    const LEN_ZERO: u64 = 0;
    const WEIGHT_ZERO: u32 = 0;
    const SUM_ZERO: u64 = 0;
    const CONSTS_ZERO: Self::Consts = Prepared {
        tau0: 0,
        tau_min: 0,
        tau_max: 0,
        keep_local: 0,
        rho: 0,
        deposit: 0,
        beta: 0,
    };

    fn prepare(cfg: &ColonyConfig, lower_bound: f64, offsets: &Offsets) -> Self::Consts {
        let lb = offsets.world_to_fixed(lower_bound);
        match cfg.algorithm {
            super::Algorithm::Improved => Prepared {
                tau0: tau_q16(cfg.tau0_ratio),
                tau_min: tau_q16(cfg.tau_min_ratio),
                tau_max: u16::MAX,
                keep_local: u64::from(q16(1.0 - cfg.local_decay)),
                rho: u64::from(q16(cfg.rho)),
                // Δ/τmax = (K / L) / (K / |SG|) = |SG| / L, in Q16.
                deposit: lb.saturating_mul(u64::from(u16::MAX)),
                beta: cfg.beta,
            },
            super::Algorithm::Classic => {
                let cap = classic_cap(cfg, lower_bound);
                // Δ/cap = Q / (L·cap), in Q16: numerator Q·65535/cap in length units.
                let num = cfg.deposit / cap * 65535.0 * (lb as f64 / lower_bound);
                Prepared {
                    tau0: tau_q16(cfg.deposit / lower_bound / cap),
                    tau_min: 1,
                    tau_max: u16::MAX,
                    keep_local: u64::from(ONE_Q16),
                    rho: u64::from(q16(cfg.rho)),
                    deposit: if num >= 1.8e19 { u64::MAX } else { num as u64 },
                    beta: cfg.beta,
                }
            }
        }
    }

    fn tau0(c: &Self::Consts) -> u16 {
        c.tau0
    }

    #[inline(always)]
    fn weight(tau: u16, eta: u16, factor: u16) -> u32 {
        // τ times the heuristic S/(D·Q) in Q16, η·f/2^16: two 32-bit multiplies and a shift,
        // and the argmax then compares single registers.
        u32::from(tau) * ((u32::from(eta) * u32::from(factor)) >> 16)
    }

    #[inline(always)]
    fn detour_weight(tau: u16, x: u32) -> u32 {
        let frac = EXP2_FRAC_Q16.get((x & 63) as usize).copied().unwrap_or(0);
        // τ·frac < 2^32, so 32-bit arithmetic is exact. The colony passes x <= DETOUR_X_MAX,
        // which makes the `min` free; it keeps the shift below 32 for any caller.
        let p = u32::from(tau) * frac;
        p >> (x.min(DETOUR_X_MAX) >> 6)
    }

    #[inline(always)]
    fn drawable(w: u32) -> u64 {
        u64::from(w.max(1))
    }

    #[inline(always)]
    fn classic_weight(c: &Self::Consts, tau: u16, eta: u16, factor: u16) -> u64 {
        // (η·f)^β in Q32, so that small products keep their precision; τ·p < 2^48.
        let e = u64::from((u32::from(eta) * u32::from(factor)) >> 16);
        let mut p: u64 = 1 << 32;
        for _ in 0..c.beta {
            p = (p * e) >> 16;
        }
        u64::from(tau) * p
    }

    #[inline(always)]
    fn widen(w: u32) -> u64 {
        u64::from(w)
    }

    #[inline(always)]
    fn add(a: u64, b: u64) -> u64 {
        // Every summand is below 2^48 and a decision has at most 56, so the sum cannot wrap.
        a.wrapping_add(b)
    }

    #[inline(always)]
    fn draw<R: Rng>(sum: u64, rng: &mut R) -> u64 {
        ((u128::from(rng.next_u64()) * u128::from(sum)) >> 64) as u64
    }

    #[inline(always)]
    fn move_len(offsets: &Offsets, o: usize) -> u64 {
        offsets.fixed(o)
    }

    #[inline(always)]
    fn len_add(a: u64, b: u64) -> u64 {
        // A move is at most 2^32 ([`Offsets::fixed`]: D/D_max in 32 fractional bits), so a
        // path of fewer than 2^32 moves cannot wrap: two instructions, not a saturation.
        a.wrapping_add(b)
    }

    #[inline(always)]
    fn local_update(c: &Self::Consts, tau: u16) -> u16 {
        let t = (u64::from(tau) * c.keep_local) >> 16;
        (t as u16).max(c.tau_min)
    }

    fn deposit_for(c: &Self::Consts, len: u64) -> u16 {
        let d = c.deposit.checked_div(len).unwrap_or(u64::MAX);
        d.min(u64::from(c.tau_max)) as u16
    }

    fn global_update(c: &Self::Consts, tau: u16, delta: u16) -> u16 {
        let keep = u64::from(ONE_Q16) - c.rho;
        let t = (u64::from(tau) * keep + u64::from(delta) * c.rho) >> 16;
        (t.min(u64::from(c.tau_max)) as u16).max(c.tau_min)
    }

    fn evaporate(c: &Self::Consts, tau: u16) -> u16 {
        let t = (u64::from(tau) * (u64::from(ONE_Q16) - c.rho)) >> 16;
        (t as u16).max(c.tau_min)
    }

    fn add_deposit(c: &Self::Consts, tau: u16, delta: u16) -> u16 {
        tau.saturating_add(delta).min(c.tau_max)
    }
}

impl Kernel for Float {
    type Tau = f32;
    type Weight = f32;
    type Sum = f32;
    type Length = f32;
    type Consts = Prepared<f32, f32>;
    const NAME: &'static str = "f32";
    const TAU_ZERO: f32 = 0.0;
    const LEN_ZERO: f32 = 0.0;
    const WEIGHT_ZERO: f32 = 0.0;
    const SUM_ZERO: f32 = 0.0;
    const CONSTS_ZERO: Self::Consts = Prepared {
        tau0: 0.0,
        tau_min: 0.0,
        tau_max: 0.0,
        keep_local: 0.0,
        rho: 0.0,
        deposit: 0.0,
        beta: 0,
    };

    fn prepare(cfg: &ColonyConfig, lower_bound: f64, _offsets: &Offsets) -> Self::Consts {
        match cfg.algorithm {
            super::Algorithm::Improved => {
                let tau_max = cfg.deposit / lower_bound;
                Prepared {
                    tau0: (cfg.tau0_ratio * tau_max) as f32,
                    tau_min: (cfg.tau_min_ratio * tau_max) as f32,
                    tau_max: tau_max as f32,
                    keep_local: (1.0 - cfg.local_decay) as f32,
                    rho: cfg.rho as f32,
                    deposit: cfg.deposit as f32,
                    beta: cfg.beta,
                }
            }
            super::Algorithm::Classic => {
                let cap = classic_cap(cfg, lower_bound);
                Prepared {
                    tau0: (cfg.deposit / lower_bound) as f32,
                    tau_min: (cap / 65535.0) as f32,
                    tau_max: cap as f32,
                    keep_local: 1.0,
                    rho: cfg.rho as f32,
                    deposit: cfg.deposit as f32,
                    beta: cfg.beta,
                }
            }
        }
    }

    fn tau0(c: &Self::Consts) -> f32 {
        c.tau0
    }

    #[inline(always)]
    fn weight(tau: f32, eta: u16, factor: u16) -> f32 {
        tau * f32::from(eta) * f32::from(factor)
    }

    #[inline(always)]
    fn detour_weight(tau: f32, x: u32) -> f32 {
        // The same Q16 fractions as the fixed kernel, so both weigh alike (exact in f32).
        let frac = EXP2_FRAC_Q16.get((x & 63) as usize).copied().unwrap_or(0) as f32;
        libm::scalbnf(
            tau * frac * (1.0 / 65536.0),
            -((x.min(DETOUR_X_MAX) >> 6) as i32),
        )
    }

    #[inline(always)]
    fn drawable(w: f32) -> f32 {
        w
    }

    #[inline(always)]
    fn classic_weight(c: &Self::Consts, tau: f32, eta: u16, factor: u16) -> f32 {
        let e = f32::from(eta) * f32::from(factor) * (1.0 / 4_294_836_225.0);
        let mut p = 1.0_f32;
        for _ in 0..c.beta {
            p *= e;
        }
        tau * p
    }

    #[inline(always)]
    fn widen(w: f32) -> f32 {
        w
    }

    #[inline(always)]
    fn add(a: f32, b: f32) -> f32 {
        a + b
    }

    #[inline(always)]
    fn draw<R: Rng>(sum: f32, rng: &mut R) -> f32 {
        let u = (rng.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0);
        u * sum
    }

    #[inline(always)]
    fn move_len(offsets: &Offsets, o: usize) -> f32 {
        offsets.single(o)
    }

    #[inline(always)]
    fn len_add(a: f32, b: f32) -> f32 {
        a + b
    }

    #[inline(always)]
    fn local_update(c: &Self::Consts, tau: f32) -> f32 {
        (tau * c.keep_local).max(c.tau_min)
    }

    fn deposit_for(c: &Self::Consts, len: f32) -> f32 {
        if len > 0.0 {
            c.deposit / len
        } else {
            c.tau_max
        }
    }

    fn global_update(c: &Self::Consts, tau: f32, delta: f32) -> f32 {
        // `max` then `min`, not `f32::clamp`: clamp panics when `tau_min > tau_max` or either
        // is NaN; this gives the same value whenever clamp would not panic.
        ((1.0 - c.rho) * tau + c.rho * delta)
            .max(c.tau_min)
            .min(c.tau_max)
    }

    fn evaporate(c: &Self::Consts, tau: f32) -> f32 {
        ((1.0 - c.rho) * tau).max(c.tau_min)
    }

    fn add_deposit(c: &Self::Consts, tau: f32, delta: f32) -> f32 {
        (tau + delta).min(c.tau_max)
    }
}

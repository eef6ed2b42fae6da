//! The fixed-point flight kernel: τ in Q16, weights in `u32`, sums and lengths in `u64`.

use super::{
    DETOUR_X_MAX, EXP2_FRAC_Q16, Fixed, Kernel, ONE_Q16, Prepared, classic_cap, q16, tau_q16,
};
use crate::colony::ColonyConfig;
use crate::grid::Offsets;
use crate::params::{Algorithm, KernelKind};
use rand_core::Rng;

impl Kernel for Fixed {
    type Tau = u16;
    type Weight = u32;
    type Sum = u64;
    type Length = u64;
    type Consts = Prepared<u16, u64>;
    const KIND: KernelKind = KernelKind::Fixed;
    const TAU_ZERO: u16 = 0;
    const LEN_ZERO: u64 = 0;
    const WEIGHT_ZERO: u32 = 0;
    const SUM_ZERO: u64 = 0;
    const CONSTS_ZERO: Self::Consts = Prepared::filled(0, 0);
    #[cfg(feature = "reference-walk")]
    type Plain = crate::colony::PlainFixed;

    fn prepare<const S: usize>(
        cfg: &ColonyConfig,
        lower_bound: f64,
        offsets: &Offsets<S>,
    ) -> Self::Consts {
        let lb = offsets.world_to_fixed(lower_bound);
        match cfg.algorithm {
            // Improved (validation keeps `Optimal` from ever starting a colony).
            Algorithm::Improved | Algorithm::Optimal => Prepared {
                tau0: tau_q16(cfg.tau0_ratio),
                tau_min: tau_q16(cfg.tau_min_ratio),
                tau_max: u16::MAX,
                keep_local: u64::from(q16(1.0 - cfg.local_decay)),
                rho: u64::from(q16(cfg.rho)),
                // Δ/τmax = (K / L) / (K / |SG|) = |SG| / L, in Q16.
                deposit: lb.saturating_mul(u64::from(u16::MAX)),
                beta: cfg.beta,
            },
            Algorithm::Classic => {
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
    fn move_len<const S: usize>(offsets: &Offsets<S>, o: usize) -> u64 {
        offsets.fixed(o)
    }

    #[inline(always)]
    fn len_add(a: u64, b: u64) -> u64 {
        // A move is at most 2^32 ([`Offsets::fixed`]: D/D_max in 32 fractional bits), so a
        // path of fewer than 2^32 moves cannot wrap: a plain add, not a saturating one.
        a.wrapping_add(b)
    }

    fn world_len<const S: usize>(offsets: &Offsets<S>, len: f64) -> u64 {
        offsets.world_to_fixed(len)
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

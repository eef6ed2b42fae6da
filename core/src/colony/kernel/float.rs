//! The `f32` reference kernel: the same algorithm as [`Fixed`](super::Fixed) in `f32`.

use super::{DETOUR_X_MAX, EXP2_FRAC_Q16, Float, Kernel, Prepared, classic_cap};
use crate::colony::ColonyConfig;
use crate::grid::Offsets;
use crate::params::{Algorithm, KernelKind};
use rand_core::Rng;

impl Kernel for Float {
    type Tau = f32;
    type Weight = f32;
    type Sum = f32;
    type Length = f32;
    type Consts = Prepared<f32, f32>;
    const KIND: KernelKind = KernelKind::Float;
    const TAU_ZERO: f32 = 0.0;
    const LEN_ZERO: f32 = 0.0;
    const WEIGHT_ZERO: f32 = 0.0;
    const SUM_ZERO: f32 = 0.0;
    const CONSTS_ZERO: Self::Consts = Prepared::filled(0.0, 0.0);
    #[cfg(feature = "reference-walk")]
    type Plain = crate::colony::PlainFloat;

    fn prepare<const S: usize>(
        cfg: &ColonyConfig,
        lower_bound: f64,
        _offsets: &Offsets<S>,
    ) -> Self::Consts {
        match cfg.algorithm {
            // Improved (validation keeps `Optimal` from ever starting a colony).
            Algorithm::Improved | Algorithm::Optimal => {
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
            Algorithm::Classic => {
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
    fn move_len<const S: usize>(offsets: &Offsets<S>, o: usize) -> f32 {
        offsets.single(o)
    }

    #[inline(always)]
    fn len_add(a: f32, b: f32) -> f32 {
        a + b
    }

    fn world_len<const S: usize>(_offsets: &Offsets<S>, len: f64) -> f32 {
        len as f32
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

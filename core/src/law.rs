//! The rest-to-rest time law of SPEC §8 and of the tracker: `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`.
//!
//! A move of length `L` at peak speed `v` takes `T = 1.875·L/v` ([`PEAK`]: the largest
//! `ds/dτ`, at `τ = 1/2`), starts and ends at rest (zero velocity and acceleration), and its
//! progress `s` rises monotonically from 0 to 1. The planner's moving-obstacle test
//! (`motion`) and the tracker's segments (`tracking`) both use this one definition.

use nalgebra::RealField;

/// Peak of `ds/dτ` for the quintic law: `T = PEAK·L/v`.
pub const PEAK: f64 = 1.875;

/// Progress `s(τ)` of the quintic law at normalised time `τ`, clamped to `[0, 1]`.
#[inline]
pub fn quintic<T: RealField + Copy>(tau: T) -> T {
    let u = tau.max(T::zero()).min(T::one());
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    u * u * u * (c(10.0) + u * (c(-15.0) + u * c(6.0)))
}

/// `ds/dτ` of the quintic law at `τ` (0 outside `[0, 1]`).
#[inline]
pub fn quintic_rate<T: RealField + Copy>(tau: T) -> T {
    if tau <= T::zero() || tau >= T::one() {
        return T::zero();
    }
    let one_minus = T::one() - tau;
    nalgebra::convert::<f64, T>(30.0) * tau * tau * one_minus * one_minus
}

/// Duration `T = PEAK·L/v` of a move of length `length` at peak speed `speed`, computed as
/// `(PEAK·length)/speed` so that a move of one plane spacing is exactly 16 motion buckets
/// (`motion::Timing`).
#[inline]
pub fn duration(length: f64, speed: f64) -> f64 {
    (PEAK * length) / speed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_law_rises_from_rest_to_rest_and_peaks_at_the_middle() {
        assert_eq!(quintic(0.0_f64), 0.0);
        assert_eq!(quintic(1.0_f64), 1.0);
        assert_eq!(quintic(0.5_f64), 0.5);
        assert_eq!(quintic(-1.0_f64), 0.0);
        assert_eq!(quintic(2.0_f64), 1.0);
        assert_eq!(quintic_rate(0.5_f64), PEAK);
        let mut last = 0.0;
        for i in 1..=1000 {
            let s = quintic(f64::from(i) / 1000.0);
            assert!(s >= last);
            last = s;
        }
        // Slope by finite differences matches the rate.
        let h = 1e-6;
        for tau in [0.1_f64, 0.3, 0.7, 0.9] {
            let fd = (quintic(tau + h) - quintic(tau - h)) / (2.0 * h);
            assert!((fd - quintic_rate(tau)).abs() < 1e-6);
        }
        assert_eq!(duration(2.0, 1.0), 3.75);
    }
}

//! Real numbers in and out without `core::fmt`'s float code.
//!
//! `core`'s float formatting (Grisu with a Dragon4 fallback, big-number
//! tables) and float parsing (`dec2flt` with its power-of-five table) cost
//! about 36 KB of flash together, a quarter of the firmware's budget. The
//! firmware needs neither in general:
//!
//! * [`Decimal9`] prints an `f64` with exactly 9 decimals using integer
//!   arithmetic only, rounded exactly (ties to even, like `format!("{:.9}")`,
//!   which the host tests check). The `PLAN` line's hash already carries the
//!   exact length bits, so 9 decimals are plenty for a human and for the
//!   host-versus-target comparison.
//! * [`widen`] turns a wire `f32` into the `f64` of the short decimal it came
//!   from (0.3f32 -> 0.3, not 0.30000001192092896), with one correctly
//!   rounded IEEE division instead of a decimal round trip.

use core::fmt;

/// An `f64` displayed with exactly 9 decimals (`-12.345678901`), rounded
/// exactly from its bits, ties to even. Finite values of magnitude `>= 2^64`
/// print as `out-of-range`; NaN and infinities as `NaN`, `inf`, `-inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decimal9(pub f64);

/// 10^9: the scale of the 9 printed decimals.
const SCALE: u64 = 1_000_000_000;

impl Decimal9 {
    /// Sign, integer part and the 9 decimals as an integer (`< 10^9`), or
    /// `None` for NaN, infinities and magnitudes `>= 2^64`.
    pub fn parts(self) -> Option<(bool, u64, u32)> {
        let bits = self.0.to_bits();
        let negative = bits >> 63 == 1;
        let biased = ((bits >> 52) & 0x7ff) as i32;
        let fraction = bits & ((1u64 << 52) - 1);
        if biased == 0x7ff {
            return None;
        }
        // value = mant * 2^e2 exactly.
        let (mant, e2) = if biased == 0 {
            (fraction, -1074)
        } else {
            (fraction | (1u64 << 52), biased - 1075)
        };
        if e2 >= 0 {
            // An integer: exact if it fits in u64 (e2 <= 11 since mant < 2^53).
            if e2 > 11 {
                return None;
            }
            return Some((negative, mant << e2, 0));
        }
        let k = e2.unsigned_abs();
        if k > 124 {
            // value < 2^53 * 2^-125 < 10^-21: every decimal is 0, no rounding up.
            return Some((negative, 0, 0));
        }
        let int = if k >= 64 { 0 } else { mant >> k };
        let mask = (1u128 << k) - 1;
        // Fraction as frac / 2^k, frac < 2^k; frac * 10 < 2^128 since k <= 124.
        let mut frac = u128::from(mant) & mask;
        let mut digits = 0u64;
        for _ in 0..9 {
            frac *= 10;
            digits = digits * 10 + (frac >> k) as u64;
            frac &= mask;
        }
        // Remainder frac / 2^k against one half: ties go to the even digit.
        let half = 1u128 << (k - 1);
        let mut int = int;
        if frac > half || (frac == half && digits % 2 == 1) {
            digits += 1;
            if digits == SCALE {
                digits = 0;
                int += 1;
            }
        }
        Some((negative, int, digits as u32))
    }
}

impl fmt::Display for Decimal9 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.parts() {
            Some((negative, int, digits)) => {
                let sign = if negative { "-" } else { "" };
                write!(f, "{sign}{int}.{digits:09}")
            }
            None if self.0.is_nan() => f.write_str("NaN"),
            None if self.0 == f64::INFINITY => f.write_str("inf"),
            None if self.0 == f64::NEG_INFINITY => f.write_str("-inf"),
            None => f.write_str("out-of-range"),
        }
    }
}

/// Widens a wire `f32` to the `f64` nearest the decimal the ground wrote.
///
/// For `j = 0, 1, …, 15` decimal places it takes `m = round(x * 10^j)` and
/// returns `m / 10^j` (one IEEE division of two exact values, so the `f64`
/// nearest the decimal `m * 10^-j`) as soon as that narrows back to `x`. This
/// is the shortest decimal that round-trips `x` with the fewest decimal
/// places, the one `format!("{x}")` prints, whenever it has at most 15
/// decimals and `|m| < 2^53`; otherwise (and for non-finite values, which the
/// core refuses) it returns plain `f64::from(x)`.
pub fn widen(x: f32) -> f64 {
    let w = f64::from(x);
    if !x.is_finite() {
        return w;
    }
    let mut scale = 1.0f64;
    for _ in 0..=15 {
        let m = libm::round(w * scale);
        if libm::fabs(m) >= 9_007_199_254_740_992.0 {
            break;
        }
        let c = m / scale;
        if c as f32 == x {
            return c;
        }
        scale *= 10.0;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::format;
    use std::string::ToString;

    /// A small deterministic generator (no dependency).
    fn lcg(state: &mut u64) -> u64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        *state
    }

    #[test]
    fn decimal9_matches_core_fmt() {
        let mut values = std::vec![
            0.0,
            -0.0,
            1.0,
            0.5,
            29.291627649163196,
            27.442183252431413,
            25.275254574433934,
            24.867613721680335,
            // Exact binary ties at the 10th decimal (2^-10, 3 * 2^-10).
            0.0009765625,
            0.0029296875,
            // Near the rounding edges of the 9th decimal and the integer part.
            1.0000000005,
            0.9999999995,
            0.99999999949,
            1e-10,
            5e-10,
            f64::MIN_POSITIVE,
            5e-324,
            18446744073709549568.0, // largest f64 below 2^64
            4503599627370495.5,
            123_456_789.123_456_79,
        ];
        let mut s = 0x5eed;
        for _ in 0..20_000 {
            let bits = lcg(&mut s);
            let v = f64::from_bits(bits);
            if v.is_finite() && v.abs() < 1.8e19 {
                values.push(v);
            }
            // Lengths-like values and exact binary ties.
            values.push((lcg(&mut s) >> 11) as f64 / 9_007_199_254_740_992.0 * 100.0);
            values.push((lcg(&mut s) % 100_000) as f64 / 1024.0);
        }
        for v in values {
            assert_eq!(Decimal9(v).to_string(), format!("{v:.9}"), "{v:e}");
        }
    }

    #[test]
    fn decimal9_non_finite_and_huge() {
        assert_eq!(Decimal9(f64::NAN).to_string(), "NaN");
        assert_eq!(Decimal9(f64::INFINITY).to_string(), "inf");
        assert_eq!(Decimal9(f64::NEG_INFINITY).to_string(), "-inf");
        assert_eq!(Decimal9(1.8446744073709552e19).to_string(), "out-of-range");
    }

    #[test]
    fn widen_matches_shortest_round_trip() {
        let reference = |x: f32| format!("{x}").parse::<f64>().unwrap();
        let mut values: std::vec::Vec<f32> = std::vec![
            0.3,
            1.0,
            21.0,
            20.0,
            11.0,
            1.25,
            1.5,
            0.0,
            -0.0,
            -3.75,
            0.1,
            0.2,
            1e-5,
            123.456,
            16_777_216.0,
            1e10,
            0.05,
            2.675,
        ];
        let mut s = 0xfeed;
        for _ in 0..20_000 {
            // Short decimals as a ground would write them: k / 10^d.
            let k = (lcg(&mut s) % 2_000_001) as i64 - 1_000_000;
            let d = (lcg(&mut s) % 7) as i32;
            values.push((k as f64 / 10f64.powi(d)) as f32);
            // Arbitrary f32 values of moderate magnitude.
            let x = f32::from_bits(lcg(&mut s) as u32);
            if x.is_finite() && x.abs() < 1e6 && x.abs() > 1e-3 {
                values.push(x);
            }
        }
        let mut differ = 0;
        for x in values {
            let w = widen(x);
            assert_eq!(w as f32, x, "widen({x}) does not narrow back");
            let r = reference(x);
            // The decimals written by people must agree exactly.
            if w.to_bits() != r.to_bits() {
                differ += 1;
            }
        }
        assert_eq!(
            differ, 0,
            "values whose widening differs from Display+parse"
        );
    }
}

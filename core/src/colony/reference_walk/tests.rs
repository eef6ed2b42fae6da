//! Unit tests of the parent module (moved out of it to keep it short).

use super::*;

extern crate std;

#[test]
fn the_greedy_choice_is_the_first_largest_weight() {
    assert_eq!(first_max(&[(3, 5u64), (7, 9), (9, 9), (12, 1)]), Some(7));
    assert_eq!(first_max(&[(3, 0u64), (7, 0)]), Some(3));
    assert_eq!(first_max(&[(40, 1.5f32), (41, 2.5), (63, 2.5)]), Some(41));
    assert_eq!(first_max::<u64>(&[]), None);
}

#[test]
fn the_roulette_scans_the_running_sums() {
    // Slices [0, 2), [2, 2) (empty), [2, 5), [5, 6); the draw is r = floor(u·6 / 2^64).
    let c = [(1, 2u64), (4, 0), (8, 3), (33, 1)];
    let pick = |r: u64| {
        // The u in the middle of draw r's range.
        let u = ((2 * u128::from(r) + 1) << 64) / 12;
        linear_roulette::<PlainFixed, _>(&c, &mut Fixed1(u as u64))
    };
    let picks: std::vec::Vec<_> = (0..6).map(pick).collect();
    assert_eq!(
        picks,
        [Some(1), Some(1), Some(8), Some(8), Some(8), Some(33)]
    );
    // Zero total: the lowest offset, and no draw.
    let mut rng = Fixed1(u64::MAX);
    let none = [(5, 0u64), (6, 0)];
    assert_eq!(linear_roulette::<PlainFixed, _>(&none, &mut rng), Some(5));
    assert_eq!(rng.0, u64::MAX, "no draw for an empty wheel");
    // A draw at the total takes the last non-empty slice.
    let f = [(2, 1u64), (3, 0), (5, 1), (9, 0)];
    assert_eq!(linear_roulette::<AtTotal, _>(&f, &mut rng), Some(5));
    assert_eq!(linear_roulette::<PlainFixed, _>(&[], &mut rng), None);
}

/// Fixed-point sums whose draw is always the total (unreachable with the real draws,
/// kept by both walks all the same).
enum AtTotal {}

impl PlainArithmetic for AtTotal {
    type Tau = u16;
    type Value = u64;
    const ZERO: u64 = 0;
    fn ratio(_: u16, _: u16, _: u16) -> u64 {
        0
    }
    fn power(_: u16, _: u16, _: u16, _: u8) -> u64 {
        0
    }
    fn detour(_: u16, _: u32) -> u64 {
        0
    }
    fn slice(w: u64) -> u64 {
        w
    }
    fn add(sum: u64, w: u64) -> u64 {
        sum + w
    }
    fn draw<R: Rng>(total: u64, _: &mut R) -> u64 {
        total
    }
}

/// A random source that returns one fixed value (and records nothing else).
struct Fixed1(u64);

impl rand_core::TryRng for Fixed1 {
    type Error = core::convert::Infallible;
    fn try_next_u32(&mut self) -> Result<u32, Self::Error> {
        let v = (self.0 >> 32) as u32;
        self.0 = 0;
        Ok(v)
    }
    fn try_next_u64(&mut self) -> Result<u64, Self::Error> {
        let v = self.0;
        self.0 = 0;
        Ok(v)
    }
    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Self::Error> {
        dst.fill(0);
        Ok(())
    }
}

#[test]
fn the_detour_code_wraps_only_between_point_codes_and_clamps() {
    let bias = DETOUR_BIAS; // 384: here + bias is the point code the difference starts at
    assert_eq!(detour_x(200 + bias, 500, 100, 1), 400);
    // Across the 2^16 wrap of the point codes: 10 − 65000 = 546 (mod 2^16).
    assert_eq!(detour_x(65_000 + bias, 10, 100, 1), 546 + 100);
    // Far worse than here clamps high, not round to the best weight.
    assert_eq!(detour_x(bias, 32_700, 100, 1), DETOUR_X_MAX);
    // Better than the bias allows: 0.
    assert_eq!(detour_x(300 + bias, 0, 100, 1), 0);
    // β scales the code, clamped again.
    assert_eq!(detour_x(200 + bias, 500, 100, 3), 1200);
    assert_eq!(detour_x(200 + bias, 1500, 100, 3), DETOUR_X_MAX);
}

//! Regression tests for panics found by the link-time proof (`scripts/panic-check.sh`) and by
//! the fuzz loops (issue 7). Each case once reached a panic branch through the public API.

use spacearm_core::colony::{Fixed, Float, Kernel, Prepared};
use spacearm_core::reference::PAPER_PARAMS;
use spacearm_core::scene::{MainAxis, Scene, SceneError};

fn float_consts(tau_min: f32, tau_max: f32) -> Prepared<f32, f32> {
    Prepared {
        tau0: 1.0,
        tau_min,
        tau_max,
        keep_local: 0.7,
        rho: 0.2,
        deposit: 100.0,
        beta: 1,
    }
}

/// `Float::global_update` used `f32::clamp`, which panics when `tau_min > tau_max` or either
/// bound is NaN. It now clamps with `max` then `min`, which never panics.
#[test]
fn float_global_update_never_panics_on_inconsistent_bounds() {
    for (lo, hi) in [
        (2.0, 1.0),
        (f32::NAN, 1.0),
        (0.0, f32::NAN),
        (f32::NAN, f32::NAN),
        (f32::INFINITY, 0.0),
    ] {
        let c = float_consts(lo, hi);
        for (tau, delta) in [(0.5, 0.5), (f32::NAN, 1.0), (1e30, -1e30)] {
            let _ = Float::global_update(&c, tau, delta);
        }
    }
}

/// Where `clamp` would not panic, the new form gives exactly its value.
#[test]
fn float_global_update_matches_clamp_on_consistent_bounds() {
    let c = float_consts(0.01, 1.0);
    for (tau, delta) in [(0.5, 0.5), (0.0, 0.0), (1.0, 10.0), (0.02, 0.0), (0.9, 4.0)] {
        let want = ((1.0 - c.rho) * tau + c.rho * delta).clamp(c.tau_min, c.tau_max);
        assert_eq!(
            Float::global_update(&c, tau, delta).to_bits(),
            want.to_bits()
        );
    }
}

/// The fixed kernel's update was already written with `min`/`max`: inconsistent bounds do
/// not panic there either. (`rho` must stay a Q16 fraction <= 1.0, as `Kernel::prepare`
/// makes it: a hand-made `rho > 65536` overflows `1 - rho` in debug builds.)
#[test]
fn fixed_global_update_never_panics_on_inconsistent_bounds() {
    let c = Prepared {
        tau0: 10,
        tau_min: 60_000,
        tau_max: 5,
        keep_local: 40_000,
        rho: 13_107,
        deposit: u64::MAX,
        beta: 1,
    };
    for (tau, delta) in [(0, 0), (u16::MAX, u16::MAX), (1, 65_000)] {
        let _ = Fixed::global_update(&c, tau, delta);
    }
}

/// `frame::check_total` multiplied three dimensions of up to 2^30 each in `u64`: a spacing
/// of 1e-6 over the paper box overflowed (a panic in debug builds, a wrapped total in
/// release). Found by the bad-input catalogue (`tests/bad-input/grid-exceeds-u32.toml`).
/// The spacings are the smallest the scene takes over a box of 1000 (ten tolerances, 1.001e-5,
/// issue 16) and above: 1e8 points per axis still overflow the `u64` product.
#[test]
fn grid_point_count_overflowing_u64_is_grid_too_large() {
    for main_axis in [MainAxis::X, MainAxis::StartGoal] {
        for h in [1.1e-5, 2e-5, 5e-5] {
            let mut p = PAPER_PARAMS;
            p.main_axis = main_axis;
            p.spacing = [h; 3];
            p.bounds_min = [0.0; 3];
            p.bounds_max = [1000.0; 3];
            p.start = [0.0, 0.0, 0.0];
            p.goal = [1000.0, 0.0, 0.0];
            let r = Scene::<1>::new_checked(p, &[]);
            assert_eq!(
                r.err(),
                Some(SceneError::GridTooLarge),
                "spacing {h} ({main_axis:?})"
            );
        }
    }
}

/// The window check computed `(2a + 1)(2b + 1)` in `u32`: `[65535, 65535]` overflowed (a
/// panic in debug builds), and in release `[30875, 34776]` wrapped to 7 offsets and was
/// accepted. Found by `fuzz_scene_toml` (debug build) on `window = [65535, 65535]`.
#[test]
fn huge_windows_are_too_large_not_overflowing() {
    for window in [
        [65535, 65535],
        [30875, 34776],
        [24072, 44604],
        [65535, 1],
        [28, 0],
    ] {
        let mut p = PAPER_PARAMS;
        p.window = window;
        let want = if window.contains(&0) {
            SceneError::EmptyWindow
        } else {
            SceneError::WindowTooLarge
        };
        assert_eq!(
            Scene::<1>::new_checked(p, &[]).err(),
            Some(want),
            "{window:?}"
        );
    }
}

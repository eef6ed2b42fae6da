//! The `f32` certificates against the exact test: on random units the filtered test gives
//! the exact test's verdict every time, and the certificates settle most units.
//!
//! The cases are built to be hard for a filter: solids with faces through grid points
//! (integer corners, clearance 0) and obstacles at rest or moving along an axis, so that
//! many units touch a face exactly, besides random turned solids and velocities, with and
//! without the surprise guard, on both grid frames.

use super::*;
use crate::geometry::ConvexPolyhedron;
use crate::grid::Heuristic;
use crate::reference::SmallGrid;
use crate::reference::testing::{open_grid, open_params};
use crate::scene::{MainAxis, SceneParams};
use proptest::prelude::*;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro128PlusPlus;

extern crate std;
use std::boxed::Box;
use std::sync::OnceLock;
use std::vec::Vec;

/// Frame x (window 2) and a start-goal frame (turned axes, window 3).
fn grids() -> &'static [Box<SmallGrid>; 2] {
    static GRIDS: OnceLock<[Box<SmallGrid>; 2]> = OnceLock::new();
    GRIDS.get_or_init(|| {
        let build = |p: SceneParams| open_grid(p, Heuristic::Ratio);
        [
            build(open_params(
                [10.0, 8.0, 6.0],
                [2, 2],
                [0.0, 4.0, 3.0],
                [10.0, 4.0, 3.0],
            )),
            build(SceneParams {
                main_axis: MainAxis::StartGoal,
                bounds_min: [0.0; 3],
                bounds_max: [8.0, 7.0, 6.0],
                spacing: [1.0, 0.75, 0.75],
                window: [3, 3],
                clearance: 0.0,
                start: [1.0, 1.5, 1.0],
                goal: [7.5, 6.0, 5.0],
            }),
        ]
    })
}

fn grid(i: usize) -> &'static SmallGrid {
    grids().get(i).unwrap()
}

/// One random case: a grid, up to three solids with their updates, a guard, a decision.
#[derive(Debug, Clone)]
struct Case {
    grid: usize,
    seed: u64,
}

fn uniform(rng: &mut Xoshiro128PlusPlus, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (f64::from(rng.next_u32()) / 4_294_967_296.0)
}

/// A solid near the grid's middle: an axis box with integer corners (faces through grid
/// points of the x frame) or a random turned, tapered box, inflated by 0, 0.3 or a random
/// clearance.
fn solid(rng: &mut Xoshiro128PlusPlus, grid: &SmallGrid) -> ConvexPolyhedron {
    let mid = (grid.world(grid.start()) + grid.world(grid.goal())) * 0.5;
    let mut v = Vec::new();
    if rng.next_u32().is_multiple_of(2) {
        let lo: [f64; 3] =
            core::array::from_fn(|x| libm::floor(mid[x]) + f64::from(rng.next_u32() % 5) - 3.0);
        let hi: [f64; 3] = core::array::from_fn(|x| lo[x] + f64::from(1 + rng.next_u32() % 3));
        for i in 0..8 {
            v.push(core::array::from_fn(|x| {
                if i >> x & 1 == 0 { lo[x] } else { hi[x] }
            }));
        }
    } else {
        let c: [f64; 3] = core::array::from_fn(|x| mid[x] + uniform(rng, -3.0, 3.0));
        let h: [f64; 3] = core::array::from_fn(|_| uniform(rng, 0.3, 1.5));
        let (s, co) = libm::sincos(uniform(rng, 0.0, 6.3));
        let top = uniform(rng, 0.3, 1.0);
        for i in 0..8 {
            let t = if i & 4 == 0 { 1.0 } else { top };
            let x = h[0] * t * if i & 1 == 0 { -1.0 } else { 1.0 };
            let y = h[1] * t * if i & 2 == 0 { -1.0 } else { 1.0 };
            let z = h[2] * if i & 4 == 0 { -1.0 } else { 1.0 };
            v.push([c[0] + co * x - s * y, c[1] + s * x + co * y, c[2] + z]);
        }
    }
    let hull = ConvexPolyhedron::from_vertices(&v).unwrap();
    match rng.next_u32() % 3 {
        0 => hull,
        1 => hull.inflated(0.3),
        _ => hull.inflated(uniform(rng, 0.01, 0.8)),
    }
}

/// A velocity: at rest, along one axis (integer speeds) or random.
fn velocity(rng: &mut Xoshiro128PlusPlus) -> [f64; 3] {
    match rng.next_u32() % 4 {
        0 => [0.0; 3],
        1 => {
            let mut w = [0.0; 3];
            w[(rng.next_u32() % 3) as usize] = f64::from(rng.next_u32() % 3) - 1.0;
            w
        }
        _ => core::array::from_fn(|_| uniform(rng, -1.0, 1.0)),
    }
}

/// The movers of a case, bound to its grid and predicted from its update.
fn movers(case: &Case) -> (Movers<3, 28>, Xoshiro128PlusPlus) {
    let g = grid(case.grid);
    let mut rng = Xoshiro128PlusPlus::seed_from_u64(case.seed);
    let mut m: Movers<3, 28> = Movers::new();
    m.bind(g, uniform(&mut rng, 0.3, 2.0)).unwrap();
    let n = 1 + rng.next_u32() % 3;
    for _ in 0..n {
        m.push(&solid(&mut rng, g)).unwrap();
    }
    // An update at a bucket boundary (times exactly on the grid) or at any time.
    let q = m.timing().quantum();
    let t_ref = if rng.next_u32().is_multiple_of(2) {
        q * f64::from(rng.next_u32() % 64)
    } else {
        uniform(&mut rng, 0.0, 8.0)
    };
    let states: Vec<MoverState> = (0..n)
        .map(|_| MoverState {
            shift: if rng.next_u32().is_multiple_of(2) {
                [0.0; 3]
            } else {
                core::array::from_fn(|_| f64::from(rng.next_u32() % 5) - 2.0)
            },
            velocity: velocity(&mut rng),
        })
        .collect();
    m.predict(t_ref, &states).unwrap();
    // Bound again after the update (it keeps the predictions, the f32 image's too) or not.
    if rng.next_u32().is_multiple_of(4) {
        let speed = m.timing().speed();
        m.bind(g, speed).unwrap();
    }
    if rng.next_u32().is_multiple_of(2) {
        let before = m.timing().bucket_at_or_after(t_ref) + rng.next_u32() % 40;
        m.guard(
            uniform(&mut rng, 0.0, 0.5),
            before,
            uniform(&mut rng, 0.0, 2.0),
        )
        .unwrap();
    }
    (m, rng)
}

/// What one case's comparison saw.
#[derive(Default, Debug)]
struct Census {
    units: u64,
    hits: u64,
    settled: u64,
    exact: u64,
}

/// Compares the filtered and the exact verdicts of every move and a few holds of a few
/// decisions of `case`.
fn compare(case: &Case) -> Result<Census, TestCaseError> {
    let g = grid(case.grid);
    let (m, mut rng) = movers(case);
    let k_ref = m.timing().bucket_at_or_after(m.reference_time());
    let mut c = Census::default();
    for _ in 0..8 {
        let at = loop {
            let p = rng.next_u32() % g.stats().points;
            if g.is_live(p) && g.mask(p) != 0 {
                break p;
            }
        };
        let k = k_ref + rng.next_u32() % 48;
        let mask = g.mask(at);
        let fast = m.moves_safe::<true, _, _, _>(g, at, k, mask);
        let exact = m.moves_safe::<false, _, _, _>(g, at, k, mask);
        prop_assert_eq!(fast, exact, "moves from {} at bucket {}", at, k);
        c.units += u64::from(mask.count_ones());
        c.hits += u64::from((mask & !exact).count_ones());
        for j in [1u32, 4, 16, 64] {
            let fast = m.hold_safe::<true, _, _, _>(g, at, k, k + j);
            let exact = m.hold_safe::<false, _, _, _>(g, at, k, k + j);
            prop_assert_eq!(fast, exact, "hold at {} from bucket {} for {}", at, k, j);
            c.units += 1;
            c.hits += u64::from(!exact);
        }
    }
    [c.settled, c.exact] = m.tally.get();
    Ok(c)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn the_f32_filter_never_changes_a_verdict(grid in 0usize..2, seed in any::<u64>()) {
        compare(&Case { grid, seed })?;
    }
}

/// A census over fixed seeds: every verdict agrees; the filter settles most units (or it
/// saves nothing), and leaves some to the exact test (or these cases test nothing close to
/// a boundary).
#[test]
fn the_f32_filter_settles_most_units_and_defers_the_close_ones() {
    let mut t = Census::default();
    for seed in 0..400u64 {
        let c = compare(&Case {
            grid: (seed % 2) as usize,
            seed,
        })
        .unwrap();
        t.units += c.units;
        t.hits += c.hits;
        t.settled += c.settled;
        t.exact += c.exact;
    }
    std::println!("{t:?}");
    assert_eq!(t.settled + t.exact, t.units);
    assert!(t.settled * 10 >= t.units * 8, "{t:?}");
    assert!(t.exact * 100 >= t.units, "{t:?}");
}

#[test]
fn the_f32_slice_table_is_the_exact_one() {
    for (a, b) in super::fast::SLICE_S32.iter().zip(super::movers::SLICE_S) {
        assert_eq!(f64::from(*a), b);
    }
}

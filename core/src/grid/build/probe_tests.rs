//! The probe against the exact tests: on random cluttered scenes (floor frustums and floating
//! turned boxes, both frames, clearances including 0 so that faces pass through grid points),
//! every point's free verdict and every window move's clear verdict equals the exact `f64`
//! test's ([`Scene::is_free`], [`Scene::segment_is_clear`]), and the counts say how many went
//! to the exact test. The scenes come from their own generator; nothing here is tuned on them.

extern crate std;

use super::probe::Probe;
use super::solids_of;
use crate::frame::Frame;
use crate::geometry::filter::SolidF32;
use crate::grid::Offsets;
use crate::scene::{MainAxis, Scene, SceneParams};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::vec::Vec;

/// 16 obstacles of 8 vertices: the board's capacities.
type Board = Scene<16, 8, 12>;

fn uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    lo + (hi - lo) * u
}

/// Eight vertices: a frustum standing on `z = 0` (turned about z), or a box turned about a
/// random axis floating above it. Corners on whole or half units now and then, so that
/// faces meet grid points exactly.
fn obstacle(rng: &mut Xoshiro256PlusPlus) -> [[f64; 3]; 8] {
    let snap = rng.next_u64().is_multiple_of(3);
    let r = |rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64| {
        let x = uniform(rng, lo, hi);
        if snap { (x * 2.0).round() / 2.0 } else { x }
    };
    let (cx, cy) = (r(rng, 3.0, 17.0), r(rng, 1.0, 19.0));
    let mut v = [[0.0; 3]; 8];
    if rng.next_u64().is_multiple_of(2) {
        let (b, t, h) = (r(rng, 0.8, 2.5), uniform(rng, 0.2, 0.9), r(rng, 1.0, 6.0));
        let turn = if snap { 0.0 } else { uniform(rng, 0.0, 1.6) };
        for (i, p) in v.iter_mut().enumerate() {
            let top = i >= 4;
            let a = turn + core::f64::consts::FRAC_PI_2 * (i % 4) as f64;
            let s = if top { b * t } else { b };
            let z = if top { h } else { 0.0 };
            *p = [cx + s * libm::cos(a), cy + s * libm::sin(a), z];
        }
    } else {
        let cz = r(rng, 2.0, 8.0);
        let half = [r(rng, 0.5, 2.0), r(rng, 0.5, 2.0), r(rng, 0.5, 1.5)];
        let (ax, ang) = (
            rng.next_u64() % 3,
            if snap { 0.0 } else { uniform(rng, 0.0, 1.5) },
        );
        let (c, s) = (libm::cos(ang), libm::sin(ang));
        for (i, p) in v.iter_mut().enumerate() {
            let q = [
                if i & 1 == 0 { -half[0] } else { half[0] },
                if i & 2 == 0 { -half[1] } else { half[1] },
                if i & 4 == 0 { -half[2] } else { half[2] },
            ];
            let t = match ax {
                0 => [q[0], c * q[1] - s * q[2], s * q[1] + c * q[2]],
                1 => [c * q[0] + s * q[2], q[1], -s * q[0] + c * q[2]],
                _ => [c * q[0] - s * q[1], s * q[0] + c * q[1], q[2]],
            };
            *p = [cx + t[0], cy + t[1], cz + t[2]];
        }
    }
    v
}

/// A random valid scene of 10 to 16 obstacles (redrawn until start and goal are free).
fn scene(rng: &mut Xoshiro256PlusPlus) -> Board {
    loop {
        let n = 10 + (rng.next_u64() % 7) as usize;
        let obstacles: Vec<[[f64; 3]; 8]> = (0..n).map(|_| obstacle(rng)).collect();
        let refs: Vec<&[[f64; 3]]> = obstacles.iter().map(|o| o.as_slice()).collect();
        let axis = if rng.next_u64().is_multiple_of(3) {
            MainAxis::StartGoal
        } else {
            MainAxis::X
        };
        let clearance = [0.0, 0.3, uniform(rng, 0.05, 0.6)][(rng.next_u64() % 3) as usize];
        let params = SceneParams {
            main_axis: axis,
            bounds_min: [0.0, 0.0, 0.0],
            bounds_max: [20.0, 20.0, 10.0],
            spacing: [1.0, 1.0, 1.0],
            window: [2, 2],
            clearance,
            start: [0.0, uniform(rng, 0.0, 20.0).round(), 1.0],
            goal: [20.0, uniform(rng, 0.0, 20.0).round(), 1.0],
        };
        if let Ok(s) = Board::new_checked(params, &refs) {
            return s;
        }
    }
}

/// Every verdict of the probe on `scene` against the exact tests; returns (point tests,
/// points left to the exact test, move tests, moves left to it) as the probe counted them.
fn compare(scene: &Board) -> [u32; 4] {
    let frame = Frame::new(scene.params()).unwrap();
    let window = scene.params().window;
    let mut solids = [SolidF32::<12>::EMPTY; 16];
    solids_of(scene, &mut solids);
    let probe = Probe::new(scene, &frame, &solids, window);
    let offsets: Offsets = Offsets::build(&frame, window);
    let [planes, rows, cols] = frame.dims();
    for g in 0..frame.len() {
        let c = frame.coord(g);
        let w = frame.world(c);
        assert_eq!(probe.is_free(c), scene.is_free(&w), "point {c:?}");
        assert_eq!(
            probe.in_bounds(c),
            scene.bounds().contains(&w, scene.tolerance()),
            "bounds {c:?}"
        );
        if c[0] + 1 >= planes {
            continue;
        }
        let mut moves = probe.at(c, probe.slab(c[0]));
        for o in 0..offsets.count() {
            let (dj, dk) = offsets.step(o);
            let (tj, tk) = (
                i64::from(c[1]) + i64::from(dj),
                i64::from(c[2]) + i64::from(dk),
            );
            if tj < 0 || tk < 0 || tj >= i64::from(rows) || tk >= i64::from(cols) {
                continue;
            }
            let t = [c[0] + 1, tj as u32, tk as u32];
            let exact = scene.segment_is_clear(&w, &frame.world(t));
            assert_eq!(moves.clear(t), exact, "move {c:?} -> {t:?}");
        }
    }
    let n = probe.counts();
    [
        n.points_filtered,
        n.points_exact,
        n.moves_filtered,
        n.moves_exact,
    ]
}

#[test]
fn every_verdict_equals_the_exact_test_on_random_cluttered_scenes() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(17);
    let mut total = [0u64; 4];
    for _ in 0..8 {
        let s = scene(&mut rng);
        for (t, n) in total.iter_mut().zip(compare(&s)) {
            *t += u64::from(n);
        }
    }
    std::println!(
        "points: {} tests, {} exact; moves: {} tests, {} exact",
        total[0],
        total[1],
        total[2],
        total[3]
    );
    // The filter must do the bulk of the work, or it is no filter at all.
    assert!(
        total[2] > 100_000,
        "too few move tests reached the filter: {total:?}"
    );
    assert!(
        total[3] * 50 < total[2],
        "over 2% of moves went to the exact test: {total:?}"
    );
    assert!(
        total[1] * 50 < total[0],
        "over 2% of points went to the exact test: {total:?}"
    );
}

#[test]
fn the_paper_scene_agrees_too() {
    use crate::reference::{PAPER_OBSTACLES, PAPER_PARAMS};
    let [a, b, c] = &PAPER_OBSTACLES;
    let s = Board::new_checked(PAPER_PARAMS, &[a, b, c]).unwrap();
    let [_, points_exact, moves, moves_exact] = compare(&s);
    assert!(moves > 0);
    std::println!("paper: {moves} move tests, {moves_exact} exact, {points_exact} points exact");
}

//! The moving-obstacle test against dense sampling of the true motion: conservative (every
//! sampled touch is reported unsafe), including the guard against bounded surprises.

use super::*;
use crate::geometry::{ConvexPolyhedron, Vec3, vec3};
use crate::grid::Heuristic;
use crate::law::quintic;
use crate::reference::SmallGrid;
use crate::reference::testing::{self, open_params};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro128PlusPlus;

extern crate std;
use std::boxed::Box;
use std::vec::Vec;

fn open_grid() -> Box<SmallGrid> {
    let p = open_params([10.0, 8.0, 6.0], [2, 2], [0.0, 4.0, 3.0], [10.0, 4.0, 3.0]);
    testing::open_grid(p, Heuristic::Ratio)
}

fn uniform(rng: &mut Xoshiro128PlusPlus, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (f64::from(rng.next_u32()) / 4_294_967_296.0)
}

/// A random convex solid near the middle of the box, inflated by 0.3.
fn random_solid(rng: &mut Xoshiro128PlusPlus) -> ConvexPolyhedron {
    let c = [
        uniform(rng, 3.0, 7.0),
        uniform(rng, 2.0, 6.0),
        uniform(rng, 1.5, 4.5),
    ];
    let h = [
        uniform(rng, 0.3, 1.2),
        uniform(rng, 0.3, 1.2),
        uniform(rng, 0.3, 1.2),
    ];
    let top = uniform(rng, 0.3, 1.0);
    let mut v = Vec::new();
    for i in 0..8 {
        let s = if i & 4 == 0 { 1.0 } else { top };
        v.push([
            c[0] + h[0] * s * if i & 1 == 0 { -1.0 } else { 1.0 },
            c[1] + h[1] * s * if i & 2 == 0 { -1.0 } else { 1.0 },
            c[2] + h[2] * if i & 4 == 0 { -1.0 } else { 1.0 },
        ]);
    }
    ConvexPolyhedron::from_vertices(&v).unwrap().inflated(0.3)
}

fn inside(solid: &ConvexPolyhedron, p: &Vec3, place: &Vec3) -> bool {
    let q = p - place;
    solid.faces().iter().all(|f| f.signed_distance(&q) <= 0.0)
}

/// Counts of one comparison run.
#[derive(Default, Debug)]
struct Tally {
    units: u32,
    touched: u32,
    reported: u32,
}

/// Samples one unit (hold `hold` buckets at `at` from bucket `k`, then offset `o`) against
/// an obstacle whose velocity after `t_ref` is `w_true` (`w` is what the update said).
#[allow(clippy::too_many_arguments)]
fn sampled_touch(
    g: &SmallGrid,
    t: &Timing,
    solid: &ConvexPolyhedron,
    st: &MoverState,
    w_true: Vec3,
    t_ref: f64,
    at: u32,
    k: u32,
    o: Option<usize>,
    hold_to: u32,
) -> bool {
    let place = |time: f64| vec3(st.shift) + w_true * (time - t_ref);
    let a = g.world(at);
    let samples = 600;
    match o {
        None => (0..=samples).any(|i| {
            let time = t.at(k) + (t.at(hold_to) - t.at(k)) * f64::from(i) / f64::from(samples);
            inside(solid, &a, &place(time))
        }),
        Some(o) => {
            let b = g.world(g.target(at, o));
            let dur = t.duration(g.offsets(), o);
            let end = t.at(k + t.buckets(o));
            (0..=samples).any(|i| {
                let time = t.at(k) + (end - t.at(k)) * f64::from(i) / f64::from(samples);
                let s = quintic((time - t.at(k)) / dur);
                inside(solid, &(a + (b - a) * s), &place(time))
            })
        }
    }
}

fn compare(seed: u64, guard: bool) -> Tally {
    let g = open_grid();
    let mut rng = Xoshiro128PlusPlus::seed_from_u64(seed);
    let mut tally = Tally::default();
    for _ in 0..80 {
        let solid = random_solid(&mut rng);
        let speed = uniform(&mut rng, 0.5, 2.0);
        let mut m: Movers<4, 28> = Movers::new();
        m.bind(&*g, speed).unwrap();
        m.push(&solid).unwrap();
        let t_ref = uniform(&mut rng, 0.0, 5.0);
        let w = vec3([
            uniform(&mut rng, -1.0, 1.0),
            uniform(&mut rng, -1.0, 1.0),
            uniform(&mut rng, -0.5, 0.5),
        ]);
        let st = MoverState {
            shift: [
                uniform(&mut rng, -2.0, 2.0),
                uniform(&mut rng, -2.0, 2.0),
                0.0,
            ],
            velocity: [w.x, w.y, w.z],
        };
        m.predict(t_ref, &[st]).unwrap();
        let timing = *m.timing();
        let k = timing.bucket_at_or_after(t_ref) + rng.next_u32() % 40;
        // With the guard on, the true velocity differs by up to the growth.
        let growth = 0.4;
        let w_true = if guard {
            m.guard(growth, k + 1, 0.0).unwrap();
            let d = vec3([
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
            ]);
            w + d.normalize() * growth * uniform(&mut rng, 0.0, 1.0)
        } else {
            w
        };
        // A live point off the last plane.
        let at = loop {
            let p = rng.next_u32() % g.stats().points;
            if g.is_live(p) && g.mask(p) != 0 {
                break p;
            }
        };
        let mask = g.mask(at);
        let safe = m.safe_moves(&*g, at, k, mask);
        assert_eq!(safe & !mask, 0, "only bits of the mask");
        for o in 0..64 {
            if mask >> o & 1 == 0 {
                continue;
            }
            tally.units += 1;
            let touched = sampled_touch(&g, &timing, &solid, &st, w_true, t_ref, at, k, Some(o), 0);
            let reported = safe >> o & 1 == 0;
            tally.touched += u32::from(touched);
            tally.reported += u32::from(reported);
            assert!(
                !touched || reported,
                "seed {seed}: a touching move reported safe (offset {o})"
            );
        }
        let hold = 1 + rng.next_u32() % 64;
        let touched = sampled_touch(
            &g,
            &timing,
            &solid,
            &st,
            w_true,
            t_ref,
            at,
            k,
            None,
            k + hold,
        );
        let reported = !m.hold_is_safe(&*g, at, k, k + hold);
        assert!(
            !touched || reported,
            "seed {seed}: a touching hold reported safe"
        );
    }
    tally
}

#[test]
fn conservative_against_dense_sampling() {
    let mut total = Tally::default();
    for seed in 1..=4 {
        let t = compare(seed, false);
        total.units += t.units;
        total.touched += t.touched;
        total.reported += t.reported;
    }
    std::println!("{total:?}");
    // The sampling must have found touches, or the test proves nothing; and the test must
    // not refuse everything.
    assert!(total.touched > 150, "{total:?}");
    assert!(total.reported < total.units / 2, "{total:?}");
    // Not much more conservative than it must be: at most half again as many refusals as
    // sampled touches (seeds 1-4: 314 refused, 248 touched, of 5,126 units).
    assert!(total.reported * 2 <= total.touched * 3, "{total:?}");
}

#[test]
fn the_guard_covers_velocity_changes_up_to_its_growth() {
    let mut total = Tally::default();
    for seed in 11..=14 {
        let t = compare(seed, true);
        total.units += t.units;
        total.touched += t.touched;
    }
    assert!(total.touched > 50, "{total:?}");
}

#[test]
fn the_slice_table_is_the_law() {
    for (k, s) in super::movers::SLICE_S.iter().enumerate() {
        assert_eq!(*s, quintic(k as f64 / 4.0));
    }
}

#[test]
fn unbound_movers_refuse_everything_and_no_movers_allow_everything() {
    let g = open_grid();
    let mut m: Movers<2, 28> = Movers::new();
    let at = g.start();
    assert_eq!(
        m.safe_moves(&*g, at, 0, g.mask(at)),
        g.mask(at),
        "none: all safe"
    );
    m.push(&random_solid(&mut Xoshiro128PlusPlus::seed_from_u64(3)))
        .unwrap();
    assert_eq!(
        m.safe_moves(&*g, at, 0, g.mask(at)),
        0,
        "unbound: none safe"
    );
    assert!(!m.hold_is_safe(&*g, at, 0, 4));
    m.bind(&*g, 1.0).unwrap();
    assert_eq!(m.predict(0.0, &[]), Err(MotionError::StateCount));
    assert_eq!(
        m.predict(f64::NAN, &[MoverState::STILL]),
        Err(MotionError::BadTime)
    );
    assert_eq!(m.guard(-1.0, 3, 0.0), Err(MotionError::BadSurprise));
    assert_eq!(m.guard(0.1, 3, f64::NAN), Err(MotionError::BadPeriod));
}

//! The time-expanded optimum against brute force over every plan of its family on tiny
//! grids, and as the yardstick of the timed colonies.

use super::*;
use crate::colony::{ColonyConfig, Preset, TimedAnts, TimedConfig};
use crate::geometry::{ConvexPolyhedron, vec3};
use crate::grid::Heuristic;
use crate::motion::{Dynamic, MoverState, Movers, TimedPlan};
use crate::reference::testing::{open_grid, open_params};
use crate::reference::{SmallColony, SmallGrid};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro128PlusPlus;

extern crate std;
use std::boxed::Box;
use std::vec;
use std::vec::Vec;

fn grid(bounds_max: [f64; 3], window: [u16; 2], start: [f64; 3], goal: [f64; 3]) -> Box<SmallGrid> {
    open_grid(
        open_params(bounds_max, window, start, goal),
        Heuristic::Ratio,
    )
}

fn cube(c: [f64; 3], h: f64) -> ConvexPolyhedron {
    let mut v = Vec::new();
    for i in 0..8 {
        let s = |b: i32| if i >> b & 1 == 0 { -h } else { h };
        v.push([c[0] + s(0), c[1] + s(1), c[2] + s(2)]);
    }
    ConvexPolyhedron::from_vertices(&v).unwrap()
}

fn uniform(rng: &mut Xoshiro128PlusPlus, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (f64::from(rng.next_u32()) / 4_294_967_296.0)
}

/// The least arrival over every plan of the optimum's family: each path of feasible moves,
/// each hold vector whose last departure is within the horizon.
fn brute(g: &SmallGrid, m: &Movers<2, 28>, horizon: u32) -> Option<f64> {
    let t = *m.timing();
    let mut best: Option<f64> = None;
    let mut paths: Vec<Vec<u8>> = vec![vec![]];
    for _ in 1..g.planes() {
        let mut next = Vec::new();
        for p in &paths {
            let mut at = g.start();
            for &o in p {
                at = g.target(at, usize::from(o));
            }
            let mask = g.mask(at);
            for o in 0..64u8 {
                if mask >> o & 1 == 1 {
                    let mut q = p.clone();
                    q.push(o);
                    next.push(q);
                }
            }
        }
        paths = next;
    }
    for p in &paths {
        let n = p.len();
        let moving: u32 = p[..n - 1].iter().map(|&o| t.buckets(usize::from(o))).sum();
        let Some(spare) = horizon.checked_sub(1 + moving) else {
            continue;
        };
        // Every hold vector with sum <= spare (the last departure < horizon).
        let mut holds = vec![0u32; n];
        loop {
            let mut plan: TimedPlan<25> = TimedPlan::new(g.start(), 0);
            for (&o, &h) in p.iter().zip(&holds) {
                plan.push(h as u16, o).unwrap();
            }
            if plan.is_valid(g, m) {
                let a = plan.end(g, &t).arrive;
                if best.is_none_or(|b| a < b) {
                    best = Some(a);
                }
            }
            // Next hold vector in lexicographic order with the sum bound.
            let mut i = 0;
            loop {
                if i == n {
                    break;
                }
                holds[i] += 1;
                if holds.iter().sum::<u32>() <= spare {
                    break;
                }
                holds[i] = 0;
                i += 1;
            }
            if i == n {
                break;
            }
        }
    }
    best
}

#[test]
fn the_sweep_finds_the_least_arrival_of_every_plan_in_its_family() {
    // 4 planes × 3 rows × 1 column (the window's column steps leave the grid): at most 27
    // paths of 3 moves.
    let g = grid([3.0, 2.0, 0.5], [1, 1], [0.0, 1.0, 0.0], [3.0, 1.0, 0.0]);
    let mut rng = Xoshiro128PlusPlus::seed_from_u64(5);
    let mut with_holds = 0;
    let mut compared = 0;
    for case in 0..16 {
        let mut m: Movers<2, 28> = Movers::new();
        m.bind(&*g, 1.0).unwrap();
        // Crossing the rows at 1..4 s, when the arm is about there.
        let speed = uniform(&mut rng, 0.5, 1.5) * if rng.next_u32() & 1 == 0 { -1.0 } else { 1.0 };
        let cross = uniform(&mut rng, 1.0, 4.0);
        let c = [uniform(&mut rng, 1.0, 2.0), 1.0 - speed * cross, 0.0];
        m.push(&cube(c, uniform(&mut rng, 0.3, 0.7)).inflated(0.2))
            .unwrap();
        let v = [0.0, speed, 0.0];
        m.predict(
            0.0,
            &[MoverState {
                shift: [0.0; 3],
                velocity: v,
            }],
        )
        .unwrap();
        let horizon = 56;
        let mut bits =
            vec![0u32; TimedOptimum::words_for(g.stats().live as usize, horizon as usize)];
        let got =
            TimedOptimum::new(&mut bits).solve::<_, _, _, _, 25>(&*g, &m, g.start(), 0, horizon);
        let want = brute(&g, &m, horizon);
        match (got, want) {
            (Ok((plan, arrival)), Some(b)) => {
                assert!(plan.is_valid(&*g, &m), "case {case}");
                assert_eq!(plan.end(&*g, m.timing()).arrive, arrival, "case {case}");
                assert_eq!(arrival, b, "case {case}");
                with_holds += usize::from(plan.holds().iter().any(|&h| h > 0));
                compared += 1;
            }
            (Err(OptimumError::Unreachable), None) => {}
            (got, want) => panic!("case {case}: {:?} against {want:?}", got.map(|p| p.1)),
        }
    }
    // The cases must include plans that hold, or the time dimension was not tested.
    std::println!("{compared} compared, {with_holds} with holds");
    assert!(
        compared >= 8 && with_holds >= 3,
        "{compared} compared, {with_holds} hold"
    );
}

#[test]
fn no_colony_arrives_before_the_optimum() {
    let g = grid([12.0, 8.0, 6.0], [1, 1], [0.0, 4.0, 3.0], [12.0, 4.0, 3.0]);
    let mut m: Movers<2, 28> = Movers::new();
    m.bind(&*g, 1.0).unwrap();
    m.push(&cube([6.0, -1.0, 3.0], 1.5).inflated(0.3)).unwrap();
    m.predict(
        0.0,
        &[MoverState {
            shift: [0.0; 3],
            velocity: [0.0, 0.4, 0.0],
        }],
    )
    .unwrap();
    let horizon = 1024;
    let mut bits = vec![0u32; TimedOptimum::words_for(g.stats().live as usize, horizon as usize)];
    let (plan, best): (TimedPlan<25>, f64) = TimedOptimum::new(&mut bits)
        .solve(&*g, &m, g.start(), 0, horizon)
        .unwrap();
    assert!(plan.is_valid(&*g, &m));
    for seed in 1..=5 {
        let mut c = Box::new(SmallColony::new());
        let mut ants = Box::new(TimedAnts::new());
        let cfg = ColonyConfig::improved(Preset::Paper);
        c.start_timed(
            &*g,
            &cfg,
            seed,
            &TimedConfig::DEFAULT,
            &mut ants,
            g.start(),
            0,
        )
        .unwrap();
        for _ in 0..cfg.iterations {
            c.step_timed(&*g, &m, &mut ants).unwrap();
        }
        assert!(c.best().unwrap().length >= best, "seed {seed}");
    }
    // The scratch is checked, and so is the origin.
    let mut small = [0u32; 4];
    assert_eq!(
        TimedOptimum::new(&mut small)
            .solve::<_, _, _, _, 25>(&*g, &m, g.start(), 0, horizon)
            .err(),
        Some(OptimumError::ScratchTooSmall)
    );
    assert_eq!(
        TimedOptimum::new(&mut bits)
            .solve::<_, _, _, _, 25>(&*g, &m, g.goal(), 0, horizon)
            .err(),
        Some(OptimumError::Origin)
    );
    let _ = vec3([0.0; 3]);
    assert!(m.is_active());
}

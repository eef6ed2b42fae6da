//! Timed runs against a moving obstacle: valid by the movers' own test and by dense
//! sampling of the plan's motion, warm restarts, the classic colony, dropped ants.

use super::*;
use crate::geometry::{ConvexPolyhedron, Vec3, vec3};
use crate::grid::Heuristic;
use crate::law::quintic;
use crate::motion::{Dynamic, MoverState, Movers, TimedPlan};
use crate::reference::testing::{self, open_params};
use crate::reference::{SmallColony, SmallGrid};

extern crate std;
use std::boxed::Box;

const ANTS: usize = crate::reference::SMALL_ANTS;
const MOVES: usize = crate::reference::SMALL_MOVES;

fn open_grid(h: Heuristic) -> Box<SmallGrid> {
    let p = open_params([12.0, 8.0, 6.0], [1, 1], [0.0, 4.0, 3.0], [12.0, 4.0, 3.0]);
    testing::open_grid(p, h)
}

/// A box of half-size `h` around `c`, inflated by 0.3.
fn cube(c: [f64; 3], h: f64) -> ConvexPolyhedron {
    let mut v = std::vec::Vec::new();
    for i in 0..8 {
        let s = |b: i32| if i >> b & 1 == 0 { -h } else { h };
        v.push([c[0] + s(0), c[1] + s(1), c[2] + s(2)]);
    }
    ConvexPolyhedron::from_vertices(&v).unwrap().inflated(0.3)
}

/// A wall of half-width 1.5 across the straight line, sweeping +y at 0.4 units/s: the
/// straight path meets it.
fn crossing(g: &SmallGrid) -> (Movers<2, 28>, ConvexPolyhedron, Vec3) {
    let solid = cube([6.0, -1.0, 3.0], 1.5);
    let w = vec3([0.0, 0.4, 0.0]);
    let mut m = Movers::new();
    m.bind(g, 1.0).unwrap();
    m.push(&solid).unwrap();
    m.predict(
        0.0,
        &[MoverState {
            shift: [0.0; 3],
            velocity: [w.x, w.y, w.z],
        }],
    )
    .unwrap();
    (m, solid, w)
}

/// Dense sampling of a plan's motion against the solid translating at `w` from `t = 0`.
fn sampled_clear(
    g: &SmallGrid,
    m: &Movers<2, 28>,
    plan: &TimedPlan<25>,
    solid: &ConvexPolyhedron,
    w: Vec3,
) -> bool {
    let t = m.timing();
    let wps: std::vec::Vec<_> = plan.waypoints(g, t).collect();
    let inside = |p: Vec3, time: f64| {
        let q = p - w * time;
        solid.faces().iter().all(|f| f.signed_distance(&q) <= 0.0)
    };
    for pair in wps.windows(2) {
        let (a, b) = (g.world(pair[0].point), g.world(pair[1].point));
        for i in 0..=400 {
            let f = f64::from(i) / 400.0;
            // The hold (and the rest before it) at a, then the move.
            let th = pair[0].arrive + (pair[0].depart - pair[0].arrive) * f;
            let tm = pair[0].depart + (pair[1].arrive - pair[0].depart) * f;
            let s = quintic(f);
            if inside(a, th) || inside(a + (b - a) * s, tm) {
                return false;
            }
        }
    }
    true
}

fn run_timed(
    g: &SmallGrid,
    m: &Movers<2, 28>,
    cfg: &ColonyConfig,
    seed: u64,
) -> (Box<SmallColony>, Box<TimedAnts<ANTS, MOVES>>) {
    let mut c = Box::new(SmallColony::new());
    let mut ants = Box::new(TimedAnts::new());
    c.start_timed(g, cfg, seed, &TimedConfig::DEFAULT, &mut ants, g.start(), 0)
        .unwrap();
    for _ in 0..cfg.iterations {
        c.step_timed(g, m, &mut ants).unwrap();
    }
    (c, ants)
}

#[test]
fn the_straight_path_collides_and_the_timed_plan_is_safe() {
    let g = open_grid(Heuristic::Detour);
    let (m, solid, w) = crossing(&g);
    // The straight path (offset of (0, 0) every plane) meets the wall.
    let straight = (0..g.offsets().count())
        .find(|&o| g.offsets().step(o) == (0, 0))
        .unwrap();
    let mut line: TimedPlan<25> = TimedPlan::new(g.start(), 0);
    for _ in 0..12 {
        line.push(0, straight as u8).unwrap();
    }
    assert!(!line.is_valid(&*g, &m) && !sampled_clear(&g, &m, &line, &solid, w));
    for seed in 1..=3 {
        let (c, ants) = run_timed(&g, &m, &ColonyConfig::improved(Preset::Tuned), seed);
        let plan: TimedPlan<25> = c.best_timed(&ants).unwrap();
        assert!(plan.is_valid(&*g, &m), "seed {seed}");
        assert!(sampled_clear(&g, &m, &plan, &solid, w), "seed {seed}");
        let end = plan.end(&*g, m.timing());
        assert_eq!(end.point, g.goal());
        // The best figure is the plan's time to the goal.
        assert_eq!(c.best().unwrap().length, end.arrive);
        assert!(end.arrive >= 22.5, "no faster than the straight line");
    }
}

#[test]
fn a_warm_restart_plans_on_from_a_waypoint_of_the_first_plan() {
    let g = open_grid(Heuristic::Detour);
    let (m, solid, w) = crossing(&g);
    let (mut c, mut ants) = run_timed(&g, &m, &ColonyConfig::improved(Preset::Tuned), 4);
    let first: TimedPlan<25> = c.best_timed(&ants).unwrap();
    let wp = first.waypoints(&*g, m.timing()).nth(4).unwrap();
    c.restart_timed(&*g, &mut ants, wp.point, wp.rest, 20)
        .unwrap();
    let mut last = None;
    for _ in 0..20 {
        last = Some(c.step_timed(&*g, &m, &mut ants).unwrap());
    }
    assert!(last.unwrap().done);
    let plan: TimedPlan<25> = c.best_timed(&ants).unwrap();
    assert_eq!((plan.origin(), plan.start()), (wp.point, wp.rest));
    assert!(plan.is_valid(&*g, &m));
    assert!(sampled_clear(&g, &m, &plan, &solid, w));
    assert_eq!(plan.moves().len(), 8);
    // The goal is a refused origin, and so is a point that is not live.
    assert_eq!(
        c.restart_timed(&*g, &mut ants, g.goal(), 0, 5),
        Err(ColonyError::Origin)
    );
    assert_eq!(
        c.restart_timed(&*g, &mut ants, g.start(), 0, 0),
        Err(ColonyError::Config(ConfigError::Iterations))
    );
}

#[test]
fn the_classic_colony_plans_in_time_too() {
    let g = open_grid(Heuristic::Ratio);
    let (m, solid, w) = crossing(&g);
    let (c, ants) = run_timed(&g, &m, &ColonyConfig::classic(), 2);
    let plan: TimedPlan<25> = c.best_timed(&ants).unwrap();
    assert!(plan.is_valid(&*g, &m) && sampled_clear(&g, &m, &plan, &solid, w));
}

#[test]
fn ants_that_cannot_go_on_are_dropped() {
    let g = open_grid(Heuristic::Ratio);
    // An obstacle covering the whole box, forever.
    let mut m: Movers<2, 28> = Movers::new();
    m.bind(&*g, 1.0).unwrap();
    m.push(&cube([6.0, 4.0, 3.0], 20.0)).unwrap();
    m.predict(0.0, &[MoverState::STILL]).unwrap();
    let cfg = ColonyConfig {
        iterations: 3,
        ..ColonyConfig::improved(Preset::Paper)
    };
    let (c, ants) = run_timed(&g, &m, &cfg, 1);
    assert!(c.best().is_none());
    assert_eq!(ants.dropped(), 20);
    assert_eq!(c.history(), &[0.0, 0.0, 0.0]);
}

#[test]
fn timed_runs_are_deterministic() {
    let g = open_grid(Heuristic::Detour);
    let (m, _, _) = crossing(&g);
    let cfg = ColonyConfig::improved(Preset::Tuned);
    let (a, aa) = run_timed(&g, &m, &cfg, 9);
    let (b, bb) = run_timed(&g, &m, &cfg, 9);
    let (pa, pb): (TimedPlan<25>, TimedPlan<25>) =
        (a.best_timed(&aa).unwrap(), b.best_timed(&bb).unwrap());
    assert_eq!(pa, pb);
    assert_eq!(a.history(), b.history());
    assert!(m.is_active());
}

#[test]
fn an_iteration_walked_a_few_ants_at_a_time_is_the_whole_iteration() {
    let g = open_grid(Heuristic::Detour);
    let (m, _, _) = crossing(&g);
    for cfg in [
        ColonyConfig::improved(Preset::Tuned),
        ColonyConfig::classic(),
    ] {
        let n = usize::from(cfg.ants);
        let (whole, whole_ants) = run_timed(&g, &m, &cfg, 7);
        for most in [1u8, 5, 23] {
            let mut c = Box::new(SmallColony::new());
            let mut ants = Box::new(TimedAnts::new());
            c.start_timed(&*g, &cfg, 7, &TimedConfig::DEFAULT, &mut ants, g.start(), 0)
                .unwrap();
            for i in 0..cfg.iterations {
                // ⌈n / most⌉ slices, the last one ends the iteration.
                let slices = n.div_ceil(usize::from(most));
                for s in 1..=slices {
                    let p = c.step_timed_ants(&*g, &m, &mut ants, most).unwrap();
                    assert_eq!(p.is_some(), s == slices, "iteration {i}, slice {s}");
                }
            }
            assert_eq!(c.history(), whole.history(), "most {most}");
            let (a, b) = (c.best().unwrap(), whole.best().unwrap());
            assert_eq!((a.moves, a.length), (b.moves, b.length));
            let (pa, pb): (TimedPlan<25>, TimedPlan<25>) = (
                c.best_timed(&ants).unwrap(),
                whole.best_timed(&whole_ants).unwrap(),
            );
            assert_eq!(pa.holds(), pb.holds());
            assert_eq!(ants.dropped(), whole_ants.dropped());
            // A warm restart in the middle of an iteration starts a new one at its first ant.
            c.step_timed_ants(&*g, &m, &mut ants, most).unwrap();
            c.restart_timed(&*g, &mut ants, g.start(), 0, 2).unwrap();
            let slices = n.div_ceil(usize::from(most));
            let ends = (0..slices)
                .filter(|_| {
                    c.step_timed_ants(&*g, &m, &mut ants, most)
                        .unwrap()
                        .is_some()
                })
                .count();
            assert_eq!(ends, 1);
        }
    }
}

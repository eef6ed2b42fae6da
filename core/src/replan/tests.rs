//! Tests of the closed loop (`super`).

use super::*;
use crate::geometry::{ConvexPolyhedron, vec3};
use crate::grid::Heuristic;
use crate::motion::{MoverState, Movers};
use crate::reference::SmallGrid;
use crate::scene::{MainAxis, Scene, SceneParams};

extern crate std;
use std::boxed::Box;

/// A 6-plane corridor without obstacles, movers bound to it, and the straight offset.
pub(super) fn setup() -> (Box<SmallGrid>, Movers<2, 28>, u8) {
    let p = SceneParams {
        main_axis: MainAxis::X,
        bounds_min: [0.0; 3],
        bounds_max: [6.0, 4.0, 4.0],
        spacing: [1.0; 3],
        window: [1, 1],
        clearance: 0.0,
        start: [0.0, 2.0, 2.0],
        goal: [6.0, 2.0, 2.0],
    };
    let mut g = Box::new(SmallGrid::new());
    g.build(&Scene::<1>::new_checked(p, &[]).unwrap(), Heuristic::Ratio)
        .unwrap();
    let mut m = Movers::new();
    m.bind(&*g, 1.0).unwrap();
    let straight = (0..g.offsets().count())
        .find(|&o| g.offsets().step(o) == (0, 0))
        .unwrap() as u8;
    (g, m, straight)
}

fn line(g: &SmallGrid, o: u8) -> TimedPlan<8> {
    let mut p = TimedPlan::new(g.start(), 0);
    for _ in 0..6 {
        p.push(0, o).unwrap();
    }
    p
}

#[test]
fn an_update_commits_the_move_in_progress_and_interrupts_a_hold() {
    let (g, m, o) = setup();
    let t = *m.timing();
    let cfg = LoopConfig::new_checked(1.0, 0.2, 0.0).unwrap();
    let mut c = Closed::new(Some(line(&g, o)), g.start(), cfg);
    // 16 buckets per move: at t = 1 s the arm is on its first move, which ends at
    // bucket 16 (1.875 s); the replan is ready long before.
    let r = c.cut(&*g, &m, 1.0).unwrap();
    assert_eq!(
        (r.origin, r.rest, r.start),
        (g.target(g.start(), usize::from(o)), 16, 16)
    );
    assert_eq!(r.guard_before, t.bucket_at_or_after(2.0));
    assert_eq!(c.committed(&*g, &t).count(), 1);
    // No plan: the rest of the old one is kept.
    assert_eq!(c.adopt(&*g, &m, None), Adopted::KeptOld);
    assert_eq!(c.plan().moves().len(), 5);
    // At 3.7 s the arm is about to arrive at waypoint 1 of this plan (bucket 32, 3.75 s),
    // before the replan is ready (3.9 s): its next move departs then and is still safe,
    // so it is committed too and the replan starts at the waypoint after.
    let r = c.cut(&*g, &m, 3.7).unwrap();
    assert_eq!((r.rest, r.start), (48, 48));
    assert_eq!(c.stats().late, 0);
    assert_eq!(c.committed(&*g, &t).count(), 2);
    let mut wait = TimedPlan::<8>::new(r.origin, r.start);
    for _ in 0..3 {
        wait.push(2, o).unwrap();
    }
    assert_eq!(c.adopt(&*g, &m, Some(&wait)), Adopted::Replanned);
    assert_eq!(c.plan().holds(), &[2, 2, 2]);
    // On the last move there is nothing to replan.
    let last = c.plan().waypoints(&*g, &t).nth(2).unwrap();
    assert!(c.is_final(&*g, &t, last.depart) && c.cut(&*g, &m, last.depart).is_none());
    assert_eq!(c.stats().replans, 2);
}

#[test]
fn a_unit_the_update_finds_unsafe_is_not_committed_and_the_arm_waits_for_the_replan() {
    let (g, mut m, o) = setup();
    // A cube on the line at x = 3 (still): the move from x = 2 to x = 3 is unsafe.
    let mut v = std::vec::Vec::new();
    for i in 0..8 {
        let s = |b: i32| if i >> b & 1 == 0 { -0.3 } else { 0.3 };
        v.push([3.0 + s(0), 2.0 + s(1), 2.0 + s(2)]);
    }
    m.push(&ConvexPolyhedron::from_vertices(&v).unwrap())
        .unwrap();
    m.predict(3.7, &[MoverState::STILL]).unwrap();
    let t = *m.timing();
    let cfg = LoopConfig::new_checked(1.0, 0.2, 0.0).unwrap();
    let mut c = Closed::new(Some(line(&g, o)), g.start(), cfg);
    let r = c.cut(&*g, &m, 3.7).unwrap();
    assert_eq!(g.world(r.origin).x, 2.0);
    assert_eq!((r.rest, r.start), (32, t.bucket_at_or_after(3.9)));
    assert_eq!(c.stats().late, 1);
}

#[test]
fn an_unsafe_plan_is_refused_and_the_arm_holds() {
    let (g, mut m, o) = setup();
    // A slab sweeping down the line towards the start.
    let slab = ConvexPolyhedron::from_vertices(&[
        [4.0, 0.0, 0.0],
        [4.5, 0.0, 0.0],
        [4.0, 4.0, 0.0],
        [4.5, 4.0, 0.0],
        [4.0, 0.0, 4.0],
        [4.5, 0.0, 4.0],
        [4.0, 4.0, 4.0],
        [4.5, 4.0, 4.0],
    ])
    .unwrap();
    m.push(&slab).unwrap();
    m.predict(
        0.5,
        &[MoverState {
            shift: [0.0; 3],
            velocity: [-0.2, 0.0, 0.0],
        }],
    )
    .unwrap();
    let t = *m.timing();
    let cfg = LoopConfig::new_checked(1.0, 0.0, 0.0).unwrap();
    let mut c = Closed::new(Some(line(&g, o)), g.start(), cfg);
    let r = c.cut(&*g, &m, 0.5).unwrap();
    let tail = c.plan().tail(&*g, &t, 1).unwrap();
    assert!(!tail.is_valid(&*g, &m));
    assert_eq!(c.adopt(&*g, &m, Some(&tail)), Adopted::Held);
    assert_eq!((c.plan().origin(), c.plan().start()), (r.origin, r.rest));
    assert_eq!(c.stats().held, 1);
    let _ = vec3([0.0; 3]);
}

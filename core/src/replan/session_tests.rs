//! Tests of the step-wise loop (`session.rs`) with a scripted planner: what it is asked to
//! start and when, and what the loop does with what it returns.

use super::tests::setup;
use super::*;
use crate::motion::{MoverState, Movers};
use crate::reference::SmallGrid;

extern crate std;
use std::boxed::Box;
use std::vec::Vec;

type M = Movers<2, 28>;

/// Plans the straight line from the start when cold (after `slices` slices), finds nothing
/// when warm; records every start.
struct Script {
    straight: u8,
    slices: u32,
    left: u32,
    warm: bool,
    cold_ok: bool,
    warm_ok: bool,
    sliced: u32,
    starts: Vec<(&'static str, u32, u32)>,
}

impl Script {
    fn new(straight: u8, slices: u32) -> Self {
        Script {
            straight,
            slices,
            left: 0,
            warm: false,
            cold_ok: true,
            warm_ok: true,
            sliced: 0,
            starts: Vec::new(),
        }
    }
}

impl SlicePlanner<SmallGrid, M, 8> for Script {
    type Error = ();

    fn start_cold(&mut self, _: &SmallGrid, origin: u32, start: u32) -> Result<(), ()> {
        self.starts.push(("cold", origin, start));
        self.warm = false;
        self.left = self.slices;
        self.cold_ok.then_some(()).ok_or(())
    }

    fn start_warm(&mut self, _: &SmallGrid, origin: u32, start: u32) -> Result<(), ()> {
        self.starts.push(("warm", origin, start));
        self.warm = true;
        self.left = self.slices;
        self.warm_ok.then_some(()).ok_or(())
    }

    fn slice(&mut self, g: &SmallGrid, _: &M) -> Slice<8> {
        self.sliced += 1;
        self.left -= 1;
        if self.left > 0 {
            return Slice::Running;
        }
        if self.warm {
            return Slice::Done(None);
        }
        let mut p = TimedPlan::new(g.start(), 0);
        for _ in 0..6 {
            p.push(0, self.straight).unwrap();
        }
        Slice::Done(Some(p))
    }
}

fn config() -> LoopConfig {
    LoopConfig::new_checked(1.0, 0.2, 0.0).unwrap()
}

/// The session after the cold plan (three slices) of the straight line.
fn planned() -> (Box<SmallGrid>, M, Script, Session<8>) {
    let (g, mut m, o) = setup();
    let mut p = Script::new(o, 3);
    let mut s = Session::new(config());
    assert_eq!(
        s.update(&*g, &mut m, &mut p, 0.0, &[]),
        Ok(Update::Predicted)
    );
    assert_eq!(s.start(&*g, &m, &mut p, g.start()), Ok(Ok(())));
    assert_eq!(s.phase(), Phase::Cold);
    // No update while the cold plan runs.
    assert_eq!(
        s.update(&*g, &mut m, &mut p, 0.1, &[]),
        Err(SessionError::NotRunning)
    );
    assert_eq!(s.last_update(), Some(0.0));
    let done: Vec<bool> = (0..3).map(|_| s.step(&*g, &m, &mut p).unwrap()).collect();
    assert_eq!(done, [false, false, true]);
    assert_eq!(s.outcome(), Some(Outcome::Cold(true)));
    assert_eq!(s.phase(), Phase::Executing);
    assert_eq!(s.step(&*g, &m, &mut p), Err(SessionError::NotRunning));
    (g, m, p, s)
}

#[test]
fn an_update_cuts_restarts_warm_and_a_late_update_abandons_the_replan() {
    let (g, mut m, mut p, mut s) = planned();
    let first = g.target(g.start(), usize::from(p.straight));
    // At 0.5 s the arm is on its first move (16 buckets): the replan starts at its end.
    let Ok(Update::Replanning(r)) = s.update(&*g, &mut m, &mut p, 0.5, &[]) else {
        panic!("no cut");
    };
    assert_eq!((r.origin, r.rest, r.start), (first, 16, 16));
    assert_eq!(p.starts.last(), Some(&("warm", first, 16)));
    assert!(!s.step(&*g, &m, &mut p).unwrap());
    // The next update comes first: the replan is abandoned, the old plan kept.
    assert!(matches!(
        s.update(&*g, &mut m, &mut p, 1.0, &[]),
        Ok(Update::Replanning(_))
    ));
    assert_eq!(s.outcome(), Some(Outcome::Unfinished(Adopted::KeptOld)));
    assert_eq!(
        (s.unfinished(), s.stats().kept, s.stats().replans),
        (1, 1, 2)
    );
    // This one runs to its end and finds nothing: the old plan again.
    while !s.step(&*g, &m, &mut p).unwrap() {}
    assert_eq!(s.outcome(), Some(Outcome::Replan(Adopted::KeptOld)));
    assert_eq!(s.closed().unwrap().plan().moves().len(), 5);
    // The current plan's waypoints: from the first move's end, every x of the line once.
    let mut xs = Vec::new();
    s.executed(&*g, m.timing(), |w| xs.push(g.world(w.point).x));
    assert_eq!(xs, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}

#[test]
fn a_planner_that_cannot_restart_starts_cold_and_one_that_cannot_start_ends_with_nothing() {
    let (g, mut m, mut p, mut s) = planned();
    p.warm_ok = false;
    let Ok(Update::Replanning(r)) = s.update(&*g, &mut m, &mut p, 0.5, &[]) else {
        panic!("no cut");
    };
    let n = p.starts.len();
    assert_eq!(
        &p.starts[n - 2..],
        &[("warm", r.origin, r.start), ("cold", r.origin, r.start)]
    );
    while !s.step(&*g, &m, &mut p).unwrap() {}
    // The cold plan is from the start, not the request's origin: refused, the old kept.
    assert_eq!(s.outcome(), Some(Outcome::Replan(Adopted::KeptOld)));
    p.cold_ok = false;
    let sliced = p.sliced;
    assert!(s.update(&*g, &mut m, &mut p, 1.5, &[]).is_ok());
    assert_eq!(s.step(&*g, &m, &mut p), Ok(true));
    assert_eq!(p.sliced, sliced, "no slice of a plan that never started");
    assert_eq!(s.outcome(), Some(Outcome::Replan(Adopted::KeptOld)));
}

#[test]
fn a_refused_update_changes_nothing() {
    let (g, mut m, mut p, mut s) = planned();
    let before = (s.phase(), s.last_update(), s.stats(), p.starts.len());
    let bad = [
        (0.5, &[MoverState::STILL][..], MotionError::StateCount),
        (0.0, &[][..], MotionError::BadTime),
        (f64::INFINITY, &[][..], MotionError::BadTime),
    ];
    for (t, states, e) in bad {
        let r = s.update(&*g, &mut m, &mut p, t, states);
        assert_eq!(r, Err(SessionError::Motion(e)));
        assert_eq!(
            (s.phase(), s.last_update(), s.stats(), p.starts.len()),
            before
        );
    }
    // A cold plan that cannot start leaves the session failed, ready to start again.
    let (g, mut m, o) = setup();
    let mut p = Script::new(o, 1);
    p.cold_ok = false;
    let mut s: Session<8> = Session::new(config());
    assert!(s.update(&*g, &mut m, &mut p, 0.0, &[]).is_ok());
    assert_eq!(s.start(&*g, &m, &mut p, g.start()), Ok(Err(())));
    assert_eq!(s.phase(), Phase::Failed);
    p.cold_ok = true;
    assert_eq!(s.start(&*g, &m, &mut p, g.start()), Ok(Ok(())));
}

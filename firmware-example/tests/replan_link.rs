//! Host tests of the replanning loop over the link (SPEC §8) with embedded-hal-mock: mover
//! update frames through the control loop into the `ReplanPlanner` on the crossing scene's
//! boxes (short colony runs: 4 cold iterations, 2 per replan). The busy pin is high around
//! every replan slice, one slice per period; a refused update (before the movers are bound,
//! the wrong count, a time that does not advance, a planner without movers, a non-finite
//! number) changes nothing; an update that comes before the previous replan is done
//! abandons it, and the loop falls back and says so. The whole crossing scene over this link
//! is compared with `host-sim simulate` in `tests/tests/replan_link.rs`.

mod common;

use common::{Link, body, drain, fix_crc, frame, wire};
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as PinTx};
use firmware_example::app::{AppBuffers, Controller, NoBusyPin};
use firmware_example::core_planner::CorePlanner;
use firmware_example::crossing::{self, REQUEST};
use firmware_example::paper::paper_scene;
use firmware_example::planner::StepPlanner;
use firmware_example::protocol::{CommandRef, FrameError, MoverUpdate, PlanState, Preset};
use firmware_example::replan_planner::{Outcome, ReplanConfig, ReplanPlanner, ReplanState};
use spacearm_core::colony::{Algorithm, ColonyConfig};
use spacearm_core::motion::{MoverState, Track};
use spacearm_core::replan::Adopted;

const COLD: u16 = 4;
const WARM: u16 = 2;

/// The paper scene on its detour grid (the crossing scene's static part).
fn loaded() -> Box<CorePlanner> {
    let mut core = Box::new(CorePlanner::new());
    core.load_scene(&paper_scene(Preset::Tuned.heuristic()))
        .expect("paper scene");
    core
}

fn config() -> ReplanConfig {
    let ants = ColonyConfig::for_algorithm(Algorithm::Improved, Preset::Tuned).ants;
    ReplanConfig::new_checked(1.0, 1.0, 0.3, (COLD, WARM), (ants, 0)).expect("config")
}

/// The boxes' true states at `t` (the crossing scene's tracks).
fn states(t: f64) -> Vec<MoverState> {
    let tracks: [Track; 2] = crossing::tracks().expect("tracks");
    tracks
        .iter()
        .map(|m| MoverState {
            shift: m.displacement_at(t),
            velocity: m.velocity_at(t),
        })
        .collect()
}

fn update(t: f64) -> Vec<u8> {
    let u = MoverUpdate::new_checked(t, &states(t)).expect("update");
    frame(&CommandRef::MoverUpdate(&u))
}

fn slices(n: usize) -> Vec<PinTx> {
    (0..n)
        .flat_map(|_| [PinTx::set(State::High), PinTx::set(State::Low)])
        .collect()
}

#[test]
fn each_replan_slice_is_one_period_with_the_busy_pin_around_it() {
    let mut core = loaded();
    let mut state = Box::new(ReplanState::new());
    let mut rp = ReplanPlanner::new(&mut core, &mut state, config());
    crossing::bind(&mut rp).expect("bind");
    let mut bufs = Box::new(AppBuffers::new());
    let pin = PinMock::new(&slices(usize::from(COLD + WARM)));
    let mut ctl = Controller::new(&mut rp, &mut bufs, pin, Link::new());

    // The update of t = 0: a prediction, no slice.
    ctl.link_mut().inject(&update(0.0));
    let r = ctl.run_period().unwrap();
    assert!(!r.stepped);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    // The start: the cold plan, one iteration per period.
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(REQUEST)));
    for i in 0..COLD {
        let r = ctl.run_period().unwrap();
        assert!(r.stepped);
        assert_eq!(r.finished, i + 1 == COLD, "period {i}");
    }
    assert_eq!(ctl.planner().outcome(), Some(Outcome::Cold(true)));
    let d = drain(ctl.link_mut());
    assert_eq!(d.bad, 0);
    assert_eq!(d.waypoints.len(), 1);
    assert_eq!(Some(d.waypoints[0].hash), ctl.planner().hash());
    assert_eq!(d.statuses.last().map(|s| s.state), Some(PlanState::Done));
    // The update of t = 1: the cut and WARM periods of replanning.
    ctl.link_mut().inject(&update(1.0));
    for i in 0..WARM {
        let r = ctl.run_period().unwrap();
        assert!(r.stepped && r.finished == (i + 1 == WARM), "period {i}");
    }
    let r = ctl.run_period().unwrap();
    assert!(!r.stepped, "nothing to do until the next update");
    assert!(matches!(ctl.planner().outcome(), Some(Outcome::Replan(_))));
    assert_eq!(ctl.planner().stats().replans, 1);
    let d = drain(ctl.link_mut());
    assert_eq!((d.bad, d.waypoints.len()), (0, 1));
    assert_eq!(d.statuses.last().map(|s| s.steps), Some(u32::from(WARM)));
    assert_eq!(ctl.stats().commands_rejected, 0);
    let (mut pin, _) = ctl.release();
    pin.done();
}

/// Counters, outcome and executed digest: what a refused command must leave alone.
fn snapshot(ctl: &Controller<'_, ReplanPlanner<'_>, NoBusyPin, Link>) -> String {
    let p = ctl.planner();
    format!(
        "{:?} {:?} {:?} {:x}",
        p.state(),
        p.outcome(),
        p.stats(),
        p.executed(|_| {})
    )
}

/// Runs periods until one has nothing to step (bounded).
fn run_while_stepping(ctl: &mut Controller<'_, ReplanPlanner<'_>, NoBusyPin, Link>) {
    for _ in 0..100 {
        if !ctl.run_period().unwrap().stepped {
            return;
        }
    }
    panic!("still planning after 100 periods");
}

#[test]
fn refused_updates_change_nothing() {
    // Before the movers are bound: refused.
    let mut core = loaded();
    let mut state = Box::new(ReplanState::new());
    let mut rp = ReplanPlanner::new(&mut core, &mut state, config());
    let mut bufs = Box::new(AppBuffers::new());
    let mut ctl = Controller::new(&mut rp, &mut bufs, NoBusyPin, Link::new());
    ctl.link_mut().inject(&update(0.0));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().commands_rejected, 1);
    drop(ctl);
    // The static planner has no moving obstacles: refused.
    let mut flight = loaded();
    let mut ctl = Controller::new(&mut *flight, &mut bufs, NoBusyPin, Link::new());
    ctl.link_mut().inject(&update(0.0));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().commands_rejected, 1);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    drop(ctl);

    crossing::bind(&mut rp).expect("bind");
    let mut ctl = Controller::new(&mut rp, &mut bufs, NoBusyPin, Link::new());
    // A start before any update: refused (the cold plan needs a prediction).
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(REQUEST)));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().commands_rejected, 1);
    ctl.link_mut().inject(&update(0.0));
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(REQUEST)));
    run_while_stepping(&mut ctl);
    assert_eq!(ctl.planner().outcome(), Some(Outcome::Cold(true)));
    ctl.link_mut().inject(&update(1.0));
    run_while_stepping(&mut ctl);
    assert!(matches!(ctl.planner().outcome(), Some(Outcome::Replan(_))));
    let before = snapshot(&ctl);
    let rejected = ctl.stats().commands_rejected;
    let one = MoverUpdate::new_checked(2.0, &states(2.0)[..1]).unwrap();
    let again = MoverUpdate::new_checked(1.0, &states(1.0)).unwrap();
    let earlier = MoverUpdate::new_checked(0.5, &states(0.5)).unwrap();
    for (i, u) in [one, again, earlier].iter().enumerate() {
        ctl.link_mut().inject(&frame(&CommandRef::MoverUpdate(u)));
        let r = ctl.run_period().unwrap();
        assert!(!r.stepped, "case {i}");
        assert_eq!(ctl.stats().commands_rejected, rejected + 1 + i as u32);
        assert_eq!(snapshot(&ctl), before, "case {i}");
    }
    // A non-finite velocity with a good CRC: the frame is rejected before the planner.
    let u = MoverUpdate::new_checked(2.0, &states(2.0)).unwrap();
    let mut b = body(&CommandRef::MoverUpdate(&u));
    let at = 3 + 9 + 48 + 24; // header, time and count, mover 0; mover 1's velocity
    b[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    fix_crc(&mut b);
    ctl.link_mut().inject(&wire(&b));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().frames_rejected(), 1);
    assert_eq!(ctl.stats().rejected_of(FrameError::BadPayload), 1);
    assert_eq!(snapshot(&ctl), before);
}

#[test]
fn an_update_before_the_replan_is_done_abandons_it_and_says_so() {
    let mut core = loaded();
    let mut state = Box::new(ReplanState::new());
    let mut rp = ReplanPlanner::new(&mut core, &mut state, config());
    crossing::bind(&mut rp).expect("bind");
    let mut bufs = Box::new(AppBuffers::new());
    let mut ctl = Controller::new(&mut rp, &mut bufs, NoBusyPin, Link::new());
    ctl.link_mut().inject(&update(0.0));
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(REQUEST)));
    for _ in 0..COLD {
        ctl.run_period().unwrap();
    }
    assert_eq!(ctl.planner().outcome(), Some(Outcome::Cold(true)));
    // Two updates in one period: the first one's replan never gets its slices.
    ctl.link_mut().inject(&update(1.0));
    ctl.link_mut().inject(&update(2.0));
    ctl.run_period().unwrap();
    let abandoned = ctl.planner().outcome();
    assert!(
        matches!(
            abandoned,
            Some(Outcome::Unfinished(Adopted::KeptOld | Adopted::Held))
        ),
        "{abandoned:?}"
    );
    assert_eq!(ctl.planner().unfinished(), 1);
    let s = ctl.planner().stats();
    assert_eq!(s.replans, 2);
    assert_eq!(s.kept + s.held, 1, "the fallback is counted: {s:?}");
    assert_eq!(s.unsafe_units, 0);
    // The second one's replan runs as usual.
    for _ in 1..WARM {
        ctl.run_period().unwrap();
    }
    assert!(matches!(ctl.planner().outcome(), Some(Outcome::Replan(_))));
    assert_eq!(ctl.stats().commands_rejected, 0);
}

/// With `ants_per_period` an iteration is `⌈ants / ants_per_period⌉` periods: the cold plan
/// and a replan take that many times their iterations, and the replan's latency counts them.
#[test]
fn with_ants_per_period_an_iteration_takes_several_periods() {
    let ants = ColonyConfig::for_algorithm(Algorithm::Improved, Preset::Tuned).ants;
    let per = 3u8;
    // 20 ants, 3 a period: 7 periods an iteration (counted here, not by the loop's rule).
    let slices = (0..ants).step_by(usize::from(per)).count() as u16;
    let cfg = ReplanConfig::new_checked(1.0, 1.0, 0.3, (COLD, WARM), (ants, per)).expect("config");
    let latency = f64::from(WARM) * f64::from(slices) * 0.01;
    assert_eq!(cfg.loop_config.latency, latency);
    let mut core = loaded();
    let mut state = Box::new(ReplanState::new());
    let mut rp = ReplanPlanner::new(&mut core, &mut state, cfg);
    crossing::bind(&mut rp).expect("bind");
    let mut bufs = Box::new(AppBuffers::new());
    let mut ctl = Controller::new(&mut rp, &mut bufs, NoBusyPin, Link::new());
    ctl.link_mut().inject(&update(0.0));
    assert!(!ctl.run_period().unwrap().stepped);
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(REQUEST)));
    let cold = COLD * slices;
    for i in 0..cold {
        let r = ctl.run_period().unwrap();
        assert!(
            r.stepped && r.finished == (i + 1 == cold),
            "cold period {i}"
        );
    }
    assert_eq!(ctl.planner().outcome(), Some(Outcome::Cold(true)));
    ctl.link_mut().inject(&update(1.0));
    let warm = WARM * slices;
    for i in 0..warm {
        let r = ctl.run_period().unwrap();
        assert!(
            r.stepped && r.finished == (i + 1 == warm),
            "warm period {i}"
        );
    }
    assert!(!ctl.run_period().unwrap().stepped);
    assert!(matches!(ctl.planner().outcome(), Some(Outcome::Replan(_))));
    assert_eq!(ctl.stats().commands_rejected, 0);
}

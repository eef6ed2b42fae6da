//! Host tests of the control loop with embedded-hal-mock: the busy pin around every slice,
//! the fixed-rate schedule and its overrun count, rejected frames that change nothing, and
//! the commands' effects. The state the controller reports is the planner's own.

mod common;

use common::{Link, body, drain, fix_crc, frame, req, wire};
use embedded_hal::digital::OutputPin;
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as PinTx};
use firmware_example::app::{AppBuffers, Controller, Monotonic, RX_BUDGET, Schedule};
use firmware_example::paper::paper_scene;
use firmware_example::planner::{DummyPlanner, StepPlanner};
use firmware_example::protocol::{
    CommandRef, FrameError, Heuristic, MAX_OBSTACLES, MAX_WIRE, ObstacleMsg, ObstacleUpdate,
    PlanState, SceneMsg, msg_type,
};

fn paper() -> SceneMsg {
    paper_scene(Heuristic::Ratio)
}

fn new_ctl<'a, B: OutputPin>(
    planner: &'a mut DummyPlanner,
    bufs: &'a mut AppBuffers,
    pin: B,
) -> Controller<'a, DummyPlanner, B, Link> {
    Controller::new(planner, bufs, pin, Link::new())
}

/// Runs periods until the link's input is consumed; returns how many.
fn run_until_drained<B: OutputPin>(ctl: &mut Controller<'_, DummyPlanner, B, Link>) -> usize {
    let mut n = 0;
    while ctl.link_mut().rx_pending() > 0 {
        ctl.run_period().unwrap();
        n += 1;
        assert!(n < 100, "link never drained");
    }
    n
}

/// Number of slices the dummy needs for the paper scene (x from 1 to 21, spacing 1).
const PAPER_SLICES: usize = 20;

/// A clock whose work costs what the test says: each period's work takes `work` ticks (read
/// when the schedule asks the time), waiting jumps to the deadline.
struct WorkClock {
    t: u32,
    work: u32,
    wakes: Vec<u32>,
}

impl Monotonic for WorkClock {
    fn now(&mut self) -> u32 {
        self.t += self.work;
        self.t
    }
    fn wait_until(&mut self, deadline: u32) {
        self.t = self.t.max(deadline);
        self.wakes.push(self.t);
    }
}

#[test]
fn busy_pin_brackets_every_slice_and_the_loop_keeps_its_rate() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let scene = paper();
    let upload = frame(&CommandRef::SceneUpload(&scene));
    let upload_periods = upload.len().div_ceil(RX_BUDGET);
    let pin_tx: Vec<PinTx> = (0..PAPER_SLICES)
        .flat_map(|_| [PinTx::set(State::High), PinTx::set(State::Low)])
        .collect();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&pin_tx));
    let period = 10;
    let mut clock = WorkClock {
        t: 1000,
        work: 3,
        wakes: vec![],
    };
    let mut schedule = Schedule::new(clock.t, period);
    ctl.link_mut().inject(&upload);
    for _ in 0..upload_periods {
        let r = ctl.run_scheduled(&mut schedule, &mut clock).unwrap();
        assert!(!r.stepped);
    }
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(7))));

    let mut finished_at = None;
    for i in 0..PAPER_SLICES + 1 {
        // Period 4's work takes 2.5 periods: one overrun, two deadlines skipped.
        clock.work = if i == 4 { 25 } else { 3 };
        let r = ctl.run_scheduled(&mut schedule, &mut clock).unwrap();
        assert_eq!(r.stepped, i < PAPER_SLICES, "slice in period {i}");
        if r.finished {
            finished_at = Some(i);
        }
    }
    assert_eq!(finished_at, Some(PAPER_SLICES - 1));
    assert_eq!(ctl.state(), PlanState::Done);
    assert_eq!(schedule.overruns(), 1);
    // Every wake is on the 10-tick grid from the start (not 10 + work apart), and the overrun
    // skipped the grid points it ran past.
    assert!(
        clock.wakes.iter().all(|t| (t - 1000) % period == 0),
        "{:?}",
        clock.wakes
    );
    let n = upload_periods + 4;
    assert_eq!(
        clock.wakes[n] - clock.wakes[n - 1],
        3 * period,
        "{:?}",
        clock.wakes
    );

    let (mut pin, mut link) = ctl.release();
    pin.done();
    let d = drain(&mut link);
    assert_eq!(d.bad, 0);
    // Upload ack, start ack, then the final status after the waypoints.
    assert_eq!(d.statuses.len(), 3);
    assert_eq!(d.statuses[0].state, PlanState::SceneLoaded);
    assert_eq!(d.statuses[1].state, PlanState::Planning);
    assert_eq!(d.statuses[1].overruns, 0);
    let last = d.statuses[2];
    assert_eq!(last.state, PlanState::Done);
    assert_eq!(last.steps, PAPER_SLICES as u32);
    assert_eq!(last.overruns, 1, "the overrun is reported");
    assert_eq!(d.waypoints.len(), 1);
    let w = &d.waypoints[0];
    assert_eq!(w.seed, 7);
    assert_eq!(w.points.len(), PAPER_SLICES + 1);
    assert_eq!(w.points[0], scene.start);
    assert_eq!(w.points[PAPER_SLICES], scene.goal);
    // Straight line (1,4,2) -> (21,14,1): sqrt(400 + 100 + 1).
    assert!(
        (w.length - 501f32.sqrt()).abs() < 1e-4,
        "length {}",
        w.length
    );
    assert_eq!(last.best_length.map(f32::to_bits), Some(w.length.to_bits()));
}

#[test]
fn idle_period_does_not_touch_the_busy_pin() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]));
    for _ in 0..2 {
        let r = ctl.run_period().unwrap();
        assert!(!r.stepped);
    }
    assert_eq!(ctl.state(), PlanState::Idle);
    let (mut pin, _) = ctl.release();
    pin.done();
}

/// A controller with the paper scene loaded and no plan running.
fn loaded<'a>(
    planner: &'a mut DummyPlanner,
    bufs: &'a mut AppBuffers,
) -> Controller<'a, DummyPlanner, PinMock, Link> {
    let mut ctl = new_ctl(planner, bufs, PinMock::new(&[]));
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&paper())));
    run_until_drained(&mut ctl);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    assert_eq!(ctl.stats().frames_ok, 1);
    let _ = drain(ctl.link_mut());
    ctl
}

/// Feeds `bytes`, runs enough periods to consume them, and checks that exactly `expect`
/// rejections of `kind` were counted while nothing else changed.
fn assert_rejected(bytes: &[u8], kind: FrameError, expect: u32) {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = loaded(&mut planner, &mut bufs);
    let before = ctl.planner().clone();
    let stats_before = *ctl.stats();

    assert_eq!(ctl.link_mut().inject(bytes), bytes.len());
    for _ in 0..bytes.len().div_ceil(RX_BUDGET) {
        ctl.run_period().unwrap();
    }
    assert_eq!(ctl.link_mut().rx_pending(), 0);
    let s = *ctl.stats();
    assert_eq!(s.rejected_of(kind), expect, "{kind} count, stats {s:?}");
    assert_eq!(s.frames_rejected(), expect, "only {kind}, stats {s:?}");
    assert_eq!(s.frames_ok, stats_before.frames_ok, "no frame accepted");
    assert_eq!(s.last_error, kind.code());
    assert_eq!(ctl.planner(), &before, "planner state unchanged");
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    assert_eq!(ctl.scene(), Some(&paper()), "stored scene unchanged");
    // Rejected frames get no reply (they may be line noise).
    assert_eq!(ctl.link_mut().tx_pending(), 0);

    // The link resynchronises: a valid frame right after is accepted, and its status reply
    // reports the rejection.
    ctl.link_mut().inject(&frame(&CommandRef::StatusRequest));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().frames_ok, stats_before.frames_ok + 1);
    let d = drain(ctl.link_mut());
    assert_eq!(d.statuses.len(), 1);
    assert_eq!(d.statuses[0].frames_rejected, expect);
    assert_eq!(d.statuses[0].last_error, kind.code());
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn corrupted_crc_is_rejected_and_counted() {
    let mut b = body(&CommandRef::StartPlan(req(9)));
    let n = b.len();
    b[n - 1] ^= 0x01;
    assert_rejected(&wire(&b), FrameError::BadCrc, 1);
}

#[test]
fn corrupted_payload_byte_is_rejected_by_crc() {
    let mut b = body(&CommandRef::SceneUpload(&paper()));
    b[40] ^= 0x10; // inside the payload, CRC left as sent
    assert_rejected(&wire(&b), FrameError::BadCrc, 1);
}

#[test]
fn truncated_frame_is_rejected_and_counted() {
    let b = body(&CommandRef::SceneUpload(&paper()));
    // Lose the tail (CRC and the last obstacle bytes), then the line idles.
    assert_rejected(&wire(&b[..b.len() - 7]), FrameError::Truncated, 1);
    // A frame shorter than any header.
    assert_rejected(&wire(&b[..2]), FrameError::Truncated, 1);
}

#[test]
fn frame_longer_than_declared_is_rejected() {
    let mut b = body(&CommandRef::StatusRequest);
    b.push(0xAA);
    assert_rejected(&wire(&b), FrameError::LengthMismatch, 1);
}

#[test]
fn oversized_frames_are_rejected_and_counted() {
    // On the wire: more non-zero bytes than any frame can have.
    let mut bytes = vec![0x55u8; MAX_WIRE + 10];
    bytes.push(0);
    assert_rejected(&bytes, FrameError::Oversized, 1);

    // In the header: a declared length above MAX_PAYLOAD, with a valid CRC.
    let mut small = vec![0u8; 5 + 10];
    small[0] = msg_type::START_PLAN;
    small[1..3].copy_from_slice(&2000u16.to_le_bytes());
    fix_crc(&mut small);
    assert_rejected(&wire(&small), FrameError::Oversized, 1);
}

#[test]
fn garbage_is_rejected_never_accepted() {
    // Deterministic pseudo-random noise with delimiters sprinkled in.
    let mut x: u32 = 0x1234_5678;
    let mut bytes = Vec::new();
    for i in 0..2000 {
        x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let b = (x >> 24) as u8;
        bytes.push(if i % 37 == 36 { 0 } else { b });
    }
    bytes.push(0);
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = loaded(&mut planner, &mut bufs);
    let before = ctl.planner().clone();
    ctl.link_mut().inject(&bytes);
    for _ in 0..bytes.len().div_ceil(RX_BUDGET) {
        ctl.run_period().unwrap();
    }
    let s = *ctl.stats();
    assert_eq!(s.frames_ok, 1, "only the scene upload was ever accepted");
    // 2000 bytes with a 0x00 every 37 (plus those in the noise): dozens of frames.
    assert!(s.frames_rejected() >= 40, "stats {s:?}");
    assert_eq!(ctl.planner(), &before);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    assert_eq!(ctl.scene(), Some(&paper()));
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn unknown_type_and_bad_payload_are_rejected() {
    // A reply type sent to the device (e.g. a looped-back frame).
    let mut b = body(&CommandRef::StatusRequest);
    b[0] = msg_type::STATUS;
    fix_crc(&mut b);
    assert_rejected(&wire(&b), FrameError::UnknownType, 1);

    // A scene whose clearance is NaN, CRC correct.
    let mut scene = paper();
    scene.clearance = f32::NAN;
    assert_rejected(
        &frame(&CommandRef::SceneUpload(&scene)),
        FrameError::BadPayload,
        1,
    );

    // A scene with more obstacles than the planner holds (the wire's limit is the planner's).
    let mut scene = paper();
    while scene.obstacles.len() < MAX_OBSTACLES {
        scene.obstacles.push(scene.obstacles[0].clone()).unwrap();
    }
    let mut b = body(&CommandRef::SceneUpload(&scene));
    let n_obst_at = 3 + 1 + scene.name.len() + 68;
    assert_eq!(usize::from(b[n_obst_at]), MAX_OBSTACLES);
    b[n_obst_at] += 1;
    fix_crc(&mut b);
    assert_rejected(&wire(&b), FrameError::BadPayload, 1);

    // An obstacle with 3 vertices (not a solid), CRC correct.
    let mut p = vec![msg_type::OBSTACLE_UPDATE, 0, 0, 0, 3];
    p.extend(std::iter::repeat_n(0u8, 36));
    let len = (p.len() - 3) as u16;
    p[1..3].copy_from_slice(&len.to_le_bytes());
    p.extend_from_slice(&[0, 0]);
    fix_crc(&mut p);
    assert_rejected(&wire(&p), FrameError::BadPayload, 1);
}

#[test]
fn unknown_heuristic_byte_is_rejected() {
    let scene = paper();
    // type, len:u16, name_len, name, main_axis, then the heuristic.
    let at = 3 + 1 + scene.name.len() + 1;
    for bad in [3u8, 0x7f, 0xff] {
        let mut b = body(&CommandRef::SceneUpload(&scene));
        assert_eq!(b[at], 0);
        b[at] = bad;
        fix_crc(&mut b);
        assert_rejected(&wire(&b), FrameError::BadPayload, 1);
    }
}

#[test]
fn rejected_frame_mid_plan_does_not_disturb_planning() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let pin_tx: Vec<PinTx> = (0..PAPER_SLICES)
        .flat_map(|_| [PinTx::set(State::High), PinTx::set(State::Low)])
        .collect();
    let mut reference = DummyPlanner::new();
    reference.load_scene(&paper()).unwrap();
    reference.start(&req(5)).unwrap();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&pin_tx));
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&paper())));
    run_until_drained(&mut ctl);
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(5))));
    let mut b = body(&CommandRef::StartPlan(req(6)));
    let n = b.len();
    b[n - 2] ^= 0xFF;
    let bad = wire(&b);
    for i in 0..PAPER_SLICES {
        if i == 5 {
            ctl.link_mut().inject(&bad);
        }
        let r = ctl.run_period().unwrap();
        assert!(reference.step().unwrap() == r.finished);
        assert_eq!(ctl.planner(), &reference, "slice {i}");
    }
    assert_eq!(ctl.stats().rejected_of(FrameError::BadCrc), 1);
    let d = drain(ctl.link_mut());
    assert_eq!(d.waypoints.len(), 1);
    assert_eq!(
        d.waypoints[0].seed, 5,
        "the corrupted start(6) never took effect"
    );
    assert_eq!(Some(d.waypoints[0].hash), reference.hash());
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn commands_without_scene_or_with_bad_index_are_refused() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]));
    let fresh = DummyPlanner::new();
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(1))));
    ctl.run_period().unwrap();
    assert_eq!(ctl.state(), PlanState::Idle);
    assert_eq!(ctl.stats().commands_rejected, 1);
    assert_eq!(ctl.stats().frames_ok, 1);
    assert_eq!(ctl.planner(), &fresh);
    assert_eq!(ctl.scene(), None);
    let d = drain(ctl.link_mut());
    assert_eq!(d.statuses.len(), 1, "a refused command is still answered");
    assert_eq!(d.statuses[0].last_error, 0x10);

    let scene = paper();
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&scene)));
    run_until_drained(&mut ctl);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    let loaded = ctl.planner().clone();
    let update = ObstacleUpdate {
        index: 9,
        obstacle: scene.obstacles[0].clone(),
    };
    ctl.link_mut()
        .inject(&frame(&CommandRef::ObstacleUpdate(&update)));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().commands_rejected, 2);
    assert_eq!(ctl.stats().last_error, 0x11);
    assert_eq!(ctl.planner(), &loaded);
    assert_eq!(ctl.scene(), Some(&scene));
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn obstacle_update_replaces_and_appends_up_to_the_capacity() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = loaded(&mut planner, &mut bufs);
    let mut o = ObstacleMsg::new();
    for v in [
        [2.0, 2.0, 1.0],
        [3.0, 2.0, 1.0],
        [2.0, 3.0, 1.0],
        [2.0, 2.0, 2.0],
    ] {
        o.vertices.push(v).unwrap();
    }
    let at = |index| ObstacleUpdate {
        index,
        obstacle: o.clone(),
    };
    // Replace 1, append 3.. up to the capacity (the paper scene has 3), then one past it.
    let cap = u8::try_from(MAX_OBSTACLES).unwrap();
    let indices: Vec<u8> = core::iter::once(1).chain(3..=cap).collect();
    for &index in &indices {
        ctl.link_mut()
            .inject(&frame(&CommandRef::ObstacleUpdate(&at(index))));
    }
    run_until_drained(&mut ctl);
    assert_eq!(ctl.stats().frames_ok, 1 + indices.len() as u32);
    assert_eq!(ctl.stats().commands_rejected, 1);
    let s = ctl.scene().unwrap();
    assert_eq!(s.obstacles.len(), MAX_OBSTACLES);
    assert_eq!(s.obstacles[1], o);
    for k in 3..MAX_OBSTACLES {
        assert_eq!(s.obstacles[k], o, "obstacle {k}");
    }
    assert_eq!(s.obstacles[0], paper().obstacles[0]);
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn link_input_is_bounded_per_period() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]));
    let f = frame(&CommandRef::SceneUpload(&paper()));
    assert!(f.len() > RX_BUDGET, "scene frame spans periods");
    ctl.link_mut().inject(&f);
    let r = ctl.run_period().unwrap();
    assert_eq!(r.bytes_in, RX_BUDGET);
    assert_eq!(ctl.state(), PlanState::Idle, "frame not complete yet");
    let mut periods = 1;
    while ctl.link_mut().rx_pending() > 0 {
        ctl.run_period().unwrap();
        periods += 1;
    }
    assert_eq!(periods, f.len().div_ceil(RX_BUDGET));
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn same_seed_gives_the_same_bits() {
    let run = |seed| {
        let mut p = DummyPlanner::new();
        p.load_scene(&paper()).unwrap();
        p.start(&req(seed)).unwrap();
        let mut steps = 0;
        while !p.step().unwrap() {
            steps += 1;
            assert!(steps < 100);
        }
        let mut path = heapless::Vec::new();
        (p.best(&mut path).map(f32::to_bits), p.hash(), path)
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1).1, run(2).1, "the seed enters the (placeholder) hash");
}

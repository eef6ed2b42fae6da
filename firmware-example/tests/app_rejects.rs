//! Host tests of the controller's frame rejection: corrupt, truncated, oversized, garbage and
//! unknown frames are counted by kind, change nothing (planner, scene, state) and get no
//! reply, the link resynchronises on the next valid frame, and a rejected frame in the middle
//! of a plan leaves the planning exactly as without it.

mod common;

use common::controller::{
    PAPER_SLICES, busy_pin_per_slice, loaded, new_ctl, paper, run_until_drained,
};
use common::{body, drain, fix_crc, frame, req, wire};
use embedded_hal_mock::eh1::digital::Mock as PinMock;
use firmware_example::app::{AppBuffers, RX_BUDGET};
use firmware_example::planner::{DummyPlanner, StepPlanner};
use firmware_example::protocol::{
    CommandRef, FrameError, MAX_OBSTACLES, MAX_WIRE, PlanState, msg_type,
};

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
    let pin_tx = busy_pin_per_slice();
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

//! Host tests of the application layer with embedded-hal-mock: busy pin and
//! delay transactions, the framed link (valid, corrupted, truncated, garbage,
//! oversized frames), and encode/decode round trips.

use embedded_hal::delay::DelayNs;
use embedded_hal::digital::OutputPin;
use embedded_hal_mock::eh1::delay::{CheckedDelay, NoopDelay, Transaction as DelayTx};
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as PinTx};
use firmware_example::app::{AppBuffers, Controller, RX_BUDGET};
use firmware_example::link::MemLink;
use firmware_example::planner::{DummyPlanner, StepPlanner, paper_scene};
use firmware_example::wire::{
    Algorithm, Command, CommandRef, EncodeScratch, FrameError, FrameReceiver, GridHeuristic,
    MAX_WIRE, ObstacleMsg, PlanRequest, PlanState, Preset, Reply, ReplyRef, RxEvent, SceneMsg,
    StatusMsg, WaypointsMsg, decode_command, decode_reply, encode_command, encode_reply, msg_type,
};

type Link = MemLink<4096, 4096>;
const PERIOD: u32 = 2_500_000;

fn req(seed: u64) -> PlanRequest {
    PlanRequest {
        seed,
        algorithm: Algorithm::Improved,
        preset: Preset::Paper,
    }
}

/// A complete wire frame for a command.
fn frame(cmd: &CommandRef<'_>) -> Vec<u8> {
    let mut scratch = EncodeScratch::new();
    let mut out = [0u8; MAX_WIRE + 1];
    let n = encode_command(cmd, &mut scratch, &mut out).expect("encodes");
    out[..n].to_vec()
}

/// The decoded body (type, len, payload, crc) of a command frame.
fn body(cmd: &CommandRef<'_>) -> Vec<u8> {
    let mut f = frame(cmd);
    assert_eq!(f.pop(), Some(0), "frame ends with the delimiter");
    let n = cobs::decode_in_place(&mut f).expect("valid COBS");
    f.truncate(n);
    f
}

/// Wraps an arbitrary body as a wire frame (COBS + delimiter), CRC untouched.
fn wire(body: &[u8]) -> Vec<u8> {
    let mut out = vec![0u8; cobs::max_encoding_length(body.len()) + 1];
    let n = cobs::encode(body, &mut out);
    out[n] = 0;
    out.truncate(n + 1);
    out
}

/// Recomputes the CRC of a body after editing it.
fn fix_crc(body: &mut [u8]) {
    let n = body.len();
    let crc = firmware_example::wire::FRAME_CRC.checksum(&body[..n - 2]);
    body[n - 2..].copy_from_slice(&crc.to_le_bytes());
}

struct Decoded {
    statuses: Vec<StatusMsg>,
    waypoints: Vec<WaypointsMsg>,
    bad: usize,
}

fn drain(link: &mut Link) -> Decoded {
    let mut rx = FrameReceiver::new();
    let mut slot = WaypointsMsg::new();
    let mut d = Decoded {
        statuses: vec![],
        waypoints: vec![],
        bad: 0,
    };
    while let Some(b) = link.take() {
        match rx.push(b) {
            RxEvent::Pending => {}
            RxEvent::Error(_) => d.bad += 1,
            RxEvent::Frame(n) => match decode_reply(rx.body(n), &mut slot) {
                Ok(Reply::Status(s)) => d.statuses.push(s),
                Ok(Reply::Waypoints) => d.waypoints.push(slot.clone()),
                Err(_) => d.bad += 1,
            },
        }
    }
    d
}

fn new_ctl<'a, B: OutputPin, D: DelayNs>(
    planner: &'a mut DummyPlanner,
    bufs: &'a mut AppBuffers,
    pin: B,
    delay: D,
) -> Controller<'a, DummyPlanner, B, D, Link> {
    Controller::new(planner, bufs, pin, delay, Link::new(), PERIOD)
}

/// Runs periods until the link's input is consumed; returns how many.
fn run_until_drained<B: OutputPin, D: DelayNs>(
    ctl: &mut Controller<'_, DummyPlanner, B, D, Link>,
) -> usize {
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

#[test]
fn busy_pin_brackets_every_slice_and_every_period_waits_the_fixed_delay() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let scene = paper_scene();
    let upload = frame(&CommandRef::SceneUpload(&scene));
    // The upload takes `upload_periods` periods (bounded input per period),
    // the start frame arrives in the next one, which runs the first slice;
    // the plan needs PAPER_SLICES slices; one idle period follows.
    let upload_periods = upload.len().div_ceil(RX_BUDGET);
    let periods = upload_periods + PAPER_SLICES + 1;
    let pin_tx: Vec<PinTx> = (0..PAPER_SLICES)
        .flat_map(|_| [PinTx::set(State::High), PinTx::set(State::Low)])
        .collect();
    let delay_tx: Vec<DelayTx> = (0..periods).map(|_| DelayTx::delay_ns(PERIOD)).collect();
    let mut ctl = new_ctl(
        &mut planner,
        &mut bufs,
        PinMock::new(&pin_tx),
        CheckedDelay::new(&delay_tx),
    );
    ctl.link_mut().inject(&upload);
    for _ in 0..upload_periods {
        let r = ctl.run_period().expect("period runs");
        assert!(!r.stepped);
    }
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(7))));

    let mut finished_at = None;
    for i in 0..PAPER_SLICES + 1 {
        let r = ctl.run_period().expect("period runs");
        assert_eq!(r.stepped, i < PAPER_SLICES, "slice in period {i}");
        if r.finished {
            finished_at = Some(i);
        }
    }
    assert_eq!(finished_at, Some(PAPER_SLICES - 1));
    assert_eq!(ctl.state(), PlanState::Done);

    let (mut pin, mut delay, mut link) = ctl.release();
    pin.done();
    delay.done();
    let d = drain(&mut link);
    assert_eq!(d.bad, 0);
    // Upload ack, start ack, then the final status after the waypoints.
    assert_eq!(d.statuses.len(), 3);
    assert_eq!(d.statuses[0].state, PlanState::SceneLoaded);
    assert_eq!(d.statuses[1].state, PlanState::Planning);
    let last = d.statuses[2];
    assert_eq!(last.state, PlanState::Done);
    assert_eq!(last.steps, PAPER_SLICES as u32);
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
fn idle_period_does_not_touch_the_busy_pin_but_still_waits() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let delay_tx = [DelayTx::delay_ns(PERIOD), DelayTx::delay_ns(PERIOD)];
    let mut ctl = new_ctl(
        &mut planner,
        &mut bufs,
        PinMock::new(&[]),
        CheckedDelay::new(&delay_tx),
    );
    for _ in 0..2 {
        let r = ctl.run_period().unwrap();
        assert!(!r.stepped);
    }
    assert_eq!(ctl.state(), PlanState::Idle);
    let (mut pin, mut delay, _) = ctl.release();
    pin.done();
    delay.done();
}

/// A controller with the paper scene loaded and no plan running, plus a
/// snapshot of the planner, for the rejection tests.
fn loaded<'a>(
    planner: &'a mut DummyPlanner,
    bufs: &'a mut AppBuffers,
) -> Controller<'a, DummyPlanner, PinMock, NoopDelay, Link> {
    let mut ctl = new_ctl(planner, bufs, PinMock::new(&[]), NoopDelay::new());
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&paper_scene())));
    run_until_drained(&mut ctl);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    assert_eq!(ctl.stats().frames_ok, 1);
    let _ = drain(ctl.link_mut());
    ctl
}

/// Feeds `bytes`, runs enough periods to consume them, and checks that exactly
/// `expect` rejections of `kind` were counted while nothing else changed.
fn assert_rejected(bytes: &[u8], kind: FrameError, expect: u32) {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = loaded(&mut planner, &mut bufs);
    let before = ctl.planner().clone();
    let scene_before = paper_scene();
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
    // Rejected frames get no reply (they may be line noise).
    assert_eq!(ctl.link_mut().tx_pending(), 0);

    // The link resynchronises: a valid frame right after is accepted, and
    // its status reply reports the rejection.
    ctl.link_mut().inject(&frame(&CommandRef::StatusRequest));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().frames_ok, stats_before.frames_ok + 1);
    let d = drain(ctl.link_mut());
    assert_eq!(d.statuses.len(), 1);
    assert_eq!(d.statuses[0].frames_rejected, expect);
    assert_eq!(d.statuses[0].last_error, kind.code());
    let (mut pin, _, _) = ctl.release();
    pin.done();
    assert_eq!(bufs.scene(), Some(&scene_before), "stored scene unchanged");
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
    let scene = paper_scene();
    let mut b = body(&CommandRef::SceneUpload(&scene));
    b[40] ^= 0x10; // inside the payload, CRC left as sent
    assert_rejected(&wire(&b), FrameError::BadCrc, 1);
}

#[test]
fn truncated_frame_is_rejected_and_counted() {
    let scene = paper_scene();
    let b = body(&CommandRef::SceneUpload(&scene));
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
    let (mut pin, _, _) = ctl.release();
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
    let mut scene = paper_scene();
    scene.clearance = f32::NAN;
    assert_rejected(
        &frame(&CommandRef::SceneUpload(&scene)),
        FrameError::BadPayload,
        1,
    );

    // An obstacle with 3 vertices (not a solid), CRC correct.
    let mut p = vec![msg_type::OBSTACLE_UPDATE, 0, 0, 0, 3];
    p.extend(std::iter::repeat_n(0u8, 36));
    let len = (p.len() - 3) as u16;
    p[1..3].copy_from_slice(&len.to_le_bytes());
    p.extend_from_slice(&[0, 0]);
    fix_crc(&mut p);
    assert_rejected(&wire(&p), FrameError::BadPayload, 1);
}

/// Offset of the heuristic byte in a scene upload body: type, len:u16,
/// name_len, name, main_axis, then the heuristic.
fn heuristic_at(scene: &SceneMsg) -> usize {
    3 + 1 + scene.name.len() + 1
}

#[test]
fn scene_heuristic_round_trips_and_defaults_to_ratio() {
    assert_eq!(SceneMsg::empty().heuristic, GridHeuristic::Ratio);
    assert_eq!(GridHeuristic::default(), GridHeuristic::Ratio);
    assert_eq!(paper_scene().heuristic, GridHeuristic::Ratio);
    let mut slot = SceneMsg::empty();
    for (h, byte) in [
        (GridHeuristic::Ratio, 0u8),
        (GridHeuristic::Product, 1),
        (GridHeuristic::Detour, 2),
    ] {
        assert_eq!(h.to_byte(), byte);
        assert_eq!(GridHeuristic::from_byte(byte), Some(h));
        let mut scene = paper_scene();
        scene.heuristic = h;
        let b = body(&CommandRef::SceneUpload(&scene));
        assert_eq!(b[heuristic_at(&scene)], byte, "wire byte of {h:?}");
        assert_eq!(
            decode_command(&b, &mut slot),
            Ok(Command::SceneUpload),
            "{h:?} decodes"
        );
        assert_eq!(slot, scene, "{h:?} round trip");
    }
    assert_eq!(GridHeuristic::from_byte(3), None);
}

#[test]
fn unknown_heuristic_byte_is_rejected() {
    let scene = paper_scene();
    let at = heuristic_at(&scene);
    for bad in [3u8, 0x7f, 0xff] {
        let mut b = body(&CommandRef::SceneUpload(&scene));
        assert_eq!(b[at], 0);
        b[at] = bad;
        fix_crc(&mut b);
        let mut slot = SceneMsg::empty();
        assert_eq!(
            decode_command(&b, &mut slot),
            Err(FrameError::BadPayload),
            "byte {bad}"
        );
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
    reference.load_scene(&paper_scene()).unwrap();
    reference.start(&req(5)).unwrap();
    let mut ctl = new_ctl(
        &mut planner,
        &mut bufs,
        PinMock::new(&pin_tx),
        NoopDelay::new(),
    );
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&paper_scene())));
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
    let (mut pin, _, _) = ctl.release();
    pin.done();
}

#[test]
fn commands_without_scene_or_with_bad_index_are_refused() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]), NoopDelay::new());
    let fresh = DummyPlanner::new();
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(1))));
    ctl.run_period().unwrap();
    assert_eq!(ctl.state(), PlanState::Idle);
    assert_eq!(ctl.stats().commands_rejected, 1);
    assert_eq!(ctl.stats().frames_ok, 1);
    assert_eq!(ctl.planner(), &fresh);
    let d = drain(ctl.link_mut());
    assert_eq!(d.statuses.len(), 1, "a refused command is still answered");
    assert_eq!(d.statuses[0].last_error, 0x10);

    let scene = paper_scene();
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&scene)));
    run_until_drained(&mut ctl);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    let loaded = ctl.planner().clone();
    let obstacle = scene.obstacles[0].clone();
    ctl.link_mut().inject(&frame(&CommandRef::ObstacleUpdate {
        index: 9,
        obstacle: &obstacle,
    }));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().commands_rejected, 2);
    assert_eq!(ctl.planner(), &loaded);
    let (mut pin, _, _) = ctl.release();
    pin.done();
    assert_eq!(bufs.scene(), Some(&scene));
}

#[test]
fn obstacle_update_replaces_and_appends() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = loaded(&mut planner, &mut bufs);
    let mut o = ObstacleMsg {
        vertices: heapless::Vec::new(),
    };
    for v in [
        [2.0, 2.0, 1.0],
        [3.0, 2.0, 1.0],
        [2.0, 3.0, 1.0],
        [2.0, 2.0, 2.0],
    ] {
        o.vertices.push(v).unwrap();
    }
    ctl.link_mut().inject(&frame(&CommandRef::ObstacleUpdate {
        index: 1,
        obstacle: &o,
    }));
    ctl.link_mut().inject(&frame(&CommandRef::ObstacleUpdate {
        index: 3,
        obstacle: &o,
    }));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().frames_ok, 3);
    assert_eq!(ctl.stats().commands_rejected, 0);
    let (mut pin, _, _) = ctl.release();
    pin.done();
    let s = bufs.scene().unwrap();
    assert_eq!(s.obstacles.len(), 4);
    assert_eq!(s.obstacles[1], o);
    assert_eq!(s.obstacles[3], o);
    assert_eq!(s.obstacles[0], paper_scene().obstacles[0]);
}

#[test]
fn link_input_is_bounded_per_period() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]), NoopDelay::new());
    let scene = paper_scene();
    let f = frame(&CommandRef::SceneUpload(&scene));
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
    let (mut pin, _, _) = ctl.release();
    pin.done();
}

#[test]
fn commands_round_trip_through_the_framing() {
    let scene = paper_scene();
    let obstacle = scene.obstacles[2].clone();
    let cmds = [
        CommandRef::SceneUpload(&scene),
        CommandRef::ObstacleUpdate {
            index: 2,
            obstacle: &obstacle,
        },
        CommandRef::StartPlan(PlanRequest {
            seed: u64::MAX - 3,
            algorithm: Algorithm::Classic,
            preset: Preset::Tuned,
        }),
        CommandRef::StatusRequest,
    ];
    let mut rx = FrameReceiver::new();
    let mut slot = SceneMsg::empty();
    for cmd in &cmds {
        let f = frame(cmd);
        assert!(!f[..f.len() - 1].contains(&0), "COBS removes zeros");
        let mut got = None;
        for b in &f {
            if let RxEvent::Frame(n) = rx.push(*b) {
                got = Some(decode_command(rx.body(n), &mut slot).expect("decodes"));
            }
        }
        match (cmd, got.expect("one frame")) {
            (CommandRef::SceneUpload(s), Command::SceneUpload) => assert_eq!(&slot, *s),
            (
                CommandRef::ObstacleUpdate { index, obstacle },
                Command::ObstacleUpdate {
                    index: i,
                    obstacle: o,
                },
            ) => {
                assert_eq!(*index, i);
                assert_eq!(*obstacle, &o);
            }
            (CommandRef::StartPlan(r), Command::StartPlan(g)) => assert_eq!(*r, g),
            (CommandRef::StatusRequest, Command::StatusRequest) => {}
            (c, g) => panic!("{c:?} came back as {g:?}"),
        }
    }
}

#[test]
fn replies_round_trip_through_the_framing() {
    let points: Vec<[f32; 3]> = (0..64)
        .map(|i| [i as f32 * 0.5, -1.25, f32::MIN_POSITIVE * i as f32])
        .collect();
    let status = StatusMsg {
        state: PlanState::Failed,
        last_error: 0x20,
        frames_ok: 123_456,
        frames_rejected: 7,
        commands_rejected: 2,
        steps: u32::MAX,
        best_length: Some(33.25),
    };
    let mut scratch = EncodeScratch::new();
    let mut out = [0u8; MAX_WIRE + 1];
    let mut rx = FrameReceiver::new();
    let mut slot = WaypointsMsg::new();

    let n = encode_reply(
        &ReplyRef::Waypoints {
            seed: 42,
            length: 27.5,
            hash: 0xdead_beef_0123_4567,
            points: &points,
        },
        &mut scratch,
        &mut out,
    )
    .unwrap();
    let mut got = None;
    for b in &out[..n] {
        if let RxEvent::Frame(k) = rx.push(*b) {
            got = Some(decode_reply(rx.body(k), &mut slot).unwrap());
        }
    }
    assert_eq!(got, Some(Reply::Waypoints));
    assert_eq!(slot.seed, 42);
    assert_eq!(slot.length, 27.5);
    assert_eq!(slot.hash, 0xdead_beef_0123_4567);
    assert_eq!(slot.points.as_slice(), points.as_slice());

    let n = encode_reply(&ReplyRef::Status(status), &mut scratch, &mut out).unwrap();
    let mut got = None;
    for b in &out[..n] {
        if let RxEvent::Frame(k) = rx.push(*b) {
            got = Some(decode_reply(rx.body(k), &mut slot).unwrap());
        }
    }
    assert_eq!(got, Some(Reply::Status(status)));

    // 65 waypoints do not fit the format: refused at encode, not truncated.
    let too_many = vec![[0.0f32; 3]; 65];
    assert!(
        encode_reply(
            &ReplyRef::Waypoints {
                seed: 0,
                length: 0.0,
                hash: 0,
                points: &too_many
            },
            &mut scratch,
            &mut out
        )
        .is_err()
    );
}

#[test]
fn same_seed_gives_the_same_bits() {
    let run = |seed| {
        let mut p = DummyPlanner::new();
        p.load_scene(&paper_scene()).unwrap();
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

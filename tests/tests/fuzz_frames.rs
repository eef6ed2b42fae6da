//! Fuzzing the firmware's framed link (issue 7) through its public API.
//!
//! Each case is a byte stream: valid command frames (random scenes, obstacle updates, plan
//! starts, status requests), some mutated on the wire, some mutated in the body with the
//! CRC recomputed (so the payload parser sees them), random garbage, and over-long runs.
//!
//! - The decoder (`FrameReceiver` + `decode_command`, and `decode_reply` on the same
//!   frames) never panics; every frame ends as exactly one accepted command or one
//!   `FrameError`.
//! - Every valid frame alone decodes back to the message that was encoded.
//! - One case in sixteen also goes through the real control loop: `Controller` with the real
//!   `CorePlanner` (spacearm-core's grid and colony) behind an in-memory link. Its counters
//!   must equal the decoder's count of accepted and rejected frames, and every reply it
//!   sends must decode. A plan the stream started runs for a bounded number of periods.
//!
//! Corpus: `tests/fuzz-corpus/frames/*.hex`, replayed by `corpus_frames_replay_cleanly`.

use std::convert::Infallible;

use embedded_hal::delay::DelayNs;
use embedded_hal::digital::{ErrorType, OutputPin};
use firmware_example::app::{AppBuffers, Controller};
use firmware_example::core_planner::CorePlanner;
use firmware_example::link::MemLink;
use firmware_example::planner::{StepPlanner, paper_scene};
use firmware_example::wire::{
    Algorithm, Command, CommandRef, EncodeScratch, FRAME_CRC, FrameError, FrameReceiver, MAX_WIRE,
    MainAxis, ObstacleMsg, PlanRequest, PlanState, Preset, Reply, RxEvent, SceneMsg, WaypointsMsg,
    decode_command, decode_reply, encode_command,
};
use spacearm_tests::fuzz::{self, Budget, Report, Rng};

/// A busy pin that accepts everything.
struct Pin;
impl ErrorType for Pin {
    type Error = Infallible;
}
impl OutputPin for Pin {
    fn set_low(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
    fn set_high(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
}

/// A delay that returns at once.
struct NoDelay;
impl DelayNs for NoDelay {
    fn delay_ns(&mut self, _ns: u32) {}
}

type Link = MemLink<4096, 4096>;

fn small_f32(rng: &mut Rng) -> f32 {
    if rng.one_in(12) {
        *rng.pick(&[
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
            0.0,
            -0.0,
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
        ])
    } else {
        (rng.below(41) as f32 - 10.0) * *rng.pick(&[1.0, 0.5, 0.25])
    }
}

fn vec3(rng: &mut Rng) -> [f32; 3] {
    [small_f32(rng), small_f32(rng), small_f32(rng)]
}

/// A random scene message: the paper scene with some fields redrawn.
fn scene(rng: &mut Rng) -> SceneMsg {
    let mut s = paper_scene();
    if rng.one_in(2) {
        return s;
    }
    s.name.clear();
    for _ in 0..1 + rng.below(16) {
        let _ = s.name.push(char::from(b'!' + rng.below(94) as u8));
    }
    if rng.one_in(3) {
        s.main_axis = MainAxis::StartGoal;
    }
    if rng.one_in(2) {
        s.spacing = [
            *rng.pick(&[0.5, 1.0, 2.0]),
            *rng.pick(&[0.5, 1.0, 2.0]),
            *rng.pick(&[0.5, 1.0, 2.0]),
        ];
    }
    if rng.one_in(3) {
        s.window = [rng.byte() % 5, rng.byte() % 5];
    }
    if rng.one_in(3) {
        s.start = vec3(rng);
        s.goal = vec3(rng);
    }
    if rng.one_in(4) {
        s.bounds_min = vec3(rng);
        s.bounds_max = vec3(rng);
    }
    if rng.one_in(3) {
        s.clearance = small_f32(rng);
    }
    let n = rng.below(7);
    let template = s.obstacles[0].clone();
    s.obstacles.clear();
    for _ in 0..n {
        let _ = s.obstacles.push(obstacle(rng, &template));
    }
    s
}

fn obstacle(rng: &mut Rng, template: &ObstacleMsg) -> ObstacleMsg {
    let mut o = template.clone();
    if rng.one_in(2) {
        o.vertices.clear();
        for _ in 0..4 + rng.below(5) {
            let _ = o.vertices.push(vec3(rng));
        }
    }
    o
}

/// One valid command, encoded as a wire frame (COBS + 0x00).
fn command_frame(rng: &mut Rng) -> Vec<u8> {
    let mut scratch = EncodeScratch::new();
    let mut out = vec![0u8; MAX_WIRE + 1];
    let s = scene(rng);
    let template = paper_scene().obstacles[0].clone();
    let o = obstacle(rng, &template);
    let cmd = match rng.below(8) {
        0..=2 => CommandRef::SceneUpload(&s),
        3 => CommandRef::ObstacleUpdate {
            index: rng.byte() % 8,
            obstacle: &o,
        },
        4..=6 => CommandRef::StartPlan(PlanRequest {
            seed: rng.u64() % 4,
            algorithm: *rng.pick(&[Algorithm::Improved, Algorithm::Classic, Algorithm::Optimal]),
            preset: *rng.pick(&[Preset::Paper, Preset::Tuned]),
        }),
        _ => CommandRef::StatusRequest,
    };
    let n = encode_command(&cmd, &mut scratch, &mut out).expect("valid commands encode");
    out.truncate(n);
    out
}

/// Edits the decoded body of a frame and re-frames it with a correct CRC, so that the
/// payload parser sees the damage.
fn mutate_body(rng: &mut Rng, frame: &[u8]) -> Vec<u8> {
    let mut body = frame[..frame.len() - 1].to_vec();
    let Ok(n) = cobs::decode_in_place(&mut body) else {
        return frame.to_vec();
    };
    body.truncate(n);
    // Payload edits (type byte and length too, sometimes).
    for _ in 0..1 + rng.below(3) {
        if body.len() > 5 {
            let i = if rng.one_in(4) {
                rng.below(3)
            } else {
                3 + rng.below(body.len() - 5)
            };
            body[i] = match rng.below(3) {
                0 => rng.byte(),
                1 => body[i] ^ (1 << rng.below(8)),
                _ => *rng.pick(&[0x00, 0xff, 0x7f, 0x80]),
            };
        }
    }
    if rng.one_in(4) && body.len() > 5 {
        // Shorten or lengthen the payload and keep the declared length consistent.
        let payload = body.len() - 5;
        let keep = rng.below(payload + 8);
        let mut p = body[3..3 + payload].to_vec();
        p.resize(keep, rng.byte());
        body.truncate(3);
        body.extend_from_slice(&p);
        body[1..3].copy_from_slice(&(keep.min(u16::MAX as usize) as u16).to_le_bytes());
        body.extend_from_slice(&[0, 0]);
    }
    if body.len() >= 5 {
        let at = body.len() - 2;
        let crc = FRAME_CRC.checksum(&body[..at]);
        body[at..].copy_from_slice(&crc.to_le_bytes());
    }
    let mut out = vec![0u8; cobs::max_encoding_length(body.len()) + 1];
    let n = cobs::encode(&body, &mut out);
    out.truncate(n);
    out.push(0);
    out
}

/// The byte stream of one case.
fn generate(rng: &mut Rng) -> Vec<u8> {
    let mut stream = Vec::new();
    for _ in 0..1 + rng.below(8) {
        let mut f = command_frame(rng);
        match rng.below(10) {
            0..=2 => {}
            3..=5 => f = mutate_body(rng, &f),
            6 | 7 => {
                for _ in 0..1 + rng.below(4) {
                    fuzz::mutate_bytes(rng, &mut f);
                }
            }
            8 => {
                f = (0..rng.below(64)).map(|_| rng.byte()).collect();
            }
            _ => {
                // Over-long run without a delimiter.
                f = (0..MAX_WIRE + rng.below(300))
                    .map(|_| 1 + rng.byte() % 255)
                    .collect();
                f.push(0);
            }
        }
        stream.extend_from_slice(&f);
    }
    stream
}

/// Per-kind counts of what the decoder made of a stream.
#[derive(Debug, Default, PartialEq, Eq)]
struct Tally {
    ok: u32,
    rejected: [u32; FrameError::COUNT],
}

/// Feeds a stream to a fresh receiver and the command decoder (and the reply decoder, which
/// must reject or accept without panicking too).
fn decode_stream(stream: &[u8], report: &mut Report) -> Tally {
    let mut rx = FrameReceiver::new();
    let mut slot = SceneMsg::empty();
    let mut wp = WaypointsMsg::new();
    let mut t = Tally::default();
    for &b in stream {
        match rx.push(b) {
            RxEvent::Pending => {}
            RxEvent::Error(e) => {
                t.rejected[e.index()] += 1;
                report.count(format!("frame:{e:?}"));
            }
            RxEvent::Frame(n) => {
                let body = rx.body(n);
                let _ = decode_reply(body, &mut wp);
                match decode_command(body, &mut slot) {
                    Ok(c) => {
                        t.ok += 1;
                        report.count(format!(
                            "ok:{}",
                            match c {
                                Command::SceneUpload => "scene",
                                Command::ObstacleUpdate { .. } => "obstacle",
                                Command::StartPlan(_) => "start",
                                Command::StatusRequest => "status",
                            }
                        ));
                    }
                    Err(e) => {
                        t.rejected[e.index()] += 1;
                        report.count(format!("frame:{e:?}"));
                    }
                }
            }
        }
    }
    t
}

/// A valid frame alone decodes to what was encoded (scene uploads compared field by field).
fn check_round_trip(rng: &mut Rng) -> Result<(), String> {
    let mut scratch = EncodeScratch::new();
    let mut out = vec![0u8; MAX_WIRE + 1];
    let s = scene(rng);
    let n = encode_command(&CommandRef::SceneUpload(&s), &mut scratch, &mut out)
        .map_err(|e| format!("encode: {e:?}"))?;
    let mut rx = FrameReceiver::new();
    let mut slot = SceneMsg::empty();
    let mut got = None;
    for &b in &out[..n] {
        if let RxEvent::Frame(len) = rx.push(b) {
            got = Some(decode_command(rx.body(len), &mut slot));
        }
    }
    // The encoder does not validate numbers; the decoder refuses non-finite ones and an
    // empty box or spacing. Only a scene the decoder accepts must come back unchanged.
    match got {
        Some(Ok(Command::SceneUpload)) if slot != s => Err(format!("round trip changed {s:?}")),
        Some(Ok(Command::SceneUpload)) | Some(Err(FrameError::BadPayload)) => Ok(()),
        other => Err(format!("valid frame decoded as {other:?}")),
    }
}

/// Runs a stream through the real control loop; checks its counters against `want`.
fn through_controller(stream: &[u8], want: &Tally, report: &mut Report) -> Result<(), String> {
    let mut planner: Box<CorePlanner> = Box::new(CorePlanner::new());
    let mut bufs = Box::new(AppBuffers::new());
    let mut ctl = Controller::new(&mut *planner, &mut bufs, Pin, NoDelay, Link::new(), 1000);
    let mut rest = stream;
    let mut replies = FrameReceiver::new();
    let mut wp = WaypointsMsg::new();
    let mut periods = 0;
    let mut drain = |ctl: &mut Controller<'_, CorePlanner, Pin, NoDelay, Link>,
                     report: &mut Report|
     -> Result<(), String> {
        while let Some(b) = ctl.link_mut().take() {
            match replies.push(b) {
                RxEvent::Pending => {}
                RxEvent::Frame(n) => match decode_reply(replies.body(n), &mut wp) {
                    Ok(Reply::Status(_)) => report.count("reply:status"),
                    Ok(Reply::Waypoints) => report.count("reply:waypoints"),
                    Err(e) => return Err(format!("the firmware sent a bad reply: {e:?}")),
                },
                RxEvent::Error(e) => return Err(format!("the firmware sent a bad frame: {e:?}")),
            }
        }
        Ok(())
    };
    while !rest.is_empty() || ctl.link_mut().rx_pending() > 0 {
        let n = ctl.link_mut().inject(rest);
        rest = &rest[n..];
        ctl.run_period()
            .map_err(|e| format!("period failed: {e:?}"))?;
        drain(&mut ctl, report)?;
        periods += 1;
        if periods > 10_000 {
            return Err("link never drained".into());
        }
    }
    let stats = *ctl.stats();
    let got = Tally {
        ok: stats.frames_ok,
        rejected: stats.rejected,
    };
    if &got != want {
        return Err(format!("controller counted {got:?}, decoder {want:?}"));
    }
    // Let a started plan run to its end (100 iterations for both presets), bounded.
    for _ in 0..150 {
        if ctl.state() != firmware_example::wire::PlanState::Planning {
            break;
        }
        ctl.run_period()
            .map_err(|e| format!("period failed: {e:?}"))?;
        drain(&mut ctl, report)?;
    }
    report.count(format!("state:{:?}", ctl.state()));
    Ok(())
}

fn exercise(stream: &[u8], controller: bool, report: &mut Report) -> Result<(), String> {
    let tally = decode_stream(stream, report);
    if controller {
        through_controller(stream, &tally, report)?;
    }
    Ok(())
}

#[test]
fn fuzz_frame_decoder_and_control_loop_never_panic() {
    let budget = Budget::from_env();
    let report = fuzz::run(
        "frames",
        &budget,
        |rng, report| {
            check_round_trip(rng)?;
            let stream = generate(rng);
            let controller = rng.one_in(16);
            exercise(&stream, controller, report)
        },
        |seed| {
            let mut rng = Rng::new(seed);
            let _ = check_round_trip(&mut rng);
            fuzz::to_hex(&generate(&mut rng)).into_bytes()
        },
    );
    report.finish("frames", &budget);
}

#[test]
fn corpus_frames_replay_cleanly() {
    let files = fuzz::corpus_files("frames", "hex");
    assert!(files.len() >= 5, "corpus too small: {files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        let bytes = fuzz::parse_hex(&text).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        exercise(&bytes, true, &mut Report::default())
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}

/// Encodes one command as a wire frame.
fn frame_of(cmd: &CommandRef<'_>) -> Vec<u8> {
    let mut scratch = EncodeScratch::new();
    let mut out = vec![0u8; MAX_WIRE + 1];
    let n = encode_command(cmd, &mut scratch, &mut out).expect("valid commands encode");
    out.truncate(n);
    out
}

/// Feeds `frames` to the controller, one period per chunk the link takes, then runs
/// `extra` more periods (or until the plan ends, when `extra` is `None`).
fn feed(
    ctl: &mut Controller<'_, CorePlanner, Pin, NoDelay, Link>,
    frames: &[u8],
    extra: Option<usize>,
) {
    let mut rest = frames;
    while !rest.is_empty() || ctl.link_mut().rx_pending() > 0 {
        let n = ctl.link_mut().inject(rest);
        rest = &rest[n..];
        ctl.run_period().expect("period");
        while ctl.link_mut().take().is_some() {}
    }
    let periods = extra.unwrap_or(1_000);
    for _ in 0..periods {
        if extra.is_none() && ctl.state() != PlanState::Planning {
            break;
        }
        ctl.run_period().expect("period");
        while ctl.link_mut().take().is_some() {}
    }
}

/// A scene that passes every check and that only the grid build can refuse (the paper
/// scene without obstacles has more live points than `SmallGrid` holds) costs the planner
/// its grid, whose memory the build reuses. The controller loads its stored scene again
/// and restarts the running plan with the same request: the plan ends with the result of
/// an undisturbed one, and the refusal is counted. (Before, the plan ended as `Failed`,
/// error 0x20: `tests/fuzz-corpus/frames/refused-update-while-planning.hex`.)
#[test]
fn a_scene_only_the_grid_build_refuses_keeps_the_running_plan() {
    let scene = paper_scene();
    let mut empty = paper_scene();
    empty.obstacles.clear();
    let start = PlanRequest {
        seed: 1,
        algorithm: Algorithm::Improved,
        preset: Preset::Paper,
    };
    let mut setup = frame_of(&CommandRef::SceneUpload(&scene));
    setup.extend(frame_of(&CommandRef::StartPlan(start)));

    let mut planner: Box<CorePlanner> = Box::new(CorePlanner::new());
    let mut bufs = Box::new(AppBuffers::new());
    let mut ctl = Controller::new(&mut *planner, &mut bufs, Pin, NoDelay, Link::new(), 1000);
    feed(&mut ctl, &setup, None);
    assert_eq!(ctl.state(), PlanState::Done);
    let undisturbed = ctl.planner().hash().expect("finished plan");

    let mut planner: Box<CorePlanner> = Box::new(CorePlanner::new());
    let mut bufs = Box::new(AppBuffers::new());
    let mut ctl = Controller::new(&mut *planner, &mut bufs, Pin, NoDelay, Link::new(), 1000);
    feed(&mut ctl, &setup, Some(10));
    assert_eq!(ctl.state(), PlanState::Planning, "10 of 100 iterations in");
    feed(
        &mut ctl,
        &frame_of(&CommandRef::SceneUpload(&empty)),
        Some(0),
    );
    assert_eq!(ctl.stats().commands_rejected, 1, "the upload is refused");
    assert!(
        ctl.planner().has_scene(),
        "the stored scene is loaded again"
    );
    assert_eq!(ctl.state(), PlanState::Planning, "the plan goes on");
    assert_eq!(ctl.scene(), Some(&scene), "the stored scene is the old one");
    feed(&mut ctl, &[], None);
    assert_eq!(ctl.state(), PlanState::Done);
    assert_eq!(
        ctl.planner().hash(),
        Some(undisturbed),
        "same result as undisturbed"
    );
}

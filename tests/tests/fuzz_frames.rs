//! Fuzzing the firmware's link (issues 7 and 16) through its public API.
//!
//! Each case is a byte stream of frames both ways: valid commands (random scenes, obstacle
//! updates, starts, status requests) and replies (status, waypoints), some mutated on the wire,
//! some in the body with the CRC made right again (so the payload parsers see the damage),
//! random garbage and over-long runs. Checked, on every frame:
//!
//! - the receiver agrees with an independent de-framer (the `cobs` crate's whole-buffer
//!   `decode_in_place` plus the length limit) on every segment between delimiters;
//! - `decode_command` and `decode_reply`, and every message's own parser applied to the payload
//!   whatever its type (`SceneUpload` + `SceneMsg::parse_into`, `ObstacleUpdate::parse`,
//!   `MoverUpdate::parse` (against an independent reading of its layout), `PlanRequest::parse`,
//!   the status request, `StatusMsg::parse`, `WaypointsMsg::parse_into`),
//!   never panic; a refusal leaves the caller's slot exactly as it was (a sentinel value); an
//!   accepted payload emits back to the same bytes;
//! - one case in sixteen also goes through the real control loop (`Controller` with the real
//!   `CorePlanner` behind an in-memory link): its counters equal the decoder's, every reply it
//!   sends decodes, and a plan the stream started runs for a bounded number of periods.
//!
//! Corpus: `tests/fuzz-corpus/frames/*.hex`, replayed by `corpus_frames_replay_cleanly`.

use firmware_example::app::{AppBuffers, Controller, NoBusyPin};
use firmware_example::core_planner::CorePlanner;
use firmware_example::link::MemLink;
use firmware_example::paper::paper_scene;
use firmware_example::protocol::scene::SceneUpload;
use firmware_example::protocol::{
    Command, CommandRef, EncodeScratch, Frame, FrameError, FrameReceiver, Heuristic, MAX_WIRE,
    MoverUpdate, ObstacleUpdate, PlanRequest, PlanState, Reply, RxEvent, SceneMsg, StatusMsg,
    WaypointsMsg, decode_command, decode_reply, encode_command, status,
};
use spacearm_tests::frames::{generate, scene};
use spacearm_tests::frames_ref::{reference_frames, reference_mover_update};
use spacearm_tests::fuzz::{self, Budget, Report, Rng};

type Link = MemLink<4096, 4096>;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every message parser on one payload: no panic, the slot untouched on refusal, an accepted
/// payload emitted back to the same bytes.
fn check_parsers(payload: &[u8], report: &mut Report) -> Result<(), String> {
    let mut sentinel = paper_scene(Heuristic::Product);
    sentinel.name.clear();
    let _ = sentinel.name.push_str("SENTINEL");
    sentinel.window = [9, 9];
    let mut slot = sentinel.clone();
    match SceneUpload::new_checked(payload).and_then(|v| SceneMsg::parse_into(&v, &mut slot)) {
        Err(_) if slot != sentinel => return Err("a refused scene changed the slot".into()),
        Err(_) => {}
        Ok(()) => {
            report.count("parse:scene");
            let mut again = vec![0u8; payload.len() + 8];
            let n = slot
                .emit(&mut again)
                .map_err(|e| format!("re-emit scene: {e}"))?;
            if again[..n] != *payload {
                return Err(format!("scene re-emits differently: {slot:?}"));
            }
        }
    }
    if let Ok(u) = ObstacleUpdate::parse(payload) {
        report.count("parse:obstacle");
        let mut again = vec![0u8; payload.len() + 8];
        let n = u
            .emit(&mut again)
            .map_err(|e| format!("re-emit obstacle: {e}"))?;
        if again[..n] != *payload {
            return Err(format!("obstacle update re-emits differently: {u:?}"));
        }
    }
    let reference = reference_mover_update(payload);
    match MoverUpdate::parse(payload) {
        Ok(u) => {
            report.count("parse:movers");
            let mine = (
                u.time(),
                u.movers()
                    .iter()
                    .flat_map(|m| [m.shift, m.velocity].concat())
                    .collect::<Vec<f64>>(),
            );
            if reference.as_ref().map(|(t, v)| (t.to_bits(), bits(v)))
                != Some((mine.0.to_bits(), bits(&mine.1)))
            {
                return Err(format!(
                    "mover update accepted, reference says {reference:?}"
                ));
            }
            let mut again = vec![0u8; payload.len() + 8];
            let n = u
                .emit(&mut again)
                .map_err(|e| format!("re-emit movers: {e}"))?;
            if again[..n] != *payload {
                return Err(format!("mover update re-emits differently: {u:?}"));
            }
        }
        Err(_) if reference.is_some() => {
            return Err(format!(
                "mover update refused, reference accepts {reference:?}"
            ));
        }
        Err(_) => {}
    }
    if let Ok(r) = PlanRequest::parse(payload) {
        report.count("parse:start");
        let mut again = [0u8; 16];
        let n = r
            .emit(&mut again)
            .map_err(|e| format!("re-emit start: {e}"))?;
        if again[..n] != *payload {
            return Err(format!("start re-emits differently: {r:?}"));
        }
    }
    if status::parse_request(payload).is_ok() && !payload.is_empty() {
        return Err("a status request with a payload".into());
    }
    if let Ok(s) = StatusMsg::parse(payload) {
        report.count("parse:status");
        let mut again = [0u8; 32];
        let n = s
            .emit(&mut again)
            .map_err(|e| format!("re-emit status: {e}"))?;
        // Without a length the length bytes are not kept (emitted as 0.0).
        let keep = if s.best_length.is_some() { n } else { n - 4 };
        if again[..keep] != payload[..keep] {
            return Err(format!("status re-emits differently: {s:?}"));
        }
    }
    let mut wp_sentinel = WaypointsMsg::new();
    wp_sentinel.seed = 7;
    wp_sentinel.length = 1.5;
    let _ = wp_sentinel.points.push([1.0, 2.0, 3.0]);
    let mut wp = wp_sentinel.clone();
    match WaypointsMsg::parse_into(payload, &mut wp) {
        Err(_) if wp != wp_sentinel => return Err("refused waypoints changed the slot".into()),
        Err(_) => {}
        Ok(()) => {
            report.count("parse:waypoints");
            let mut again = vec![0u8; payload.len() + 8];
            let n = wp
                .emit(&mut again)
                .map_err(|e| format!("re-emit waypoints: {e}"))?;
            if again[..n] != *payload {
                return Err("waypoints re-emit differently".into());
            }
        }
    }
    Ok(())
}

/// Per-kind counts of what the command decoder made of a stream.
#[derive(Debug, Default, PartialEq, Eq)]
struct Tally {
    ok: u32,
    rejected: [u32; FrameError::COUNT],
}

/// Feeds a stream to a fresh receiver and every decoder; checks the receiver against the
/// reference de-framer and the decoders against the untouched-slot and round-trip rules.
fn decode_stream(stream: &[u8], report: &mut Report) -> Result<Tally, String> {
    let mut rx = FrameReceiver::new();
    let mut got: Vec<Result<Vec<u8>, FrameError>> = Vec::new();
    let mut t = Tally::default();
    let sentinel = paper_scene(Heuristic::Detour);
    for &b in stream {
        match rx.push(b) {
            RxEvent::Pending => {}
            RxEvent::Error(e) => {
                got.push(Err(e));
                t.rejected[e.index()] += 1;
                report.count(format!("frame:{e:?}"));
            }
            RxEvent::Frame(n) => {
                let body = rx.body(n);
                got.push(Ok(body.to_vec()));
                if let Ok(frame) = Frame::new_checked(body) {
                    check_parsers(frame.payload(), report)?;
                }
                let mut wp = WaypointsMsg::new();
                if let Ok(r) = decode_reply(body, &mut wp) {
                    report.count(format!(
                        "reply:{}",
                        if r == Reply::Waypoints {
                            "waypoints"
                        } else {
                            "status"
                        }
                    ));
                }
                let mut slot = sentinel.clone();
                match decode_command(body, &mut slot) {
                    Ok(c) => {
                        t.ok += 1;
                        report.count(match c {
                            Command::SceneUpload => "ok:scene",
                            Command::ObstacleUpdate(_) => "ok:obstacle",
                            Command::StartPlan(_) => "ok:start",
                            Command::MoverUpdate(_) => "ok:movers",
                            Command::StatusRequest => "ok:status",
                        });
                    }
                    Err(e) => {
                        if slot != sentinel {
                            return Err(format!("a refused frame ({e:?}) changed the scene slot"));
                        }
                        t.rejected[e.index()] += 1;
                        report.count(format!("frame:{e:?}"));
                    }
                }
            }
        }
    }
    let want = reference_frames(stream);
    if got != want {
        return Err(format!(
            "receiver {got:?}\n differs from the reference de-framer {want:?}"
        ));
    }
    Ok(t)
}

/// A valid frame alone decodes to what was encoded (scene uploads compared field by field).
fn check_round_trip(rng: &mut Rng) -> Result<(), String> {
    let s = scene(rng);
    let mut scratch = EncodeScratch::new();
    let mut out = vec![0u8; MAX_WIRE + 1];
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
    // The encoder does not validate numbers; the decoder refuses non-finite ones and an empty
    // box or spacing. Only a scene the decoder accepts must come back unchanged.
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
    let mut ctl = Controller::new(&mut *planner, &mut bufs, NoBusyPin, Link::new());
    let mut rest = stream;
    let mut replies = FrameReceiver::new();
    let mut wp = WaypointsMsg::new();
    let mut drain = |ctl: &mut Controller<'_, CorePlanner, NoBusyPin, Link>,
                     report: &mut Report|
     -> Result<(), String> {
        while let Some(b) = ctl.link_mut().take() {
            match replies.push(b) {
                RxEvent::Pending => {}
                RxEvent::Frame(n) => match decode_reply(replies.body(n), &mut wp) {
                    Ok(Reply::Status(_)) => report.count("sent:status"),
                    Ok(Reply::Waypoints) => report.count("sent:waypoints"),
                    Err(e) => return Err(format!("the firmware sent a bad reply: {e:?}")),
                },
                RxEvent::Error(e) => return Err(format!("the firmware sent a bad frame: {e:?}")),
            }
        }
        Ok(())
    };
    let mut periods = 0;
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
        if ctl.state() != PlanState::Planning {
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
    let tally = decode_stream(stream, report)?;
    if controller {
        through_controller(stream, &tally, report)?;
    }
    Ok(())
}

#[test]
fn fuzz_frame_decoders_and_control_loop_never_panic() {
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
    // Every parser must have accepted something, or the generator no longer reaches them.
    for what in [
        "parse:scene",
        "parse:obstacle",
        "parse:movers",
        "parse:start",
        "parse:status",
        "parse:waypoints",
    ] {
        assert!(
            report.outcomes.get(what).is_some_and(|n| *n > 0) || report.cases < 50,
            "{what} never accepted in {} cases",
            report.cases
        );
    }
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

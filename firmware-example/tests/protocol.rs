//! Host tests of the link protocol through its public API: every message round trips, the
//! bytes are the documented layout (built here by hand from the crate docs' table), and a
//! failed decode leaves the caller's slot exactly as it was.

mod common;

use common::{body, fix_crc, frame};
use firmware_example::paper::paper_scene;
use firmware_example::protocol::{
    Algorithm, Command, CommandRef, EncodeScratch, FrameError, FrameReceiver, Heuristic,
    MAX_REPLY_BODY, MAX_REPLY_WIRE, MAX_WAYPOINTS, MAX_WIRE, MainAxis, ObstacleMsg, ObstacleUpdate,
    PlanRequest, PlanState, Preset, Reply, ReplyRef, RxEvent, SceneMsg, StatusMsg, WaypointsMsg,
    decode_command, decode_reply, encode_reply,
};

/// Frame bodies found in a hex stream.
fn bodies(bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut rx = FrameReceiver::new();
    let mut out = Vec::new();
    for &b in bytes {
        if let RxEvent::Frame(n) = rx.push(b) {
            out.push(rx.body(n).to_vec());
        }
    }
    out
}

/// The paper scene's upload payload written field by field from the crate docs' table (not
/// with the crate's layout tables).
fn paper_payload_by_hand(s: &SceneMsg) -> Vec<u8> {
    let mut p = vec![s.name.len() as u8];
    p.extend_from_slice(s.name.as_bytes());
    p.push(0); // main_axis x
    p.push(0); // heuristic ratio
    for v in [s.bounds_min, s.bounds_max, s.spacing] {
        for c in v {
            p.extend_from_slice(&c.to_le_bytes());
        }
    }
    p.extend_from_slice(&s.window);
    p.extend_from_slice(&s.clearance.to_le_bytes());
    for v in [s.start, s.goal] {
        for c in v {
            p.extend_from_slice(&c.to_le_bytes());
        }
    }
    p.push(s.obstacles.len() as u8);
    for o in &s.obstacles {
        p.push(o.vertices.len() as u8);
        for v in &o.vertices {
            for c in v {
                p.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    p
}

#[test]
fn the_scene_upload_is_the_documented_layout() {
    let scene = paper_scene(Heuristic::Ratio);
    let b = body(&CommandRef::SceneUpload(&scene));
    assert_eq!(b[0], 0x01);
    let len = usize::from(u16::from_le_bytes([b[1], b[2]]));
    assert_eq!(&b[3..3 + len], paper_payload_by_hand(&scene).as_slice());

    let mut slot = SceneMsg::empty();
    assert_eq!(decode_command(&b, &mut slot), Ok(Command::SceneUpload));
    assert_eq!(slot, scene);
}

#[test]
fn commands_round_trip_through_the_framing() {
    let mut scene = paper_scene(Heuristic::Detour);
    scene.main_axis = MainAxis::StartGoal;
    scene.window = [3, 1];
    let update = ObstacleUpdate {
        index: 2,
        obstacle: scene.obstacles[2].clone(),
    };
    let cmds = [
        CommandRef::SceneUpload(&scene),
        CommandRef::ObstacleUpdate(&update),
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
            (CommandRef::ObstacleUpdate(u), Command::ObstacleUpdate(g)) => assert_eq!(*u, &g),
            (CommandRef::StartPlan(r), Command::StartPlan(g)) => assert_eq!(*r, g),
            (CommandRef::StatusRequest, Command::StatusRequest) => {}
            (c, g) => panic!("{c:?} came back as {g:?}"),
        }
    }
}

#[test]
fn every_heuristic_byte_round_trips_and_ratio_is_the_default() {
    assert_eq!(SceneMsg::empty().heuristic, Heuristic::Ratio);
    let mut slot = SceneMsg::empty();
    for (h, byte) in [
        (Heuristic::Ratio, 0u8),
        (Heuristic::Product, 1),
        (Heuristic::Detour, 2),
    ] {
        let scene = paper_scene(h);
        let b = body(&CommandRef::SceneUpload(&scene));
        assert_eq!(b[3 + 1 + scene.name.len() + 1], byte, "wire byte of {h:?}");
        assert_eq!(decode_command(&b, &mut slot), Ok(Command::SceneUpload));
        assert_eq!(slot, scene, "{h:?} round trip");
    }
}

fn waypoints(n: usize) -> WaypointsMsg {
    let mut w = WaypointsMsg::new();
    w.seed = 42;
    w.length = 27.5;
    w.hash = 0xdead_beef_0123_4567;
    for i in 0..n {
        w.points
            .push([i as f32 * 0.5, -1.25, f32::MIN_POSITIVE * i as f32])
            .unwrap();
    }
    w
}

/// Encodes `reply` with the flight side's buffers, sized for the largest reply only.
fn reply_body(reply: &ReplyRef<'_>) -> Vec<u8> {
    let mut scratch = EncodeScratch::<MAX_REPLY_BODY>::new();
    let mut out = [0u8; MAX_REPLY_WIRE + 1];
    let n = encode_reply(reply, &mut scratch, &mut out).unwrap();
    bodies(&out[..n]).remove(0)
}

#[test]
fn replies_round_trip_through_the_framing() {
    let w = waypoints(MAX_WAYPOINTS);
    let status = StatusMsg {
        state: PlanState::Failed,
        last_error: 0x20,
        frames_ok: 123_456,
        frames_rejected: 7,
        commands_rejected: 2,
        steps: u32::MAX,
        overruns: 3,
        best_length: Some(33.25),
    };
    let mut slot = WaypointsMsg::new();
    let b = reply_body(&ReplyRef::Waypoints(&w));
    assert_eq!(b.len(), 5 + 21 + 12 * MAX_WAYPOINTS);
    assert_eq!(decode_reply(&b, &mut slot), Ok(Reply::Waypoints));
    assert_eq!(slot, w);
    let b = reply_body(&ReplyRef::Status(status));
    assert_eq!(decode_reply(&b, &mut slot), Ok(Reply::Status(status)));
    // The status payload in the documented order.
    assert_eq!(b[3], 4);
    assert_eq!(b[4], 0x20);
    assert_eq!(&b[5..9], &123_456u32.to_le_bytes());
    assert_eq!(&b[21..25], &3u32.to_le_bytes());
    assert_eq!(b[25], 1);
    assert_eq!(&b[26..30], &33.25f32.to_le_bytes());
}

/// A scene slot no decode of these tests would produce.
fn sentinel_scene() -> SceneMsg {
    let mut s = paper_scene(Heuristic::Product);
    s.name.clear();
    s.name.push_str("SENTINEL").unwrap();
    s.clearance = 1234.5;
    s.window = [7, 7];
    s.obstacles.truncate(1);
    s
}

/// Every single-byte change (with the CRC made right again) and every truncation of a valid
/// frame that the decoder refuses leaves the slot as it was.
#[test]
fn a_failed_decode_leaves_the_slot_untouched() {
    let mut scene = paper_scene(Heuristic::Ratio);
    scene.obstacles.push(scene.obstacles[1].clone()).unwrap();
    let good = body(&CommandRef::SceneUpload(&scene));
    let sentinel = sentinel_scene();
    let mut refused = 0;
    let mut check = |b: &[u8]| {
        let mut slot = sentinel.clone();
        match decode_command(b, &mut slot) {
            Err(_) => {
                assert_eq!(slot, sentinel, "changed by a refused frame {b:02x?}");
                refused += 1;
            }
            Ok(Command::SceneUpload) => assert_ne!(slot, sentinel),
            Ok(other) => panic!("a scene became {other:?}"),
        }
    };
    for i in 3..good.len() - 2 {
        for v in [0x00, 0xff, 0x7f, 0x80, 0x01, good[i] ^ 0x40] {
            let mut b = good.clone();
            b[i] = v;
            fix_crc(&mut b);
            check(&b);
        }
    }
    for cut in 0..good.len() {
        let mut b = good[..cut].to_vec();
        if b.len() >= 5 {
            let len = (b.len() - 5) as u16;
            b[1..3].copy_from_slice(&len.to_le_bytes());
            fix_crc(&mut b);
        }
        check(&b);
    }
    // Most changes are refused: a NaN, a bad count, an unknown byte, a name byte...
    assert!(refused > 300, "only {refused} refused");

    // The same for the ground's waypoints slot.
    let good = reply_body(&ReplyRef::Waypoints(&waypoints(5)));
    let sentinel = waypoints(2);
    let mut refused = 0;
    for i in 3..good.len() - 2 {
        for v in [0xff, 0x7f, 0x80, 0x00] {
            let mut b = good.clone();
            b[i] = v;
            fix_crc(&mut b);
            let mut slot = sentinel.clone();
            if decode_reply(&b, &mut slot).is_err() {
                assert_eq!(slot, sentinel);
                refused += 1;
            }
        }
    }
    assert!(refused > 20, "only {refused} refused");
}

#[test]
fn more_waypoints_than_the_planner_holds_are_refused() {
    let b = reply_body(&ReplyRef::Waypoints(&waypoints(MAX_WAYPOINTS)));
    // Claim one point more and carry it: refused, not cut.
    let mut p = b[3..b.len() - 2].to_vec();
    p[20] += 1;
    p.extend_from_slice(&[0; 12]);
    let mut long = vec![0x82];
    long.extend_from_slice(&(p.len() as u16).to_le_bytes());
    long.extend_from_slice(&p);
    long.extend_from_slice(&[0, 0]);
    fix_crc(&mut long);
    let mut slot = WaypointsMsg::new();
    assert_eq!(decode_reply(&long, &mut slot), Err(FrameError::BadPayload));
    assert!(slot.points.is_empty());
}

#[test]
fn an_obstacle_update_needs_a_solid() {
    let mut o = ObstacleMsg::new();
    for v in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        o.vertices.push(v).unwrap();
    }
    let u = ObstacleUpdate {
        index: 0,
        obstacle: o,
    };
    let mut scratch = EncodeScratch::new();
    let mut out = [0u8; MAX_WIRE + 1];
    assert!(
        firmware_example::protocol::encode_command(
            &CommandRef::ObstacleUpdate(&u),
            &mut scratch,
            &mut out
        )
        .is_err(),
        "three vertices are refused at encode"
    );
}

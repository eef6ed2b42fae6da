//! Link byte streams for the firmware's fuzz target (`tests/tests/fuzz_frames.rs`): valid
//! commands and replies from random messages, mutated on the wire or in the body (with the CRC
//! made right, so the payload parsers see the damage), garbage and over-long runs.

use firmware_example::capacity::MOVERS;
use firmware_example::paper::paper_scene;
use firmware_example::protocol::{
    CommandRef, EncodeScratch, FRAME_CRC, Heuristic, MAX_WIRE, MainAxis, MoverUpdate, ObstacleMsg,
    ObstacleUpdate, PlanRequest, PlanState, ReplyRef, SceneMsg, StatusMsg, WaypointsMsg,
    encode_command, encode_reply,
};
use spacearm_core::motion::MoverState;
use spacearm_core::params::{Algorithm, Choice, Preset};

use crate::fuzz::{self, Rng};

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
pub fn scene(rng: &mut Rng) -> SceneMsg {
    let mut s = paper_scene(*rng.pick(Heuristic::ALL));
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
        s.spacing = [0; 3].map(|_| *rng.pick(&[0.5, 1.0, 2.0]));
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
    let template = s.obstacles[0].clone();
    s.obstacles.clear();
    for _ in 0..rng.below(5) {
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

fn small_f64(rng: &mut Rng) -> f64 {
    (rng.below(81) as f64 - 40.0) * *rng.pick(&[1.0, 0.1, 0.25, 1e-9])
}

/// A random mover update: 0..=MOVERS movers, finite numbers (the mutations make the rest).
fn mover_update(rng: &mut Rng) -> MoverUpdate {
    let states: Vec<MoverState> = (0..rng.below(MOVERS + 1))
        .map(|_| MoverState {
            shift: [0; 3].map(|_| small_f64(rng)),
            velocity: [0; 3].map(|_| small_f64(rng)),
        })
        .collect();
    let t = small_f64(rng).abs();
    MoverUpdate::new_checked(t, &states).expect("finite updates are valid")
}

fn waypoints(rng: &mut Rng) -> WaypointsMsg {
    let mut w = WaypointsMsg::new();
    w.seed = rng.u64();
    w.length = f32::from_bits(rng.u64() as u32);
    w.hash = rng.u64();
    for _ in 0..rng.below(26) {
        let _ = w.points.push(vec3(rng));
    }
    w
}

fn status_msg(rng: &mut Rng) -> StatusMsg {
    StatusMsg {
        state: *rng.pick(PlanState::ALL),
        last_error: rng.byte(),
        frames_ok: rng.u64() as u32,
        frames_rejected: rng.u64() as u32,
        commands_rejected: rng.u64() as u32,
        steps: rng.u64() as u32,
        overruns: rng.u64() as u32,
        best_length: rng.one_in(2).then(|| small_f32(rng)),
    }
}

/// One valid message (a command, or in one case of four a reply), encoded as a wire frame.
fn message_frame(rng: &mut Rng) -> Vec<u8> {
    let mut scratch = EncodeScratch::new();
    let mut out = vec![0u8; MAX_WIRE + 1];
    if rng.one_in(4) {
        let w = waypoints(rng);
        let reply = if rng.one_in(2) {
            ReplyRef::Waypoints(&w)
        } else {
            ReplyRef::Status(status_msg(rng))
        };
        let n = encode_reply(&reply, &mut scratch, &mut out).expect("valid replies encode");
        out.truncate(n);
        return out;
    }
    let s = scene(rng);
    let template = paper_scene(Heuristic::Ratio).obstacles[0].clone();
    let u = ObstacleUpdate {
        index: rng.byte() % 8,
        obstacle: obstacle(rng, &template),
    };
    let movers = mover_update(rng);
    let cmd = match rng.below(9) {
        0..=2 => CommandRef::SceneUpload(&s),
        3 => CommandRef::ObstacleUpdate(&u),
        8 => CommandRef::MoverUpdate(&movers),
        4..=6 => CommandRef::StartPlan(PlanRequest {
            seed: rng.u64() % 4,
            algorithm: *rng.pick(Algorithm::ALL),
            preset: *rng.pick(Preset::ALL),
        }),
        _ => CommandRef::StatusRequest,
    };
    let n = encode_command(&cmd, &mut scratch, &mut out).expect("valid commands encode");
    out.truncate(n);
    out
}

/// Edits the decoded body of a frame and re-frames it with a correct CRC, so that the payload
/// parsers see the damage.
fn mutate_body(rng: &mut Rng, frame: &[u8]) -> Vec<u8> {
    let mut body = frame[..frame.len() - 1].to_vec();
    let Ok(n) = cobs::decode_in_place(&mut body) else {
        return frame.to_vec();
    };
    body.truncate(n);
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
pub fn generate(rng: &mut Rng) -> Vec<u8> {
    let mut stream = Vec::new();
    for _ in 0..1 + rng.below(8) {
        let mut f = message_frame(rng);
        match rng.below(10) {
            0..=2 => {}
            3..=5 => f = mutate_body(rng, &f),
            6 | 7 => {
                for _ in 0..1 + rng.below(4) {
                    fuzz::mutate_bytes(rng, &mut f);
                }
            }
            8 => f = (0..rng.below(64)).map(|_| rng.byte()).collect(),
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

//! Helpers shared by the host tests: frames as the ground sends them, a reply drain, the
//! loopback link type.
#![allow(dead_code)] // each test file uses its own subset

pub mod controller;

use firmware_example::link::MemLink;
use firmware_example::protocol::{
    Algorithm, CommandRef, EncodeScratch, FRAME_CRC, FrameReceiver, MAX_WIRE, PlanRequest, Preset,
    Reply, RxEvent, StatusMsg, WaypointsMsg, decode_reply, encode_command,
};

/// The link the tests drive the controller through.
pub type Link = MemLink<4096, 4096>;

/// A paper-preset improved request with `seed`.
pub fn req(seed: u64) -> PlanRequest {
    PlanRequest {
        seed,
        algorithm: Algorithm::Improved,
        preset: Preset::Paper,
    }
}

/// A complete wire frame for a command.
pub fn frame(cmd: &CommandRef<'_>) -> Vec<u8> {
    let mut scratch = EncodeScratch::new();
    let mut out = [0u8; MAX_WIRE + 1];
    let n = encode_command(cmd, &mut scratch, &mut out).expect("encodes");
    out[..n].to_vec()
}

/// The decoded body (type, len, payload, crc) of a command frame.
pub fn body(cmd: &CommandRef<'_>) -> Vec<u8> {
    let mut f = frame(cmd);
    assert_eq!(f.pop(), Some(0), "frame ends with the delimiter");
    let n = cobs::decode_in_place(&mut f).expect("valid COBS");
    f.truncate(n);
    f
}

/// Wraps an arbitrary body as a wire frame (COBS + delimiter), CRC untouched.
pub fn wire(body: &[u8]) -> Vec<u8> {
    let mut out = vec![0u8; cobs::max_encoding_length(body.len()) + 1];
    let n = cobs::encode(body, &mut out);
    out[n] = 0;
    out.truncate(n + 1);
    out
}

/// Recomputes the CRC of a body after editing it.
pub fn fix_crc(body: &mut [u8]) {
    let n = body.len();
    let crc = FRAME_CRC.checksum(&body[..n - 2]);
    body[n - 2..].copy_from_slice(&crc.to_le_bytes());
}

/// The replies found on the link.
pub struct Decoded {
    pub statuses: Vec<StatusMsg>,
    pub waypoints: Vec<WaypointsMsg>,
    pub bad: usize,
}

/// Decodes every reply waiting on the link.
pub fn drain(link: &mut Link) -> Decoded {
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

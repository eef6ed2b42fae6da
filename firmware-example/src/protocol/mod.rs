//! The link protocol: COBS framing, CRC-16, one module per message.
//!
//! The named choices a message carries (main axis, grid heuristic, algorithm, preset) are the
//! core's own definitions (`spacearm_core::params`), with the core's wire codes; only the
//! reported [`PlanState`] is the firmware's.
//!
//! Each message module has its layout as a table of named byte ranges (`layout`), a checked
//! view of a received payload (`new_checked` validates the structure once, so the accessors
//! cannot fail) and its value type (the `Repr`) with `parse` and `emit` side by side, both
//! reading the same table. Everything works on fixed-capacity buffers and returns typed
//! errors: no input, however hostile, can make these functions panic or allocate, and a failed
//! decode leaves the caller's slot as it was. The ground station's halves (command encoders,
//! reply decoders) are behind the `ground` feature: the flight image cannot link them.
//!
//! # Wire format
//!
//! ```text
//! wire  = COBS(body) 0x00                  0x00 delimits frames, never occurs inside
//! body  = type:u8 len:u16le payload[len] crc:u16le
//! crc   = CRC-16/IBM-3740 ("CCITT-FALSE": poly 0x1021, init 0xFFFF, no reflect,
//!         xorout 0) over type, len and payload
//! ```
//!
//! All numbers are little-endian; reals are IEEE-754 `f32` and must be finite unless said
//! otherwise. `len <= MAX_PAYLOAD` (862: the largest scene upload); an encoded frame longer
//! than [`MAX_WIRE`] bytes is dropped up to the next 0x00. COBS framing resynchronises at
//! every delimiter, so a damaged frame costs only itself. The capacities are the planner's
//! ([`crate::capacity`]): 8 obstacles of 4..=8 vertices, 25 waypoints.
//!
//! | type | direction | module | payload |
//! |------|-----------|--------|---------|
//! | 0x01 scene upload | ground -> fw | [`scene`] | `name_len:u8 (1..=16) name (printable ASCII, no '=') main_axis:u8 (0 x, 1 start-goal) heuristic:u8 (0 ratio, 1 product, 2 detour) bounds_min:3f bounds_max:3f spacing:3f window:2u8 clearance:f start:3f goal:3f n_obst:u8 (<=8) { n_vert:u8 (4..=8) vert:3f * n_vert } * n_obst` |
//! | 0x02 obstacle update | ground -> fw | [`obstacle`] | `index:u8 n_vert:u8 vert:3f * n_vert` (index = count appends) |
//! | 0x03 start plan | ground -> fw | [`start`] | `seed:u64 algorithm:u8 (0 improved, 1 classic, 2 optimal) preset:u8 (0 paper, 1 tuned)` |
//! | 0x04 status request | ground -> fw | [`status`] | empty |
//! | 0x05 mover update | ground -> fw | [`movers`] | `time:f64 (>= 0) n:u8 (<= MOVERS) { shift:3f64 velocity:3f64 } * n` (`f64`: see the module) |
//! | 0x81 status | fw -> ground | [`status`] | `state:u8 (0 idle, 1 scene, 2 planning, 3 done, 4 failed) last_error:u8 frames_ok:u32 frames_rejected:u32 commands_rejected:u32 steps:u32 overruns:u32 has_len:u8 len:f` |
//! | 0x82 waypoints | fw -> ground | [`waypoints`] | `seed:u64 length:f hash:u64 n:u8 (<=25) point:3f * n` |
//!
//! Rejections are checked in this order and counted per kind ([`FrameError`]): COBS invalid,
//! oversized (wire too long or `len > MAX_PAYLOAD`), truncated (body shorter than `len` + 5),
//! longer than declared, CRC mismatch, unknown type, malformed payload. A rejected frame
//! never reaches the planner. Every accepted command is answered with a status frame; a
//! finished plan sends a waypoints frame then a status frame.

pub mod command;
mod error;
pub mod field;
pub mod frame;
#[cfg(feature = "ground")]
pub mod ground;
pub mod movers;
pub mod obstacle;
pub mod receiver;
pub mod reply;
pub mod scene;
pub mod start;
pub mod status;
pub mod waypoints;

pub use command::{Command, decode_command};
pub use error::{EncodeError, FrameError};
pub use frame::{EncodeScratch, FRAME_CRC, FRAME_OVERHEAD, Frame, msg_type};
#[cfg(feature = "ground")]
pub use ground::{CommandRef, Reply, decode_reply, encode_command};
pub use movers::MoverUpdate;
pub use obstacle::{ObstacleMsg, ObstacleUpdate};
pub use receiver::{FrameReceiver, RxEvent};
pub use reply::{ReplyRef, encode_reply};
pub use scene::SceneMsg;
pub use spacearm_core::params::{Algorithm, Heuristic, MainAxis, Preset};
pub use start::PlanRequest;
pub use status::{PlanState, StatusMsg};
pub use waypoints::WaypointsMsg;

use crate::capacity;

/// Longest scene name, in bytes (printable ASCII only: it is printed in `PLAN` lines).
pub const MAX_NAME: usize = 16;
/// Most obstacles a scene may hold: the planner's [`capacity::SCENE_OBSTACLES`].
pub const MAX_OBSTACLES: usize = capacity::SCENE_OBSTACLES;
/// Most vertices per obstacle: the planner's [`capacity::OBSTACLE_VERTICES`].
pub const MAX_VERTICES: usize = capacity::OBSTACLE_VERTICES;
/// Fewest vertices per obstacle.
pub const MIN_VERTICES: usize = capacity::MIN_VERTICES;
/// Most waypoints a plan may report: the planner's [`capacity::PATH_POINTS`].
pub const MAX_WAYPOINTS: usize = capacity::PATH_POINTS;

/// A one-byte code through `from_code` (the core's choices' and [`PlanState`]'s decoder): an
/// unknown byte is a malformed payload.
fn decode<T>(from_code: fn(u8) -> Option<T>, code: u8) -> Result<T, FrameError> {
    from_code(code).ok_or(FrameError::BadPayload)
}

const fn max(a: usize, b: usize) -> usize {
    if a > b { a } else { b }
}

/// Largest payload a frame may carry: the largest message (a scene upload of
/// [`MAX_OBSTACLES`] obstacles of [`MAX_VERTICES`] vertices with the longest name).
pub const MAX_PAYLOAD: usize = max(
    max(scene::layout::MAX_LEN, waypoints::layout::MAX_LEN),
    max(
        max(status::layout::LEN, start::layout::LEN),
        max(obstacle::layout::UPDATE_MAX_LEN, movers::layout::MAX_LEN),
    ),
);
/// Largest decoded frame body.
pub const MAX_BODY: usize = MAX_PAYLOAD + FRAME_OVERHEAD;
/// Largest COBS-encoded frame, without the trailing 0x00 delimiter.
pub const MAX_WIRE: usize = cobs::max_encoding_length(MAX_BODY);
/// Largest payload the flight side sends: a reply (status or waypoints), far less than a
/// scene upload, so its transmit buffers are sized by this.
pub const MAX_REPLY_PAYLOAD: usize = max(waypoints::layout::MAX_LEN, status::layout::LEN);
/// Largest reply frame body.
pub const MAX_REPLY_BODY: usize = MAX_REPLY_PAYLOAD + FRAME_OVERHEAD;
/// Largest COBS-encoded reply frame, without the trailing 0x00 delimiter.
pub const MAX_REPLY_WIRE: usize = cobs::max_encoding_length(MAX_REPLY_BODY);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_payload_limit_is_the_largest_message() {
        // name_len, name, axis, heuristic, bounds and spacing, window, clearance, start and
        // goal, n_obst; then per obstacle n_vert and its vertices.
        let header = 1 + MAX_NAME + 1 + 1 + 3 * 12 + 2 + 4 + 2 * 12 + 1;
        assert_eq!(header, 86);
        let obstacle = 1 + 12 * MAX_VERTICES;
        assert_eq!(scene::layout::MAX_LEN, header + MAX_OBSTACLES * obstacle);
        assert_eq!(MAX_PAYLOAD, 862, "the figure in the module docs");
        assert_eq!(MAX_PAYLOAD, scene::layout::MAX_LEN);
        assert_eq!(waypoints::layout::MAX_LEN, 21 + 12 * MAX_WAYPOINTS);
        assert!(MAX_PAYLOAD <= usize::from(u16::MAX));
    }
}

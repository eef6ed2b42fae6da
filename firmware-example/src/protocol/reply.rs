//! The flight side's transmit path: one spacecraft-to-ground reply out as a wire frame.

use super::EncodeError;
use super::frame::{EncodeScratch, msg_type};
use super::status::StatusMsg;
use super::waypoints::WaypointsMsg;

/// A spacecraft-to-ground message to encode, borrowing its payload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplyRef<'a> {
    /// Status.
    Status(StatusMsg),
    /// Waypoints of a finished plan.
    Waypoints(&'a WaypointsMsg),
}

/// Encodes a reply as a complete wire frame (COBS bytes plus the trailing 0x00) into `out`;
/// returns its length.
pub fn encode_reply<const BODY: usize>(
    reply: &ReplyRef<'_>,
    scratch: &mut EncodeScratch<BODY>,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let payload = scratch.payload_mut();
    let (ty, len) = match reply {
        ReplyRef::Status(s) => (msg_type::STATUS, s.emit(payload)?),
        ReplyRef::Waypoints(w) => (msg_type::WAYPOINTS, w.emit(payload)?),
    };
    scratch.encode(ty, len, out)
}

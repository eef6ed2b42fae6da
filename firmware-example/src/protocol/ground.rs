//! The ground station's side of the link: commands out, replies in. Behind the `ground`
//! feature, so the flight image cannot call it; the QEMU scenario (its loopback ground
//! station) and the tests enable it.

use super::frame::{EncodeScratch, Frame, msg_type};
use super::movers::MoverUpdate;
use super::obstacle::ObstacleUpdate;
use super::scene::SceneMsg;
use super::start::PlanRequest;
use super::status::StatusMsg;
use super::waypoints::WaypointsMsg;
use super::{EncodeError, FrameError};

/// A ground-to-spacecraft message to encode, borrowing its payload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CommandRef<'a> {
    /// Replace the scene; planning stops until the next start.
    SceneUpload(&'a SceneMsg),
    /// Replace obstacle `index` (or append it when `index` equals the count).
    ObstacleUpdate(&'a ObstacleUpdate),
    /// Start planning the loaded scene.
    StartPlan(PlanRequest),
    /// The moving obstacles' places and velocities at an update.
    MoverUpdate(&'a MoverUpdate),
    /// Ask for a status reply.
    StatusRequest,
}

/// Encodes a command as a complete wire frame (COBS bytes plus the trailing 0x00) into
/// `out`; returns its length.
pub fn encode_command(
    cmd: &CommandRef<'_>,
    scratch: &mut EncodeScratch,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let payload = scratch.payload_mut();
    let (ty, len) = match cmd {
        CommandRef::SceneUpload(s) => (msg_type::SCENE_UPLOAD, s.emit(payload)?),
        CommandRef::ObstacleUpdate(u) => (msg_type::OBSTACLE_UPDATE, u.emit(payload)?),
        CommandRef::StartPlan(r) => (msg_type::START_PLAN, r.emit(payload)?),
        CommandRef::MoverUpdate(u) => (msg_type::MOVER_UPDATE, u.emit(payload)?),
        CommandRef::StatusRequest => (msg_type::STATUS_REQUEST, 0),
    };
    scratch.encode(ty, len, out)
}

/// A decoded spacecraft-to-ground message; waypoints are decoded into a caller-provided
/// [`WaypointsMsg`] slot (see [`decode_reply`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reply {
    /// Status.
    Status(StatusMsg),
    /// Waypoints were decoded into the slot.
    Waypoints,
}

/// Decodes a frame body (already COBS-decoded) as a reply. Waypoints are decoded into
/// `slot`; on `Err` the slot is exactly as it was.
pub fn decode_reply(body: &[u8], slot: &mut WaypointsMsg) -> Result<Reply, FrameError> {
    let frame = Frame::new_checked(body)?;
    let payload = frame.payload();
    match frame.msg_type() {
        msg_type::STATUS => Ok(Reply::Status(StatusMsg::parse(payload)?)),
        msg_type::WAYPOINTS => {
            WaypointsMsg::parse_into(payload, slot)?;
            Ok(Reply::Waypoints)
        }
        _ => Err(FrameError::UnknownType),
    }
}
